"""The claim 'jacobian' (docs/derivative-enclosure.md): exact constants, the algebra of the derivation, derivative
boxes against exact derivatives of bicubic data, sanity against fine refinement, a fold, the orientation on the
regular scheme, the Novara-Romani beta-shift mutant, and the shipped schemes."""

import json
import random
from fractions import Fraction

import numpy as np
import pytest

from certify.charmap import subdominant_eigenvector
from certify.check import replay_jacobian as R
from certify.jacobian import (DEFAULT_MAX_NODES, L_DEFAULT, approx_ray_direction, check_jacobian, cone_condition,
                              derivative_boxes, det_bounds, difference_norms, dyadic_upper, enclosure_constants,
                              ray_avoids, refine_1d, run_edge_trees, run_patch_trees, value_boxes_1d)
from certify.model.blocks import fourier_block
from certify.model.nets import PATCHES
from certify.model.scheme import load_scheme
from certify.regularity import initial_nets
from helpers import PAPER_SCHEMES, VALENCES, write_variant

SIGMA = [Fraction(1), Fraction(1), Fraction(3, 4), Fraction(1, 2), Fraction(5, 16), Fraction(3, 16), Fraction(7, 64),
         Fraction(1, 16), Fraction(9, 256), Fraction(5, 256), Fraction(11, 1024)]
CONST = enclosure_constants()
K0, K1 = dyadic_upper(CONST["K0"]), dyadic_upper(CONST["K1"])


def _eig(scheme, N):
    w = (load_scheme(scheme) if isinstance(scheme, str) else scheme).weights(N)
    return w, subdominant_eigenvector(fourier_block(w, 1))


def asymmetric(tmp_path):
    """Novara-Romani with beta_1 += 1/20 and beta_3 -= 1/20: the face rule is not reflection-symmetric."""
    edits = [(r'"1" = "81/256", "2" = "81/256"', '"1" = "81/256 + 1/20", "2" = "81/256 - 1/20"'),
             (r'^beta = \["79/256", "79/256", "-19/256"\]', 'beta = ["79/256 + 1/20", "79/256 - 1/20", "-19/256"]')]
    return load_scheme(write_variant(tmp_path, "novara-romani", edits, name="nr-asymmetric"))


def mutant(tmp_path):
    """Novara-Romani with beta_1, beta_3 -= 1/5 and beta_5, beta_{2N-1} += 1/5 (issue 13)."""
    edits = [(r'^beta = \["79/256", "79/256", "-19/256"\]',
              'beta = ["79/256 - 1/5", "79/256 - 1/5", "-19/256 + 1/5"]'),
             (r'"1" = "81/256", "2" = "81/256", "3" = "\(N-38\)/\(512\*\(N-2\)\)", "N" = "\(N-38\)/\(512\*\(N-2\)\)"',
              '"1" = "81/256 - 1/5", "2" = "81/256 - 1/5", "3" = "(N-38)/(512*(N-2)) + 1/5", '
              '"N" = "(N-38)/(512*(N-2)) + 1/5"')]
    return load_scheme(write_variant(tmp_path, "novara-romani", edits, name="nr-beta-shift"))


# ---------------------------------------------------------------- section 3: the constants

def test_constants_exact():
    assert list(difference_norms(10)) == SIGMA
    assert R.difference_norms(12) == list(difference_norms(12))          # two independent computations
    assert CONST == {"L": 10, "sigma_L": Fraction(11, 1024), "K0": Fraction(46603, 209713),
                     "K1": Fraction(1018, 1013)}
    assert R.enclosure_constants(10) == CONST
    assert enclosure_constants(2)["K1"] == Fraction(2) and enclosure_constants(2)["sigma_L"] == Fraction(3, 4)
    with pytest.raises(ValueError):
        enclosure_constants(1)                                            # sigma_1 = 1: no contraction
    assert (K0, K1) == (57, 258) and Fraction(K0, 256) >= CONST["K0"] and Fraction(K1, 256) >= CONST["K1"]


def _four_point(x):
    """One exact 4-point step of a list (values at 0..n-1): fine values at 2..2n-4 (fine index 2i <- old i)."""
    out = []
    for i in range(1, len(x) - 2):
        out += [x[i], Fraction(-x[i - 1] + 9 * x[i] + 9 * x[i + 1] - x[i + 2], 16)]
    return out + [x[len(x) - 2]]


