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
    (lambda c: c["charmap"].pop(), "=charmap: fewer records than certified leaves"),
    (lambda c: c["charmap"].append(c["charmap"][0]), "=charmap: more records than certified leaves"),
    (lambda c: c.pop("charmap"), "=charmap: recorded exactly when block 1 moves"),
    (lambda c: c.__setitem__("tree", c["tree"].replace("n", "X", 1)), "=tree: the symbol 'X' (position 5) is not one of '1cfun'"),
    (lambda c: c["charmap"][0].__setitem__("scale", 65), "charmap[0] (sub-box"),
    (lambda c: c["charmap"][0]["trees"].pop(), "trees: 23 entries, 24 required"),
    (lambda c: c["charmap"][0].__setitem__("extra", 1), "charmap[0] (sub-box"),
    (lambda c: c["charmap"][0]["trees"].__setitem__(0, "2"), "trees[0]"),
    (lambda c: c.__setitem__("tree", "n"), "unproven above the depth cap 5"),
    (lambda c: c.__setitem__("charmap", c["charmap"] * 14), "charmap: 1092 entries exceed the limit 1024"),
])
def test_forged_charmap_records_are_refused(edit, message):
    """Each forgery refused; a message starting with '=' is the whole message."""
    content = _content(5)
    edit(content)
    got = family_refusal(content)
    assert (got == message[1:]) if message.startswith("=") else (message in got)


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


def test_the_producers_attempts_at_condition_5a_are_bounded(monkeypatch):
    """A box needing more Condition 5.a attempts than MAX_ATTEMPTS (here 3: the unproven corner of the
    showcase splits further) stops with a one-line refusal naming the bound."""
    from certify.family import FamilyError
    from certify.family_box import _CharmapTrees, analyse_box
    monkeypatch.setattr(_CharmapTrees, "MAX_ATTEMPTS", 3)
    box = {"t": ("-1/64", "1/32"), "u": ("-1/32", "1/32")}
    with pytest.raises(FamilyError, match="^N = 5: Condition 5.a tried on more than 3 sub-boxes; use a smaller depth or box$"):
        analyse_box(NR, DELTAS, box, 5, name="small", depth=3)


def _moved(b0, entries):
    """The block b0 with the rational ``entries`` {(r, q): d} added (synthetic; block 1's K3 is {2, 4, 5, 6},
    the piece of 1/2 is {1, 3}, the source s = 1)."""
    from certify.model.blocks import Block
    F = b0.field
    rows = [list(r) for r in b0.rows]
    for (r, q), d in entries.items():
        rows[r][q] += F(d)
    return Block(b0.N, b0.nu, F, tuple(tuple(r) for r in rows))


def test_a_quadratic_eigenvector_is_found_and_normalised_at_the_source():
    """Synthetic directions moving K3's diagonal entry (2, 2) and couplings from the piece of 1/2 into other
    rows of K3 make P genuinely quadratic (P2, Q2 and the t u coefficient nonzero): it is still found, it is
    normalised at the source (P_s(t, u) = 1 + delta_t t + delta_u u with both deltas nonzero), and
    P / P_37 is the exact eigenvector off the samples (N = 7)."""
    b0 = fourier_block(NR.weights(7), 1)
    F, s = b0.field, 1
    bt = _moved(b0, {(2, 2): Fr(1, 8), (4, 1): Fr(1, 8)})
    bu = _moved(b0, {(2, 2): Fr(-1, 16), (6, 3): Fr(1, 16)})
    P0, P1, P2 = affine_half_eigenvector(b0, bt)
    assert P0[s] == F.one and not P1[s].is_zero() and P2[s].is_zero() and any(not x.is_zero() for x in P2)
    P = box_half_eigenvector(b0, bt, bu)
    assert all(any(not x.is_zero() for x in P[m]) for m in ((0, 2), (1, 1), (2, 0), (0, 1)))
    assert P[(0, 0)][s] == F.one and not P[(0, 1)][s].is_zero()
    assert all(P[m][s].is_zero() for m in ((2, 0), (1, 1), (0, 2)))
    for t, u in ((Fr(1, 7), Fr(-1, 9)), (Fr(-1, 5), Fr(1, 3))):
        value = _value(P, F, t, u)
        v = half_eigenvector(_combination(b0, [bt, bu], (t, u))).values
        assert [x / value[V37] for x in value[1:]] == list(v)


def test_substitute_is_the_exact_expansion():
    """_substitute of 3 + 2 x - x^2 y + 5 y^2 at x = 1/2 + 3 tau, y = -1 + 1/4 sigma, against the expansion by
    hand."""
    from certify.model.charmap_t import _substitute
    F = fourier_block(NR.weights(5), 1).field
    p = {(0, 0): F(3), (1, 0): F(2), (2, 1): F(-1), (0, 2): F(5)}
    got = _substitute(p, (Fr(1, 2), Fr(-1)), (Fr(3), Fr(1, 4)), F)
    x, y = {(0, 0): Fr(1, 2), (1, 0): Fr(3)}, {(0, 0): Fr(-1), (0, 1): Fr(1, 4)}

    def mul(a, b):
        out = {}
        for m, c in a.items():
            for n, d in b.items():
                k = (m[0] + n[0], m[1] + n[1])
                out[k] = out.get(k, 0) + c * d
        return out
    want = {(0, 0): Fr(3)}
    for coeff, poly in ((2, x), (-1, mul(mul(x, x), y)), (5, mul(y, y))):
        for m, c in poly.items():
            want[m] = want.get(m, 0) + coeff * c
    assert {m: c for m, c in got.items() if not c.is_zero()} == {m: F(c) for m, c in want.items() if c}


