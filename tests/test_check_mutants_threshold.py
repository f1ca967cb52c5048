"""Tests written to kill the mutants of certify/check/replay_threshold.py that survived mutmut 3.8.1
(runs 6, 6d and 7; docs/mutation-testing.md lists the runs and the mutants shown equivalent).

Each test pins the documented behaviour of one function of the checker's replay of the Condition 4.a
threshold certificate, with exact expected values or whole messages; its docstring names the
mutants it kills (mutmut's numbers; replay_threshold.py did not change from run 6d to run 7, so they
agree, and the run-7 tests say which run).
"""

import copy
import json
from fractions import Fraction
from pathlib import Path

import pytest

from certify.check import replay_threshold as R
from certify.check.errors import CheckFailure
from certify.model.canonical import content_hash

ROOT = Path(__file__).resolve().parent.parent
ARCHIVED = ROOT / "certificates" / "condition4" / "threshold.json"
F = Fraction


def _doc():
    return json.loads(ARCHIVED.read_text())


def _content():
    return _doc()["certificate"]


def _file_failure(path):
    with pytest.raises(CheckFailure) as info:
        R.verify_threshold_file(path)
    return str(info.value)


def _failure(content):
    with pytest.raises(CheckFailure) as info:
        R.verify_threshold_content(content)
    return str(info.value)


# ------------------------------------------------------------------ the file and the result line


def test_threshold_result_line_in_full():
    """The OK line of the archived certificate, every note joined by '; ' and the region's polynomials
    written term by term (kills ThresholdResult.line 3, _show_poly 2-4)."""
    assert R.verify_threshold_file(ARCHIVED).line() == (
        "OK condition 4.a threshold: sigma in (9/320, 19/48) exactly (paper: sigma >= 29/1024); the paper's "
        "29/1024 is inside it; at c = -1 (C = 25/64) lambda = 1/4 is a simple root and the other three have "
        "modulus < 1/4; the admissible C at c in [-1, 1] is below (349/960) + (-9/320) c^1 + (-1/960) c^2 "
        "(lambda = 1/4) and above (-143/320) + (3/64) c^1 + (-1/960) c^2 (lambda = -1/4) for c >= c_x, above "
        "the smaller root of D3 (a complex pair on |lambda| = 1/4) for c <= c_x, c_x in [17867/65536, "
        "4467/16384]")
    assert R._show_poly((F(0), F(2), F(0), F(-1, 3))) == "(2) c^1 + (-1/3) c^3"


def test_threshold_file_is_read_by_the_envelope_reader(tmp_path):
    """verify_threshold_file reads through envelope.read_document with the threshold schema: a valence
    certificate, a non-JSON file, an edited file and a missing one are refused by their whole messages."""
    valence = ROOT / "certificates" / "novara-romani" / "N005.json"
    assert _file_failure(valence) == "unknown schema 'certify-certificate/1' (expected certify-threshold/1)"
    bad = tmp_path / "threshold.json"
    bad.write_text("{")
    assert _file_failure(bad).startswith("not a JSON file (truncated or corrupted): ")
    doc = _doc()
    doc["certificate"]["claim"]["sigma_upper"] = "19/49"
    bad.write_text(json.dumps(doc))
    assert _file_failure(bad) == "content_sha256 does not match the content (the file was edited or corrupted)"
    assert _file_failure(tmp_path / "absent.json") == "cannot read (No such file or directory)"
    doc["content_sha256"] = content_hash(doc["certificate"])
    bad.write_text(json.dumps(doc))
    assert _file_failure(bad) == "claim sigma_upper: 19/49 is not the exact root of point 10"


# ------------------------------------------------------------------ the region (_check_region, _sign_pattern)


def _edited(edit):
    content = _content()
    edit(content)
    return content


@pytest.mark.parametrize("edit,message", [
    (lambda c: c.__setitem__("region", []), "region: expected an object, found list"),
    (lambda c: c["region"].pop("signs"), "region: missing 'signs'"),
    (lambda c: c["region"].__setitem__("ends", []), "region ends: expected an object, found list"),
    (lambda c: c["region"]["ends"].pop("L1"), "region ends: missing 'L1'"),
    (lambda c: c["region"]["ends"].__setitem__("U4", [1]), "region end U4 coefficient 0: expected a rational 'p/q', found int"),
    (lambda c: c["region"].__setitem__("switch", []), "region switch: expected an object, found list"),
    (lambda c: c["region"]["switch"].pop("interval"), "region switch: missing 'interval'"),
    (lambda c: c["region"]["switch"].__setitem__("poly", "x"), "region switch poly: expected a list, found str"),
])
def test_region_records_refused_by_whole_message(edit, message):
    """Malformed region data, each named in full (kills _check_region 3, 6, 7, 11, 12, 21, 24, 25, 28, 29, 42, 48,
    51, 52, 55, 56, 63)."""
    assert _failure(_edited(edit)) == message


def _p(*coeffs):
    return tuple(F(x) for x in coeffs)