def test_derivation_identities_exact():
    """(2.2)-(2.5) on random integer data, exactly: the derived scheme, the difference scheme, the halved
    second-difference scheme and the midpoint defect."""
    rng = random.Random(7)
    for _ in range(50):
        x = [Fraction(rng.randint(-1000, 1000)) for _ in range(12)]
        f = _four_point(x)                                  # fine index j <-> f[j - 2]
        fine = {j + 2: v for j, v in enumerate(f)}
        g = [x[i + 1] - x[i] for i in range(11)]
        e = [g[i + 1] - g[i] for i in range(10)]
        d2 = {i: x[i - 1] - 2 * x[i] + x[i + 1] for i in range(1, 11)}
        for i in range(2, 8):
            g2i, g2i1 = 2 * (fine[2 * i + 1] - fine[2 * i]), 2 * (fine[2 * i + 2] - fine[2 * i + 1])
            assert g2i == g[i] - (e[i - 1] + e[i]) / 8 and g2i1 == g[i] + (e[i - 1] + e[i]) / 8     # (2.2)
            e2i = g2i1 - g2i
            e2i1 = 2 * (fine[2 * i + 3] - fine[2 * i + 2]) - g2i1
            assert e2i == (2 * e[i - 1] + 2 * e[i]) / 8 and e2i1 == (-e[i - 1] + 6 * e[i] - e[i + 1]) / 8  # (2.3)
            dd_even = fine[2 * i - 1] - 2 * fine[2 * i] + fine[2 * i + 1]
            dd_odd = fine[2 * i] - 2 * fine[2 * i + 1] + fine[2 * i + 2]
            assert dd_even == (-d2[i - 1] + 6 * d2[i] - d2[i + 1]) / 16 and dd_odd == (d2[i] + d2[i + 1]) / 8  # (2.4)
            assert fine[2 * i + 1] - (x[i] + x[i + 1]) / 2 == -(d2[i] + d2[i + 1]) / 16               # (2.5)


# ---------------------------------------------------------------- section 4: boxes against exact derivatives

def _poly(C, x, y):
    return sum(C[i][j] * x ** i * y ** j for i in range(4) for j in range(4))


def _poly_x(C, x, y):
    return sum(i * C[i][j] * x ** (i - 1) * y ** j for i in range(1, 4) for j in range(4))


def _poly_y(C, x, y):
    return sum(j * C[i][j] * x ** i * y ** (j - 1) for i in range(4) for j in range(1, 4))


def _exact_refine(net):
    """The four exact child nets (child order) of a 6x6 net of Fractions."""
    rows = [_four_point(list(r))[0:7] for r in net]                   # fine columns 2..8
    cols = [_four_point([rows[m][n] for m in range(6)])[0:7] for n in range(7)]
    fine = [[cols[n][m] for n in range(7)] for m in range(7)]
    return [[row[s:s + 6] for row in fine[r:r + 6]] for r in (0, 1) for s in (0, 1)]


def _boxes(net):
    """Producer (int64, dyadic K) and checker (exact K) boxes of f_s and f_t of an integer net, as Fractions."""
    a = np.array([net], dtype=np.int64)
    ps = derivative_boxes(a, a, K0, K1)
    pt = derivative_boxes(a.transpose(0, 2, 1), a.transpose(0, 2, 1), K0, K1)
    Q = CONST["K0"].denominator * CONST["K1"].denominator
    cs = R.derivative_box(net, net, CONST["K0"], CONST["K1"])
    ct = R.derivative_box([list(c) for c in zip(*net)], [list(c) for c in zip(*net)], CONST["K0"], CONST["K1"])
    return {"producer": ((int(ps[0][0]), int(ps[1][0])), (int(pt[0][0]), int(pt[1][0]))),
            "checker": ((Fraction(cs[0], Q), Fraction(cs[1], Q)), (Fraction(ct[0], Q), Fraction(ct[1], Q)))}


POINTS = [(Fraction(i, 6), Fraction(j, 6)) for i in range(7) for j in range(7)] + \
         [(Fraction(1, 97), Fraction(96, 97)), (Fraction(50, 99), Fraction(1, 3))]
