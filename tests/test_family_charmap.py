"""Affine families whose Delta has a nu = +-1 part: block 1 moves, and with it the characteristic map
(certify.family: the exact eigenvector P(t) of certify.model.charmap_t, Condition 5.a for every t of a
t-piece on nets polynomial in t, certify.regularity_t; the checker: replay_family._charmap with
certify.check.poly_nets).  Novara-Romani with gamma_j + t cos(2 pi (j - 1)/N), the mode nu = 1."""

import json
from fractions import Fraction as Fr

import pytest

from certify.api import certify_valence
from certify.check import replay_family as RF
from certify.family import analyse_affine, delta_scheme, family_certificate, segments
from certify.model.scheme import load_scheme
from helpers import family_refusal

NR = load_scheme("novara-romani")
MODE1 = {"gamma": {"default": "cos(2*pi*(j-1)/N)"}}


def _content(box=("-1/64", "1/32"), N=7):
    return json.loads(json.dumps(family_certificate(analyse_affine(NR, MODE1, box, N, name="mode1"))))


def test_the_certified_t_of_the_mode_1_family():
    """N = 7: 5.a is proven on [-1/64, x] piece by piece and the upper end is block 1's K3 at its a4 end (the
    spectral end, as for any K3); the certificate replays, every certified segment with its 24 trees."""
    r = analyse_affine(NR, MODE1, ("-1/64", "1/32"), 7, name="mode1")
    assert r.charmap is not None and r.binding == {"lower": 1, "upper": 1} and r.ends["upper"][0] == "a4"
    assert r.certified[:2] == (Fr(-1, 64), Fr(2735, 131072)) and r.certified[2:] == (True, True)
    assert abs(float(r.ends["upper"][1].to_acb(64).real.mid()) - 0.0208668444769) < 1e-12
    segs = segments(r)
    assert [s["verdict"] for s in segs] == ["certified", "undecided", "fails"] and len(segs[0]["trees"]) == 24
    got = RF.verify_family_content(_content())
    assert [v for _, _, v in got.segments] == ["certified", "undecided", "fails"]
    assert "the characteristic map moves: Condition 5.a replayed on 1 t-pieces) N=7: certified [-1/64, " in got.line()
    assert "block 1 moves, and with it the characteristic map: Condition 5.a proven for every t on 1 pieces" in r.line()


@pytest.mark.parametrize("t, certified", [(Fr(-1, 64), True), (Fr(1, 100), True), (Fr(1, 32), False)])
def test_mode_1_points_as_ordinary_schemes(t, certified):
    """The family's verdicts at points, each certified (or not) from scratch as an ordinary scheme; the
    failing one by bounded_curvature_spectrum (block 1's K3 has a root of modulus > 1/4)."""
    res = certify_valence(delta_scheme(NR, MODE1, t), 7)
    assert res.certified is certified
    if not certified:
        assert {c["name"]: c["result"] for c in res.content["claims"]}["bounded_curvature_spectrum"] is False


def test_where_condition_5a_is_not_proven_nothing_is_claimed():
    """Below about t = -0.033 (N = 7) the quadtrees do not close at depth 14 on pieces down to 1/4096: the
    segment is "unproven" (the ordinary scheme there is certified by the Jacobian route, which the family
    does not use yet), and no t is reported certified."""
    r = analyse_affine(NR, MODE1, ("-1/16", "-15/256"), 7, name="mode1")
    assert r.certified is None and [s["verdict"] for s in segments(r)] == ["unproven"]
    assert RF.verify_family_content(json.loads(json.dumps(family_certificate(r)))).segments == \
        [(Fr(-1, 16), Fr(-15, 256), "unproven")]


def _tree(c, k=0):
    return c["segments"][0]["trees"][k]


@pytest.mark.parametrize("edit, message", [
    (lambda c: c["segments"][0]["trees"].__setitem__(0, "0"), "segment 0: Condition 5.a, check 0: "),
    (lambda c: c["segments"][0]["trees"].__setitem__(0, _tree(c) + "0"),
     "segment 0: Condition 5.a, check 0: the quadtree string continues after its root is complete"),
    (lambda c: c["segments"][0]["trees"].__setitem__(0, _tree(c).replace("0", "x", 1)),
     "segment 0 trees[0]: the symbol 'x'"),
    (lambda c: c["segments"][0]["trees"].pop(), "segment 0 trees: 23 entries, 24 required"),
    (lambda c: c["segments"][0].pop("trees"), "segment 0: missing 'trees'"),
    (lambda c: c["segments"][0].__setitem__("scale", 65), "segment 0 scale: 65 is outside -64..64"),
    (lambda c: c["segments"][0].__setitem__("scale", "9"), "segment 0 scale: expected an integer, found str"),
    (lambda c: c["segments"][1].__setitem__("verdict", "certified"), "segment 1: missing 'scale'"),
    (lambda c: c["segments"][0].__setitem__("to", c["segments"][2]["to"]) or c["segments"].__delitem__(slice(1, 3)),
     "segment 0: not admissible at an end"),
])
def test_forged_mode_1_certificates_are_refused(edit, message):
    content = _content()
    edit(content)
    assert family_refusal(content).startswith(message)


