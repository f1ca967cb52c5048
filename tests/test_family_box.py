"""Two-parameter affine families on a box (certify/family_box.py; the checker's _box in
certify/check/replay_family.py): the partition agrees with the one-parameter theorem where the two
directions are independent, points of certified and failing sub-boxes behave so as ordinary schemes, the
checker replays the quadtree and refuses forged leaves, trees and records."""

import json
import re
from fractions import Fraction as Fr
from pathlib import Path

import pytest

from certify.api import certify_valence
from certify.check import replay_family as RF
from certify.check.errors import CheckFailure
from certify.check.verify import verify_paths
from certify.condition4 import admissible
from certify.family import analyse
from certify.family_box import analyse_box, box_certificate
from certify.family_cli import UsageError, family_data, family_file
from certify.model.family import ModeError, deltas_definition
from certify.model.scheme import load_scheme, scheme_from_data

from helpers import edited_copy, family_refusal

ROOT = Path(__file__).resolve().parent.parent
FILE = ROOT / "schemes" / "families" / "novara-romani-modes2-3-box.toml"
NR = load_scheme("novara-romani")
DELTAS = {"t": {"gamma": {"default": "cos(2*pi*2*(j-1)/N)"}}, "u": {"gamma": {"default": "cos(2*pi*3*(j-1)/N)"}}}
BOX = {"t": ("-1/4", "1/32"), "u": ("-1/16", "1/16")}


def _at(t, u):
    return scheme_from_data(deltas_definition(NR.data, DELTAS, {"t": t, "u": u}), "point")


def _result(N=9, depth=5):
    return analyse_box(NR, DELTAS, BOX, N, name="box", depth=depth)


def _content(N=9, depth=5):
    return json.loads(json.dumps(box_certificate(_result(N, depth))))


def test_deltas_definition_is_the_two_modes():
    """S + t Delta_t + u Delta_u has the weights of S + t mode 2 + u mode 3 (N = 9, t = 1/64, u = -1/32)."""
    from certify.model.family import mode_definition
    both = scheme_from_data(mode_definition(mode_definition(NR.data, 2, Fr(1, 64)), 3, Fr(-1, 32)), "m")
    assert _at(Fr(1, 64), Fr(-1, 32)).weights(9).values == both.weights(9).values
    for deltas, point in (({"t": {}}, {"t": 0, "u": 0}), (DELTAS, {"t": 0}), ([], {})):
        with pytest.raises(ModeError, match=re.escape("deltas and the point give exactly the parameters ['t', 'u']")):
            deltas_definition(NR.data, deltas, point)


def test_independent_directions_give_the_product_of_the_one_parameter_intervals():
    """Mode 2 moves C_2 (t) and mode 3 moves C_3 (u) only: a sub-box is certified exactly when it lies in the
    product of the exact one-parameter intervals, and every failing sub-box lies outside it (N = 9)."""
    r = _result(N=9, depth=5)
    k2, k3 = analyse(NR, 2, BOX["t"], 9), analyse(NR, 3, BOX["u"], 9)
    w = NR.weights(9)
    from certify.model.blocks import fourier_sums
    C = fourier_sums(w, "gamma")
    c2, c3 = w.field.cos_turns(Fr(2, 9)), w.field.cos_turns(Fr(3, 9))
    ok_t = lambda t: admissible(c2, C[2] + Fr(9, 2) * t)              # noqa: E731
    ok_u = lambda u: admissible(c3, C[3] + Fr(9, 2) * u)              # noqa: E731
    assert [m["s"] for m in r.moved["k3"]] == [[Fr(9, 2), 0], [0, Fr(9, 2)], [0, Fr(9, 2)], [Fr(9, 2), 0]]
    for t0, t1, u0, u1, v in r.leaves:
        if v == "c":
            assert ok_t(t0) and ok_t(t1) and ok_u(u0) and ok_u(u1)
        if v == "f":
            assert not (ok_t(t0) or ok_t(t1)) or not (ok_u(u0) or ok_u(u1))
    assert k2.certified is not None and k3.certified is not None
    assert {v for *_, v in r.leaves} == {"c", "f", "u"} and abs(float(r.area("c")) - 0.315) < 0.05


