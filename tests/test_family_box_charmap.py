"""Two-parameter boxes whose Delta moves block 1 (certify/family_box.py with certify/regularity_t.box_trees;
the checker's _box_charmap and _box_tree in certify/check/replay_family.py): the exact eigenvector P(t, u),
its nets, the shipped showcase certificates, points of certified sub-boxes as ordinary schemes, and forged
Condition 5.a records that must be refused."""

import copy
import json
from fractions import Fraction as Fr
from pathlib import Path

import pytest

from certify.api import certify_valence
from certify.family import delta_scheme
from certify.model.blocks import fourier_block
from certify.model.charmap_t import _check_identity, _combination, affine_half_eigenvector, box_half_eigenvector, box_nets
from certify.model.family import deltas_definition
from certify.model.linalg import half_eigenvector
from certify.model.nets import V37
from certify.model.scheme import load_scheme, scheme_from_data

from helpers import family_refusal

ROOT = Path(__file__).resolve().parent.parent
CERTS = ROOT / "certificates" / "families" / "novara-romani-gamma1-beta1-box"
NR = load_scheme("novara-romani")
G1 = {"gamma": {"default": "cos(2*pi*(j-1)/N)"}}
B1 = {"beta": {"default": "cos(2*pi*(j-1)/N) + cos(2*pi*(j-2)/N)"}}
DELTAS = {"t": G1, "u": B1}


def _blocks(N, dt=G1, du=B1):
    return (fourier_block(NR.weights(N), 1), fourier_block(delta_scheme(NR, dt, 1).weights(N), 1),
            fourier_block(delta_scheme(NR, du, 1).weights(N), 1))


def _value(P, F, t, u):
    T, U = F(t), F(u)
    return [sum((p[i] * T ** a * U ** b for (a, b), p in P.items()), F.zero) for i in range(43)]


@pytest.mark.parametrize("N", [5, 7])
def test_the_box_eigenvector_is_the_eigenvector(N):
    """P(t, u) / P_37(t, u) is the normalised eigenvector of B0 + t Dt + u Du for 1/2 at three points off the
    samples, exactly; P has a u-part (the beta mode moves the coupling B_1) and restricts on the axes to the
    one-parameter P."""
    b0, bt, bu = _blocks(N)
    P = box_half_eigenvector(b0, bt, bu)
    F = b0.field
    assert any(not x.is_zero() for x in P[(0, 1)]) and any(not x.is_zero() for x in P[(1, 0)])
    for t, u in ((Fr(1, 7), Fr(-1, 9)), (Fr(-1, 50), Fr(1, 40)), (Fr(0), Fr(1, 3))):
        value = _value(P, F, t, u)
        v = half_eigenvector(_combination(b0, [bt, bu], (t, u))).values
        assert [x / value[V37] for x in value[1:]] == list(v)
    assert (P[(0, 0)], P[(1, 0)], P[(2, 0)]) == affine_half_eigenvector(b0, bt)
    assert (P[(0, 0)], P[(0, 1)], P[(0, 2)]) == affine_half_eigenvector(b0, bu)


def test_a_wrong_cross_coefficient_is_refused():
    """The identity is checked monomial by monomial: a P whose t u coefficient is changed in one entry, or
    dropped where it is needed, fails it (the second with a cross term made nonzero by a synthetic block)."""
    b0, bt, bu = _blocks(7)
    P = box_half_eigenvector(b0, bt, bu)
    F = b0.field
    forged = dict(P)
    forged[(1, 1)] = list(P[(1, 1)])
    forged[(1, 1)][9] = forged[(1, 1)][9] + F(Fr(1, 1000))
    with pytest.raises(ValueError, match="exponents"):
        _check_identity(b0, [bt, bu], forged)
    forged = {m: p for m, p in P.items() if m != (0, 1)}
    with pytest.raises(ValueError, match=r"exponents \(0, 1\)"):
        _check_identity(b0, [bt, bu], forged)


def test_a_block_whose_eigenvector_is_not_quadratic_is_refused():
    """Two directions both moving two diagonal entries of K3 (synthetic blocks): refused with the reason."""
    from certify.model.blocks import Block
    b0 = fourier_block(NR.weights(7), 1)
    F = b0.field
    rows = [list(r) for r in b0.rows]
    rows[2][2] += F(Fr(1, 8))
    rows[4][4] += F(Fr(1, 8))
    b1 = Block(7, 1, F, tuple(tuple(r) for r in rows))
    with pytest.raises(ValueError, match="not quadratic in t"):
        box_half_eigenvector(b0, b1, b1)