CORNERS = [(Fraction(i, 3), Fraction(j, 3)) for i in range(4) for j in range(4)]


def test_boxes_contain_bicubic_derivatives():
    """The scheme reproduces bicubics: for F[m][n] = p(n, m) the patch is p and f_s = p_x, f_t = p_y exactly; the
    boxes of the patch and of its children at depth 1 and 2 (where the derivatives are 2^-d p_x) contain them at
    every sampled point, for the producer's and the checker's arithmetic."""
    rng = random.Random(11)
    for trial in range(5):
        C = [[rng.randint(-9, 9) for _ in range(4)] for _ in range(4)]
        scale = 64 ** 2                                              # children to depth 2 stay integral
        net = [[scale * _poly(C, n, m) for n in range(6)] for m in range(6)]
        todo = [(net, 0, Fraction(2), Fraction(2))]                  # (net, depth, origin of the cell in the patch)
        while todo:
            z, d, x0, y0 = todo.pop()
            assert all(v.denominator == 1 for row in z for v in map(Fraction, row))
            boxes = _boxes([[int(v) for v in row] for row in z])
            h = Fraction(1, 2 ** d)
            for u, v in (POINTS if d == 0 else CORNERS):
                px = scale * h * _poly_x(C, x0 + h * u, y0 + h * v)
                py = scale * h * _poly_y(C, x0 + h * u, y0 + h * v)
                for (bs, bt) in boxes.values():
                    assert bs[0] <= px <= bs[1] and bt[0] <= py <= bt[1], (trial, d, u, v)
            if d < 2:
                for c, child in enumerate(_exact_refine(z)):
                    r, s = divmod(c, 2)
                    todo.append((child, d + 1, x0 + h * Fraction(s, 2), y0 + h * Fraction(r, 2)))


def test_boxes_need_the_constants():
    """The bound terms matter: for p = x^2 (f_s = 2s on [2, 3], differences 5) the box without them, [5, 5],
    misses; with them it is [5 - 2 K_1, 5 + 2 K_1] (producer: K_1 rounded up to 258/256)."""
    net = [[n * n for n in range(6)] for _ in range(6)]
    (ps, _), (cs, _) = _boxes(net)["producer"], _boxes(net)["checker"]
    assert cs == (5 - 2 * CONST["K1"], 5 + 2 * CONST["K1"])
    assert ps == (5 - 3, 5 + 3)                                    # ceil(2 * 258 / 256) = 3 (integer units)
    assert not (5 <= 4 <= 5)                                       # p_x(2) = 4 is outside [G22, G32] = [5, 5]


def _float_refine(z, levels):
    """Float 4-point refinement along axis 0, ``levels`` times; the window shrinks to
    [2 - 2^(1-k), 3 + 2^(1-k)] of the original positions 0..5, sampled at steps 2^-k."""
    for _ in range(levels):
        f = np.empty((z.shape[0] * 2 - 5,) + z.shape[1:])
        f[0::2] = z[1:-1]
        f[1::2] = (-z[:-3] + 9 * z[1:-2] + 9 * z[2:-1] - z[3:]) / 16
        z = f
    return z


def _positions(count, k):
    return 2 - 2.0 ** (1 - k) + np.arange(count) / 2 ** k


def test_lemmas_against_fine_refinement_random_1d():
    """Sanity (floats): Lemma F bounds |X - linear| and Lemma D bounds |X' - y_2| for random 1D data, at the
    samples X(t_j) and the difference quotients (= X' somewhere between two samples) of a fine refinement."""
    rng = np.random.default_rng(3)
    K0f, K1f, k = float(CONST["K0"]), float(CONST["K1"]), 10
    for _ in range(200):
        x = rng.normal(size=6) * rng.choice([1e-3, 1, 1e3])
        y = _float_refine(x.copy(), k)
        t = _positions(len(y), k)
        inside = (t >= 2) & (t <= 3)
        E = np.abs(x[:-2] - 2 * x[1:-1] + x[2:]).max()
        lin = (3 - t) * x[2] + (t - 2) * x[3]
        assert np.all(np.abs(y - lin)[inside] <= K0f * E + 1e-9 * np.abs(x).max())
        dq = np.diff(y) * 2 ** k
        between = (t[:-1] >= 2) & (t[1:] <= 3)
        D = np.abs(np.diff(np.diff(x))).max()
        assert np.all(np.abs(dq - (x[3] - x[2]))[between] <= K1f * D + 1e-7 * np.abs(x).max())