def test_points_of_certified_and_failing_sub_boxes_as_ordinary_schemes():
    """The centre of the largest certified and of the largest failing sub-box (N = 7): certified, and not
    certified by bounded_curvature_spectrum, from scratch."""
    r = _result(N=7, depth=4)
    for verdict in ("c", "f"):
        t0, t1, u0, u1, _ = max((x for x in r.leaves if x[4] == verdict), key=lambda x: (x[1] - x[0]) * (x[3] - x[2]))
        res = certify_valence(_at((t0 + t1) / 2, (u0 + u1) / 2), 7)
        assert res.certified is (verdict == "c")
        if verdict == "f":
            claims = {c["name"]: c["result"] for c in res.content["claims"]}
            assert claims["bounded_curvature_spectrum"] is False


def test_the_certificate_replays_and_its_line():
    got = RF.verify_family_content(_content())
    r = _result()
    counts = {v: sum(1 for *_, w in r.leaves if w == v) for v in "cfu"}
    assert got.line() == (f"OK family box (novara-romani + t Delta_t + u Delta_u, Delta sha256 "
                          f"{got.delta_sha256[:16]}) N=9: {counts['c']} certified, {counts['f']} failing, "
                          f"{counts['u']} undecided sub-boxes")
    assert [(a, b, c, d) for a, b, c, d, _ in got.segments] == [(a, b, c, d) for a, b, c, d, _ in r.leaves]


def _first(tree, symbol):
    return tree.index(symbol)


def _fails_before(content, position):
    return content["tree"][:position].count("f")


def _flip(symbol_from, symbol_to):
    def edit(c):
        n = _first(c["tree"], symbol_from)
        if symbol_from == "f":
            c["fails"].pop(_fails_before(c, n))
        if symbol_to == "f":
            c["fails"].insert(_fails_before(c, n), 0)
        c["tree"] = c["tree"][:n] + symbol_to + c["tree"][n + 1:]
    return edit


@pytest.mark.parametrize("edit, message", [
    (_flip("f", "c"), "not admissible at a corner"),
    (_flip("c", "f"), "admissible at a corner"),
    (lambda c: c.update(tree="u", fails=[]), "undecided above the depth cap 5"),
    (lambda c: c.__setitem__("tree", c["tree"][:-1]), "tree: the quadtree string ends early"),
    (lambda c: c.__setitem__("tree", c["tree"] + "c"), "tree: the quadtree string continues after its root is complete"),
    (lambda c: c.__setitem__("tree", "1" * 6 + c["tree"]), "tree: deeper than the recorded depth 5"),
    (lambda c: c.__setitem__("tree", c["tree"].replace("c", "x", 1)), "tree: "),
    (lambda c: c["fails"].append(0), "fails: more entries than failing leaves"),
    (lambda c: c["fails"].pop(), "fails: fewer entries than failing leaves"),
    (lambda c: c["fails"].__setitem__(0, 9), "fails[0]: 9 is outside 0..3"),
    (lambda c: c["moved"]["k3"][0].__setitem__("s", ["9/2", "1"]), "moved: the recorded moving K3 are not"),
    (lambda c: c["moved"]["k3"][0].__setitem__("s", ["9/2"]), "moved: k3[0] s: 1 entries, 2 required"),
    (lambda c: c["family"].__setitem__("depth", 11), "family: depth: 11 is outside 0..10"),
    (lambda c: c["family"]["box"].pop("u"), "family: box: missing 'u'"),
    (lambda c: c["family"]["box"].__setitem__("u", ["1", "0"]), "family: box u [1, 0] is empty"),
    (lambda c: c["family"].__setitem__("resolution", "1/2"), "family: unknown field(s) ['resolution']"),
    (lambda c: c.__setitem__("segments", []), "content: unknown field(s) ['segments']"),
    (lambda c: c["family"]["delta"].pop("u"), "family: deltas and the point give exactly the parameters ['t', 'u']"),
    (lambda c: c["family"]["delta"]["u"].__setitem__("gamma", {"default": "cos(2*pi*(j-1)/N)"}),
     "moved: the recorded moving K3 are not the blocks'"),
])
def test_forged_box_certificates_are_refused(edit, message):
    content = _content()
    edit(content)
    assert message in family_refusal(content)