@pytest.mark.parametrize("g,m,lo,hi,expected", [
    ((), _p(0, 1), F(0), F(0), None),                                    # the zero polynomial
    (_p(1), _p(0, 1), F(0), F(0), (1, 1)),                               # a constant
    (_p(-2, 0, 1), _p(0, 1), F(0), F(0), (-1, -1)),                      # c^2 - 2: roots outside [-1, 1]
    (_p(F(-1, 4), 0, 1), _p(F(-1, 2), 1), F(1, 4), F(3, 4), None),       # two roots inside, same signs at the ends
    (_p(F(1, 4), -1, 1), _p(F(-1, 2), 1), F(1, 4), F(3, 4), None),       # a double root inside
    (_p(F(-1, 2), 1), _p(F(-1, 2), 1), F(1, 4), F(3, 4), (-1, 1)),       # one root, at c_x
    (_p(F(-1, 2), 1), _p(F(-1, 2), 1), F(1, 2), F(3, 4), (-1, 1)),       # ... at the lower end of its interval
    (_p(F(-1, 2), 1), _p(F(-1, 3), 1), F(3, 10), F(2, 5), None),         # one root, not c_x
    (_p(-1, 1), _p(-1, 1), F(1, 2), F(1), None),                         # c - 1: zero at c = 1
    (_p(F(-1, 2), F(1, 2), 1), _p(F(-1, 2), F(1, 2), 1), F(1, 4), F(3, 4), None),   # (c + 1)(c - 1/2): zero at -1
])
def test_sign_pattern_cases(g, m, lo, hi, expected):
    """(sign on [-1, c_x), sign on (c_x, 1]) only for g nonzero at +-1 with no root in [-1, 1] (same signs) or
    exactly one, simple, at the root c_x of m in [lo, hi] (opposite signs); else None (kills _sign_pattern 1, 2,
    9, 10, 12, 18, 20, 29, 36, 46, 48, 49, 53-55, 65, 77)."""
    assert R._sign_pattern(g, m, lo, hi) == expected


def test_linear_root_needs_one_linear_term_with_a_constant_coefficient():
    """C(c) = -P_0(c) / P_1 for P = P_0(c) + P_1 C, P_1 a constant; C^2 + C and c C + 1 are refused by their
    whole message (kills _linear_root 9, 12)."""
    P = {(0, 0): F(1, 2), (2, 0): F(3), (0, 1): F(2)}                   # 1/2 + 3 c^2 + 2 C
    assert R._linear_root(P, "end") == _p(F(-1, 4), 0, F(-3, 2))
    for bad in ({(0, 1): F(1), (0, 2): F(1)}, {(1, 1): F(1), (0, 0): F(1)}):
        with pytest.raises(CheckFailure) as info:
            R._linear_root(bad, "region end X")
        assert str(info.value) == "region end X: not linear in C with a constant coefficient"


def _switch(poly, interval):
    return lambda c: c["region"].__setitem__("switch", {"poly": poly, "interval": interval})


NOT_ISOLATED = "region: the switch interval does not isolate one root of its polynomial inside (-1, 1)"


@pytest.mark.parametrize("edit,message", [
    (lambda c: c["region"]["switch"].__setitem__("poly", [0.5]),
     "region switch poly coefficient 0: expected a rational 'p/q', found float"),
    (lambda c: c["region"]["switch"].__setitem__("interval", ["0"]), "region switch interval: 1 entries, 2 required"),
    # a linear switch polynomial passes this test and fails on the signs (kills _check_region 86, 87)
    (_switch(["-17867/65536", "1"], ["17867/65536", "17867/65536"]),
     "region signs[0]: D3 at C = L0(c) does not have the signs (-1, 1)"),
    # c_x must lie strictly inside (-1, 1) (kills 90-92, 94)
    (_switch(["3/2", "1"], ["-3/2", "-3/2"]), NOT_ISOLATED),
    (_switch(["1", "1"], ["-1", "-1"]), NOT_ISOLATED),
    (_switch(["-1", "1"], ["1", "1"]), NOT_ISOLATED),
    (_switch(["-3/2", "1"], ["3/2", "3/2"]), NOT_ISOLATED),
    (lambda c: c["region"].__setitem__("signs", 3), "region signs: expected a list, found int"),
    (lambda c: c["region"]["signs"].pop(), "region signs: 14 entries, 15 required"),
    (lambda c: c["region"]["signs"].__setitem__(0, []), "region signs[0]: expected an object, found list"),
    (lambda c: c["region"]["signs"][0].pop("left"), "region signs[0]: missing 'left'"),
    # Condition at c = -1 (kills _check_c_minus_one 3, 6, 7, 11, 12, 26, 31-33, 41-43, 64, 68, 73, 74)
    (lambda c: c.__setitem__("c_minus_one", []), "c_minus_one: expected an object, found list"),
    (lambda c: c["c_minus_one"].pop("C"), "c_minus_one: missing 'C'"),
    (lambda c: c["c_minus_one"].__setitem__("C", "1/4"), "c_minus_one: C must be 25/64"),
    (lambda c: c["c_minus_one"].__setitem__("C", 0.39), "c_minus_one C: expected a rational 'p/q', found float"),
    (lambda c: c["c_minus_one"].__setitem__("q", [0.5]), "c_minus_one q coefficient 0: expected a rational 'p/q', found float"),
    (lambda c: c["c_minus_one"].__setitem__("q", ["1"]), "c_minus_one: the recorded quartic is wrong"),
])
def test_switch_signs_and_c_minus_one_refused_by_whole_message(edit, message):
    """The region's switch point and sign records, and the record at c = -1, each malformed datum named in
    full (kills _check_region 68, 69, 72, 77, 78, 101, 105, 112, 113, 117, 120 and the mutants listed by case)."""
    assert _failure(_edited(edit)) == message


def _sign_entry(i, key, value):
    return lambda c: c["region"]["signs"][i].__setitem__(key, value)


