"""Condition 5.a (Section 5.3, eq. (5.4), Remark 5.3) on the normalised characteristic mesh, proven.

What is proven
--------------
For each of the 24 checks of a valence (the x and the y net of each of the 12 patches
of sector 0, :data:`certify.charmap.CHECKS`) the check's quadtree is a subdivision of
the patch into sub-patches (step 10 of Section 5.3) such that the 6x6 net of every
leaf satisfies Condition 5.a (i)-(iii) as docs/reading-notes.md section 3 reads it.  When all 24 pass,
and the rules are reflection-symmetric (:func:`certify.conditions.symmetry_claim`), the
characteristic map is regular (Remark 5.3: Deng-Ma's lemma gives positive x and y
components of the u-derivative of every sub-patch, and Peters-Reif 2008, Thm 5.25,
turns this into regularity for symmetric rules); with the Fourier indices 1, N-1 of the
subdominant eigenvalue (spectrum claims) it is also injective.  For an asymmetric rule
the u-direction test does not prove regularity, and none is claimed.

Condition 5.a on one 6x6 net z[m][n] (m = row = grid y = the u direction, n = column;
the face is rows 2..3, columns 2..3, i.e. i = j = 2 in the indices of (5.4), whose net
rows are i-2..i+3):

    c_m      = max_{n=1..4} |2 z[m][n] - z[m][n-1] - z[m][n+1]|        m = 0..5
    Delta_m  = max(z[m+1][2] - z[m][2], z[m+1][3] - z[m][3])           m = 0..4
    delta_m  = min(same)                                                m = 0..4
    (i)   c_{m+1} + c_m < 4 delta_m                                     m = 0..4
    (ii)  1/K <= (4 delta_{m+1} - (c_{m+2} + c_{m+1})) / (4 Delta_m + (c_{m+1} + c_m)) <= K,  m = 0..3
    (iii) 1/K <= (4 Delta_{m+1} + (c_{m+2} + c_{m+1})) / (4 delta_m - (c_{m+1} + c_m)) <= K,  m = 0..3

with K = 3 + 2 sqrt(2).  (i) is read as a product, not as the ratio of the paper (which
would accept delta_m <= 0).  Each ratio inequality is decided, after proving its
denominator den > 0, as den <= K num and num <= K den.

Rigour: fixed-point integer interval arithmetic
------------------------------------------------
Every net entry is an integer interval [lo, hi] in units of 2^-P (default P = 44; if a
magnitude bound fails, check_regularity retries with P - 8), held
in numpy int64 arrays of shape (count, 6, 6), batched over a whole level of all 24
quadtrees.  Integer addition, subtraction and multiplication by small constants are
exact; the magnitude of every level is checked (|z| <= 2^47 units, so every quantity
below stays under 2^62: no overflow can occur, and an OverflowError is raised if the
bound fails).  The only rounding anywhere is explicit and directed:

- initial nets (:func:`initial_nets`): lo = floor(2^P t), hi = ceil(2^P t) of the exact
  coordinate t (decided from Arb balls; when a ball meets an integer the exact equality
  is decided in Q(zeta_M));
- refinement (:func:`refine`): the 4-point rule (-a + 9b + 9c - d)/16 on intervals with
  the lower endpoint floor((-a_hi + 9 b_lo + 9 c_lo - d_hi) / 16) and the upper endpoint
  ceil((-a_lo + 9 b_hi + 9 c_hi - d_lo) / 16) (arithmetic shifts = floor division), rows
  first, then columns (a face point is rounded twice: width <= 3 units from a point net);
- none in the conditions: c, Delta, delta and the numerators and denominators are
  bounded by exact integer interval formulas (upper and lower bounds for |.|, max, min),
  every inequality is required for the worst endpoints, and the irrational K is handled
  exactly (:func:`le_K`: rational bounds 985/169 < K < 1189/204, and in between the exact
  test A - 3B <= 0 or (A - 3B)^2 <= 8 B^2 in Python integers).

So each interval contains the exact value of the net entry, and a net "passes" only if
every inequality holds for every point of its intervals.  No float decides anything.

Quadtree
--------
A net that does not pass is split into four: the 6x6 net is refined by the 4-point rule
in rows and then in columns (old index i -> fine index 2i; the face is fine 4..6; the
halves' nets are fine 2..7 and 3..8, whose new points 3, 5, 7 need old points 0..5
only).  Child order (:data:`CHILD_ORDER`): 0 = (rows low, columns low), 1 = (low, high),
2 = (high, low), 3 = (high, high), "low" = fine 2..7.  A quadtree is recorded as its
preorder string: '0' = leaf that passes, '1' = split into 4 children (in child order),
'x' = leaf that does not pass (at max_depth, or when the net budget is exhausted).

Caps (options of :func:`check_regularity`, recorded in the certificate's ``options``): ``max_depth``,
the depth of the subdivision, and ``max_nets`` (default :data:`DEFAULT_MAX_NETS`), the number of
nets one level of all 24 quadtrees together may hold: a level whose failing nets would have more
children than that is not refined.  Memory grows with max_nets (about 600 bytes per net of a
level, a few times over while a level is refined).  A check that is not proven within the caps
is "inconclusive", and the reason names the cap and the option that raises it.
:func:`replay` re-runs a recorded tree without any search.
"""