def test_a_failing_leaf_must_name_the_failing_k3():
    """A failing leaf of block 3 (u) inside the admissible t of block 2, recorded as failing by block 2: refused,
    naming the sub-box (N = 9)."""
    r, content = _result(), _content()
    w = NR.weights(9)
    from certify.model.blocks import fourier_sums
    C2, c2 = fourier_sums(w, "gamma")[2], w.field.cos_turns(Fr(2, 9))
    k, leaf = next((k, x) for k, x in enumerate(x for x in r.leaves if x[4] == "f")
                   if r.fails[k] == 1 and admissible(c2, C2 + Fr(9, 2) * x[0]) and admissible(c2, C2 + Fr(9, 2) * x[1]))
    content["fails"][k] = 0
    with pytest.raises(CheckFailure) as info:
        RF.verify_family_content(content)
    t0, t1, u0, u1, _ = leaf
    assert str(info.value) == f"tree: sub-box [{t0}, {t1}] x [{u0}, {u1}]: admissible at a corner"


def test_the_family_file_and_verify_in_place(tmp_path, capsys):
    from certify.cli import main
    assert main(["--scheme", str(FILE), "--N", "7", "--out", str(tmp_path)]) == 0
    assert "N=7 novara-romani-modes2-3-box: on the box (t, u) in [-1/4, 1/32]x[-1/16, 1/16]" in capsys.readouterr().out
    assert verify_paths([str(tmp_path)]) == 0
    assert capsys.readouterr().out.splitlines()[-1] == "1 of 1 certificates verified"


@pytest.mark.parametrize("old, new, message", [
    ('u = ["-1/16", "1/16"]', 'u = "0..1"', "[family] u must be two rationals as strings"),
    ("depth = 6", "depth = 11", "[family] depth must be an integer in 0..10"),
    ("depth = 6", 'depth = 6\nmode = 2', "a two-parameter family has base, t, u, depth"),
    ("[family.delta.u]", "[family.delta.v]", "[family.delta.t] and [family.delta.u] each move beta and/or gamma"),
    ('u = ["-1/16", "1/16"]\n', '', "[family] depth belongs to a two-parameter family"),
])
def test_box_family_file_errors(tmp_path, old, new, message):
    path = edited_copy(FILE, tmp_path, old, new)
    with pytest.raises(UsageError) as info:
        family_file(str(path), family_data(str(path)))
    assert message in str(info.value)


def test_json_of_a_box_family(capsys):
    from certify.family_cli import family_main
    assert family_main(["--scheme", str(FILE), "--N", "7", "--json"]) == 0
    row = json.loads(capsys.readouterr().out)
    assert row["family"] == "affine-box" and row["depth"] == 6 and set(row["area"]) == {"c", "f", "u"}
    assert sum(Fr(x) for x in row["area"].values()) == 1