def test_boxes_against_fine_refinement_random_2d():
    """Sanity (floats): the int64 boxes of random interval nets hold the difference quotients of a fine
    refinement of the patch (each equals f_s or f_t at a point of the cell)."""
    rng = np.random.default_rng(5)
    k = 6
    for _ in range(40):
        net = rng.normal(size=(6, 6)) * 2 ** 20
        lo = np.floor(net).astype(np.int64)
        hi = lo + 1
        z = _float_refine(_float_refine(net, k).T, k).T                 # rows: t, columns: s
        p = _positions(z.shape[0], k)
        rows = (p >= 2) & (p <= 3)
        pairs = (p[:-1] >= 2) & (p[1:] <= 3)
        fs = (np.diff(z, axis=1) * 2 ** k)[np.ix_(rows, pairs)]
        ft = (np.diff(z, axis=0) * 2 ** k)[np.ix_(pairs, rows)]
        bs = derivative_boxes(lo[None], hi[None], K0, K1)
        bt = derivative_boxes(lo.T[None].copy(), hi.T[None].copy(), K0, K1)
        assert bs[0][0] - 1e-6 <= fs.min() and fs.max() <= bs[1][0] + 1e-6
        assert bt[0][0] - 1e-6 <= ft.min() and ft.max() <= bt[1][0] + 1e-6


# ---------------------------------------------------------------- section 5: sign, orientation, folds

def test_regular_orientation():
    """N = 4 regular rules: the mesh is (x + iy)/(6 + 6i), so det(f_x, f_y) = 1/72 > 0 on every patch: the claim
    holds at depth 0; exchanging the x and y nets reverses the orientation and every patch is negative."""
    w, eig = _eig("regular", 4)
    claim, data = check_jacobian(w, eig)
    assert claim.result is True and claim.values["max_depth"] == 0 and claim.values["leaves"] == 12
    assert claim.values["winding_number"] == 1 and data["winding"]["ray"] == [-1, 0]
    lo, hi = initial_nets(eig)
    d_lo, _ = det_bounds(lo[0::2], hi[0::2], lo[1::2], hi[1::2], K0, K1)
    assert (d_lo > 0).all()
    _, d_hi = det_bounds(lo[1::2], hi[1::2], lo[0::2], hi[0::2], K0, K1)
    assert (d_hi < 0).all()


def _constant_nets(x_net, y_net):
    lo = np.array([x_net, y_net] * 12, dtype=np.int64)
    return lo, lo.copy()


def test_fold_fails():
    """f = (x, (y - 12/5)^2): det = 2 (t - 12/5) changes sign inside the cell.  The root is undecided, the
    sub-patches below t = 12/5 are proven negative and those above positive: the tree has leaves 'n' and '0' (the
    claim's verdict is False) and never passes."""
    x_net = [[n << 20 for n in range(6)] for m in range(6)]
    y_net = [[((5 * m - 12) ** 2) << 14 for n in range(6)] for m in range(6)]
    lo, hi = _constant_nets(x_net, y_net)
    run = run_patch_trees(lo, hi, CONST, max_depth=6)
    assert all(t.startswith("1") and "n" in t and "0" in t for t in run.trees), run.trees[0]
    assert run.positive_leaves > 0 and R.jacobian_verdict(sum(run.negative), sum(run.undecided), 0, True) is False
    K = (CONST["K0"], CONST["K1"])
    assert R.det_sign(x_net, x_net, y_net, y_net, *K) == 0
    signs, todo = set(), [(x_net, y_net, 0)]                      # the checker's signs down to depth 3
    while todo:
        xn, yn, d = todo.pop()
        signs.add(R.det_sign(xn, xn, yn, yn, *K))
        if d < 3:
            todo += [(cx[0], cy[0], d + 1) for cx, cy in zip(R.refine_children(xn, xn), R.refine_children(yn, yn))]
    assert signs == {-1, 0, 1}