@pytest.mark.parametrize("e", [0, 5])
def test_the_box_coefficients_are_the_scaled_mesh(e):
    """box_nets at (tau, sigma) in {0, 1/2, 1}^2 is 2^-e omega^k v_idx(t, u) |P_37(t, u)|^2 with v the exact
    normalised eigenvector at t = t0 + (t1 - t0) tau, u = u0 + (u1 - u0) sigma, for every net key (N = 5);
    the monomials are (0, 0) first, then those with a nonzero coefficient."""
    N = 5
    b0, bt, bu = _blocks(N)
    P = box_half_eigenvector(b0, bt, bu)
    F = b0.field
    box = {"t": (Fr(-1, 64), Fr(1, 128)), "u": (Fr(1, 64), Fr(1, 32))}
    monomials, nets = box_nets(P, N, box, e)
    assert monomials[0] == (0, 0) and len(monomials) == len(set(monomials)) > 3
    assert all(any(not cs[n].is_zero() for cs in nets.values()) for n in range(1, len(monomials)))
    for tau in (Fr(0), Fr(1, 2), Fr(1)):
        for sigma in (Fr(0), Fr(1, 2), Fr(1)):
            t = box["t"][0] + (box["t"][1] - box["t"][0]) * tau
            u = box["u"][0] + (box["u"][1] - box["u"][0]) * sigma
            value = _value(P, F, t, u)
            v = half_eigenvector(_combination(b0, [bt, bu], (t, u))).values
            factor = value[V37] * value[V37].conj() * F(Fr(1, 2 ** e))
            X, Y = F(tau), F(sigma)
            for (k, idx), cs in nets.items():
                got = sum((c * X ** i * Y ** j for (i, j), c in zip(monomials, cs)), F.zero)
                assert got == (F.zero if idx == 0 else F.zeta(F.M // N * k) * v[idx - 1] * factor), (k, idx)


def _content(N=5):
    return json.loads((CERTS / f"N{N:03d}.json").read_text())["certificate"]


def _leaves(content):
    """(sub-box, symbol) of the recorded quadtree in preorder (the producer's and the checker's order)."""
    box = {p: tuple(Fr(x) for x in content["family"]["box"][p]) for p in ("t", "u")}
    stack, out, pos = [(*box["t"], *box["u"])], [], 0
    while stack:
        t0, t1, u0, u1 = stack.pop()
        symbol, pos = content["tree"][pos], pos + 1
        if symbol == "1":
            tm, um = (t0 + t1) / 2, (u0 + u1) / 2
            stack.extend(reversed([(t0, tm, u0, um), (tm, t1, u0, um), (t0, tm, um, u1), (tm, t1, um, u1)]))
        else:
            out.append(((t0, t1, u0, u1), symbol, pos - 1))
    return out


def test_the_showcase_certificates_verify():
    """The shipped certificates N = 5, 6, 7 replay, with every verdict present at N = 7 and the characteristic
    map's Condition 5.a replayed on every certified sub-box."""
    from certify.check.replay_family import verify_family_file
    for N in (5, 6, 7):
        check = verify_family_file(CERTS / f"N{N:03d}.json")
        verdicts = {v for *_, v in check.segments}
        assert check.charmap and verdicts == {"certified", "fails", "undecided", "unproven"}, (N, verdicts)
        assert len(_content(N)["charmap"]) == sum(v == "certified" for *_, v in check.segments)


def _point(sub, weight=Fr(1, 3)):
    t0, t1, u0, u1 = sub
    return t0 + (t1 - t0) * weight, u0 + (u1 - u0) * weight


def test_points_of_certified_sub_boxes_certify_as_ordinary_schemes():
    """A point inside a certified sub-box of N = 5 (one near the unproven region, one far from it), taken as an
    ordinary scheme, certifies (Condition 5.a included)."""
    leaves = [sub for sub, symbol, _ in _leaves(_content(5)) if symbol == "c"]
    lowest = min(leaves, key=lambda s: s[2])                   # nearest u = -1/32, next to the unproven part
    for sub in (lowest, leaves[-1]):
        t, u = _point(sub)
        scheme = scheme_from_data(deltas_definition(NR.data, DELTAS, {"t": t, "u": u}), "point")
        result = certify_valence(scheme, 5)
        assert result.summary["certified"] is True, (t, u, result.summary)


def _forge_unproven_as_certified(content, trees=None):
    leaves = _leaves(content)
    sub, symbol, pos = next(x for x in leaves if x[1] == "n")
    before = sum(1 for _, s, p in leaves if s == "c" and p < pos)
    content["tree"] = content["tree"][:pos] + "c" + content["tree"][pos + 1:]
    content["charmap"].insert(before, {"scale": 8, "trees": trees or ["0"] * 24})
    return sub


def test_an_unproven_sub_box_claimed_certified_is_refused():
    """The soundness forgery: an unproven leaf (Condition 5.a does not close there) relabelled certified with
    leaves that claim to pass, or with the trees of a genuine certified leaf: refused by the replay of
    Condition 5.a on that sub-box's own nets."""
    content = _content(5)
    _forge_unproven_as_certified(content)
    assert "Condition 5.a, check" in family_refusal(content)
    content = _content(5)
    _forge_unproven_as_certified(content, trees=copy.deepcopy(content["charmap"][0]["trees"]))
    assert "Condition 5.a, check" in family_refusal(content)


@pytest.mark.parametrize("edit, message", [
    (lambda c: c["charmap"].pop(), "charmap: fewer records than certified leaves"),
    (lambda c: c["charmap"].append(c["charmap"][0]), "charmap: more records than certified leaves"),
    (lambda c: c.pop("charmap"), "charmap: recorded exactly when block 1 moves"),
    (lambda c: c["charmap"][0].__setitem__("scale", 65), "charmap[0] (sub-box"),
    (lambda c: c["charmap"][0]["trees"].pop(), "trees: 23 entries, 24 required"),
    (lambda c: c["charmap"][0].__setitem__("extra", 1), "charmap[0] (sub-box"),
    (lambda c: c["charmap"][0]["trees"].__setitem__(0, "2"), "trees[0]"),
    (lambda c: c.__setitem__("tree", "n"), "unproven above the depth cap 5"),
    (lambda c: c.__setitem__("charmap", c["charmap"] * 14), "charmap: 1092 entries exceed the limit 1024"),
])
def test_forged_charmap_records_are_refused(edit, message):
    content = _content(5)
    edit(content)
    assert message in family_refusal(content)


def test_charmap_records_where_block_1_does_not_move_are_refused():
    """The two-mode box of modes 2 and 3 (block 1 fixed): a charmap record, or an unproven leaf, is refused."""
    from test_family_box import _content as modes_content
    content = modes_content(N=7, depth=2)
    content["charmap"] = []
    assert family_refusal(content) == "charmap: recorded, but block 1 does not move"
    content.pop("charmap")
    content["tree"] = content["tree"].replace("u", "n", 1).replace("c", "n", 1)
    assert "tree: " in family_refusal(content)


def test_a_two_parameter_file_whose_block_1_moves(tmp_path, capsys):
    """novara-romani-tu.toml with its t along the mode nu = 1 (depth 2, N = 7): certify family writes a box
    certificate with Condition 5.a records, the checker replays it (translated from the file, the
    characteristic map moving), and the table and the JSON have the unproven column."""
    from certify.family_cli import family_main
    text = (ROOT / "schemes" / "families" / "novara-romani-tu.toml").read_text()
    for old, new in (("t*cos(2*pi*2*(j-1)/N)", "t*cos(2*pi*(j-1)/N)"), ("t*cos(2*pi*2/N)", "t*cos(2*pi/N)"),
                     ("t*cos(2*pi*2*(N-1)/N)", "t*cos(2*pi*(N-1)/N)"), ('t = ["-1/4", "1/32"]', 't = ["-1/64", "1/32"]'),
                     ("depth = 6", "depth = 2")):
        assert old in text, old
        text = text.replace(old, new)
    path = tmp_path / "tu1.toml"
    path.write_text(text)
    assert family_main(["--scheme", str(path), "--N", "7", "--out", str(tmp_path / "out"), "--table", "md"]) == 0
    out = capsys.readouterr().out
    assert "| N | certified | failing | undecided | 5.a unproven |" in out
    cert = tmp_path / "out" / "families" / "novara-romani-tu" / "N007.json"
    from certify.check.replay_family import verify_family_file
    line = verify_family_file(cert).line()
    assert "the characteristic map moves: Condition 5.a replayed on" in line and "translated from its [parameters] file" in line
    assert family_main(["--scheme", str(path), "--N", "7", "--json"]) == 0
    row = json.loads(capsys.readouterr().out)
    assert set(row["area"]) == set(row["sub_boxes"]) == set("cfun")


def test_the_producer_keeps_to_the_checkers_bound_on_records(monkeypatch):
    """More certified sub-boxes with Condition 5.a records than the checker reads (MAX_BOX_CHARMAP, here
    lowered to 0) is a one-line refusal naming the bound, not a certificate the checker would refuse; at
    the bound the box is analysed (one certified sub-box, the whole small box, with its record)."""
    from certify.check import replay_family as RF
    from certify.family import FamilyError
    from certify.family_box import analyse_box
    monkeypatch.setattr(RF, "MAX_BOX_CHARMAP", 0)
    box = {"t": ("-1/128", "1/128"), "u": ("-1/128", "1/128")}
    with pytest.raises(FamilyError, match="N = 5: 1 certified sub-boxes with Condition 5.a records exceed the "
                                          "checker's bound 0; use a smaller depth or box"):
        analyse_box(NR, DELTAS, box, 5, name="small", depth=1)
    monkeypatch.setattr(RF, "MAX_BOX_CHARMAP", 1)
    r = analyse_box(NR, DELTAS, box, 5, name="small", depth=1)
    assert [v for *_, v in r.leaves] == ["c"] and len(r.records) == 1 and len(r.records[0]["trees"]) == 24