@pytest.mark.parametrize("edit,message", [
    # a repeated entry would leave a required sign check out (kills _check_region 153, 156)
    (lambda c: c["region"]["signs"].__setitem__(1, copy.deepcopy(c["region"]["signs"][0])),
     "region signs[1]: ('L0', 'D3') is not required or repeated"),
    (_sign_entry(0, "condition", "a0"), "region signs[0]: ('L0', 'a0') is not required or repeated"),       # 150
    (_sign_entry(0, "end", "X9"), "region signs[0] end: 'X9' is not one of ['L0', 'L1', 'U4']"),         # 134, 135, 138
    (_sign_entry(0, "condition", "a9"),
     "region signs[0] condition: 'a9' is not one of ['D3', 'a0', 'a1', 'a2', 'a3', 'a4']"),            # 142, 143, 146
    (_sign_entry(0, "poly", ["1"]), "region signs[0]: ('L0', 'D3') polynomial is wrong"),                # 165
    (_sign_entry(0, "poly", [0.5]), "region signs[0] poly coefficient 0: expected a rational 'p/q', found float"),  # 169
])
def test_region_sign_entries_refused_by_whole_message(edit, message):
    """Each of the fifteen sign records is required once, for a known end and condition, with the recomputed
    polynomial."""
    assert _failure(_edited(edit)) == message


# ------------------------------------------------------------------ c = -1: the split at z = 1, Routh-Hurwitz for cubics


def _roots_poly(*roots):
    out = (F(1),)
    for r in roots:
        out = R._mul(out, (-F(r), F(1)))
    return out


def test_split_at_one():
    """q = (z - 1) cubic with z = 1 simple: the cubic; z = 1 not a root, or a double root, refused by name
    (kills _split_at_one's rem and multiple-root checks: cubic(2) or != 1 in place of cubic(1) != 0)."""
    assert R._split_at_one(_roots_poly(1, F(1, 2), F(-1, 3), 2)) == _roots_poly(F(1, 2), F(-1, 3), 2)
    assert R._split_at_one(_roots_poly(1, 2, 3, 4)) == _roots_poly(2, 3, 4)          # cubic(2) = 0: still simple at 1
    for q, message in ((_roots_poly(2, 3, 4, 5), "z = 1 is not a root"), (_roots_poly(1, 1, 2, 3), "z = 1 is a multiple root")):
        with pytest.raises(CheckFailure) as info:
            R._split_at_one(q)
        assert str(info.value) == "c_minus_one: " + message
    cubic = R._split_at_one((F(-1), F(0), F(0), F(0), F(1)))                        # z^4 - 1 = (z - 1)(z^3 + z^2 + z + 1)
    assert cubic == (F(1), F(1), F(1), F(1)) and R._eval(cubic, F(1)) == 4


@pytest.mark.parametrize("roots,stable", [
    ((F(1, 2), F(-1, 2), F(1, 3)), True), ((F(9, 10), F(-9, 10), 0), True),
    ((F(1, 2), F(1, 2), 2), False), ((1, 0, 0), False), ((-1, 0, 0), False),         # a root on the circle: b0 or b3 = 0
    ((F(-11, 10), 0, 0), False), ((F(1, 2), F(1, 3), F(-3, 2)), False),
])
def test_hurwitz_cubic_known_cases(roots, stable):
    """Routh-Hurwitz for real cubics: the transformed coefficients of a cubic with all roots in the open unit
    disc are returned; any root on or outside the circle is refused by name (kills the mutants of b_i > 0,
    b1 b2 > b0 b3 and the default 0 of a vanishing coefficient)."""
    cubic = _roots_poly(*roots)
    if stable:
        b = R._hurwitz_cubic(cubic)
        assert len(b) == 4 and all(x > 0 for x in b) and b[1] * b[2] > b[0] * b[3]
        assert b[0] == -R._eval(cubic, F(-1)) and b[3] == R._eval(cubic, F(1))          # w -> infinity, w = 0
    else:
        with pytest.raises(CheckFailure) as info:
            R._hurwitz_cubic(cubic)
        assert str(info.value) == "c_minus_one: the cubic is not Hurwitz-stable after the Moebius map"


def test_hurwitz_cubic_against_float_roots():
    """Every monic cubic z^3 + a z^2 + b z + c with a, b, c in {-3/2, -1, ..., 3/2} (343 cubics): stable by
    Routh-Hurwitz iff numpy's roots all have modulus < 1 (cases within 1e-9 of the circle left out)."""
    import itertools
    import numpy as np
    grid = [F(k, 2) for k in range(-3, 4)]
    seen = {True: 0, False: 0}
    for a, b, c in itertools.product(grid, repeat=3):
        r = max(abs(np.roots([1.0, float(a), float(b), float(c)])))
        if abs(r - 1) < 1e-9:
            continue
        try:
            R._hurwitz_cubic((c, b, a, F(1)))
            got = True
        except CheckFailure:
            got = False
        assert got == (r < 1), (a, b, c, r)
        seen[got] += 1
    assert seen[True] > 10 and seen[False] > 100