def test_why_no_polynomial_eigenvector_is_found(monkeypatch):
    """No simple 1/2 (half_eigenvector gives no vector) at a sample, or at the cross sample of a box: a
    ValueError naming where; the checker's replay wraps the reason as 'block 1 moves, but ...'."""
    import certify.model.charmap_t as CT
    from certify.check import replay_family as RF
    from certify.check.errors import CheckFailure
    b0, bt, bu = _blocks(7)
    real = CT.half_eigenvector
    monkeypatch.setattr(CT, "half_eigenvector", lambda b: type("R", (), {"values": None})())
    with pytest.raises(ValueError, match="^no simple eigenvalue 1/2 with w_s != 0 at a sample t$"):
        affine_half_eigenvector(b0, bt)
    calls = []
    monkeypatch.setattr(CT, "half_eigenvector", lambda b: calls.append(1) or (real(b) if len(calls) <= 8 else
                                                                                 type("R", (), {"values": None})()))
    with pytest.raises(ValueError, match=r"^no simple eigenvalue 1/2 with w_s != 0 at \(t, u\) = \(1/16, 1/16\)$"):
        box_half_eigenvector(b0, bt, bu)
    monkeypatch.setattr(CT, "half_eigenvector", real)

    def refuse(*blocks):
        raise ValueError("the reason")
    for name, make in (("affine_half_eigenvector", lambda: RF._charmap(NR.weights(7), NR.weights(7), 7)),
                       ("box_half_eigenvector", lambda: RF._box_charmap(NR.weights(7), [NR.weights(7)] * 2, 7))):
        monkeypatch.setattr(RF, name, refuse)
        with pytest.raises(CheckFailure, match="^block 1 moves, but the reason$"):
            make()


def test_the_ok_line_of_a_box_whose_block_1_moves():
    from certify.check.replay_family import verify_family_file
    line = verify_family_file(CERTS / "N005.json").line()
    assert line == ("OK family novara-romani-gamma1-beta1-box (novara-romani + t Delta_t + u Delta_u, Delta sha256 "
                    "7173e7e78bd81b1d, the characteristic map moves: Condition 5.a replayed on 78 sub-boxes) N=5: "
                    "78 certified, 8 failing, 32 undecided, 21 unproven (Condition 5.a) sub-boxes")


def test_the_ok_lines_of_one_parameter_families_in_full():
    """The OK line of an affine family whose block 1 moves (its segments joined by ', ', Delta's digest in 16
    hex digits, 't-pieces'), and of one translated from a [parameters] file."""
    from certify.check.replay_family import verify_family_file
    families = ROOT / "certificates" / "families"
    assert verify_family_file(families / "novara-romani-mode1" / "N005.json").line() == (
        "OK family novara-romani-mode1 (novara-romani + t Delta, Delta sha256 d37a1060674b42fb, the characteristic "
        "map moves: Condition 5.a replayed on 1 t-pieces) N=5: certified [-1/64, 6299/262144], undecided "
        "[6299/262144, 25197/1048576], fails [25197/1048576, 1/32]")
    assert verify_family_file(families / "novara-romani-t" / "N005.json").line() == (
        "OK family novara-romani-t (novara-romani-t-at-t0 + t Delta, Delta sha256 505ac68f40f0c0fd, translated from "
        "its [parameters] file) N=5: certified [-1/16, 1/32]")


def test_a_box_moving_only_couplings_of_block_1():
    """Gamma mode 2 in t and beta mode 1 in u (N = 5, depth 1): block 1 moves only couplings (no K3 of block 1
    moves), which still moves the characteristic map: the certificate records Condition 5.a and replays."""
    from certify.check.replay_family import verify_family_content
    from certify.family_box import analyse_box, box_certificate
    deltas = {"t": {"gamma": {"default": "cos(2*pi*2*(j-1)/N)"}}, "u": B1}
    r = analyse_box(NR, deltas, {"t": ("-1/64", "1/64"), "u": ("-1/64", "1/64")}, 5, name="couplings", depth=1)
    content = json.loads(json.dumps(box_certificate(r)))
    assert 1 in content["moved"]["couplings"] and all(x["nu"] != 1 for x in content["moved"]["k3"])
    assert len(content["charmap"]) == content["tree"].count("c") >= 1
    check = verify_family_content(content)
    assert check.charmap and "Condition 5.a replayed on" in check.line()


