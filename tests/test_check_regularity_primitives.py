"""Direct tests of the checker's Condition 5.a primitives (certify.check.replay_regularity) against
exact arithmetic: the 4-point refinement of integer interval nets (refine_children), the leaf test
(net_passes) against an exact oracle written here from NOTES section 3 and the paper's (5.4), the
exact K test (_le_K), the quadtree walk (_walk) and the enclosures of exact net entries
(_grid_interval, _coordinate_in).
"""

import os
import random
from fractions import Fraction
from math import ceil, floor, isqrt

import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from certify.check import replay_regularity as rr
from certify.check.errors import CheckFailure
from certify.check.replay_regularity import Q_BITS, net_passes, refine_children
from certify.model.field import field

SCALE = int(os.environ.get("CHECK_PRIMITIVES_SCALE", "1"))       # more examples for a stress run


def examples(n):
    return settings(max_examples=n * SCALE, deadline=None, database=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])


# ------------------------------------------------------------------------------------ exact oracles

def refine_line_exact(v):
    """6 values -> the 7 of fine indices 2..8: old 1, new, old 2, new, old 3, new, old 4, with the
    4-point rule new = (-a + 9b + 9c - d) / 16 (exact Fractions)."""
    out = []
    for t in range(1, 5):
        out.append(Fraction(v[t]))
        if t < 4:
            out.append(Fraction(-v[t - 1] + 9 * v[t] + 9 * v[t + 1] - v[t + 2], 16))
    return out


def refine_exact(z):
    """The four exact child nets of a 6x6 net z (row m, column n), child 2r + s = fine rows 2+r..7+r,
    fine columns 2+s..7+s (refinement is linear: the order of the two directions does not matter)."""
    cols_first = [refine_line_exact([z[m][n] for m in range(6)]) for n in range(6)]        # per n: 7 along m
    fine = [refine_line_exact([cols_first[n][i] for n in range(6)]) for i in range(7)]     # 7 x 7
    return [[row[s:s + 6] for row in fine[r:r + 6]] for r in (0, 1) for s in (0, 1)]


def _le_K_exact(r):
    """r <= K = 3 + 2 sqrt 2 for a rational r: r - 3 <= 2 sqrt 2."""
    return r - 3 <= 0 or (r - 3) ** 2 <= 8


def _ge_inv_K_exact(r):
    """r >= 1/K = 3 - 2 sqrt 2 for a rational r: 3 - r <= 2 sqrt 2."""
    return 3 - r <= 0 or (3 - r) ** 2 <= 8


def oracle(z):
    """Condition 5.a (i)-(iii) for one net z (6x6 rationals), from NOTES section 3 and (5.4):
    c_m = max_{n=1..4} |2 z[m][n] - z[m][n-1] - z[m][n+1]| (m = 0..5); Delta_m, delta_m = max, min of
    z[m+1][n] - z[m][n] over n = 2, 3 (m = 0..4); (i) c_{m+1} + c_m < 4 delta_m (m = 0..4); (ii), (iii)
    1/K <= ratio <= K (m = 0..3), the denominators being positive once (i) holds."""
    c = [max(abs(2 * z[m][n] - z[m][n - 1] - z[m][n + 1]) for n in range(1, 5)) for m in range(6)]
    D = [max(z[m + 1][n] - z[m][n] for n in (2, 3)) for m in range(5)]
    d = [min(z[m + 1][n] - z[m][n] for n in (2, 3)) for m in range(5)]
    if not all(c[m + 1] + c[m] < 4 * d[m] for m in range(5)):
        return False
    for m in range(4):
        r2 = Fraction(4 * d[m + 1] - (c[m + 2] + c[m + 1])) / (4 * D[m] + (c[m + 1] + c[m]))
        r3 = Fraction(4 * D[m + 1] + (c[m + 2] + c[m + 1])) / (4 * d[m] - (c[m + 1] + c[m]))
        if not all(_ge_inv_K_exact(r) and _le_K_exact(r) for r in (r2, r3)):
            return False
    return True


K_LO = Fraction(985, 169)                   # 985/169 < 3 + 2 sqrt 2 (checked in a test below)


def margin_ok(z, eps):
    """The net passes with relative slack eps in every inequality (a rational K_LO < K stands for K)."""
    c = [max(abs(2 * z[m][n] - z[m][n - 1] - z[m][n + 1]) for n in range(1, 5)) for m in range(6)]
    D = [max(z[m + 1][n] - z[m][n] for n in (2, 3)) for m in range(5)]
    d = [min(z[m + 1][n] - z[m][n] for n in (2, 3)) for m in range(5)]
    if not all(c[m + 1] + c[m] <= (1 - eps) * 4 * d[m] for m in range(5)):
        return False
    for m in range(4):
        r2 = Fraction(4 * d[m + 1] - (c[m + 2] + c[m + 1])) / (4 * D[m] + (c[m + 1] + c[m]))
        r3 = Fraction(4 * D[m + 1] + (c[m + 2] + c[m + 1])) / (4 * d[m] - (c[m + 1] + c[m]))
        if not all((1 + eps) / K_LO <= r and r * (1 + eps) <= K_LO for r in (r2, r3)):
            return False
    return True


# ------------------------------------------------------------------------------------ random nets