def test_the_records_of_a_moving_characteristic_map_are_refused_elsewhere():
    """Without block 1 moving (Delta = mode 2), a certified segment with trees, or an "unproven" one, is refused."""
    content = json.loads(json.dumps(family_certificate(analyse_affine(
        NR, {"gamma": {"default": "cos(2*pi*2*(j-1)/N)"}}, ("0", "1/64"), 7, name="m2"))))
    seg = content["segments"][0]
    assert seg["verdict"] == "certified"
    seg.update(scale=9, trees=["0"] * 24)
    assert family_refusal(content) == "segment 0: unknown field(s) ['scale', 'trees']"
    seg.pop("scale"), seg.pop("trees")
    seg["verdict"] = "unproven"
    assert family_refusal(content).startswith("segment 0 verdict: 'unproven' is not one of")


def test_swapped_x_and_y_trees_are_refused():
    """Patch 4's x-check needs a deeper tree than its y-check, which passes at the root: swapped, the x-check
    fails (each coordinate has its own nets)."""
    content = _content()
    trees = content["segments"][0]["trees"]
    assert len(trees[8]) > 1 and trees[9] == "0"
    trees[8], trees[9] = trees[9], trees[8]
    assert family_refusal(content).startswith("segment 0: Condition 5.a, check 8: a leaf marked as passing (depth 0)")


def test_the_nets_of_a_segment_are_its_own(monkeypatch):
    """The checker forms the polynomial nets of each certified segment on that segment, t = p + (q - p) tau."""
    content, seen = _content(), []
    original = RF.tau_nets
    monkeypatch.setattr(RF, "tau_nets", lambda P, N, a, w, e: seen.append((a, w, e)) or original(P, N, a, w, e))
    RF.verify_family_content(content)
    seg = content["segments"][0]
    assert seen == [(Fr(seg["from"]), Fr(seg["to"]) - Fr(seg["from"]), seg["scale"])]


def test_couplings_only_in_block_1():
    """beta_j + t (cos(2 pi (j - 1)/N) + cos(2 pi (j - 2)/N)), the betas' mode nu = 1: only the coupling B_1 moves,
    no K3, so the spectrum holds on the whole box; the characteristic map moves, and 5.a is replayed on it."""
    delta = {"beta": {"default": "cos(2*pi*(j-1)/N) + cos(2*pi*(j-2)/N)"}}
    r = analyse_affine(NR, delta, ("-1/64", "1/64"), 7, name="b1")
    assert r.k3 == [] and r.moved["couplings"] == [1, 6] and r.charmap is not None
    assert r.certified == (Fr(-1, 64), Fr(1, 64), True, True)
    got = RF.verify_family_content(json.loads(json.dumps(family_certificate(r))))
    assert got.charmap and {v for _, _, v in got.segments} == {"certified"}


@pytest.mark.parametrize("tree, message", [
    ("X", "segment 0 trees[0]: the symbol 'X' (position 0) is not one of '01'"),
    ("0" * ((1 << 20) + 1), "segment 0 trees[0]: a string of 1048577 characters exceeds the limit 1048576"),
])
def test_malformed_trees_by_whole_message(tree, message):
    content = _content()
    content["segments"][0]["trees"][0] = tree
    assert family_refusal(content) == message


@pytest.mark.parametrize("lengths, message", [
    ([180000] * 24, "segment 0 trees[23]: the trees exceed 4194304 characters together"),
    ([174762] * 23 + [4194304 - 23 * 174762],
     "segment 0: Condition 5.a, check 0: a leaf marked as passing (depth 0) fails Condition 5.a"),
])
def test_the_trees_of_a_certificate_are_bounded_together(lengths, message):
    """At most 2^22 characters of trees in all, counted before any tree is followed (exactly 2^22 is allowed:
    then the first tree is followed, and refused for what it is)."""
    content = _content()
    content["segments"][0]["trees"] = ["0" * n for n in lengths]
    assert family_refusal(content) == message