@pytest.mark.parametrize("edit,message", [
    (lambda c: c["c_minus_one"].__setitem__("cubic", ["1"]), "c_minus_one: the recorded cubic is wrong"),
    (lambda c: c["c_minus_one"].__setitem__("cubic", [0.5]), "c_minus_one cubic coefficient 0: expected a rational 'p/q', found float"),
    (lambda c: c["c_minus_one"].__setitem__("cubic_hurwitz", [0.5, "1", "1", "1"]),
     "c_minus_one cubic_hurwitz: expected a rational 'p/q', found float"),
    (lambda c: c["c_minus_one"].__setitem__("cubic_hurwitz", ["1"]), "c_minus_one cubic_hurwitz: 1 entries, 4 required"),
    (lambda c: c["c_minus_one"].__setitem__("cubic_hurwitz", 3), "c_minus_one cubic_hurwitz: expected a list, found int"),
    (lambda c: c["c_minus_one"].__setitem__("cubic_hurwitz", ["1", "1", "1", "1"]), "c_minus_one: the recorded transformed cubic is wrong"),
])
def test_c_minus_one_records_by_whole_message(edit, message):
    """The recorded cubic and its transform at c = -1, each malformed or wrong datum named in full."""
    assert _failure(_edited(edit)) == message


# ------------------------------------------------------------------ the claim and the truth at critical points


def _claim_edit(key, value):
    return lambda c: c["claim"].__setitem__(key, value)


@pytest.mark.parametrize("edit,message", [
    (lambda c: c.__setitem__("claim", []), "claim: expected an object, found list"),
    (lambda c: c["claim"].pop("sigma_upper"), "claim: missing 'sigma_upper'"),
    (_claim_edit("lower_point", -1), "claim lower_point: -1 is outside 0..12"),
    (_claim_edit("lower_point", 0), "cell 1: admissible is False, the claim says otherwise"),
    (_claim_edit("lower_point", 12), "claim upper_point: 10 is outside 13..12"),
    (_claim_edit("lower_point", 13), "claim lower_point: 13 is outside 0..12"),
    (_claim_edit("upper_point", 7), "claim upper_point: 7 is outside 8..12"),
    (_claim_edit("upper_point", 8), "cell 9: admissible is True, the claim says otherwise"),
    (_claim_edit("upper_point", 12), "cell 11: admissible is False, the claim says otherwise"),
    (_claim_edit("upper_point", 13), "claim upper_point: 13 is outside 8..12"),
    (_claim_edit("sigma_lower", 0.5), "claim sigma_lower: expected a rational 'p/q', found float"),
    (_claim_edit("sigma_lower", "1/3"), "claim sigma_lower: 1/3 is not the exact root of point 7"),
    (_claim_edit("paper_sigma", 0.5), "claim paper_sigma: expected a rational 'p/q', found float"),
    (_claim_edit("paper_sigma", "1/2"), "claim paper_sigma: 1/2 is not the paper's 29/2^10"),
])
def test_claim_refused_by_whole_message(edit, message):
    """The claimed admissible interval: its point indices within range (lower in 0..n-1, upper above it),
    the cells and points it calls admissible the replayed ones, its ends the exact roots, the paper's
    29/2^10 (kills _check_claim 3, 6, 7, 11, 12, 26-28, 32, 35-39, 42-44, 48, 51-56, 72, 85, 89, 97, 102, 103)."""
    assert _failure(_edited(edit)) == message


def _truth_case(P, f, left=(True, 1), right=(True, 1), comp="resultant", own=True):
    """_point_truth at point 0 of condition a0 with P(c, sigma), the critical polynomial f of the point, and
    the (truth, sign at c = 1) of the cells on both sides."""
    pt = ("a0" if own else "a1", comp, F(0), F(0), None)
    return lambda rule: R._point_truth(0, pt, {"a0": (P, {comp: f})}, [{"a0": left}, {"a0": right}], "a0", rule)


def _truth_failure(case, rule):
    with pytest.raises(CheckFailure) as info:
        case(rule)
    return str(info.value)


def test_point_truth_resultant_rule():
    """The rule 'resultant' holds at a root sigma* of f when P(1, .) > 0 there and Res_sigma(P, f), a polynomial
    in c, has no root in [-1, 1]: P = sigma + c gives Res(P, sigma - 2) = c + 2 (applies), Res(P, sigma) = c (a root
    at 0: refused, kills _point_truth 84, 87), Res(P, sigma - 1) = c + 1 (a root at c = -1 exactly: refused,
    kills 93), Res(sigma, sigma) = 0 (79); P(1, .) < 0 there refuses the rule (58)."""
    P = {(0, 1): F(1), (1, 0): F(1)}                                            # sigma + c
    assert _truth_case(P, (F(-2), F(1)))("resultant") is True
    for root in (F(3, 2), F(-3, 2)):              # Res = c - 3/2 and c + 3/2: roots outside [-1, 1] (kills 105, 107)
        assert _truth_case(P, (root, F(1)))("resultant") is True
    prefix = "point 0, condition a0: "
    for f in ((F(0), F(1)), (F(-1), F(1))):
        assert _truth_failure(_truth_case(P, f), "resultant") == (
            prefix + "the resultant has a root in c in [-1, 1]; the rule does not apply")
    assert _truth_failure(_truth_case({(0, 1): F(1)}, (F(0), F(1))), "resultant") == (
        prefix + "the resultant in sigma vanishes identically")
    assert _truth_failure(_truth_case(P, (F(-2), F(1)), left=(True, -1)), "resultant") == (
        prefix + "rule 'resultant' needs P(1, .) > 0 there")