import hashlib
from dataclasses import dataclass

import numpy as np
from flint import acb, acb_poly, arb, ctx, fmpq

from . import encode
from .check.verify import MAX_NETS_OPTION
from .charmap import point_balls, subdominant_eigenvector
from .model.nets import CHECKS, layout, net_keys
from .conditions import Claim

__all__ = ["RegularityResult", "check_regularity", "initial_nets", "refine", "condition_5a",
           "inequality_matrix", "exact_inequalities", "condition_5a_exact", "nets_sha256", "le_K",
           "run_quadtrees", "replay", "tree_levels", "INEQUALITIES", "CHILD_ORDER", "P_DEFAULT", "K_LO", "K_HI",
           "DEFAULT_MAX_NETS"]

P_DEFAULT = 44                     # |coordinates| <= 1 here (v_37 = 1), room up to 8
MAG_BITS = 47                      # |net entry| <= 2^47 units at every level
K_LO = (985, 169)                  # 985/169 < 3 + 2 sqrt(2)   (convergents of K)
K_HI = (1189, 204)                 # 1189/204 > 3 + 2 sqrt(2)
DEFAULT_MAX_NETS = 1 << 16         # budget of nets per level (all 24 checks together; ~40 MB)
CHILD_ORDER = ("rows low, columns low", "rows low, columns high", "rows high, columns low",
               "rows high, columns high")
PASS, SPLIT, FAIL = 0, 1, 2
_SYMBOL = {PASS: "0", SPLIT: "1", FAIL: "x"}


def _inequality_names():
    names = [f"(i) c[{m + 1}] + c[{m}] < 4 delta[{m}]" for m in range(5)]
    for m in range(4):
        names += [f"(ii) denominator 4 Delta[{m}] + c[{m + 1}] + c[{m}] > 0",
                  f"(ii) 1/K <= (4 delta[{m + 1}] - c[{m + 2}] - c[{m + 1}]) / (4 Delta[{m}] + c[{m + 1}] + c[{m}])",
                  f"(ii) (4 delta[{m + 1}] - c[{m + 2}] - c[{m + 1}]) / (4 Delta[{m}] + c[{m + 1}] + c[{m}]) <= K",
                  f"(iii) denominator 4 delta[{m}] - c[{m + 1}] - c[{m}] > 0",
                  f"(iii) 1/K <= (4 Delta[{m + 1}] + c[{m + 2}] + c[{m + 1}]) / (4 delta[{m}] - c[{m + 1}] - c[{m}])",
                  f"(iii) (4 Delta[{m + 1}] + c[{m + 2}] + c[{m + 1}]) / (4 delta[{m}] - c[{m + 1}] - c[{m}]) <= K"]
    return names


INEQUALITIES = _inequality_names()   # code k of condition_5a = INEQUALITIES[k] (m = net row, 0..5)


# ------------------------------------------------------------------ exact K comparisons

def _le_K_exact(a, b):
    """a <= (3 + 2 sqrt 2) b for Python integers, exactly."""
    d = a - 3 * b
    if b >= 0:
        return d <= 0 or d * d <= 8 * b * b
    return d <= 0 and d * d >= 8 * b * b


def le_K(A, B):
    """Elementwise A <= K B, K = 3 + 2 sqrt(2), for int64 arrays with |A|, |B| < 2^52; exact.

    Decided by the rational bounds K_LO < K < K_HI (products < 2^63), and where they do not
    decide, by :func:`_le_K_exact` on Python integers.
    """
    A = np.asarray(A, dtype=np.int64)
    B = np.asarray(B, dtype=np.int64)
    if A.size and max(int(np.abs(A).max()), int(np.abs(B).max())) >= 1 << 52:
        raise OverflowError("le_K needs |A|, |B| < 2^52")
    pos = B >= 0
    (pl, ql), (ph, qh) = K_LO, K_HI
    true_ = np.where(pos, ql * A <= pl * B, qh * A <= ph * B)
    false_ = np.where(pos, qh * A > ph * B, ql * A > pl * B)
    out = true_.copy()
    undecided = ~(true_ | false_)
    if undecided.any():
        for idx in zip(*np.nonzero(undecided)):
            out[idx] = _le_K_exact(int(A[idx]), int(B[idx]))
    return out