@pytest.mark.parametrize("edit, message", [
    (lambda c: c["moved"]["k3"].__setitem__(0, []), 'moved: k3[0]: expected an object, found list'),
    (lambda c: c["moved"]["k3"][0].__setitem__("x", 1), "moved: k3[0]: unknown field(s) ['x']"),
    (lambda c: c["moved"]["k3"][0].__setitem__("piece", [2, 4, 5, 43]), 'moved: k3[0] piece index 3: 43 is outside 0..42'),
    (lambda c: c["moved"]["k3"][0].__setitem__("piece", [-1, 4, 5, 6]), 'moved: k3[0] piece index 0: -1 is outside 0..42'),
    (lambda c: c["moved"]["k3"][0].__setitem__("piece", [2, 4, 5]), 'moved: k3[0] piece: 3 entries, 4 required'),
    (lambda c: c["moved"]["k3"][0].__setitem__("piece", "x"), 'moved: k3[0] piece: expected a list, found str'),
    (lambda c: c["moved"]["k3"][0].__setitem__("s", ["x", "0"]), "moved: k3[0] s: 'x' is not a rational 'p' or 'p/q'"),
    (lambda c: c["moved"]["k3"][0].__setitem__("nu", (1 << 20) + 1), 'moved: k3[0] nu: 1048577 is outside 0..1048576'),
    (lambda c: c["moved"]["k3"][0].__setitem__("nu", -1), 'moved: k3[0] nu: -1 is outside 0..1048576'),
    (lambda c: c["moved"]["k3"][0].__setitem__("nu", 1 << 20), "moved: the recorded moving K3 are not the blocks' (nu, entry, piece, s)"),
    (lambda c: c["moved"]["k3"][0].__setitem__("entry", 43), 'moved: k3[0] entry: 43 is outside 0..42'),
    (lambda c: c.__setitem__("tree", "c" * ((1 << 22) + 1)), 'tree: a string of 4194305 characters exceeds the limit 4194304'),
    (lambda c: c.__setitem__("tree", 5), 'tree: expected a string, found int'),
    (lambda c: c.__setitem__("tree", c["tree"].replace("c", "x", 1)), "tree: the symbol 'x' (position 8) is not one of '1cfu'"),
    (lambda c: c.__setitem__("fails", "x"), 'fails: expected a list, found str'),
    (lambda c: c.__setitem__("fails", [0] * ((1 << 22) + 1)), 'fails: 4194305 entries exceed the limit 4194304'),
    (lambda c: c.__setitem__("tree", c["tree"][:-1]), 'tree: the quadtree string ends early'),
    (lambda c: c.__setitem__("tree", c["tree"] + "c"), 'tree: the quadtree string continues after its root is complete'),
    (lambda c: c["fails"].append(0), 'fails: more entries than failing leaves'),
    (lambda c: c["fails"].pop(), 'fails: fewer entries than failing leaves'),
    (lambda c: c["family"].__setitem__("depth", 4), 'tree: deeper than the recorded depth 4'),
    (lambda c: c["family"].__setitem__("name", "Bad"), "family: name 'Bad' is not a safe name"),
    (lambda c: c["family"]["box"].__setitem__("t", "x"), 'family: box t: expected a list, found str'),
    (lambda c: c["family"]["box"].__setitem__("v", ["0", "1"]), "family: box: unknown field(s) ['v']"),
    (lambda c: c["family"]["box"].__setitem__("t", ["x", "1"]), "family: box t (lower): 'x' is not a rational 'p' or 'p/q'"),
    (lambda c: c["family"]["box"].__setitem__("t", ["0", "x"]), "family: box t (upper): 'x' is not a rational 'p' or 'p/q'"),
    (lambda c: c["family"]["box"].__setitem__("t", ["0", "1", "2"]), "family: box t: 3 entries, 2 required"),
    (lambda c: c["family"].__setitem__("name", 7), "family: name: expected a string, found int"),
    (lambda c: c["family"].__setitem__("name", "a" * 65), "family: name: a string of 65 characters exceeds the limit 64"),
])
def test_box_records_refused_by_whole_message(edit, message):
    """Each datum of an affine-box record, malformed, refused by its whole one-line message (run 9f)."""
    content = _content()
    edit(content)
    assert family_refusal(content) == message


def _forged_root(box, failing, depth=0):
    """A box certificate whose tree is one failing leaf, the root, recorded as failing by K3 ``failing``."""
    r = analyse_box(NR, DELTAS, box, 9, name="box", depth=depth)
    content = json.loads(json.dumps(box_certificate(r)))
    content.update(tree="f", fails=[failing])
    return content


