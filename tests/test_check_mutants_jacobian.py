"""Tests written to kill the mutants of certify/check/replay_jacobian.py that survived a mutmut 3.8.1 run
(issue 13; docs/mutation-testing.md lists the run and the mutants shown equivalent).

Each forgery starts from the genuine record of Deng-Ma N = 8 (two patches split once, 18 leaves, ray (-1, 0))
and must be rejected with one CheckFailure whose whole message names the claim and the datum; the primitives
are checked against exact values.  The comment of each test names the mutants it kills.
"""

import copy
from fractions import Fraction
from types import SimpleNamespace

import pytest

from certify.check import replay_jacobian as R
from certify.check.errors import CheckFailure
from certify.check.intervals import Box
from certify.check.replay import Replay
from certify.model.field import field

from test_check_jacobian import _record, _replay

LIMIT = R.MAX_TREE_CHARS            # 2^20: the bound of every recorded count


@pytest.fixture(scope="module")
def genuine():
    return _record("deng-ma", 8)


def _message(record, edit=None, claim_edit=None):
    """The one-line rejection of the replay (test_check_jacobian._replay) of an edited record."""
    with pytest.raises(CheckFailure) as info:
        _replay(record, edit, claim_edit)
    return str(info.value)


def _setter(*path_and_value):
    *path, key, value = path_and_value

    def edit(data):
        for p in path:
            data = data[p]
        data[key] = value
    return edit


def _deleter(*path):
    *path, key = path

    def edit(data):
        for p in path:
            data = data[p]
        del data[key]
    return edit


# ------------------------------------------------------------------ validated reading of the record

READING = [
    # _read_constants: the record's name in every message (mutants 3, 6: no name; 7: no required keys -> KeyError)
    (_deleter("constants", "K1"), "claim jacobian: constants: missing 'K1'"),
    (_setter("constants", [10]), "claim jacobian: constants: expected an object, found list"),
    # _read_winding (mutants 3, 6, 7, 21, 25, 28, 29, 32, 42, 54, 55, 58)
    (_deleter("winding", "cone"), "claim jacobian: winding: missing 'cone'"),
    (_setter("winding", "ray", [1 << 20 | 1, 0]), "claim jacobian: winding ray: 1048577 is outside -1048576..1048576"),
    (_setter("winding", "ray", [-1, 0, 0]), "claim jacobian: winding ray: 3 entries, 2 required"),
    (_setter("winding", "ray", "-1, 0"), "claim jacobian: winding ray: expected a list, found str"),
    (_setter("winding", "cone", 1), "claim jacobian: winding cone: expected true or false, found int"),
    (lambda d: d["winding"]["edges"].pop(), "claim jacobian: winding edges: 7 entries, 8 required"),
    (lambda d: d["winding"]["edges"].append(d["winding"]["edges"][0]), "claim jacobian: winding edges: 9 entries, 8 required"),
    (_setter("winding", "edges", {}), "claim jacobian: winding edges: expected a list, found dict"),
    # _read_patch (mutants 8, 33, 34, 37, 54)
    (_deleter("patches", 4, "negative"), "claim jacobian: patch (2,0): missing 'negative'"),
    (_setter("patches", 4, "patch", "2,0"), "claim jacobian: patch (2,0) patch: expected a list, found str"),
    (_setter("patches", 4, "patch", [2, 0, 0]), "claim jacobian: patch (2,0) patch: 3 entries, 2 required"),
    (_setter("patches", 4, "tree", "1000X"),
     "claim jacobian: patch (2,0) tree: the symbol 'X' (position 4) is not one of '01nx'"),
    # _read_edge (mutants 4, 7, 8, 33, 34, 37, 44, 45, 48, 59, 61, 65): an edge tree has no 'n'
    (_deleter("winding", "edges", 1, "undecided"), "claim jacobian: edge x = 4 of patch (3,1): missing 'undecided'"),
    (_setter("winding", "edges", 1, "patch", 31), "claim jacobian: edge x = 4 of patch (3,1) patch: expected a list, found int"),
    (_setter("winding", "edges", 1, "patch", [3, 1, 0]), "claim jacobian: edge x = 4 of patch (3,1) patch: 3 entries, 2 required"),
    (_setter("winding", "edges", 1, "edge", "z = 4"),
     "claim jacobian: edge x = 4 of patch (3,1) edge: 'z = 4' is not one of ['x = 4', 'y = 4']"),
    (_setter("winding", "edges", 1, "tree", 0), "claim jacobian: edge x = 4 of patch (3,1) tree: expected a string, found int"),
    (_setter("winding", "edges", 1, "tree", "n"),
     "claim jacobian: edge x = 4 of patch (3,1) tree: the symbol 'n' (position 0) is not one of '01x'"),
    # _counts: every count is an integer 0..2^20 (mutants 4, 5, 9)
    (_setter("patches", 1, "leaves", -1), "claim jacobian: patch (0,3) leaves: -1 is outside 0..1048576"),
    (_setter("patches", 1, "leaves", LIMIT + 1), "claim jacobian: patch (0,3) leaves: 1048577 is outside 0..1048576"),
    (_setter("winding", "edges", 2, "depth", LIMIT + 1),
     "claim jacobian: edge x = 4 of patch (3,2) depth: 1048577 is outside 0..1048576"),
]