def test_point_truth_other_rules_by_whole_message():
    """'cell' at a point that is not critical for the condition needs the same truth on both sides (kills
    _point_truth 8, 18); 'c=1' only at a root of P(1, .) (29); 'sign_at_1' needs P(1, .) < 0; 'undecided' gives
    None; an unknown rule is refused."""
    P = {(0, 1): F(1), (1, 0): F(1)}
    other = _truth_case(P, (F(-2), F(1)), left=(True, 1), right=(False, 1), own=False)
    assert _truth_failure(other, "cell") == (
        "point 0, condition a0: its truth differs on the two sides of a point that is not critical for it")
    assert _truth_failure(_truth_case(P, (F(-2), F(1))), "c=1") == (
        "point 0, condition a0: rule 'c=1' at a root of the resultant polynomial")
    assert _truth_case(P, (F(-2), F(1)), comp="c=1")("c=1") is False
    assert _truth_case(P, (F(-2), F(1)), left=(False, -1))("sign_at_1") is False
    assert _truth_failure(_truth_case(P, (F(-2), F(1))), "sign_at_1") == (
        "point 0, condition a0: rule 'sign_at_1' but P(1, .) > 0 there")
    assert _truth_case(P, (F(-2), F(1)))("undecided") is None
    assert _truth_failure(_truth_case(P, (F(-2), F(1))), "guess") == "point 0, condition a0: unknown rule 'guess'"


def test_check_claim_point_inside_the_interval_must_be_admissible():
    """Three points, the cells between points 0 and 2 admissible, point 1 not: the claim (points 0 to 2)
    is refused at point 1 by its whole message (kills _check_claim 72)."""
    yes = {c: (True, 1) for c in R.CONDITIONS}
    no = dict(yes, a0=(False, 1))
    points = [("a0", "c=1", F(k), F(k), F(k)) for k in range(3)]
    claim = {"lower_point": 0, "upper_point": 2, "sigma_lower": "0", "sigma_upper": "2", "paper_sigma": "29/1024"}
    assert R._check_claim({"claim": claim}, points, [no, yes, yes, no], [False, True, False]) == (F(0), F(2), F(29, 1024))
    with pytest.raises(CheckFailure) as info:
        R._check_claim({"claim": claim}, points, [no, yes, yes, no], [False, False, False])
    assert str(info.value) == "point 1: admissible is False, the claim says otherwise"


# ------------------------------------------------------------------ points, cells and the primitives they use


@pytest.mark.parametrize("edit,message", [
    (lambda c: c.__setitem__("points", 3), "points: expected a list, found int"),
    (lambda c: c.__setitem__("points", c["points"] * 20), "points: 260 entries exceed the limit 256"),
    (lambda c: c["points"].__setitem__(0, []), "point 0: expected an object, found list"),
    (lambda c: c["points"][0].pop("interval"), "point 0: missing 'interval'"),
    (lambda c: c["points"][0].__setitem__("condition", "a9"), "point 0 condition: 'a9' is not one of ['D3', 'a0', 'a1', 'a2', 'a3', 'a4']"),
    (lambda c: c["points"][0].__setitem__("component", "c=2"), "point 0 component: 'c=2' is not one of ['c=-1', 'c=1', 'resultant']"),
    (lambda c: c["points"][0].__setitem__("interval", ["1"]), "point 0 interval: 1 entries, 2 required"),
    (lambda c: c["points"][0].__setitem__("interval", [0.5, "1"]), "point 0 interval (lower): expected a rational 'p/q', found float"),
    (lambda c: c["points"][0].__setitem__("interval", ["1", 0.5]), "point 0 interval (upper): expected a rational 'p/q', found float"),
    (lambda c: c["points"][0].__setitem__("interval", ["1", "0"]), "point 0 interval: lower end 1 above upper end 0"),
    (lambda c: c["points"][0].__setitem__("value", 0.5), "point 0 value: expected a rational 'p/q', found float"),
    (lambda c: c["points"][1].__setitem__("value", "-1/8"), "point 1: -1/8 is not the root in its interval"),
    (lambda c: c["points"][1].__setitem__("interval", [c["points"][0]["interval"][1], c["points"][1]["interval"][1]]),
     "point 1: its interval is not above (and disjoint from) the previous one"),
    (lambda c: c.__setitem__("cells", 3), "cells: expected a list, found int"),
    (lambda c: c["cells"].pop(), "cells: 13 entries, 14 required"),
    (lambda c: c["cells"].__setitem__(1, []), "cell 1: expected an object, found list"),
    (lambda c: c["cells"][1].pop("truth"), "cell 1: missing 'truth'"),
    (lambda c: c["cells"][1].__setitem__("sample", 0.5), "cell 1 sample: expected a rational 'p/q', found float"),
    (lambda c: c["cells"][1].__setitem__("sample", c["points"][0]["interval"][1]), "cell 1: sample -2763/8704 is not above point 0"),
    (lambda c: c["cells"][1].__setitem__("sample", c["points"][1]["interval"][0]), "cell 1: sample -1/8 is not below point 1"),
    (lambda c: c["cells"][1].__setitem__("sample", "-31/256"), "cell 1: sample -31/256 is not below point 1"),   # inside point 1
    (lambda c: c["cells"][1].__setitem__("truth", []), "cell 1 truth: expected an object, found list"),
    (lambda c: c["cells"][1]["truth"].pop("a0"), "cell 1 truth: missing 'a0'"),
    (lambda c: c["cells"][1]["truth"].__setitem__("a0", []), "cell 1 truth a0: expected an object, found list"),
])
def test_points_and_cells_refused_by_whole_message(edit, message):
    """The critical points (isolating intervals of the critical polynomials' roots, sorted and disjoint, exact
    values the roots) and the cells' samples (strictly between the points) and truths, each malformed datum
    named in full (kills _check_points 3, 7, 11, 12, 15, 17, 20, 21, 30, 39, 40, 43, 48, 71, 77, 80, 90, 96,
    _interval 2, 3, 6, 10, 15, 20, _check_cells 3, 4, 7, 11, 12, 17, 19, 22, 23, 30, 36, 45-47, 49, 54, 55, 57,
    60, 61, 67)."""
    assert _failure(_edited(edit)) == message