def test_a_failing_leaf_on_both_sides_or_on_the_a4_line_is_refused():
    """A root leaf recorded as failing by block 2 whose corners lie beyond both ends (t = -1/5 and 1/5, C_2 below
    and above its interval): refused, both sides.  A root leaf failing by block 3 whose lower edge is its exact a4
    end u = 11/1920 (a root lambda = 1/4, certified there): refused, a4 vanishes (N = 9)."""
    for box, failing, message in (
            ({"t": ("-1/5", "1/5"), "u": ("0", "0")}, 0, "tree: sub-box [-1/5, 1/5] x [0, 0]: the corners lie on both sides"),
            ({"t": ("0", "0"), "u": ("11/1920", "1/16")}, 1,
             "tree: sub-box [0, 0] x [11/1920, 1/16]: a4 vanishes on the sub-box (a root lambda = 1/4)")):
        assert family_refusal(_forged_root(box, failing)) == message


@pytest.mark.parametrize("edit, message", [
    (lambda c: c.__setitem__("moved", []), "moved: expected an object, found list"),
    (lambda c: c["moved"].__setitem__("x", 1), "moved: unknown field(s) ['x']"),
    (lambda c: c["moved"].pop("couplings"), "moved: missing 'couplings'"),
    (lambda c: c["moved"].__setitem__("k3", "x"), "moved: k3: expected a list, found str"),
    (lambda c: c["moved"].__setitem__("k3", c["moved"]["k3"] * 3), "moved: k3: 12 entries exceed the limit 9"),
    (lambda c: c["moved"].__setitem__("couplings", "x"), "moved: couplings: expected a list, found str"),
    (lambda c: c["moved"].__setitem__("couplings", ["2"]), "moved: couplings[0]: expected an integer, found str"),
    (lambda c: c["moved"].__setitem__("couplings", [9]), "moved: couplings[0]: 9 is outside 0..8"),
    (lambda c: c["moved"].__setitem__("couplings", [-1]), "moved: couplings[0]: -1 is outside 0..8"),
    (lambda c: c["moved"].__setitem__("couplings", [0]), "moved: the blocks whose couplings only move are []"),
    (lambda c: c["moved"].__setitem__("couplings", list(range(10))), "moved: couplings: 10 entries exceed the limit 9"),
])
def test_box_moved_records_refused_by_whole_message(edit, message):
    """The ``moved`` record of an affine-box certificate, malformed, refused by its whole message (run 9f)."""
    content = _content()
    edit(content)
    assert family_refusal(content) == message


def test_a_box_moving_block_0_and_block_3():
    """t moves weight between the gammas and the betas (block 0's K3: C_0 - N t, certified exactly for t in
    [-113/(1280 N), 497/(768 N))), u moves mode 3 (C_3): at N = 7 every certified leaf lies in the product of
    the exact intervals, every failing leaf outside it, and the checker replays the partition."""
    deltas = {"t": {"beta": {"default": "1"}, "gamma": {"default": "-1"}}, "u": DELTAS["u"]}
    box = {"t": ("-1/32", "1/8"), "u": ("-1/16", "1/16")}
    r = analyse_box(NR, deltas, box, 7, name="box0", depth=4)
    assert [(m["nu"], m["s"]) for m in r.moved["k3"]] == [(0, [Fr(-7), 0]), (3, [0, Fr(7, 2)]), (4, [0, Fr(7, 2)])]
    from certify.model.blocks import fourier_sums
    w = NR.weights(7)
    C3, c3 = fourier_sums(w, "gamma")[3], w.field.cos_turns(Fr(3, 7))
    in_t = lambda t: Fr(-113, 1280 * 7) <= t < Fr(497, 768 * 7)                      # noqa: E731
    in_u = lambda u: admissible(c3, C3 + Fr(7, 2) * u)                                 # noqa: E731
    for t0, t1, u0, u1, v in r.leaves:
        if v == "c":
            assert in_t(t0) and in_t(t1) and in_u(u0) and in_u(u1)
        if v == "f":
            assert not (in_t(t0) or in_t(t1)) or not (in_u(u0) or in_u(u1))
    assert {v for *_, v in r.leaves} == {"c", "f", "u"}
    got = RF.verify_family_content(json.loads(json.dumps(box_certificate(r))))
    assert [(a, b, c, d) for a, b, c, d, _ in got.segments] == [(a, b, c, d) for a, b, c, d, _ in r.leaves]