@pytest.mark.parametrize("k", range(len(READING)))
def test_malformed_record_is_rejected_by_name(genuine, k):
    """Every malformed datum is refused when it is read, by a message that names the record and the datum
    (not by a later mismatch or a Python error)."""
    edit, expected = READING[k]
    assert _message(genuine, edit) == expected


def test_long_constant_is_quoted_by_its_first_40_characters(genuine):
    """A forged constant is shown in 40 characters (_read_constants mutant 45: [:41])."""
    forged = "1/" + "3" * 60
    assert _message(genuine, _setter("constants", "K0", forged)) == (
        f"claim jacobian: constants K0 = {forged[:40]} is not the exact value 46603/209713 for L = 10")


# ------------------------------------------------------------------ following the trees

def test_tree_messages_name_the_patch_and_the_fault(genuine):
    """_walk_patch mutants 11, 91 and _walk_edge 10, 80, 81, 82 (message text); _replay_patches 23 (the depth,
    not the leaf count, is reported against the cap)."""
    assert _message(genuine, _setter("patches", 4, "tree", "1000")) == (
        "claim jacobian: patch (2,0): the tree string ends early")
    assert _message(genuine, _setter("patches", 4, "tree", "100000")) == (
        "claim jacobian: patch (2,0): the tree string continues after its root is complete")
    assert _message(genuine, _setter("winding", "edges", 0, "tree", "1x")) == (
        "claim jacobian: edge x = 4 of patch (3,0): the tree string ends early")
    assert _message(genuine, _setter("winding", "edges", 0, "tree", "00")) == (
        "claim jacobian: edge x = 4 of patch (3,0): the tree string continues after its root is complete")
    assert _message(genuine, _setter("max_depth_option", 0)) == (
        "claim jacobian: patch (0,2): depth 1 exceeds max_depth_option 0")


def test_values_must_be_an_object_and_may_be_absent_without_eigenvector(genuine):
    """replay_jacobian mutants 5 (message), 9 and 11 (a claim without values is 'not proven' when there is
    no eigenvector, not a failure)."""
    assert _message(genuine, claim_edit=_setter("values", [1])) == (
        "claim jacobian: values: expected an object, found list")
    w, _, content = genuine
    r = Replay(copy.deepcopy(content), w)
    r.cache["eigenvector"] = SimpleNamespace(values=None)
    assert R.replay_jacobian(r, {"name": "jacobian", "result": "not proven"}) == "not proven"


# ------------------------------------------------------------------ primitives, exact

def test_halves_round_the_four_point_value_outward_in_integers():
    """One 4-point step on integers: each new value is the floor (lower end) and ceiling (upper end) of
    (9 (b + c) - a - d) / 16, as integers (halves mutants 20, 29: true division)."""
    lo = [0, 1, 0, 0, 0, 0]
    (a_lo, a_hi), (b_lo, b_hi) = R.halves(lo, lo)
    # fine points: 1, (9*1 - 0)/16, 0, (9*0 - 1 - 0)/16, 0, (0 - 0)/16, 0
    assert a_lo == [1, 0, 0, -1, 0, 0] and a_hi == [1, 1, 0, 0, 0, 0]
    assert b_lo == [0, 0, -1, 0, 0, 0] and b_hi == [1, 0, 0, 0, 0, 0]
    assert all(type(v) is int for v in a_lo + a_hi + b_lo + b_hi)


def test_cone_condition_raises_the_precision_of_z0():
    """(C) proven only through z0 at 256 bits: cross(z0, e) = Re z0 - Im z0 = -2^-200 for e = (1, 1), while
    cross(e, z1) = 2^-200 > 0 (cone_condition mutant 6: z0 kept at 128 bits)."""
    F = field(8)
    i = F.zeta(2)
    z0 = F(1) + (1 + Fraction(1, 2 ** 200)) * i
    assert R.cone_condition(z0, z0, (1, 1)) is True


def _fake_enclose(widths):
    """An enclosure of the point 1/3 + i/5 whose re and im widths, in units 2^-64, are widths[prec]."""
    def enclose(x, prec):
        w_re, w_im = (Fraction(w) for w in widths.get(prec, (0, 0)))
        u = Fraction(1, 1 << 64)
        re, im = Fraction(1, 3), Fraction(1, 5)
        return Box((re - w_re * u / 2, re + w_re * u / 2), (im - w_im * u / 2, im + w_im * u / 2))
    return enclose


