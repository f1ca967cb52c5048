"""Condition 5.a (Section 5.3, eq. (5.4)) on the characteristic mesh: the rigorous fixed-point checks,
their soundness against a naive float64 computation, and the regularity claim (Remark 5.3)."""

import json
import random
from fractions import Fraction
from math import isqrt

import numpy as np
import pytest
from flint import arb, ctx, fmpq

from certify.certificate import build_certificate
from certify.model.blocks import fourier_block
from certify.charmap import point_balls, subdominant_eigenvector
from certify.model.nets import CHECKS, layout
from certify.regularity import (INEQUALITIES, K_HI, K_LO, check_regularity, condition_5a, condition_5a_exact,
                                exact_inequalities, inequality_matrix, initial_nets, le_K, nets_sha256, refine,
                                replay, tree_levels)
from certify.model.scheme import load_scheme
from certify.model.topology import INDEX, POINTS, normalize
from helpers import PAPER_SCHEMES, VALENCES, write_variant

K_FLOAT = 3 + 2 * 2 ** 0.5
PAPER_DEPTH = {"li-ma-bao": 7, "deng-ma": 8, "novara-romani": 9}     # Section 6
FOUND_DEPTH = {"li-ma-bao": 7, "deng-ma": 9, "novara-romani": 9}     # this reading (docs/reading-notes.md section 3)


def _run(name, N, **kw):
    w = load_scheme(name).weights(N)
    return w, check_regularity(w, fourier_block(w, 1), **kw)


# ---------------------------------------------------------------- the paper's schemes

@pytest.mark.parametrize("name", PAPER_SCHEMES)
@pytest.mark.parametrize("N", [3, 5, 6, 7, 12, 50])
def test_paper_schemes_certified(name, N):
    w, r = _run(name, N)
    assert r.summary["passed"], r.summary["reason"]
    assert r.summary["checks"] == 24 and r.summary["max_depth"] <= 10
    names = [c.name for c in r.claims]
    assert names == ["eigenvector", "condition_5a"]
    assert all(c.result is True for c in r.claims)
    json.dumps(r.data)                                   # JSON-serialisable
    assert len(r.data["checks"]) == 24
    assert sum(c["leaves"] for c in r.data["checks"]) == r.summary["leaves"]
    assert max(c["depth"] for c in r.data["checks"]) == r.summary["max_depth"]


@pytest.mark.slow
@pytest.mark.parametrize("name", PAPER_SCHEMES)
def test_full_sweep_depths(name):
    """All 3 <= N <= 50 pass within depth 10.  Maximal depths: Li-Ma-Bao 7 and Novara-Romani 9 as in
    Section 6; Deng-Ma 9 (reached from N = 39 on), where the paper says 8 (see the report)."""
    depths = {}
    for N in VALENCES:
        _, r = _run(name, N)
        assert r.summary["passed"], (N, r.summary["reason"])
        depths[N] = r.summary["max_depth"]
    assert max(depths.values()) == FOUND_DEPTH[name]
    if name == "deng-ma":
        assert min(N for N, d in depths.items() if d == 9) == 39