# ------------------------------------------------------------------ Condition 5.a on interval nets

def _quantities(lo, hi):
    """Integer interval bounds of c_m (m = 0..5), Delta_m and delta_m (m = 0..4)."""
    s_lo = 2 * lo[:, :, 1:5] - hi[:, :, 0:4] - hi[:, :, 2:6]
    s_hi = 2 * hi[:, :, 1:5] - lo[:, :, 0:4] - lo[:, :, 2:6]
    abs_hi = np.maximum(s_hi, -s_lo)                        # >= |s| on [s_lo, s_hi]
    abs_lo = np.maximum(np.maximum(s_lo, -s_hi), 0)         # <= |s| on [s_lo, s_hi]
    c_hi = abs_hi.max(axis=2)
    c_lo = abs_lo.max(axis=2)
    d_lo = lo[:, 1:, 2:4] - hi[:, :-1, 2:4]
    d_hi = hi[:, 1:, 2:4] - lo[:, :-1, 2:4]
    return c_lo, c_hi, d_lo.max(axis=2), d_hi.max(axis=2), d_lo.min(axis=2), d_hi.min(axis=2)


def inequality_matrix(lo, hi):
    """ok[b, k]: inequality INEQUALITIES[k] is proven for every net in the box [lo[b], hi[b]].

    lo, hi: int64 arrays (count, 6, 6) with lo <= hi (units 2^-P; the scale does not matter,
    every inequality is homogeneous).  Interval semantics: c, Delta, delta, the numerators and
    denominators are enclosed by integer intervals; a strict or ratio inequality counts as
    proven only for the worst endpoints (e.g. (i) as c_hi[m+1] + c_hi[m] < 4 delta_lo[m]; the
    ratio bounds as den_hi <= K num_lo and num_hi <= K den_lo after den_lo > 0).
    """
    lo = np.asarray(lo, dtype=np.int64)
    hi = np.asarray(hi, dtype=np.int64)
    _check_magnitude(lo, hi)
    return inequalities_of(*_quantities(lo, hi))


def inequalities_of(c_lo, c_hi, D_lo, D_hi, d_lo, d_hi):
    """ok[b, k] of :func:`inequality_matrix` from the interval bounds of c_m, Delta_m and delta_m (shared with
    the polynomial nets of certify.regularity_t)."""
    count = c_lo.shape[0]
    ok = np.empty((count, len(INEQUALITIES)), dtype=bool)
    ok[:, 0:5] = c_hi[:, 1:6] + c_hi[:, 0:5] < 4 * d_lo                 # (i), m = 0..4
    # (ii): num = 4 delta_{m+1} - (c_{m+2} + c_{m+1}), den = 4 Delta_m + (c_{m+1} + c_m)
    num2_lo = 4 * d_lo[:, 1:5] - (c_hi[:, 2:6] + c_hi[:, 1:5])
    num2_hi = 4 * d_hi[:, 1:5] - (c_lo[:, 2:6] + c_lo[:, 1:5])
    den2_lo = 4 * D_lo[:, 0:4] + c_lo[:, 1:5] + c_lo[:, 0:4]
    den2_hi = 4 * D_hi[:, 0:4] + c_hi[:, 1:5] + c_hi[:, 0:4]
    # (iii): num = 4 Delta_{m+1} + (c_{m+2} + c_{m+1}), den = 4 delta_m - (c_{m+1} + c_m)
    num3_lo = 4 * D_lo[:, 1:5] + c_lo[:, 2:6] + c_lo[:, 1:5]
    num3_hi = 4 * D_hi[:, 1:5] + c_hi[:, 2:6] + c_hi[:, 1:5]
    den3_lo = 4 * d_lo[:, 0:4] - (c_hi[:, 1:5] + c_hi[:, 0:4])
    den3_hi = 4 * d_hi[:, 0:4] - (c_lo[:, 1:5] + c_lo[:, 0:4])
    # with den > 0:  1/K <= num/den  <=>  den <= K num ;  num/den <= K  <=>  num <= K den
    # (a ratio inequality counts as proven only together with its denominator)
    pos2, pos3 = den2_lo > 0, den3_lo > 0
    ok[:, 5::6] = pos2
    ok[:, 6::6] = pos2 & le_K(den2_hi, num2_lo)
    ok[:, 7::6] = pos2 & le_K(num2_hi, den2_lo)
    ok[:, 8::6] = pos3
    ok[:, 9::6] = pos3 & le_K(den3_hi, num3_lo)
    ok[:, 10::6] = pos3 & le_K(num3_hi, den3_lo)
    return ok