@pytest.mark.parametrize("widths", [{128: (0, 8)}, {128: (8, 0)}, {128: (2.5, 0)}, {128: (0, Fraction(11, 5))}])
def test_grid_entries_are_at_most_two_units_wide_in_both_coordinates(monkeypatch, widths):
    """The grid pair of each coordinate is at most 2 units of 2^-64 wide and contains the enclosure, in
    units of 2^-64 (_grid mutants 3: units 2^-65; 19: 'or'; 22, 27: one width ignored; 24, 29: 3 units)."""
    monkeypatch.setattr(R, "enclose", _fake_enclose(widths))
    g = R._grid(None)
    assert 0 <= g[1] - g[0] <= 2 and 0 <= g[3] - g[2] <= 2
    re, im, u = Fraction(1, 3), Fraction(1, 5), Fraction(1, 1 << 64)
    assert g == ((re / u).__floor__(), (re / u).__ceil__(), (im / u).__floor__(), (im / u).__ceil__())


def test_grid_fails_closed_at_the_precision_cap(monkeypatch):
    """No precision gives 2 units: the claim fails with its message (_grid mutant 31)."""
    monkeypatch.setattr(R, "enclose", _fake_enclose({p: (4, 4) for p in R._PRECS}))
    with pytest.raises(CheckFailure) as info:
        R._grid(None)
    assert str(info.value) == "claim jacobian: a net entry could not be enclosed at the precision cap"


# ------------------------------------------------------------------ the verdict and the counts behind it

def test_verdict_needs_the_cone_condition():
    """Theorem 2 needs (C): without it the result is "inconclusive" even with every leaf proven; a leaf 'n'
    is False whatever else holds (jacobian_verdict mutant 2: 'undecided or (edge_undecided and not cone)')."""
    table = {(0, 0, 0, True): True, (0, 0, 0, False): "inconclusive", (0, 1, 0, True): "inconclusive",
             (0, 0, 1, True): "inconclusive", (0, 1, 1, False): "inconclusive", (1, 0, 0, True): False,
             (2, 3, 1, False): False}
    for args, result in table.items():
        assert R.jacobian_verdict(*args) == result, args


def _undecided_patch(data):
    data["patches"][4].update(tree="1xxxx", undecided=4)


def _undecided_edge(data):
    data["winding"]["edges"][0].update(tree="x", undecided=1)
    data["winding"]["winding_number"] = None


def _claim(**values):
    def edit(claim):
        claim["values"].update(values)
    return edit


def test_undecided_leaves_make_the_claim_inconclusive(genuine):
    """An 'x' leaf (a cap) on a patch or on an edge leaves the claim "inconclusive" (replay_jacobian mutants 204,
    205: the undecided counts not passed to the verdict)."""
    w, (claim, content) = genuine[0], copy.deepcopy(genuine[1:])
    _undecided_patch(content["jacobian"])
    _claim(undecided_leaves=4)(claim)
    assert R.replay_jacobian(Replay(content, w), claim) == "inconclusive"
    w, (claim, content) = genuine[0], copy.deepcopy(genuine[1:])
    _undecided_edge(content["jacobian"])
    _claim(winding_number="not proven")(claim)
    assert R.replay_jacobian(Replay(content, w), claim) == "inconclusive"


def test_forged_winding_number_and_values_are_rejected_by_name(genuine):
    """replay_jacobian mutants 137 (the replayed winding number in the message), 192-195 (both values quoted in
    160 characters)."""
    def forged_winding(data):
        _undecided_edge(data)
        data["winding"]["winding_number"] = 1
    assert _message(genuine, forged_winding) == (
        "claim jacobian: winding winding_number: recorded 1, replay gives None")
    from certify.model.canonical import canonical_json
    recorded = dict(genuine[1]["values"], leaves=19)
    text, replayed = canonical_json(recorded), canonical_json(genuine[1]["values"])
    assert len(text) > 161 and len(replayed) > 161
    assert _message(genuine, claim_edit=_claim(leaves=19)) == (
        f"claim jacobian: recorded values {text[:160]} are not the replayed ones {replayed[:160]}")


@pytest.mark.parametrize("key, value, expected", [
    ("P", 0, "claim jacobian: P: 0 is outside 1..64"),                      # mutant 45
    ("P", 65, "claim jacobian: P: 65 is outside 1..64"),                    # 46, 50
    ("max_depth_option", -1, "claim jacobian: max_depth_option: -1 is outside 0..64"),    # 56, 57
    ("max_depth_option", 65, "claim jacobian: max_depth_option: 65 is outside 0..64"),    # 56, 58, 62
])
def test_options_of_the_record_are_range_checked(genuine, key, value, expected):
    assert _message(genuine, _setter(key, value)) == expected