def test_regular_valence4():
    """N = 4 regular weights: the mesh is the grid (x + iy)/(6 + 6i); all nets are linear, depth 0."""
    w, r = _run("regular", 4)
    assert r.summary["passed"] and r.summary["max_depth"] == 0 and r.summary["leaves"] == 24
    F = w.field
    i = F.zeta(F.M // 4)
    for (x, y) in POINTS:
        assert r.eigenvector.values[INDEX[(x, y)] - 1] * (6 + 6 * i) == x + y * i


# ---------------------------------------------------------------- soundness against float64

def _float_eigenvector(block):
    """The naive way: numpy eig of M-hat_1 (float entries), eigenvalue nearest 1/2, v_37 = 1."""
    M = np.array([[complex(float(e.to_acb(64).real.mid()), float(e.to_acb(64).imag.mid()))
                   for e in row[1:]] for row in block.rows[1:]])
    vals, vecs = np.linalg.eig(M)
    k = int(np.argmin(abs(vals - 0.5)))
    v = vecs[:, k]
    return v / v[INDEX[(6, 6)] - 1]


def _float_nets(v, N):
    omega = np.exp(2j * np.pi / N)
    nets = np.empty((24, 6, 6))
    for q, ((a, b), coord) in enumerate(CHECKS):
        for m in range(6):
            for n in range(6):
                k, p = normalize(a - 2 + n, b - 2 + m)
                z = 0 if p == (0, 0) else omega ** k * v[INDEX[p] - 1]
                nets[q, m, n] = z.real if coord == "x" else z.imag
    return nets


def _float_children(z):
    def axis(rows):                       # rows: 6 x k -> fine rows 2..8
        out = []
        for t in range(1, 5):
            out.append(rows[t])
            if t < 4:
                out.append((-rows[t - 1] + 9 * rows[t] + 9 * rows[t + 1] - rows[t + 2]) / 16)
        return np.array(out)
    f = axis(axis(z).T).T
    return [f[r:r + 6, s:s + 6] for r in (0, 1) for s in (0, 1)]


@pytest.mark.parametrize("name,N", [("novara-romani", 12), ("deng-ma", 39), ("li-ma-bao", 5), ("li-ma-bao", 35)])
def test_leaves_contain_float_nets(name, N):
    """Every node of every recorded tree: its integer intervals contain the float64 net computed naively
    (float eigenvector, float refinement along the same path), up to the float's own error."""
    w = load_scheme(name).weights(N)
    block = fourier_block(w, 1)
    r = check_regularity(w, block)
    lo0, hi0 = r.nets
    P = r.data["fixed_point"]["P"]
    fnets = _float_nets(_float_eigenvector(block), N)
    scale = 2.0 ** -P
    checked = 0
    for q, entry in enumerate(r.data["checks"]):
        tree = entry["tree"]
        stack = [(lo0[q:q + 1], hi0[q:q + 1], fnets[q])]
        for ch in tree:
            lo, hi, z = stack.pop()
            tol = 1e-13
            assert np.all(lo[0] * scale <= z + tol) and np.all(z - tol <= hi[0] * scale)
            checked += 1
            if ch == "1":
                clo, chi = refine(lo, hi)
                kids = _float_children(z)
                for c in (3, 2, 1, 0):        # preorder: child 0 first
                    stack.append((clo[c:c + 1], chi[c:c + 1], kids[c]))
        assert not stack
    assert checked == sum(len(e["tree"]) for e in r.data["checks"])


@pytest.mark.parametrize("name,N", [("novara-romani", 7), ("li-ma-bao", 3)])
def test_initial_nets_enclose_exact_coordinates(name, N):
    """lo / 2^P <= t <= hi / 2^P for the exact coordinate t of every net entry (balls at 1000 bits)."""
    w = load_scheme(name).weights(N)
    eig = subdominant_eigenvector(fourier_block(w, 1))
    lo, hi = initial_nets(eig, 40)
    assert np.all(hi - lo <= 1)
    balls = point_balls(eig, 1000)
    grid = lambda k: arb(fmpq(k, 2 ** 40))
    with ctx.workprec(1000):
        for q, ((a, b), coord) in enumerate(CHECKS):
            for m, row in enumerate(layout(a, b)):
                for n, key in enumerate(row):
                    t = balls[key].real if coord == "x" else balls[key].imag
                    l, h = int(lo[q, m, n]), int(hi[q, m, n])
                    if l == h:                # proven exactly on the grid: the ball must contain it
                        assert t.overlaps(grid(l))
                    else:
                        assert h == l + 1 and t > grid(l) and t < grid(h)


# ---------------------------------------------------------------- negative controls

def _lowered_variant(tmp_path):
    """Novara-Romani with beta_1, beta_3 lowered by 1/10 and beta_5, beta_{2N-1} raised by 1/10:
    B_0 and the spectrum unchanged (Remark 5.2), the rules still symmetric."""
    old = r'"1" = "81/256", "2" = "81/256", "3" = "\(N-38\)/\(512\*\(N-2\)\)", "N" = "\(N-38\)/\(512\*\(N-2\)\)"'
    new = ('"1" = "81/256 - 1/10", "2" = "81/256 - 1/10", "3" = "(N-38)/(512*(N-2)) + 1/10", '
           '"N" = "(N-38)/(512*(N-2)) + 1/10"')
    return load_scheme(write_variant(tmp_path, "novara-romani", [(old, new)], name="nr-perturbed"))


@pytest.mark.parametrize("N", [5, 7])
def test_negative_control_not_certified(tmp_path, N):
    scheme = _lowered_variant(tmp_path)
    w = scheme.weights(N)
    base = load_scheme("novara-romani").weights(N)
    from certify.conditions import fourier_sum, symmetry_claim
    assert fourier_sum(w, "beta", 0) == fourier_sum(base, "beta", 0)
    assert symmetry_claim(w).result is True
    r = check_regularity(w, fourier_block(w, 1))
    assert not r.summary["passed"]
    reason = r.summary["reason"]
    assert "patch (" in reason and (" x " in reason or " y " in reason)
    assert any(name in reason for name in INEQUALITIES)
    c5 = r.claims[1]
    assert c5.result == "inconclusive"                   # a sufficient test that did not pass: no disproof
    failed = [c for c in r.data["checks"] if not c["passed"]]
    assert failed and all(c["failures"] and c["failures"][0]["inequality"] in INEQUALITIES for c in failed)
    json.dumps(r.data)


@pytest.mark.parametrize("N", [5, 7])
def test_asymmetric_rule_not_claimed(tmp_path, N):
    """beta_1 + 1/100, beta_3 - 1/100: Condition 5.a still passes but proves nothing for an asymmetric
    rule; regularity is proven by the interval Jacobian route alone."""
    path = write_variant(tmp_path, "novara-romani", [(r'"1" = "81/256", "2" = "81/256"',
                                                       '"1" = "81/256 + 1/100", "2" = "81/256 - 1/100"')], name="asym")
    content, _ = build_certificate(load_scheme(path), N)
    claims = {c["name"]: c for c in content["claims"]}
    assert claims["condition_5a"]["result"] is True      # Condition 5.a holds
    reg = claims["regularity"]
    assert reg["values"]["symmetry"] is False and reg["values"]["jacobian"] is True
    assert reg["result"] is True and reg["values"]["route"] == "jacobian" and content["summary"]["certified"]
    assert content["summary"]["regularity"]["route"] == "jacobian"


def test_max_depth_parameter():
    _, r = _run("novara-romani", 50, max_depth=8)
    assert not r.summary["passed"] and "max_depth 8" in r.summary["reason"]
    assert any("x" in c["tree"] for c in r.data["checks"])
    _, r = _run("novara-romani", 50, max_depth=9)
    assert r.summary["passed"] and r.summary["max_depth"] == 9


# ---------------------------------------------------------------- refinement

def _cubic(x, c):
    return c[0] + c[1] * x + c[2] * x * x + c[3] * x ** 3


def test_refinement_reproduces_cubics():
    """The 4-point rule is exact on cubics: 64 f(m, n) with f cubic in each variable refines to
    64 f at the half-integer points, with no rounding at all (lo = hi)."""
    rng = random.Random(1)
    for _ in range(20):
        cm = [rng.randint(-50, 50) for _ in range(4)]
        cn = [rng.randint(-50, 50) for _ in range(4)]
        net = np.array([[64 * _cubic(m, cm) * _cubic(n, cn) for n in range(6)] for m in range(6)], dtype=np.int64)
        clo, chi = refine(net[None], net[None])
        assert np.array_equal(clo, chi)
        for c in range(4):
            r, s = divmod(c, 2)
            want = [[Fraction(64) * _cubic(Fraction(2 + r + t, 2), cm) * _cubic(Fraction(2 + s + u, 2), cn)
                     for u in range(6)] for t in range(6)]
            assert [[Fraction(int(x)) for x in row] for row in clo[c]] == want


def _exact_children(z):
    def axis(rows):
        out = []
        for t in range(1, 5):
            out.append(rows[t])
            if t < 4:
                out.append([(-a + 9 * b + 9 * c - d) / 16 for a, b, c, d in
                            zip(rows[t - 1], rows[t], rows[t + 1], rows[t + 2])])
        return out
    rows = axis(z)
    cols = axis([list(c) for c in zip(*rows)])
    f = [list(c) for c in zip(*cols)]
    return [[row[s:s + 6] for row in f[r:r + 6]] for r in (0, 1) for s in (0, 1)]


def test_directed_rounding_encloses_exact_refinement():
    rng = random.Random(2)
    for _ in range(30):
        lo = np.array([[rng.randint(-10 ** 6, 10 ** 6) for _ in range(6)] for _ in range(6)], dtype=np.int64)
        hi = lo + np.array([[rng.randint(0, 40) for _ in range(6)] for _ in range(6)], dtype=np.int64)
        clo, chi = refine(lo[None], hi[None])
        # degenerate box: floor / ceil of the exact rational refinement where one direction is new;
        # at face points (rounded after the rows, again after the columns) an enclosure of width <= 3
        dlo, dhi = refine(lo[None], lo[None])
        ex = _exact_children([[Fraction(int(x)) for x in row] for row in lo])
        for c in range(4):
            r, s = divmod(c, 2)
            for t in range(6):
                for u in range(6):
                    e, l, h = ex[c][t][u], int(dlo[c, t, u]), int(dhi[c, t, u])
                    if (r + t) % 2 == 0 or (s + u) % 2 == 0:
                        assert l == e.numerator // e.denominator and h == -((-e.numerator) // e.denominator)
                    else:
                        assert l <= e <= h and h - l <= 3
        # random points of the box: the exact refinement lies in the children's intervals
        for _ in range(5):
            pt = [[Fraction(rng.randint(int(a) * 7, int(b) * 7), 7) for a, b in zip(ra, rb)] for ra, rb in zip(lo, hi)]
            ex = _exact_children(pt)
            for c in range(4):
                for t in range(6):
                    for u in range(6):
                        assert clo[c, t, u] <= ex[c][t][u] <= chi[c, t, u]


def test_refine_child_order_and_shapes():
    net = np.arange(36, dtype=np.int64).reshape(1, 6, 6) * 16
    lo, hi = refine(np.repeat(net, 3, axis=0), np.repeat(net, 3, axis=0))
    assert lo.shape == (12, 6, 6)
    # a linear net z = 16 (6m + n) refines to 8 (6 (fine row) + fine column), fine indices from 2 (+1 for high)
    for c in range(4):
        r, s = divmod(c, 2)
        want = np.array([[8 * (6 * (2 + r + t) + (2 + s + u)) for u in range(6)] for t in range(6)])
        assert np.array_equal(lo[c], want) and np.array_equal(lo[4 + c], want)


# ---------------------------------------------------------------- the inequalities

def _net_from_rows(g, col_offsets=None):
    """z[m][n] = g[m] (+ col_offsets[m][n]): row differences d_m = g[m+1] - g[m]."""
    z = [[g[m] for _ in range(6)] for m in range(6)]
    if col_offsets:
        for m in range(6):
            for n in range(6):
                z[m][n] += col_offsets[m][n]
    return np.array(z, dtype=np.int64)


def _code(z):
    passes, code = condition_5a(z[None], z[None])
    assert passes[0] == (code[0] == -1)
    exact = condition_5a_exact(z.tolist())
    assert exact == int(code[0])
    return int(code[0])


def test_inequalities_hand_made():
    assert _code(_net_from_rows([0, 10, 20, 30, 40, 50])) == -1            # linear: c = 0, ratios 1
    assert INEQUALITIES[_code(_net_from_rows([0, 10, 20, 30, 40, 40]))] == "(i) c[5] + c[4] < 4 delta[4]"
    assert INEQUALITIES[_code(_net_from_rows([50, 40, 30, 20, 10, 0]))].startswith("(i) c[1] + c[0]")
    # ratio d_2 / d_1 = 7 > K: (ii) upper bound fails at m = 1 (first in order)
    assert INEQUALITIES[_code(_net_from_rows([0, 10, 20, 90, 160, 230]))].startswith("(ii) (4 delta[2]")
    # ratio 1/7 < 1/K: (ii) lower bound at m = 1
    assert INEQUALITIES[_code(_net_from_rows([0, 70, 140, 150, 160, 170]))].startswith("(ii) 1/K")
    # c = 0 and the ratio d_1 / d_0 = 5828/1000 < K passes; 5829/1000 > K fails (ii) upper at m = 0
    assert _code(_net_from_rows([0, 1000, 6828, 12656, 18484, 24312])) == -1
    assert INEQUALITIES[_code(_net_from_rows([0, 1000, 6829, 12658, 18487, 24316]))].startswith("(ii) (4 delta[1]")
    # curvature across columns at row 0 breaks (i) at m = 0 only
    bump = [[0] * 6 for _ in range(6)]
    bump[0][2] = 30
    assert INEQUALITIES[_code(_net_from_rows([0, 10, 20, 30, 40, 50], bump))] == "(i) c[1] + c[0] < 4 delta[0]"


def _random_nets(rng, count):
    """Nets with row differences of widely varying ratios, column variation and some curvature."""
    base = np.exp(rng.uniform(0, 7.5, size=(count, 5, 1))).astype(np.int64) + 1
    spread = rng.integers(90, 111, size=(count, 5, 6))
    diffs = base * spread // 100
    diffs[: count // 5] -= rng.integers(0, 40, size=(count // 5, 5, 6))
    z = np.zeros((count, 6, 6), dtype=np.int64)
    z[:, 1:] = np.cumsum(diffs, axis=1)
    z += rng.integers(-40, 40, size=(count, 1, 6)) * rng.integers(0, 3, size=(count, 1, 1))
    return z


def test_inequalities_random_against_exact():
    """The vectorised integer check agrees, inequality by inequality, with the exact rational
    reference on random nets; every one of the 29 inequalities is seen to fail, and the first
    failing one covers (i), (ii) lower, (ii) upper and (iii) upper (the others cannot come first)."""
    rng = np.random.default_rng(3)
    z = _random_nets(rng, 6000)
    ok = inequality_matrix(z, z)
    passes, code = condition_5a(z, z)
    assert np.array_equal(passes, ok.all(axis=1))
    for b in range(0, z.shape[0], 5):
        assert exact_inequalities(z[b].tolist()) == ok[b].tolist()
        assert condition_5a_exact(z[b].tolist()) == int(code[b])
    assert (~ok).any(axis=0).all(), [INEQUALITIES[k] for k in np.nonzero(~(~ok).any(axis=0))[0]]
    assert ok.any(axis=0).all()
    family = lambda k: INEQUALITIES[k].split(" ")[0] + (" lower" if "1/K" in INEQUALITIES[k] else
                                                        " upper" if "<= K" in INEQUALITIES[k] else "")
    firsts = {family(k) for k in set(code.tolist()) if k >= 0}
    assert {"(i)", "(ii) lower", "(ii) upper", "(iii) upper"} <= firsts
    assert passes.any() and not passes.all()


def test_interval_check_is_monotone():
    """A box passes only if every net in it passes: shrinking the box never breaks a pass."""
    rng = np.random.default_rng(4)
    base = np.cumsum(rng.integers(50, 70, size=(500, 6, 6)), axis=1) * 16
    lo = base - rng.integers(0, 30, size=base.shape)
    hi = base + rng.integers(0, 30, size=base.shape)
    wide, _ = condition_5a(lo, hi)
    for pick in (lo, hi, base):
        point, _ = condition_5a(pick, pick)
        assert np.all(point[wide])


def test_le_K_exact_at_the_boundary():
    """floor(K B) <= K B < floor(K B) + 1, with K B = 3B + sign(B) sqrt(8 B^2) (never an integer)."""
    B = np.array([1, 2, 7, 169, 204, 10 ** 9, 123456789012, 2 ** 40 + 3, 2 ** 48], dtype=np.int64)
    for sign in (1, -1):
        Bs = sign * B
        root = [isqrt(8 * int(b) * int(b)) for b in Bs]
        floorKB = np.array([3 * int(b) + (r if b > 0 else -(r + 1)) for b, r in zip(Bs, root)], dtype=np.int64)
        assert np.all(le_K(floorKB, Bs)) and not np.any(le_K(floorKB + 1, Bs))
    assert np.all(le_K(np.zeros(3, dtype=np.int64), np.zeros(3, dtype=np.int64)))
    # the rational bounds, exactly: 985/169 < 3 + 2 sqrt 2 < 1189/204
    (pl, ql), (ph, qh) = K_LO, K_HI
    assert (pl - 3 * ql) ** 2 < 8 * ql ** 2 and (ph - 3 * qh) ** 2 > 8 * qh ** 2
    assert pl - 3 * ql > 0 and ph - 3 * qh > 0


# ---------------------------------------------------------------- replay

def test_replay_and_tree_strings():
    w, r = _run("deng-ma", 20)
    lo, hi = r.nets
    fp = r.data["fixed_point"]
    # a checker recomputes the canonical initial nets from the exact eigenvector: same bytes
    lo2, hi2 = initial_nets(subdominant_eigenvector(fourier_block(w, 1)), fp["P"])
    assert np.array_equal(lo2, np.array(fp["initial_nets"]["lo"])) and np.array_equal(hi2, hi)
    assert nets_sha256(lo2, hi2) == fp["initial_nets_sha256"]
    trees = [c["tree"] for c in r.data["checks"]]
    out = replay(lo, hi, trees)
    assert all(o["passed"] for o in out)
    assert [o["depth"] for o in out] == [c["depth"] for c in r.data["checks"]]
    assert [o["leaves"] for o in out] == [c["leaves"] for c in r.data["checks"]]
    deep = max(range(24), key=lambda q: len(trees[q]))
    assert trees[deep][0] == "1"
    tampered = list(trees)
    tampered[deep] = "0"                   # claim the root passes without subdividing: must be caught
    bad = replay(lo, hi, tampered)
    assert not bad[deep]["passed"] and bad[deep]["bad"] == [(0, deep)]
    assert tree_levels("10000") == [["1"], ["0", "0", "0", "0"]]
    for broken in ("1000", "00", "", "10x0a"):
        with pytest.raises(ValueError):
            tree_levels(broken)


def test_run_quadtrees_budget():
    """A net budget turns the would-be-split nets into failed leaves and is named in the reason."""
    _, r = _run("novara-romani", 50, max_nets=100)
    assert not r.summary["passed"] and "net budget" in r.summary["reason"]