def condition_5a(lo, hi):
    """Condition 5.a on a batch of interval nets; returns (passes, first failing code).

    passes[b] is True only if every inequality of Condition 5.a holds for every net in the
    box [lo[b], hi[b]] (:func:`inequality_matrix`); otherwise code[b] is the index in
    :data:`INEQUALITIES` of the first inequality (in that order) that is not proven (-1 when
    the net passes).  (Given (i), both denominators are positive, (ii)'s ratio is at most
    (iii)'s, so "(iii) 1/K <=" never fails first and "(ii) <= K" implies "(iii) <= K" fails
    too; all 29 are checked anyway.)
    """
    ok = inequality_matrix(lo, hi)
    passes = ok.all(axis=1)
    code = np.where(passes, -1, np.argmin(ok, axis=1))
    return passes, code


def exact_inequalities(z):
    """Reference semantics on one exact net (6x6 Fractions or ints): the 29 truth values, exactly.

    The inequalities of :data:`INEQUALITIES` in exact rational arithmetic (K by the exact
    square test); a ratio inequality with a denominator <= 0 counts as false.  Slow; for tests
    and checkers.
    """
    from fractions import Fraction

    z = [[Fraction(x) for x in row] for row in z]
    c = [max(abs(2 * z[m][n] - z[m][n - 1] - z[m][n + 1]) for n in range(1, 5)) for m in range(6)]
    diff = [(z[m + 1][2] - z[m][2], z[m + 1][3] - z[m][3]) for m in range(5)]
    D = [max(p) for p in diff]
    d = [min(p) for p in diff]

    def le_k(a, b):  # a <= K b, exactly, for rationals
        den = a.denominator * b.denominator
        return _le_K_exact(a.numerator * (den // a.denominator), b.numerator * (den // b.denominator))

    tests = [c[m + 1] + c[m] < 4 * d[m] for m in range(5)]
    for m in range(4):
        n2, d2 = 4 * d[m + 1] - (c[m + 2] + c[m + 1]), 4 * D[m] + (c[m + 1] + c[m])
        n3, d3 = 4 * D[m + 1] + (c[m + 2] + c[m + 1]), 4 * d[m] - (c[m + 1] + c[m])
        tests += [d2 > 0, d2 > 0 and le_k(d2, n2), d2 > 0 and le_k(n2, d2),
                  d3 > 0, d3 > 0 and le_k(d3, n3), d3 > 0 and le_k(n3, d3)]
    return tests


def condition_5a_exact(z):
    """The first failing code of :func:`exact_inequalities` (-1 if the exact net passes)."""
    for k, t in enumerate(exact_inequalities(z)):
        if not t:
            return k
    return -1


# ------------------------------------------------------------------ refinement

def _refine_axis(lo, hi, axis):
    """4-point refinement along axis 1 or 2 of (count, 6, *) / (count, *, 6): 6 -> 7 points.

    Output fine indices 2..8: old 1, new(0..3), old 2, new(1..4), old 3, new(2..5), old 4,
    new = (-a + 9b + 9c - d) / 16 with floor for the lower and ceiling for the upper endpoint.
    """
    if axis == 2:
        lo, hi = lo.transpose(0, 2, 1), hi.transpose(0, 2, 1)
    a_lo, b_lo, c_lo, d_lo = lo[:, 0:3], lo[:, 1:4], lo[:, 2:5], lo[:, 3:6]
    a_hi, b_hi, c_hi, d_hi = hi[:, 0:3], hi[:, 1:4], hi[:, 2:5], hi[:, 3:6]
    new_lo = (9 * (b_lo + c_lo) - a_hi - d_hi) >> 4             # floor(x / 16)
    new_hi = -((a_lo + d_lo - 9 * (b_hi + c_hi)) >> 4)          # ceil(x / 16) = -floor(-x / 16)
    shape = (lo.shape[0], 7, lo.shape[2])
    out_lo = np.empty(shape, dtype=np.int64)
    out_hi = np.empty(shape, dtype=np.int64)
    out_lo[:, 0::2], out_hi[:, 0::2] = lo[:, 1:5], hi[:, 1:5]
    out_lo[:, 1::2], out_hi[:, 1::2] = new_lo, new_hi
    if axis == 2:
        out_lo, out_hi = out_lo.transpose(0, 2, 1), out_hi.transpose(0, 2, 1)
    return out_lo, out_hi


def refine(lo, hi):
    """The 4 children of each interval net: arrays (4 count, 6, 6), children of net b at 4b..4b+3.

    Rows are refined first, then columns (:func:`_refine_axis`); child 2 r + s is the window
    of fine rows 2 + r .. 7 + r and fine columns 2 + s .. 7 + s (see :data:`CHILD_ORDER`).
    Each child interval contains the exact refined value of every net in the parent box.
    """
    lo = np.asarray(lo, dtype=np.int64)
    hi = np.asarray(hi, dtype=np.int64)
    _check_magnitude(lo, hi)
    r_lo, r_hi = _refine_axis(lo, hi, 1)
    f_lo, f_hi = _refine_axis(r_lo, r_hi, 2)                  # (count, 7, 7): fine 2..8
    count = lo.shape[0]
    c_lo = np.empty((count, 4, 6, 6), dtype=np.int64)
    c_hi = np.empty((count, 4, 6, 6), dtype=np.int64)
    for r in (0, 1):
        for s in (0, 1):
            c_lo[:, 2 * r + s] = f_lo[:, r:r + 6, s:s + 6]
            c_hi[:, 2 * r + s] = f_hi[:, r:r + 6, s:s + 6]
    return c_lo.reshape(4 * count, 6, 6), c_hi.reshape(4 * count, 6, 6)


def _check_magnitude(lo, hi):
    if lo.size and max(int(hi.max()), -int(lo.min())) > (1 << MAG_BITS):
        raise OverflowError(f"net entries exceed 2^{MAG_BITS} units; use a smaller fixed-point scale P")


# ------------------------------------------------------------------ initial nets

def _scaled_bounds(ball, P):
    """(floor(2^P L), ceil(2^P L), floor(2^P U), ceil(2^P U)) for the exact endpoints L, U of an arb ball.

    The midpoint m 2^e and radius r 2^f of an arb are exact dyadic numbers; everything
    here is Python integer arithmetic (>> is floor division by a power of two).
    """
    m, e = ball.mid().man_exp()
    r, f = ball.rad().man_exp()
    m, e, r, f = int(m), int(e), int(r), int(f)
    s = max(0, -(e + P), -(f + P))
    mid = m << (e + P + s)
    rad = r << (f + P + s)
    low, up = mid - rad, mid + rad                      # 2^P L = low / 2^s, 2^P U = up / 2^s
    return low >> s, -((-low) >> s), up >> s, -((-up) >> s)


def _exact_value(eig, key):
    """The exact complex value omega^k v_idx in Q(zeta_M)."""
    F = eig.field
    k, idx = key
    return F.zeta(F.M // eig.N * k) * eig.value(idx)


def _coordinate_equals(eig, key, coord, n, P, ball):
    """Is the coordinate (x = Re, y = Im) of omega^k v_idx exactly n / 2^P?  Decided exactly."""
    from fractions import Fraction

    z = _exact_value(eig, key)
    c = Fraction(n, 1 << P)
    if coord == "x":
        return z + z.conj() == 2 * c                    # 2 Re z = 2c
    if n == 0:
        return z == z.conj()                            # Im z = 0
    # y = c  <=>  (2 i y)^2 = -4 c^2 and sign(y) = sign(c); the ball decides sign(y) here
    if not ((ball > 0) if n > 0 else (ball < 0)):
        return False
    w = z - z.conj()                                    # = 2 i y
    return w * w == -4 * c * c


def _canonical_round(eig, key, coord, ball, P, prec):
    """[floor(2^P t), ceil(2^P t)] of the exact coordinate t, decided exactly.

    If the ball for t contains no point of the 2^-P grid, the bounds follow from its
    endpoints.  If it contains exactly one, t == that point is decided in exact arithmetic;
    if t differs from it (or the ball holds several grid points), the ball is recomputed at a
    higher precision until it no longer contains the grid point, which terminates for t off
    the grid.
    """
    while True:
        _, cl, fu, _ = _scaled_bounds(ball, P)
        if cl > fu:                                      # no integer in [2^P L, 2^P U]
            return fu, cl
        if cl == fu and _coordinate_equals(eig, key, coord, cl, P, ball):
            return cl, cl
        prec *= 2
        if prec > 1 << 16:
            raise ArithmeticError("fixed-point rounding undecided at the precision cap")
        b = point_balls(eig, prec)[key]
        ball = b.real if coord == "x" else b.imag


def initial_nets(eig, P=P_DEFAULT):
    """The 24 initial interval nets in units of 2^-P: (lo, hi) int64 arrays (24, 6, 6).

    Net q = CHECKS[q] = ((a, b), coord): entry [m][n] encloses the coordinate (x = Re,
    y = Im) of omega^k v_idx with (k, idx) = netlayout(a, b)[m][n].  lo = floor(2^P t) and
    hi = ceil(2^P t) for the exact value t (canonical, independent of the ball precision).

    A pure function of (eig, P): kept on the eigenvector (Condition 5.a and the Jacobian route use the
    same nets), each call returning fresh copies.
    """
    kept = eig.__dict__.setdefault("_initial_nets", {})
    if P not in kept:
        kept[P] = _initial_nets(eig, P)
    lo, hi = kept[P]
    return lo.copy(), hi.copy()


def _initial_nets(eig, P):
    prec = P + 96
    balls = point_balls(eig, prec)
    keys = net_keys()
    table = {}
    for key in keys:
        for coord in ("x", "y"):
            b = balls[key].real if coord == "x" else balls[key].imag
            if key[1] == 0:
                table[(key, coord)] = (0, 0)
            else:
                table[(key, coord)] = _canonical_round(eig, key, coord, b, P, prec)
    lo = np.empty((len(CHECKS), 6, 6), dtype=np.int64)
    hi = np.empty((len(CHECKS), 6, 6), dtype=np.int64)
    for q, ((a, b), coord) in enumerate(CHECKS):
        for m, row in enumerate(layout(a, b)):
            for n, key in enumerate(row):
                lo[q, m, n], hi[q, m, n] = table[(key, coord)]
    _check_magnitude(lo, hi)
    return lo, hi


def nets_sha256(lo, hi):
    """SHA-256 of the initial nets (int64 little-endian, lo then hi), for replay cross-checks."""
    data = np.ascontiguousarray(lo, dtype="<i8").tobytes() + np.ascontiguousarray(hi, dtype="<i8").tobytes()
    return hashlib.sha256(data).hexdigest()


# ------------------------------------------------------------------ quadtrees

@dataclass
class QuadtreeRun:
    """The outcome of :func:`run_quadtrees` for a batch of root nets."""

    trees: list                 # preorder string per root
    depth: list                 # maximal leaf depth per root
    leaves: list                # number of leaves per root
    passed: list                # True when every leaf of the root passes
    failures: list              # per root: [(depth, path, code)] of failed leaves (first few)
    failed_leaves: list         # per root: number of failed leaves
    budget_depth: object = None  # depth at which the net budget stopped the refinement, or None
    nets: int = 0               # nets evaluated in total


def run_quadtrees(lo, hi, max_depth=10, max_nets=DEFAULT_MAX_NETS, keep_failures=4):
    """Adaptive subdivision of every root net until it passes (Section 5.3, step 10).

    Level by level, all nets of all roots are checked at once by :func:`condition_5a`; the
    nets that do not pass are split by :func:`refine` while their depth is < max_depth and
    the next level stays within max_nets nets; otherwise they become failed leaves 'x'.
    Paths are strings of child indices (:data:`CHILD_ORDER`) from the root.
    """
    lo = np.asarray(lo, dtype=np.int64)
    hi = np.asarray(hi, dtype=np.int64)
    roots = lo.shape[0]
    levels = []                    # (status, code, root, path) per depth
    root = np.arange(roots)
    path = np.zeros(roots, dtype=np.int64)
    depth, budget_depth, total = 0, None, 0
    while True:
        passes, code = condition_5a(lo, hi)
        total += lo.shape[0]
        status = np.where(passes, PASS, SPLIT).astype(np.int8)
        failing = ~passes
        if failing.any() and (depth >= max_depth or 4 * int(failing.sum()) > max_nets):
            if depth < max_depth:
                budget_depth = depth
            status[failing] = FAIL
        levels.append((status, code, root, path))
        split = status == SPLIT
        if not split.any():
            break
        lo, hi = refine(lo[split], hi[split])
        root = np.repeat(root[split], 4)
        path = (np.repeat(path[split], 4) << 2) + np.tile(np.arange(4, dtype=np.int64), int(split.sum()))
        depth += 1
    # preorder strings, bottom-up: a split node is '1' + its 4 children's strings
    below = []
    for status, _, _, _ in reversed(levels):
        strings, p = [], 0
        for st in status.tolist():
            if st == SPLIT:
                strings.append("1" + below[p] + below[p + 1] + below[p + 2] + below[p + 3])
                p += 4
            else:
                strings.append(_SYMBOL[st])
        below = strings
    trees = below
    depths = [0] * roots
    leaves = np.zeros(roots, dtype=np.int64)
    failed = np.zeros(roots, dtype=np.int64)
    failures = [[] for _ in range(roots)]
    for d, (status, code, root, path) in enumerate(levels):
        leaf = status != SPLIT
        if leaf.any():
            leaves += np.bincount(root[leaf], minlength=roots)
            for r in np.unique(root[leaf]).tolist():
                depths[r] = d
        bad = status == FAIL
        if bad.any():
            failed += np.bincount(root[bad], minlength=roots)
            for r, pth, c in zip(root[bad].tolist(), path[bad].tolist(), code[bad].tolist()):
                if len(failures[r]) < keep_failures:
                    failures[r].append((d, _path_string(pth, d), c))
    return QuadtreeRun(trees, depths, leaves.tolist(), [f == 0 for f in failed.tolist()], failures,
                       failed.tolist(), budget_depth, total)


def _path_string(path, depth):
    return "".join(str((path >> (2 * (depth - 1 - t))) & 3) for t in range(depth))


def tree_levels(tree):
    """The nodes of a preorder quadtree string, level by level: [[symbol, ...] per depth].

    The order within a level is the order of appearance in the string, which is the order
    in which :func:`run_quadtrees` and :func:`replay` lay the nets of a level out.  Raises
    ValueError for a malformed string.
    """
    levels, stack = [], []
    for pos, ch in enumerate(tree):
        if ch not in "01x":
            raise ValueError(f"bad quadtree symbol {ch!r} at {pos}")
        if pos and not stack:
            raise ValueError("quadtree string continues after its root is complete")
        d = len(stack)
        if d == len(levels):
            levels.append([])
        levels[d].append(ch)
        if stack:
            stack[-1] -= 1
        if ch == "1":
            stack.append(4)
        while stack and stack[-1] == 0:
            stack.pop()
    if stack or not tree:
        raise ValueError("quadtree string ends early")
    return levels


def replay(lo, hi, trees):
    """Re-run recorded quadtrees without searching: the checker's view of the proof.

    lo, hi: the root nets (count, 6, 6); trees: one preorder string per root.  Every node
    marked '1' is refined, every leaf '0' must pass :func:`condition_5a`.  Returns a list
    (per root) of dicts {'passed', 'depth', 'leaves', 'bad'}: 'passed' is True exactly when
    all leaves are '0' and each of them was verified to pass; 'bad' lists the leaves marked
    '0' that do not pass (an invalid record) as (depth, index in level).
    """
    lo = np.asarray(lo, dtype=np.int64)
    hi = np.asarray(hi, dtype=np.int64)
    per_root = [tree_levels(t) for t in trees]
    out = [{"passed": "x" not in t, "depth": len(lv) - 1, "leaves": sum(t.count(s) for s in "0x"), "bad": []}
           for t, lv in zip(trees, per_root)]
    depth = 0
    while True:
        symbols, owner = [], []
        for r, lv in enumerate(per_root):
            if depth < len(lv):
                symbols += lv[depth]
                owner += [r] * len(lv[depth])
        if not symbols:
            break
        if len(symbols) != lo.shape[0]:
            raise ValueError("quadtree strings do not match the nets")
        passes, _ = condition_5a(lo, hi)
        sym = np.array(symbols)
        for i in np.nonzero((sym == "0") & ~passes)[0].tolist():
            out[owner[i]]["passed"] = False
            out[owner[i]]["bad"].append((depth, i))
        split = sym == "1"
        if not split.any():
            break
        lo, hi = refine(lo[split], hi[split])
        depth += 1
    return out


# ------------------------------------------------------------------ the claims

@dataclass
class RegularityResult:
    """Claims 'eigenvector', 'condition_5a', 'regularity'; the summary; JSON data; the pieces."""

    claims: list
    summary: dict
    data: dict
    eigenvector: object = None
    nets: tuple = ()
    run: object = None


def _check_label(q):
    (a, b), coord = CHECKS[q]
    return f"patch ({a},{b}) {coord}"


def _eigenvector_data(eig, exact_eigenvector):
    """JSON of the eigenvector: 128-bit balls of v_1..v_42 (certify.encode.cball), exact values on request.

    The exact values are large at high field degree (up to ~3.5 MB per valence for Li-Ma-Bao
    at N = 47), so by default only the balls are stored; the exact vector is
    ``RegularityResult.eigenvector.values`` and can be recomputed from the weights.
    """
    prec = 128
    with ctx.workprec(prec):
        s, c = arb.sin_cos_pi_fmpq(fmpq(2, eig.field.M))
        zeta = acb(c, s)
        balls = [encode.cball(acb_poly(x.poly)(zeta)) for x in eig.values]
    out = {"normalisation": "v_37 = 1 (grid point (6, 6))", "M": eig.field.M, "index": "v_1..v_42 in POINTS order",
           "balls": balls}
    if exact_eigenvector:
        out["exact"] = [encode.exact(x) for x in eig.values]
    return out


def skipped_regularity(reason, max_depth):
    """The claims 'eigenvector' and 'condition_5a' when the spectrum already rules C1 out
    (:func:`certify.check.decisions.regularity_skipped`): "not proven", with the reason."""
    claims = [Claim("eigenvector", "Section 5.3 steps 2-4", "not computed", "not proven", {}, reason),
              Claim("condition_5a", "Condition 5.a (i)-(iii), Section 5.3", "not computed", "not proven", {}, reason)]
    data = {"skipped": reason, "max_depth_option": max_depth}
    summary = {"max_depth": 0, "leaves": 0, "checks": len(CHECKS), "passed": False, "reason": reason}
    return RegularityResult(claims, summary, data)


def check_regularity(weights, block1, max_depth=10, P=P_DEFAULT, max_nets=DEFAULT_MAX_NETS,
                     exact_eigenvector=False):
    """The claims 'eigenvector' and 'condition_5a' for the 24 checks of valence weights.N.

    block1 = :func:`certify.model.blocks.fourier_block` (weights, 1).  The eigenvector and the nets
    are exact / rigorously rounded (module docstring); the subdivision goes down to max_depth.
    Condition 5.a is a sufficient test: a check that does not pass within the caps (depth,
    net budget) is "inconclusive", never a disproof.  The claim 'regularity' that rests on them is
    decided by :func:`certify.check.decisions.regularity_verdict`.
    """
    from .charmap import EXACT

    if not (isinstance(max_nets, int) and 1 <= max_nets <= MAX_NETS_OPTION):
        raise ValueError(f"max_nets must be an integer in 1..{MAX_NETS_OPTION}, not {max_nets!r}")
    eig = subdominant_eigenvector(block1)
    claims = [eig.claim]
    data = {"max_depth_option": max_depth, "child_order": list(CHILD_ORDER),
            "checks_order": [[list(p), c] for p, c in CHECKS]}
    if not eig.ok:
        reason = f"no characteristic mesh: {eig.claim.reason}"
        claims.append(Claim("condition_5a", "Condition 5.a (i)-(iii), Section 5.3", EXACT, "not proven", {}, reason))
        summary = {"max_depth": 0, "leaves": 0, "checks": len(CHECKS), "passed": False, "reason": reason}
        return RegularityResult(claims, summary, data, eig)

    while True:                 # fall back to a coarser grid if the magnitudes need it
        try:
            lo, hi = initial_nets(eig, P)
            run = run_quadtrees(lo, hi, max_depth, max_nets)
            break
        except OverflowError:
            if P <= 24:
                raise
            P -= 8
    data["eigenvector"] = _eigenvector_data(eig, exact_eigenvector)
    data["fixed_point"] = {"P": P,
                           "rounding": "initial: [floor(2^P t), ceil(2^P t)] of the exact coordinate t; "
                                       "refinement: floor / ceiling of (-a + 9b + 9c - d)/16",
                           "initial_nets": {"lo": lo.tolist(), "hi": hi.tolist()},
                           "initial_nets_sha256": nets_sha256(lo, hi)}
    data["inequalities"] = INEQUALITIES
    checks = []
    for q, ((a, b), coord) in enumerate(CHECKS):
        entry = {"patch": [a, b], "coordinate": coord, "passed": run.passed[q], "depth": run.depth[q],
                 "leaves": run.leaves[q], "tree": run.trees[q]}
        if not run.passed[q]:
            entry["failed_leaves"] = run.failed_leaves[q]
            entry["failures"] = [{"depth": d, "path": pth, "inequality": INEQUALITIES[c]}
                                 for d, pth, c in run.failures[q]]
        checks.append(entry)
    data["checks"] = checks
    all_pass = all(run.passed)
    reached = max(run.depth)
    leaves = sum(run.leaves)
    if all_pass:
        reason5 = (f"all {len(CHECKS)} checks (x and y of the 12 patches) pass; maximal depth {reached}, "
                   f"{leaves} leaves")
    else:
        bad = [q for q in range(len(CHECKS)) if not run.passed[q]]
        q = bad[0]
        d, pth, c = run.failures[q][0]
        limit = (f"the net budget max_nets {max_nets} (nets per level) at depth {run.budget_depth} (a cap, not a "
                 f"disproof: raise --max-nets)" if run.budget_depth is not None
                 else f"max_depth {max_depth} (a cap, not a disproof: raise --max-depth)")
        reason5 = (f"Condition 5.a not verified within {limit}: {_check_label(q)} fails "
                   f"{INEQUALITIES[c]} at depth {d} (path '{pth}')"
                   + (f"; {len(bad)} checks fail: " + ", ".join(_check_label(t) for t in bad) if len(bad) > 1 else ""))
    method = (f"fixed-point integer interval arithmetic (units 2^-{P}, directed rounding) on the exact "
              f"eigenvector; adaptive 4-point subdivision to depth {max_depth}")
    claims.append(Claim("condition_5a", "Condition 5.a (i)-(iii), Section 5.3", method,
                        True if all_pass else "inconclusive",
                        {"max_depth": reached, "leaves": leaves, "P": P}, reason5))
    summary = {"max_depth": reached, "leaves": leaves, "checks": len(CHECKS), "passed": all_pass,
               "reason": "" if all_pass else reason5}
    return RegularityResult(claims, summary, data, eig, (lo, hi), run)