def test_degenerate_jacobian_is_not_proven():
    """f = (x, (y - 5/2)^3): det = 3 (t - 5/2)^2 >= 0 vanishes on a line: never proven positive there, so the
    leaves along t = 5/2 stay undecided at the depth cap ('x'), and nothing is negative: "inconclusive"."""
    x_net = [[n << 20 for n in range(6)] for m in range(6)]
    y_net = [[((2 * m - 5) ** 3) << 16 for n in range(6)] for m in range(6)]
    lo, hi = _constant_nets(x_net, y_net)
    run = run_patch_trees(lo, hi, CONST, max_depth=4)
    assert all(u > 0 for u in run.undecided) and not any(run.negative)
    assert R.jacobian_verdict(0, sum(run.undecided), 0, True) == "inconclusive"


# ---------------------------------------------------------------- section 6: the winding number

def test_ray_avoids_cases():
    e = (-1, 0)                                                   # the negative real axis with the origin
    assert ray_avoids((1, 2, -1, 1), e)                           # right of the origin
    assert ray_avoids((-5, -1, 1, 2), e) and ray_avoids((-5, -1, -2, -1), e)      # above / below the axis
    assert not ray_avoids((-5, -1, -1, 1), e)                     # crosses the ray
    assert not ray_avoids((0, 1, -1, 1), e)                       # touches the origin
    assert R.ray_avoids((1, 2), (-1, 1), e) and not R.ray_avoids((-5, -1), (-1, 1), e)