def test_threshold_primitives_exact_values():
    """_sign(0) = 0 (kills _sign 2, 4); _primitive: integers of content 1 and the same signs, [] for the zero
    polynomial (kills _primitive 21, 22); _cauchy_bound 1 + max |a_k / a_n| and real_root_count for
    non-monic, linear and sparse polynomials (kills _cauchy_bound 7, 10, 13); _isolates with the root at
    the lower end (kills _isolates 8, 20); _cell_truth of a P vanishing at the sample (kills _cell_truth 8,
    20, 21)."""
    assert [R._sign(F(x)) for x in (0, F(-1, 3), 2)] == [0, -1, 1]
    got = R._primitive((F(1, 2), F(-3, 4), F(0), F(3, 2)))
    assert got == [2, -3, 0, 6] and all(type(x) is int for x in got)
    assert R._primitive((F(0),)) == []
    assert R._cauchy_bound((F(-1), F(1, 4))) == 5 and R.real_root_count((F(-1), F(1, 4))) == 1      # x/4 - 1: root 4
    assert R._cauchy_bound((F(0), F(-10), F(1))) == 11 and R.real_root_count((F(0), F(-10), F(1))) == 2
    assert R._cauchy_bound((F(-5), F(1))) == 6 and R.real_root_count((F(-5), F(1))) == 1
    assert R._isolates((F(-1, 2), F(1)), F(1, 2), F(1)) is True
    assert R._isolates((F(-1, 2), F(1)), F(0), F(1, 4)) is False
    assert R._cell_truth({(0, 1): F(1)}, F(0)) == (-1, 0, False)            # P = sigma: P(., 0) = 0


def _truth_rec(key, value):
    return lambda c: c["cells"][1]["truth"]["a0"].__setitem__(key, value)


@pytest.mark.parametrize("edit,message", [
    (lambda c: c["cells"][1]["truth"]["a0"].pop("holds"), "cell 1 truth a0: missing 'holds'"),
    (_truth_rec("roots", -1), "cell 1 (sigma = -1/4): condition a0 recorded -1, 1, True; replayed 0 roots in (-1, 1], "
                              "sign 1 at c = 1, holds True"),
    (_truth_rec("roots", -2), "cell 1 truth a0 roots: -2 is outside -1..64"),
    (_truth_rec("roots", 65), "cell 1 truth a0 roots: 65 is outside -1..64"),
    (_truth_rec("roots", 1.5), "cell 1 truth a0 roots: expected an integer, found float"),
    (_truth_rec("sign_at_1", -2), "cell 1 truth a0 sign_at_1: -2 is outside -1..1"),
    (_truth_rec("sign_at_1", 2), "cell 1 truth a0 sign_at_1: 2 is outside -1..1"),
    (_truth_rec("sign_at_1", 0), "cell 1 (sigma = -1/4): condition a0 recorded 0, 0, True; replayed 0 roots in (-1, 1], "
                                 "sign 1 at c = 1, holds True"),
    (_truth_rec("holds", 1), "cell 1 truth a0 holds: expected true or false, found int"),
    (lambda c: c.__setitem__("point_rules", 3), "point_rules: expected a list, found int"),
    (lambda c: c["point_rules"].pop(), "point_rules: 12 entries, 13 required"),
    (lambda c: c["point_rules"].__setitem__(0, []), "point_rules[0]: expected an object, found list"),
    (lambda c: c["point_rules"][0].pop("a0"), "point_rules[0]: missing 'a0'"),
    (lambda c: c["point_rules"][0].__setitem__("a0", "x" * 21), "point 0 rule a0: a string of 21 characters exceeds the limit 20"),
    (lambda c: c["point_rules"][0].__setitem__("a0", 3), "point 0 rule a0: expected a string, found int"),
])
def test_cell_truths_and_point_rules_refused_by_whole_message(edit, message):
    """A cell's recorded truth (roots in -1..64, the sign at c = 1 in -1..1, holds a boolean, all three as
    replayed) and the point rules (one short string per condition and point), named in full (kills
    _check_cells 67, 70, 71, 82-84, 88, 92, 94-96, 100, 104, 105, 107, 129, 130, _check_point_truths 3, 4, 7, 11,
    12, 17, 20, 21, 36, 40, 41)."""
    assert _failure(_edited(edit)) == message


def test_hurwitz_cubic_refuses_a_pair_on_the_circle():
    """(z^2 + 1)(z - 1/2): roots +-i on the unit circle; all b_i > 0 and b1 b2 = b0 b3 exactly, the Hurwitz
    boundary, which must be refused (kills _hurwitz_cubic 23: >=)."""
    cubic = (F(-1, 2), F(1), F(-1, 2), F(1))
    b = [x.get((0, 0), F(0)) for x in R._moebius([R._bconst(v) for v in cubic])]
    assert all(x > 0 for x in b) and b[1] * b[2] == b[0] * b[3]
    with pytest.raises(CheckFailure, match="not Hurwitz-stable"):
        R._hurwitz_cubic(cubic)


# ------------------------------------------------------------------ run 7: the 75 survivors of run 6d