def random_net(rng, noise=None):
    """A perturbed smooth net: A m + B n + q m^2 + p n^2 + s m n + C plus noise; both outcomes of
    Condition 5.a occur often (noise of a few tenths of A)."""
    A = rng.randint(8, 3000)
    B = rng.randint(-3000, 3000)
    q, p, s = (rng.randint(-A // 8, A // 8) for _ in range(3))
    C = rng.randint(-10 ** 6, 10 ** 6)
    if noise is None:
        noise = rng.choice([0, Fraction(1, 10), Fraction(1, 4), Fraction(3, 10), Fraction(2, 5), Fraction(1, 2)])
    amp = int(A * noise)
    return [[A * m + B * n + q * m * m + p * n * n + s * m * n + C + rng.randint(-amp, amp)
             for n in range(6)] for m in range(6)]


def ratio_net(rng):
    """A net near the ratio bounds of (ii) / (iii): from row to row the spacing changes by a factor
    near K, near 1/K or near 1, with a little curvature in both directions (c > 0 moves the ratios)."""
    s = Fraction(rng.randint(500, 3000))
    rows = [Fraction(0)]
    for _ in range(5):
        rows.append(rows[-1] + s)
        u = Fraction(rng.randint(-40, 120), 1000)
        s *= rng.choice([K_LO * (1 - u), (1 + u) / K_LO, 1 + u, 1 + u])
    B, noise = rng.randint(-500, 500), rng.choice([50, 100, 200])
    net = []
    for m in range(6):
        spacing = min(rows[min(m + 1, 5)] - rows[min(m, 4)], rows[max(m, 1)] - rows[max(m - 1, 0)])
        amp = int(spacing // noise)
        net.append([int(rows[m]) + B * n + rng.randint(-amp, amp) for n in range(6)])
    return net


nets = st.builds(random_net, st.randoms(use_true_random=False))
seeds = st.integers(0, 2 ** 32 - 1)


def vertex(rng, lo, hi):
    return [[rng.choice((a, b)) for a, b in zip(L, H)] for L, H in zip(lo, hi)]


def interior(rng, lo, hi, rational=True):
    def pick(a, b):
        if rational:
            return a + Fraction(rng.randint(0, 64), 64) * (b - a)
        return rng.randint(a, b)
    return [[pick(a, b) for a, b in zip(L, H)] for L, H in zip(lo, hi)]


def structured_vertex(rng, lo, hi):
    """A corner of the box chosen row by row: all lo, all hi, or alternating along n (the corners that
    make one row spacing large and the next small, or a row's second differences large)."""
    def row(L, H):
        kind = rng.randrange(4)
        return [(L, H)[kind][n] if kind < 2 else (L[n], H[n])[(n + kind) % 2] for n in range(6)]
    return [row(L, H) for L, H in zip(lo, hi)]


def samples(rng, lo, hi, k=12):
    """Nets in the box [lo, hi]: both extreme corners, random and structured corners, random integer
    and rational points."""
    out = [lo, hi]
    out += [vertex(rng, lo, hi) for _ in range(k)]
    out += [structured_vertex(rng, lo, hi) for _ in range(2 * k)]
    out += [interior(rng, lo, hi, rational=False) for _ in range(k // 2)]
    out += [interior(rng, lo, hi) for _ in range(k // 2)]
    return out


# ------------------------------------------------------------------------------------ refine_children

def _contains(child, exact):
    c_lo, c_hi = child
    return all(c_lo[i][j] <= exact[i][j] <= c_hi[i][j] for i in range(6) for j in range(6))


@examples(60)
@given(seeds, st.sampled_from([0, 1, 3, 100, 2 ** 20, 2 ** 40]), st.sampled_from([10, 2 ** 30, 2 ** 60]))
def test_refine_children_contains_every_exact_refinement(seed, width, magnitude):
    rng = random.Random(seed)
    lo = [[rng.randint(-magnitude, magnitude) for _ in range(6)] for _ in range(6)]
    hi = [[a + rng.randint(0, width) for a in row] for row in lo]
    children = refine_children(lo, hi)
    assert len(children) == 4
    for c_lo, c_hi in children:
        assert len(c_lo) == len(c_hi) == 6 and all(len(r) == 6 for r in c_lo + c_hi)
        assert all(isinstance(x, int) for r in c_lo + c_hi for x in r)
        assert all(a <= b for r, s in zip(c_lo, c_hi) for a, b in zip(r, s))
    for z in samples(rng, lo, hi, 8):
        for child, exact in zip(children, refine_exact(z)):
            assert _contains(child, exact)


@examples(100)
@given(seeds, st.sampled_from([10, 1000, 2 ** 50]))
def test_refine_children_of_a_point_net_is_floor_and_ceiling(seed, magnitude):
    """A point net: entries at old positions are exact, one new index gives [floor, ceil] of the exact
    value, two new indices (rounded rows, then columns: exact width <= 20/16, then floor / ceiling) within
    9/4 of it."""
    rng = random.Random(seed)
    z = [[rng.randint(-magnitude, magnitude) for _ in range(6)] for _ in range(6)]
    for k, ((c_lo, c_hi), exact) in enumerate(zip(refine_children(z, z), refine_exact(z))):
        r, s = divmod(k, 2)
        for i in range(6):
            for j in range(6):
                v, a, b = exact[i][j], c_lo[i][j], c_hi[i][j]
                new = (r + i) % 2 + (s + j) % 2                  # fine index 2 + r + i odd <=> a new value
                assert a <= v <= b
                if new < 2:
                    assert (a, b) == (floor(v), ceil(v))
                else:
                    assert b - a <= 3 and b - v < Fraction(9, 4) and v - a < Fraction(9, 4)


def test_refine_children_of_point_nets_widths_measured():
    """Over many point nets, the rows-then-columns rounding widens a doubly-new entry to at most 3."""
    rng = random.Random(11)
    worst = 0
    for _ in range(300):
        z = [[rng.randint(-10 ** 6, 10 ** 6) for _ in range(6)] for _ in range(6)]
        for c_lo, c_hi in refine_children(z, z):
            worst = max(worst, max(b - a for r, s in zip(c_lo, c_hi) for a, b in zip(r, s)))
    assert 1 <= worst <= 3


def _bicubic(coef):
    """64 P(x, y) with P of degree <= 3 in x and in y, integer coefficients coef[i][j] of x^i y^j:
    integer-valued on the half grid (denominators divide 2^3 * 2^3)."""
    return lambda x, y: 64 * sum(coef[i][j] * x ** i * y ** j for i in range(4) for j in range(4))


@examples(40)
@given(st.lists(st.lists(st.integers(-50, 50), min_size=4, max_size=4), min_size=4, max_size=4))
def test_refine_children_reproduces_bicubics_exactly_in_child_order(coef):
    """The 4-point rule reproduces cubics: for z[m][n] = 64 P(m, n) every child entry is the exact point
    64 P at the fine position: child 2r + s, entry (i, j) at m = (2 + r + i)/2, n = (2 + s + j)/2."""
    P = _bicubic(coef)
    z = [[P(m, n) for n in range(6)] for m in range(6)]
    for k, (c_lo, c_hi) in enumerate(refine_children(z, z)):
        r, s = divmod(k, 2)
        for i in range(6):
            for j in range(6):
                v = P(Fraction(2 + r + i, 2), Fraction(2 + s + j, 2))
                assert v.denominator == 1 and c_lo[i][j] == c_hi[i][j] == v


def test_refine_children_known_values():
    """A single unit impulse at (2, 2): the 4-point weights 9/16, -1/16 in each direction."""
    z = [[0] * 6 for _ in range(6)]
    z[2][2] = 256
    children = refine_children(z, z)
    c_lo, c_hi = children[0]                             # fine rows/cols 2..7 = coarse 1, 1.5, 2, 2.5, 3, 3.5
    assert c_lo == c_hi
    assert c_lo[2][2] == 256                             # coarse (2, 2)
    assert c_lo[2][1] == c_lo[1][2] == 144               # (2, 1.5): 9/16
    assert c_lo[2][5] == -16                             # (2, 3.5): -1/16
    assert c_lo[1][1] == 81 and c_lo[1][3] == 81 and c_lo[5][5] == 1 and c_lo[1][5] == -9
    assert c_lo[0][0] == 0 and c_lo[0][1] == 0
    d_lo, d_hi = children[3]                             # fine 3..8: coarse 1.5 .. 4
    assert d_lo == d_hi and d_lo[0][0] == 81 and d_lo[1][1] == 256 and d_lo[5][5] == 0
    assert children[1][0][2][0] == 144 and children[2][0][0][2] == 144


def test_refine_children_rounds_outward():
    """A row 0, 0, 1, 0, 0, 0: the new values 9/16, 9/16, -1/16 -> [0, 1], [0, 1], [-1, 0]."""
    z = [[0, 0, 1, 0, 0, 0] for _ in range(6)]
    c_lo, c_hi = refine_children(z, z)[0]
    assert (c_lo[0][1], c_hi[0][1]) == (0, 1) and (c_lo[0][3], c_hi[0][3]) == (0, 1)
    assert (c_lo[0][5], c_hi[0][5]) == (-1, 0) and (c_lo[0][2], c_hi[0][2]) == (1, 1)
    wide = [[0, 0, 16, 0, 0, 0] for _ in range(6)]
    lo, hi = [row[:] for row in wide], [row[:] for row in wide]
    hi[1][0] = 16                                        # the -1/16 weight: a wider hi lowers the lower bound
    c_lo, c_hi = refine_children(lo, hi)[0]              # child row 0 = coarse row 1
    assert (c_lo[0][1], c_hi[0][1]) == (8, 9)            # (-[0,16] + 0 + 9*16 - 0)/16 = [8, 9]
    assert (c_lo[0][3], c_hi[0][3]) == (9, 9) and (c_lo[1][1], c_hi[1][1]) == (8, 9)   # 9/16 (8..9) + 0


# ------------------------------------------------------------------------------------ _le_K

@examples(300)
@given(st.integers(-2 ** 70, 2 ** 70), st.integers(0, 2 ** 70))
def test_le_K_is_the_exact_test(a, b):
    """a <= (3 + 2 sqrt 2) b for b >= 0: K b = 3b + sqrt(8 b^2) is irrational for b > 0, so the test is
    a <= 3b + isqrt(8 b^2)."""
    assert rr._le_K(a, b) == (a <= 3 * b + isqrt(8 * b * b))


@examples(200)
@given(st.integers(0, 2 ** 80), st.integers(-3, 3))
def test_le_K_at_the_boundary(b, k):
    floor_Kb = 3 * b + isqrt(8 * b * b)
    assert rr._le_K(floor_Kb + k, b) == (k <= 0)


def test_le_K_known_values():
    assert rr._le_K(0, 0) and not rr._le_K(1, 0) and rr._le_K(-5, 0)
    assert rr._le_K(5, 1) and not rr._le_K(6, 1)              # K = 5.828...
    assert rr._le_K(985, 169) and not rr._le_K(1189, 204)       # K_LO < K < K_HI
    assert (985 - 3 * 169) ** 2 < 8 * 169 ** 2 and (1189 - 3 * 204) ** 2 > 8 * 204 ** 2


# ------------------------------------------------------------------------------------ net_passes

def test_net_passes_equals_the_oracle_on_point_nets():
    rng = random.Random(2024)
    outcomes = [0, 0]
    for _ in range(4000):
        z = random_net(rng)
        expected = oracle(z)
        assert net_passes(z, z) == expected, z
        outcomes[expected] += 1
    assert min(outcomes) > 800, outcomes                       # both outcomes occur often


def test_net_passes_equals_the_oracle_near_the_ratio_bounds():
    """Point nets whose (ii) / (iii) ratios sit near 1/K and K: the curvature terms c enter both the
    numerators and the denominators."""
    rng = random.Random(99)
    outcomes = [0, 0]
    for _ in range(3000):
        z = ratio_net(rng)
        expected = oracle(z)
        assert net_passes(z, z) == expected, z
        outcomes[expected] += 1
    assert min(outcomes) > 300, outcomes


def test_net_passes_on_boxes_near_the_ratio_bounds_is_sound():
    rng = random.Random(98)
    passed = 0
    for _ in range(1000):
        z = ratio_net(rng)
        width = rng.choice([2, 8, 30, 100])
        lo = [[x - rng.randint(0, width) for x in row] for row in z]
        hi = [[x + rng.randint(0, width) for x in row] for row in z]
        if net_passes(lo, hi):
            passed += 1
            for w in samples(rng, lo, hi, 6):
                assert oracle(w), (lo, hi, w)
    assert passed > 150, passed


@examples(200)
@given(nets)
def test_net_passes_equals_the_oracle_on_point_nets_hypothesis(z):
    assert net_passes(z, z) == oracle(z)


def _linear(A=1000, B=37, C=5):
    return [[A * m + B * n + C for n in range(6)] for m in range(6)]


def test_net_passes_known_nets():
    assert net_passes(_linear(), _linear()) and oracle(_linear())
    z = _linear(A=-1000)                                        # decreasing rows: delta < 0
    assert not net_passes(z, z) and not oracle(z)
    z = _linear(A=0)                                            # delta = 0: (i) fails (not a ratio test)
    assert not net_passes(z, z) and not oracle(z)


def _bump(A, e, m0=1, n0=1):
    z = _linear(A=A, B=0, C=0)
    z[m0][n0] += e
    return z


@pytest.mark.parametrize("m0", range(6))
@pytest.mark.parametrize("n0", range(6))
def test_net_passes_single_bump_everywhere(m0, n0):
    """One entry moved by e: passes for small e, fails for large e, exactly as the oracle, at every entry
    (each of c_m, Delta_m, delta_m and each inequality index is exercised)."""
    for e in (-900, -300, -120, -40, -1, 1, 40, 120, 300, 900, 2000):
        z = _bump(1000, e, m0, n0)
        assert net_passes(z, z) == oracle(z), (m0, n0, e)


def test_net_passes_ratio_boundaries():
    """Nets whose (ii) / (iii) ratio sits just inside and just outside [1/K, K]: the rows' spacing
    changes from A to a multiple near K (c = 0, so the ratios are delta_{m+1} / Delta_m and
    Delta_{m+1} / delta_m)."""
    for b in (169, 204, 1000, 12345):
        Kb = 3 * b + isqrt(8 * b * b)                           # floor(K b)
        for step, expect in ((Kb, True), (Kb + 1, False)):
            rows = [0, b, b + step, b + 2 * step, b + 3 * step, b + 4 * step]      # one jump b -> K b
            z = [[r + 7 * n for n in range(6)] for r in rows]
            assert net_passes(z, z) == oracle(z) == expect, (b, step)
        # the reverse jump: K b -> b, ratio b / (K b) vs 1/K
        for step, expect in ((Kb, True), (Kb + 1, False)):
            rows = [0, step, step + b, step + 2 * b, step + 3 * b, step + 4 * b]
            z = [[r - 3 * n for n in range(6)] for r in rows]
            assert net_passes(z, z) == oracle(z) == expect, (b, step)


def test_net_passes_condition_i_at_equality():
    """c_1 + c_0 = 4 delta_0 exactly is a failure ((i) is strict)."""
    z = _linear(A=100, B=0, C=0)
    z[1][1] += 200                                              # c_1 = 2 * 200 = 400 = 4 * delta_0
    assert not oracle(z) and not net_passes(z, z)
    z[1][1] -= 1
    assert net_passes(z, z) == oracle(z)


@examples(150)
@given(seeds, st.sampled_from([1, 2, 5, 20, 60]))
def test_net_passes_on_boxes_is_sound(seed, width):
    """net_passes(lo, hi) True implies the oracle at corners and interior points of the box."""
    rng = random.Random(seed)
    z = random_net(rng)
    lo = [[x - rng.randint(0, width) for x in row] for row in z]
    hi = [[x + rng.randint(0, width) for x in row] for row in z]
    if net_passes(lo, hi):
        for w in samples(rng, lo, hi, 16):
            assert oracle(w), (lo, hi, w)
        assert net_passes(z, z)


def test_net_passes_on_boxes_is_sound_bulk():
    """Many boxes near the boundary of Condition 5.a; both box outcomes must occur."""
    rng = random.Random(77)
    passed = failed = 0
    for _ in range(400):
        z = random_net(rng, rng.choice([Fraction(1, 4), Fraction(3, 10), Fraction(7, 20)]))
        width = rng.choice([1, 3, 10, 30])
        lo = [[x - rng.randint(0, width) for x in row] for row in z]
        hi = [[x + rng.randint(0, width) for x in row] for row in z]
        if net_passes(lo, hi):
            passed += 1
            for w in samples(rng, lo, hi, 10):
                assert oracle(w)
        else:
            failed += 1
    assert passed > 60 and failed > 60, (passed, failed)


@examples(150)
@given(seeds)
def test_net_passes_on_small_boxes_is_not_needlessly_weak(seed):
    """Completeness in the limit: a net passing with relative slack 2^-10 passes as the box of
    half-width 1 around 2^24 times it (the interval bounds move each quantity by at most 16 units)."""
    rng = random.Random(seed)
    z = random_net(rng)
    if not margin_ok(z, Fraction(1, 1024)):
        return
    S = 1 << 24
    big = [[S * x for x in row] for row in z]
    lo = [[x - 1 for x in row] for row in big]
    hi = [[x + 1 for x in row] for row in big]
    assert net_passes(lo, hi) and net_passes(big, hi) and net_passes(lo, big)


def test_net_passes_completeness_occurs():
    """The completeness test above is not vacuous: most random nets have the slack."""
    rng = random.Random(5)
    assert sum(margin_ok(random_net(rng, 0), Fraction(1, 1024)) for _ in range(200)) > 150


@pytest.mark.parametrize("gen", ["smooth", "ratio"])
def test_net_passes_box_bounds_each_quantity(gen):
    """Targeted boxes: one entry widened by w (every entry of the net in turn, at random); a passing box
    must pass on the whole segment of that entry (17 points)."""
    rng = random.Random(9)
    checked = 0
    for _ in range(400 if gen == "smooth" else 1200):
        z = random_net(rng, Fraction(1, 5)) if gen == "smooth" else ratio_net(rng)
        m0, n0 = rng.randrange(6), rng.randrange(6)
        w = rng.choice([50, 200, 600, 1500] if gen == "smooth" else [5, 20, 60, 200])
        lo = [row[:] for row in z]
        hi = [row[:] for row in z]
        lo[m0][n0] -= w
        hi[m0][n0] += w
        box = net_passes(lo, hi)
        if box:
            for k in range(17):
                y = [row[:] for row in z]
                y[m0][n0] = lo[m0][n0] + Fraction(k, 16) * 2 * w
                assert oracle(y)
            checked += 1
    assert checked > 50


def test_net_passes_box_of_width_zero_is_the_point_test():
    rng = random.Random(3)
    for _ in range(300):
        z = random_net(rng)
        assert net_passes(z, [row[:] for row in z]) == net_passes(z, z) == oracle(z)


# ------------------------------------------------------------------------------------ _walk

def _passing_net():
    A = 1 << 20
    z = [[A * m + (A // 3) * n for n in range(6)] for m in range(6)]
    return z, [row[:] for row in z]


def _failing_net():
    z = _linear(A=-1000)
    return z, [row[:] for row in z]


def test_walk_leaves_and_depths():
    lo, hi = _passing_net()
    assert rr._walk("0", lo, hi) == (True, 0, 1)
    assert rr._walk("x", lo, hi) == (False, 0, 1)
    assert rr._walk("10000", lo, hi) == (True, 1, 4)
    assert rr._walk("10x00", lo, hi) == (False, 1, 4)
    assert rr._walk("110000000", lo, hi) == (True, 2, 7)
    assert rr._walk("100010000", lo, hi) == (True, 2, 7)
    assert rr._walk("1" + "10000" * 4, lo, hi) == (True, 2, 16)
    assert rr._walk("1110000000000", lo, hi) == (True, 3, 10)
    flo, fhi = _failing_net()
    assert rr._walk("x", flo, fhi) == (False, 0, 1)


def test_walk_depth_cap():
    """A node '1' at depth max_depth is refused before it is refined; leaves at max_depth are fine."""
    lo, hi = _passing_net()
    assert rr._walk("0", lo, hi, max_depth=0) == (True, 0, 1)
    with pytest.raises(rr._Failure, match="the quadtree is deeper than 0"):
        rr._walk("10000", lo, hi, max_depth=0)
    assert rr._walk("10000", lo, hi, max_depth=1) == (True, 1, 4)
    with pytest.raises(rr._Failure, match="the quadtree is deeper than 1"):
        rr._walk("1" + "10000" + "000", lo, hi, max_depth=1)
    assert rr._walk("1" + "10000" + "000", lo, hi, max_depth=2) == (True, 2, 7)
    assert rr.MAX_TREE_DEPTH >= 12
    deep = "1" * (rr.MAX_TREE_DEPTH + 1)
    with pytest.raises(rr._Failure, match=f"the quadtree is deeper than {rr.MAX_TREE_DEPTH}"):
        rr._walk(deep, lo, hi)


def test_walk_rejects_a_failing_leaf_marked_passing():
    flo, fhi = _failing_net()
    with pytest.raises(rr._Failure, match=r"depth 0\) fails Condition 5.a"):
        rr._walk("0", flo, fhi)
    with pytest.raises(rr._Failure, match=r"depth 1\) fails"):
        rr._walk("10000", flo, fhi)


@pytest.mark.parametrize("tree,message", [
    ("", "ends early"), ("1", "ends early"), ("1000", "ends early"), ("11000", "ends early"),
    ("00", "continues after"), ("x0", "continues after"), ("10000x", "continues after"), ("0 ", "continues after"),
    ("2", "bad quadtree symbol '2'"), ("1000a", "bad quadtree symbol 'a'"), (" 0", "bad quadtree symbol ' '"),
    ("X", "bad quadtree symbol 'X'"), ("O", "bad quadtree symbol 'O'"), ("10\u00b9000", "bad quadtree symbol"),
])
def test_walk_rejects_malformed_trees(tree, message):
    lo, hi = _passing_net()
    with pytest.raises(rr._Failure, match=message):
        rr._walk(tree, lo, hi)


def test_walk_visits_children_in_preorder_and_child_order(monkeypatch):
    """The leaves checked are the refined children in CHILD_ORDER, depth first."""
    lo, hi = _passing_net()
    seen = []

    def recorder(a, b):
        seen.append((a, b))
        return True
    monkeypatch.setattr(rr, "net_passes", recorder)
    assert rr._walk("1" + "0x" + "1" + "0000" + "0", lo, hi) == (False, 2, 7)
    kids = refine_children(lo, hi)
    grand = refine_children(*kids[2])
    assert seen == [kids[0]] + grand + [kids[3]]


# ------------------------------------------------------------------------------------ _grid_interval

@examples(60)
@given(st.fractions(min_value=-4, max_value=4, max_denominator=10 ** 12))
def test_grid_interval_of_a_rational_is_floor_and_ceiling(q):
    F = field(12)
    t = q * 2 ** Q_BITS
    assert rr._grid_interval(F(q), "x") == (floor(t), ceil(t))
    assert rr._grid_interval(F(q), "y") == (0, 0)
    a, b = rr._grid_interval(F(q) * F.zeta(3), "y")                             # i q: sin enclosed
    assert a <= t <= b and b - a <= 2


def test_grid_interval_known_irrationals():
    F = field(24)
    s2, s3 = F.sqrt_rational(2), F.sqrt_rational(3)
    S = 1 << Q_BITS
    a, b = rr._grid_interval(s2, "x")
    assert a * a < 2 * S * S < b * b and b - a <= 2
    a, b = rr._grid_interval(F.zeta(2), "y")                # sin(pi/6) = 1/2: an exact dyadic
    assert a <= S // 2 <= b and b - a <= 2
    a, b = rr._grid_interval(F.zeta(2), "x")                # cos(pi/6) = sqrt(3)/2
    assert 4 * a * a < 3 * S * S < 4 * b * b and b - a <= 2
    a, b = rr._grid_interval(-s3 * F.zeta(6), "y")          # -i sqrt 3
    assert b < 0 and b * b < 3 * S * S < a * a and b - a <= 2


def _sqrt2_close(bits):
    p, q = 1, 1
    while 2 * q * q <= 2 ** bits:
        p, q = p + 2 * q, p + q
    return p, q


def test_grid_interval_raises_the_precision_and_fails_at_the_cap():
    F = field(8)
    s2 = F.zeta(1) + F.zeta(-1)
    p, q = _sqrt2_close(400)
    x = (s2 - F(Fraction(p, q))) * (2 ** 400)                 # |x| < 1, coefficients of 400+ bits
    a, b = rr._grid_interval(x, "x")
    assert b - a <= 2
    # exact: x = 2^400 (sqrt2 - p/q), so sqrt2 = x 2^-400 + p/q in [a, b] 2^-(Q+400) + p/q
    lo, hi = Fraction(a, 1 << (Q_BITS + 400)) + Fraction(p, q), Fraction(b, 1 << (Q_BITS + 400)) + Fraction(p, q)
    assert 0 < lo and lo * lo <= 2 <= hi * hi
    a, b = rr._grid_interval(s2 * (2 ** 80), "x")            # wide at 128 bits: sharpened until 2 units
    assert b - a <= 2 and a * a <= 2 * 4 ** (Q_BITS + 80) <= b * b
    huge = s2 * (2 ** 9000)                                  # 2 units of 2^-64 would need > 9000 bits
    with pytest.raises(CheckFailure, match="could not be enclosed at the precision cap"):
        rr._grid_interval(huge, "x")


# ------------------------------------------------------------------------------------ _coordinate_in

def test_coordinate_in_point_intervals_are_exact():
    F = field(12)
    i, s3 = F.zeta(3), F.sqrt_rational(3)
    third = Fraction(1, 3)
    x = F(third) + s3 * i                                    # 1/3 + i sqrt 3
    assert rr._coordinate_in(x, "re", third, third)
    assert not rr._coordinate_in(x, "re", third + Fraction(1, 2 ** 300), third + Fraction(1, 2 ** 300))
    y = F(Fraction(5, 7)) - F(Fraction(2, 3)) * i            # 5/7 - 2i/3
    assert rr._coordinate_in(y, "im", Fraction(-2, 3), Fraction(-2, 3))
    assert not rr._coordinate_in(y, "im", Fraction(2, 3), Fraction(2, 3))       # the square matches, the sign not
    assert not rr._coordinate_in(y, "im", Fraction(-1, 3), Fraction(-1, 3))
    assert rr._coordinate_in(F(Fraction(5, 7)), "im", 0, 0)                     # real: Im = 0 exactly
    assert rr._coordinate_in(s3, "im", 0, 0)
    assert not rr._coordinate_in(s3 + i * Fraction(1, 2 ** 500), "im", 0, 0)
    assert not rr._coordinate_in(s3, "re", 1, 1) and rr._coordinate_in(s3 * s3, "re", 3, 3)
    assert rr._coordinate_in(F.zeta(1), "im", Fraction(1, 2), Fraction(1, 2))   # sin(pi/6) = 1/2
    assert not rr._coordinate_in(F.zeta(-1), "im", Fraction(1, 2), Fraction(1, 2))


def test_coordinate_in_intervals():
    F = field(8)
    s2 = F.zeta(1) + F.zeta(-1)
    assert rr._coordinate_in(s2, "re", Fraction(141, 100), Fraction(142, 100))
    assert not rr._coordinate_in(s2, "re", Fraction(142, 100), Fraction(143, 100))
    assert not rr._coordinate_in(s2, "re", Fraction(140, 100), Fraction(141, 100))
    assert rr._coordinate_in(s2 * F.zeta(2), "im", Fraction(141, 100), Fraction(142, 100))   # i sqrt 2
    assert not rr._coordinate_in(s2 * F.zeta(2), "re", Fraction(141, 100), Fraction(142, 100))
    p, q = _sqrt2_close(3000)                                 # |sqrt2 - p/q| < 2^-3000: needs 4096+ bits
    lo, hi = sorted((Fraction(p, q), Fraction(p, q) + (1 if p * p < 2 * q * q else -1) * Fraction(1, 2 ** 2990)))
    assert rr._coordinate_in(s2, "re", lo, hi)
    p, q = _sqrt2_close(9000)                                 # beyond the cap: not decided, so not contained
    lo, hi = sorted((Fraction(p, q), Fraction(p, q) + (1 if p * p < 2 * q * q else -1)))
    assert not rr._coordinate_in(s2, "re", lo, hi)


@pytest.mark.xfail(strict=True, reason="incomplete (fail-closed): a rational endpoint equal to an irrational "
                                       "element's real part is never decided by enclosures")
def test_coordinate_in_endpoint_equal_to_the_value():
    F = field(6)
    assert rr._coordinate_in(F.zeta(1), "re", Fraction(1, 2), 1)        # Re zeta_6 = 1/2 exactly


def _arb_exact(t):
    m, e = t.man_exp()
    return Fraction(int(m)) * Fraction(2) ** int(e)


@examples(60)
@given(st.sampled_from([5, 8, 12]),
       st.lists(st.fractions(min_value=-10, max_value=10, max_denominator=100), min_size=1, max_size=6),
       st.sampled_from(["re", "im"]), st.integers(10, 200))
def test_coordinate_in_agrees_with_exact_squares(M, coeffs, part, bits):
    """Random elements and the rational interval [floor, ceil] 2^-bits of their coordinate (from the
    field's own ball evaluation): contained; shifted by 2 units: not contained."""
    F = field(M)
    x = F.element(coeffs[:F.degree])
    v = x.to_acb(bits + 64)
    t = v.real if part == "re" else v.imag
    lo_t, hi_t = t.lower(), t.upper()
    scale = 2 ** bits
    lo = Fraction(floor(_arb_exact(lo_t) * scale), scale)
    hi = Fraction(ceil(_arb_exact(hi_t) * scale), scale)
    if lo == hi:
        lo, hi = lo - Fraction(1, scale), hi + Fraction(1, scale)
    assert rr._coordinate_in(x, part, lo - Fraction(1, scale), hi + Fraction(1, scale))
    assert not rr._coordinate_in(x, part, hi + Fraction(1, scale), hi + Fraction(2, scale))
    assert not rr._coordinate_in(x, part, lo - Fraction(2, scale), lo - Fraction(1, scale))


# ------------------------------------------------------------------------------------ recorded nets

def test_nets_sha256_matches_the_producer():
    """The checker's pure-Python hash of the initial nets is the producer's numpy one, byte for byte."""
    np = pytest.importorskip("numpy")
    from certify.regularity import nets_sha256
    rng = random.Random(21)
    bound = (1 << rr.MAX_NET_BITS) - 1
    for _ in range(5):
        lo = [[[rng.randint(-bound, bound) for _ in range(6)] for _ in range(6)] for _ in range(24)]
        hi = [[[x + rng.randint(0, 5) if x < bound - 5 else x for x in row] for row in net] for net in lo]
        assert rr._nets_sha256(lo, hi) == nets_sha256(np.array(lo), np.array(hi))
        assert rr._nets_sha256(hi, lo) != rr._nets_sha256(lo, hi)
        lo[23][5][5] -= 1
        assert rr._nets_sha256(lo, hi) == nets_sha256(np.array(lo), np.array(hi))


def test_int_net_bounds_and_types():
    bound = (1 << rr.MAX_NET_BITS) - 1
    net = [[bound, -bound, 0, 1, -1, 7] for _ in range(6)]
    assert rr._int_net(net, "net") == net
    for bad, match in ((bound + 1, "is outside"), (-bound - 1, "is outside"), (True, "found bool"), (1.0, "found float"),
                       ("1", "found str")):
        broken = [row[:] for row in net]
        broken[4][2] = bad
        with pytest.raises(CheckFailure, match=r"^net entry \(4,2\): .*" + match):
            rr._int_net(broken, "net")
    with pytest.raises(CheckFailure, match="5 entries, 6 required"):
        rr._int_net(net[:5], "net")
    with pytest.raises(CheckFailure, match="7 entries, 6 required"):
        rr._int_net([row + [0] for row in net], "net")


# ------------------------------------------------------------------ the net points' integer enclosures
# (mutmut survivors of _point_grid / _int_box / _point_intervals: these boxes feed the Condition 5.a walk)

box = st.tuples(st.integers(-2 ** 70, 2 ** 70), st.integers(0, 2 ** 40))


@settings(max_examples=400, deadline=None)
@given(st.lists(box, min_size=4, max_size=4), st.lists(st.fractions(0, 1), min_size=4, max_size=4),
       st.sampled_from([64, 96, 128]))
def test_point_grid_contains_every_product(boxes, ts, prec):
    """Re and Im of (a + ib)(c + id) for a, b, c, d anywhere in their boxes (units 2^-prec) lie in the
    returned integer intervals (units 2^-Q_BITS): the corners and random interior points."""
    (a0, wa), (b0, wb), (c0, wc), (d0, wd) = boxes
    v_box, zeta = (a0, a0 + wa, b0, b0 + wb), (c0, c0 + wc, d0, d0 + wd)
    re, im = rr._point_grid(v_box, zeta, prec)
    assert re[0] <= re[1] and im[0] <= im[1]
    scale = Fraction(1 << Q_BITS, 1 << (2 * prec))
    pick = lambda lo, w, t: lo + w * t
    for corner in range(16):
        a, b, c, d = (pick(lo, w, (corner >> k) & 1) for k, (lo, w) in enumerate(boxes))
        assert re[0] <= (a * c - b * d) * scale <= re[1] and im[0] <= (a * d + b * c) * scale <= im[1]
    a, b, c, d = (pick(lo, w, t) for (lo, w), t in zip(boxes, ts))
    assert re[0] <= (a * c - b * d) * scale <= re[1] and im[0] <= (a * d + b * c) * scale <= im[1]


@settings(max_examples=300, deadline=None)
@given(st.integers(-2 ** 90, 2 ** 90), st.integers(0, 2 ** 30), st.integers(-2 ** 90, 2 ** 90),
       st.integers(0, 2 ** 30), st.integers(1, 2 ** 40))
def test_int_box_rounds_outward(re_lo, re_w, im_lo, im_w, D):
    lo, hi, jlo, jhi = rr._int_box((re_lo, re_lo + re_w, im_lo, im_lo + im_w, D))
    assert lo <= Fraction(re_lo, D) < lo + 1 and hi - 1 < Fraction(re_lo + re_w, D) <= hi
    assert jlo <= Fraction(im_lo, D) < jlo + 1 and jhi - 1 < Fraction(im_lo + im_w, D) <= jhi


@pytest.mark.parametrize("scheme,N", [("deng-ma", 7), ("novara-romani", 6), ("li-ma-bao", 5)])
def test_point_intervals_contain_the_exact_net_points(scheme, N):
    """For a genuine certificate's exact eigenvector, every net point omega^k v_idx of the 24 checks lies
    in the checker's intervals (decided exactly by _coordinate_in), each at most 2 units wide."""
    import json
    from pathlib import Path
    from certify.check.replay import Replay
    from certify.model.nets import CHECKS, net_layout
    from certify.model.scheme import load_scheme
    path = Path(__file__).resolve().parent.parent / "certificates" / scheme / f"N{N:03d}.json"
    content = json.loads(path.read_text())["certificate"]
    r = Replay(content, load_scheme(scheme).weights(N))
    eig = rr._eigenvector(r)
    F, unit = r.F, Fraction(1, 1 << Q_BITS)
    seen = 0
    for (a, b), _ in CHECKS:
        for row in net_layout(a, b):
            for k, idx in row:
                got = rr._point_intervals(r, eig, (k, idx))
                exact = F.zeta(F.M // N * k) * eig.values[idx - 1] if idx else F.zero
                for part, coord in (("re", "x"), ("im", "y")):
                    lo, hi = got[coord]
                    assert hi - lo <= 2 and rr._coordinate_in(exact, part, lo * unit, hi * unit)
                seen += 1
    assert seen == 24 * 36