def test_winding_ray_and_cone():
    """Symmetric rules: the ray is the negative real axis and (C) holds; the bisector's own direction (1, 0)
    lies inside the cone from z_0 to omega z_0, so (C) fails, and the boundary image crosses that ray at the
    diagonal point (4, 4), so its edge trees cannot pass."""
    w, eig = _eig("novara-romani", 5)
    assert approx_ray_direction(eig) == (-1, 0) and cone_condition(eig, (-1, 0)) is True
    assert cone_condition(eig, (1, 0)) is False
    lo, hi = initial_nets(eig)
    assert not any(run_edge_trees(lo, hi, CONST, (-1, 0), 10).undecided)
    bad = run_edge_trees(lo, hi, CONST, (1, 0), 4)
    assert bad.undecided[3] > 0 and bad.undecided[4] > 0           # the edges that meet at (4, 4)
    F = eig.field
    z0 = eig.values[12]
    assert R.cone_condition(z0, F.zeta(F.M // 5) * z0, (-1, 0)) is True
    assert R.cone_condition(z0, F.zeta(F.M // 5) * z0, (1, 0)) is False


def test_edge_boxes_hold_the_edge():
    """The edges' 1D boxes (Lemma F) hold the float limit of the edge columns; halving keeps them."""
    w, eig = _eig("deng-ma", 7)
    lo, hi = initial_nets(eig)
    from certify.jacobian import edge_nets
    x_lo, x_hi, y_lo, y_hi = edge_nets(lo, hi)
    b_lo, b_hi = value_boxes_1d(x_lo, x_hi, K0)
    c_lo, c_hi = refine_1d(x_lo, x_hi)
    h_lo, h_hi = value_boxes_1d(c_lo, c_hi, K0)
    for q in range(8):
        z = (x_lo[q] + x_hi[q]) / 2.0
        fine = _float_refine(z.reshape(-1, 1), 8).ravel()           # covers [1, 4]: index i <-> 1 + (i + 1)/256
        t = 1 + (np.arange(len(fine)) + 1) / 256
        seg = fine[(t >= 2) & (t <= 3)]
        assert b_lo[q] - 1 <= seg.min() and seg.max() <= b_hi[q] + 1
        assert min(h_lo[2 * q], h_lo[2 * q + 1]) >= b_lo[q] - 2 and max(h_hi[2 * q], h_hi[2 * q + 1]) <= b_hi[q] + 2


# ---------------------------------------------------------------- the claim on schemes

@pytest.mark.parametrize("name", PAPER_SCHEMES)
@pytest.mark.parametrize("N", [3, 5, 6, 7, 12, 50])
def test_paper_schemes_proven(name, N):
    w, eig = _eig(name, N)
    claim, data = check_jacobian(w, eig)
    assert claim.result is True, claim.reason
    assert claim.name == "jacobian" and claim.values["winding_number"] == 1
    assert claim.values["negative_leaves"] == 0 and claim.values["undecided_leaves"] == 0
    assert claim.values["K0"] == CONST["K0"] and claim.values["L"] == L_DEFAULT
    text = json.dumps(data)                                          # JSON-serialisable
    assert len(text) < 20_000
    assert [p["patch"] for p in data["patches"]] == [list(p) for p in PATCHES]
    assert sum(p["leaves"] for p in data["patches"]) == claim.values["leaves"]
    assert max(p["depth"] for p in data["patches"]) == claim.values["max_depth"]
    assert all(set(p["tree"]) <= set("01") for p in data["patches"])
    assert data["winding"]["winding_number"] == 1 and data["winding"]["cone"] is True


@pytest.mark.parametrize("N,expected", [(3, False), (5, False), (7, True), (12, True)])
def test_beta_shift_mutant(tmp_path, N, expected):
    """Novara-Romani with beta_1, beta_3 -= 1/5, beta_5, beta_{2N-1} += 1/5: refused at N = 3 and 5 (det < 0
    proven on a sub-patch; the winding number 1 is not proven), proven regular and injective at N = 7 and 12."""
    w, eig = _eig(mutant(tmp_path), N)
    claim, data = check_jacobian(w, eig)
    assert claim.result is expected, claim.reason
    if expected is False:
        assert claim.reason.startswith("det(f_x, f_y) < 0 on patch") and "Theorem 3" in claim.reason
        assert claim.values["negative_leaves"] > 0 and claim.values["winding_number"] == "not proven"
        assert any("n" in p["tree"] for p in data["patches"])
    else:
        assert claim.values["winding_number"] == 1 and claim.values["max_depth"] >= 1


@pytest.mark.parametrize("N", [3, 8])
def test_asymmetric_rule_proven(tmp_path, N):
    """No reflection symmetry needed (section 9): an asymmetric face rule is proven regular and injective, with a
    ray that is not the negative real axis (the sector's image is not symmetric about it) and (C) checked."""
    from certify.conditions import symmetry_claim
    w, eig = _eig(asymmetric(tmp_path), N)
    assert symmetry_claim(w).result is False
    claim, data = check_jacobian(w, eig)
    assert claim.result is True, claim.reason
    ex, ey = data["winding"]["ray"]
    assert ex < 0 and ey != 0 and data["winding"]["cone"] is True
    assert cone_condition(eig, (-1, 0)) is True and cone_condition(eig, (1, 0)) is False


def test_caps_give_inconclusive(tmp_path):
    """The mutant at N = 7 needs depth 6: with max_depth 2 or a node budget of 100 the claim is "inconclusive",
    never False, and the reason names the cap."""
    w, eig = _eig(mutant(tmp_path), 7)
    claim, data = check_jacobian(w, eig, max_depth=2)
    assert claim.result == "inconclusive" and "max_depth 2" in claim.reason
    assert claim.values["undecided_leaves"] > 0 and claim.values["negative_leaves"] == 0
    claim, _ = check_jacobian(w, eig, max_nodes=100)
    assert claim.result == "inconclusive" and "node budget (100 sub-patches per level)" in claim.reason
    assert DEFAULT_MAX_NODES >= 1 << 15


def test_no_eigenvector_not_proven():
    """Without a characteristic mesh the method does not apply: "not proven", no values."""
    w, eig = _eig("novara-romani", 5)
    eig.claim.result = False
    claim, data = check_jacobian(w, eig)
    assert claim.result == "not proven" and claim.values == {} and "skipped" in data


@pytest.mark.slow
@pytest.mark.parametrize("name", PAPER_SCHEMES)
def test_full_sweep(name):
    """All 141 certified valences are proven by the Jacobian as well (and Deng-Ma at N >= 39, where Condition 5.a
    needs depth 9, within depth 1)."""
    for N in VALENCES:
        w, eig = _eig(name, N)
        claim, _ = check_jacobian(w, eig)
        assert claim.result is True, (N, claim.reason)
        assert claim.values["max_depth"] <= 2