def test_tau_nets_of_a_quadratic_eigenvector():
    """tau_nets keeps all DEGREE + 1 = 5 coefficients: with the synthetic quadratic P (degree 4 nets) its value
    at tau = 1/3 and 1 is 2^-e omega^k v_idx(t) |P_37(t)|^2 (N = 7, t in [-1/20, 1/20], e = 2)."""
    from certify.model.charmap_t import DEGREE, block_at, tau_nets
    b0 = fourier_block(NR.weights(7), 1)
    b1 = _moved(b0, {(2, 2): Fr(1, 8), (4, 1): Fr(1, 8)})
    P = affine_half_eigenvector(b0, b1)
    F, a, w, e = b0.field, Fr(-1, 20), Fr(1, 10), 2
    nets = tau_nets(P, 7, a, w, e)
    assert all(len(cs) == DEGREE + 1 for cs in nets.values())
    assert any(not cs[DEGREE].is_zero() for cs in nets.values())
    for tau in (Fr(1, 3), Fr(1)):
        t = a + w * tau
        T, X = F(t), F(tau)
        v = half_eigenvector(block_at(b0, b1, t)).values
        p37 = P[0][V37] + T * P[1][V37] + T * T * P[2][V37]
        factor = p37 * p37.conj() * F(Fr(1, 2 ** e))
        for (k, idx), cs in nets.items():
            value = sum((c * X ** j for j, c in enumerate(cs)), F.zero)
            assert value == (F.zero if idx == 0 else F.zeta(F.M // 7 * k) * v[idx - 1] * factor), (k, idx, tau)


def test_the_not_quadratic_message_in_full():
    """K3 moving in two diagonal entries (synthetic) makes det(1/2 I - K3(t)) quadratic: no quadratic P, for one
    direction or two, refused with the whole message (the failing monomial named)."""
    b0 = fourier_block(NR.weights(7), 1)
    b1 = _moved(b0, {(2, 2): Fr(1, 8), (4, 4): Fr(1, 8)})
    for find in (lambda: affine_half_eigenvector(b0, b1), lambda: box_half_eigenvector(b0, b1, b1)):
        with pytest.raises(ValueError) as info:
            find()
        assert str(info.value) == ("(B0 + t D) P(t) = P(t)/2 fails at the monomial of exponents (1,): the eigenvector "
                                   "is not quadratic in t")


def test_a_charmap_record_belongs_to_boxes_only():
    """Only an affine-box certificate may carry ``charmap``: on a one-parameter family it is an unknown field."""
    content = json.loads((ROOT / "certificates" / "families" / "novara-romani-mode1" / "N005.json").read_text())["certificate"]
    content["charmap"] = []
    assert family_refusal(content) == "content: unknown field(s) ['charmap']"


@pytest.mark.parametrize("side", [0, 1])
def test_the_replay_uses_both_ends_of_every_coefficient_interval(monkeypatch, side):
    """With every coefficient interval widened on one side by 2^60 units (1/16), the genuine trees of the mode 1
    family (N = 5) and of the box (N = 5) no longer close: the replay must refuse them.  A checker that read one
    end twice (the interval collapsed to a point) would accept (mutant `_trees_replay` 53 of run 10b)."""
    from certify.check import replay_family as RF
    real = RF.grid_interval

    def widened(value, coord):
        lo, hi = real(value, coord)
        return (lo - (1 << 60), hi) if side == 0 else (lo, hi + (1 << 60))
    monkeypatch.setattr(RF, "grid_interval", widened)
    for folder in ("novara-romani-mode1", "novara-romani-gamma1-beta1-box"):
        content = json.loads((ROOT / "certificates" / "families" / folder / "N005.json").read_text())["certificate"]
        assert "Condition 5.a, check" in family_refusal(content), folder


def test_an_interrupted_family_run_keeps_the_valences_it_finished(tmp_path, monkeypatch, capsys):
    """Ctrl-C during the second valence of `certify --scheme FILE --N 5,6 --out DIR`: the certificate of N = 5
    is written (replayed first) and byte-identical to the shipped one, none of N = 6, and the interrupt goes
    on (certify's main turns it into its one-line message)."""
    import certify.family_box as FB
    from certify.cli import main
    real = FB.analyse_box

    def interrupted(scheme, deltas, box, N, *args):
        if N == 6:
            raise KeyboardInterrupt
        return real(scheme, deltas, box, N, *args)
    monkeypatch.setattr(FB, "analyse_box", interrupted)
    path = ROOT / "schemes" / "families" / "novara-romani-gamma1-beta1-box.toml"
    code = main(["--scheme", str(path), "--N", "5,6", "--out", str(tmp_path)])
    written = sorted(p.name for p in (tmp_path / "families" / "novara-romani-gamma1-beta1-box").iterdir())
    assert code != 0 and written == ["N005.json"]
    assert (tmp_path / "families" / "novara-romani-gamma1-beta1-box" / "N005.json").read_bytes() == (CERTS / "N005.json").read_bytes()
    assert "interrupted" in capsys.readouterr().err