def _cond(k, key, value):
    return lambda c: c["conditions"][k].__setitem__(key, value)


def _term(k, key, n, value):
    return lambda c: c["conditions"][k][key].__setitem__(n, value)


def _many_terms(count):
    return [[i // 65, i % 65, "1"] for i in range(count)]


@pytest.mark.parametrize("edit,message", [
    (lambda c: c.__setitem__("conditions", {}), "conditions: expected a list, found dict"),
    (lambda c: c["conditions"].pop(), "conditions: 5 entries, 6 required"),
    (lambda c: c["conditions"].append(c["conditions"][0]), "conditions: 7 entries, 6 required"),
    (lambda c: c["conditions"].__setitem__(2, 7), "condition a2: expected an object, found int"),
    (lambda c: c["conditions"][2].pop("poly_c_sigma"), "condition a2: missing 'poly_c_sigma'"),
    (lambda c: c["conditions"][2].pop("critical"), "condition a2: missing 'critical'"),
    (_cond(2, "name", "a3"), "conditions[2]: name 'a3', expected 'a2'"),
    (_cond(2, "name", "n" * 25), "conditions[2]: name 'nnnnnnnnnnnnnnnnnnnn', expected 'a2'"),
    (_cond(2, "name", ["a2"]), "conditions[2]: name \"['a2']\", expected 'a2'"),
    (_cond(1, "poly_cC", "x"), "condition a1: poly_cC: expected a list, found str"),
    (_cond(1, "poly_cC", _many_terms(257)), "condition a1: poly_cC: 257 entries exceed the limit 256"),
    (_cond(1, "poly_cC", _many_terms(256)), "condition a1: the recorded polynomial in (c, C) is not the one of (4.5)"),
    (_term(1, "poly_cC", 0, "x"), "condition a1: poly_cC term 0: expected a list, found str"),
    (_term(1, "poly_cC", 0, [0, 0]), "condition a1: poly_cC term 0: 2 entries, 3 required"),
    (_term(1, "poly_cC", 0, [-1, 0, "1"]), "condition a1: poly_cC term 0 (power of c): -1 is outside 0..64"),
    (_term(1, "poly_cC", 0, [65, 0, "1"]), "condition a1: poly_cC term 0 (power of c): 65 is outside 0..64"),
    (_term(1, "poly_cC", 0, [0, -1, "1"]), "condition a1: poly_cC term 0 (power of y): -1 is outside 0..64"),
    (_term(1, "poly_cC", 0, [0, 65, "1"]), "condition a1: poly_cC term 0 (power of y): 65 is outside 0..64"),
    (_term(1, "poly_cC", 1, [0, 0, "1"]), "condition a1: poly_cC: the monomial c^0 y^0 is recorded twice"),
    (_term(1, "poly_cC", 0, [0, 0, 1]), "condition a1: poly_cC term 0 (coefficient): expected a rational 'p/q', found int"),
    (_term(3, "poly_c_sigma", 0, [0, 0, 1]),
     "condition a3: poly_c_sigma term 0 (coefficient): expected a rational 'p/q', found int"),
    (_cond(3, "critical", []), "condition a3: critical: expected an object, found list"),
    (lambda c: c["conditions"][3]["critical"].pop("resultant"), "condition a3: critical: missing 'resultant'"),
    (lambda c: c["conditions"][3]["critical"]["c=1"].__setitem__(0, 1),
     "condition a3: critical c=1 coefficient 0: expected a rational 'p/q', found int"),
])
def test_conditions_refused_by_whole_message(edit, message):
    """The recorded conditions (six, in the order a0..a4, D3), their names (shown cut to 20 characters),
    bivariate polynomials (at most 256 terms, powers in 0..64, no monomial twice) and critical polynomials,
    each malformed datum named in full (kills _check_conditions 3, 4, 7, 11, 12, 20, 22, 25, 26, 37, 43, 46,
    52, 69, 78, 81, 82, 90 and _bipoly 2, 6, 10, 18-20, 24, 29-31, 35, 39, 45 of run 6d)."""
    assert _failure(_edited(edit)) == message


def test_poly_length_limit():
    """_poly reads at most MAX_DEGREE + 1 = 65 coefficients: 65 are read, 66 refused by their whole message
    (kills _poly 6-8 of run 6d)."""
    assert R._poly(["1"] * 65, "p") == (F(1),) * 65
    with pytest.raises(CheckFailure) as info:
        R._poly(["1"] * 66, "p")
    assert str(info.value) == "p: 66 entries exceed the limit 65"


@pytest.mark.parametrize("edit,message", [
    (lambda c: c.pop("claim"), "content: missing 'claim'"),
    (lambda c: c.pop("region"), "content: missing 'region'"),
    (lambda c: c.__setitem__("schema", "s" * 70), "unknown schema 'ssssssssssssssssssssssssssssssssssssssssssssssssssssssssssss'"
                                                  " (expected certify-threshold/1)"),
    (lambda c: c.__setitem__("schema", 3), "unknown schema '3' (expected certify-threshold/1)"),
    (lambda c: c.__setitem__("tool", []), "tool: expected an object, found list"),
    (lambda c: c["tool"].pop("version"), "tool: missing 'version'"),
    (lambda c: c["tool"].__setitem__("name", "t" * 50), "tool 'tttttttttttttttttttttttttttttttttttttttt' is not certify"),
])
def test_content_and_tool_refused_by_whole_message(edit, message):
    """The content's keys, its schema and its tool, named in full (strings cut to 60 and 40 characters)
    (kills verify_threshold_content 2, 5-8, 28, 34, 37, 40, 43, 44, 47, 48, 54, 62, 65 of run 6d)."""
    assert _failure(_edited(edit)) == message


def test_content_must_be_an_object():
    assert _failure([]) == "content: expected an object, found list"


def test_sturm_and_division_primitives():
    """roots_in refuses the zero polynomial by its whole message (kills roots_in 2, 6-8); _divide_one_plus_c
    divides exactly and refuses a polynomial that 1 + c does not divide (kills _divide_one_plus_c 28, 32, 33);
    _sign_at is the sign of p(a/b), for even and odd degrees (kills _sign_at 7); _int_rem keeps integers
    exact beyond 2^53 (kills _int_rem 14: true division)."""
    with pytest.raises(CheckFailure) as info:
        R.roots_in((), F(0), F(1))
    assert str(info.value) == "Sturm count of the zero polynomial"
    p = {(0, 0): F(2), (1, 0): F(2), (1, 1): F(3), (2, 1): F(3)}          # (1 + c)(2 + 3 c y)
    assert R._divide_one_plus_c(p) == {(0, 0): F(2), (1, 1): F(3)}
    with pytest.raises(CheckFailure) as info:
        R._divide_one_plus_c({(0, 0): F(1), (0, 1): F(1)})
    assert str(info.value) == "a4: 1 + c does not divide a4 along the sigma-line"
    assert [R._sign_at([1], F(x)) for x in (0, 5)] == [1, 1]
    assert [R._sign_at([-1, 2], F(x)) for x in (0, F(1, 2), 1, F(-3, 7))] == [-1, 0, 1, -1]
    assert [R._sign_at([1, 0, -4], F(x)) for x in (0, F(1, 2), 1)] == [1, 0, -1]
    big = 2 ** 60 + 1
    got = R._int_rem([0, 0, big], [1, 1])                                 # big x^2 mod (x + 1) = big
    assert got == [big] and type(got[0]) is int
    got = R._int_rem([0, 3, big], [1, 3])                                 # 3-multiple of the remainder
    assert got == [big - 9] and type(got[0]) is int


def test_determinant_and_sylvester_resultant_exact_values():
    """_det by Gaussian elimination with a row swap (sign) and a nontrivial scale (kills _det 5, 20);
    _sylvester_det against the product formula Res(f, g) = lc(f)^deg g prod g(roots of f), and for two
    constants (no rows: 1) (kills _sylvester_det 40, 41)."""
    assert R._det([[F(0), F(2)], [F(3), F(5)]]) == -6
    assert R._det([[F(2), F(1), F(0)], [F(4), F(2), F(1)], [F(0), F(1), F(3)]]) == -2
    assert R._det([[F(1), F(2)], [F(2), F(4)]]) == 0
    assert R._det([]) == 1
    # Res(f, g) = lc(f)^deg g * prod g(roots of f): f = 2 (x - 1)(x - 2), g = x + 3: 2 * (1 + 3)(2 + 3) = 40
    f, g = (F(4), F(-6), F(2)), (F(3), F(1))
    assert R._sylvester_det(f, g) == 40
    assert R._sylvester_det((F(3),), (F(5),)) == 1
    assert R._sylvester_det((F(3),), (F(1), F(2))) == 3            # Res(3, 2x + 1) = 3^1


def test_bivariate_evaluation_and_critical_polynomials():
    """_at_c with a missing power of y and of the zero polynomial (kills _at_c 14, 16, 17, 21, 23); _monic of
    the zero polynomial (kills _monic 2); critical_polynomials of a P constant in c (its resultant is [1]) and
    of degree 1 in c (Res_c(sigma c + 1, sigma) = sigma), and of a P vanishing identically at c = 1,
    refused by its whole message (kills critical_polynomials 15-17, 38)."""
    p = {(0, 0): F(1), (1, 2): F(3)}                                 # 1 + 3 c y^2
    assert R._at_c(p, 2) == (F(1), F(0), F(6))
    assert R._at_c({}, 2) == ()
    assert R._monic(()) == () and R._monic((F(2), F(4))) == (F(1, 2), F(1))
    P = {(0, 0): F(-1), (0, 1): F(2)}                                # 2 sigma - 1, no c
    assert R.critical_polynomials(P) == {"c=1": (F(-1, 2), F(1)), "c=-1": (F(-1, 2), F(1)), "resultant": (F(1),)}
    P = {(1, 1): F(1), (0, 0): F(1)}                                 # sigma c + 1: Res_c(P, sigma) = sigma
    assert R.critical_polynomials(P)["resultant"] == (F(0), F(1))
    with pytest.raises(CheckFailure) as info:
        R.critical_polynomials({(1, 1): F(1), (0, 1): F(-1)})          # (c - 1) sigma
    assert str(info.value) == "critical polynomial c=1 is identically zero"


def test_bivariate_constants_and_degrees():
    """A bivariate polynomial stores no zero coefficient: _bconst(0) is {} (kills _bconst 2); _degrees is
    (degree in c, degree in y), (0, 0) for the zero polynomial (kills _degrees 2, 4, 5, 7, 9, 10)."""
    assert R._bconst(0) == {} and R._bconst(F(1, 3)) == {(0, 0): F(1, 3)}
    assert R._degrees({}) == (0, 0)
    assert R._degrees({(2, 0): F(1), (1, 3): F(-1)}) == (2, 3)
