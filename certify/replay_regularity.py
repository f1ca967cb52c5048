"""Checker replay of the characteristic map and Condition 5.a (claims 'eigenvector',
'condition_5a', 'regularity'), without searching and without python-flint intervals.

- eigenvector: the subdominant eigenvector of M-hat_1 is recomputed exactly (a linear
  solve over Q(zeta_M), :func:`certify.charmap.subdominant_eigenvector`); the checker
  itself verifies M-hat_1 v = v/2 and v_37 = 1 entry by entry, exactly, and that every
  recorded ball contains the exact entry (enclosures by :mod:`certify.intervals`).
- condition_5a: the 24 control nets are rebuilt from the exact eigenvector and enclosed in
  integer intervals in units of 2^-Q (Q = :data:`Q_BITS`, Python integers, a different
  engine from the producer's numpy int64 grid 2^-44); each recorded quadtree is followed
  exactly as written: a node '1' is refined by the 4-point rule with floor / ceiling
  rounding, a leaf '0' must satisfy all of Condition 5.a (i)-(iii) for every point of its
  intervals (exact integer comparisons, K = 3 + 2 sqrt 2 by the exact square test), a leaf
  'x' is a recorded failure.  Depths and leaf counts are recomputed.
- regularity: claimed iff the eigenvector is proven, every check passes and the exact
  reflection symmetry holds (Remark 5.3).
"""

from fractions import Fraction

from .charmap import CHECKS, net_layout, subdominant_eigenvector
from .encode import decode_cball
from .intervals import enclose
from .replay import CheckFailure

__all__ = ["REPLAY_REGULARITY", "Q_BITS", "net_passes", "refine_children"]

Q_BITS = 64
_PRECS = (128, 256, 512, 1024, 2048, 4096, 8192)


class _Failure(Exception):
    pass


def _fail(message):
    raise CheckFailure(message)


def _eigenvector(r):
    if "eigenvector" not in r.cache:
        r.cache["eigenvector"] = subdominant_eigenvector(r.block(1))
    return r.cache["eigenvector"]


def replay_eigenvector(r, claim):
    """True iff an exact v with M-hat_1 v = v/2, v_37 = 1 exists; recorded balls must contain it."""
    eig = _eigenvector(r)
    if not eig.ok:
        return False
    B, F = r.block(1), r.F
    v = [F.zero] + list(eig.values)                     # 43-vector, centre entry 0 (nu = 1)
    for i in range(1, 43):
        lhs = sum((B.entry(i, j) * v[j] for j in range(1, 43) if not B.entry(i, j).is_zero()), F.zero)
        if lhs * 2 != v[i]:
            _fail(f"claim eigenvector: (M-hat_1 v)_{i} != v_{i}/2")
    if v[37] != F.one:
        _fail("claim eigenvector: v_37 != 1")
    recorded = r.content["regularity"]["eigenvector"]["balls"]
    if len(recorded) != 42:
        _fail("claim eigenvector: recorded eigenvector does not have 42 entries")
    for i, (x, obj) in enumerate(zip(eig.values, recorded), start=1):
        if not _ball_contains(x, decode_cball(obj)):
            _fail(f"claim eigenvector: recorded ball of v_{i} does not contain the exact eigenvector")
    return True


def _ball_contains(x, bounds):
    """The exact complex number x lies in the rectangle ((re_lo, re_hi), (im_lo, im_hi))."""
    return all(_coordinate_in(x, part, lo, hi) for (lo, hi), part in zip(bounds, ("re", "im")))


def _coordinate_in(x, part, lo, hi):
    """lo <= Re x <= hi (part "re") or lo <= Im x <= hi (part "im"), for rationals lo <= hi.

    A point interval is decided exactly in Q(zeta_M): Re x = q iff x + conj x = 2q; Im x = q
    iff x = conj x for q = 0, else (x - conj x)^2 = -4 q^2 and Im x has the sign of q (from an
    enclosure).  Otherwise an enclosure of x, sharpened until it fits or the precision cap is
    reached, must lie inside [lo, hi].
    """
    if lo == hi:
        d = x - x.conj()
        if part == "re" and x + x.conj() != 2 * lo:
            return False
        if part == "im" and (d != 0 if lo == 0 else d * d != -4 * lo * lo):
            return False
        if part == "re" or lo == 0:
            return True
    for prec in _PRECS:
        box = enclose(x, prec)
        low, high = box.re if part == "re" else box.im
        if lo == hi and ((low > 0) if lo > 0 else (high < 0)):
            return True                                  # the sign of the exact Im x
        if lo != hi and lo <= low and high <= hi:
            return True
    return False


# ------------------------------------------------------------------ integer interval nets


def _grid_interval(value, coord):
    """[floor(2^Q t), ceil(2^Q t)] containing t = Re or Im of an exact number (adaptive precision)."""
    scale = 1 << Q_BITS
    for prec in _PRECS:
        box = enclose(value, prec)
        lo, hi = box.re if coord == "x" else box.im
        a, b = lo * scale, hi * scale
        a_int = a.numerator // a.denominator
        b_int = -((-b.numerator) // b.denominator)
        if b_int - a_int <= 2:
            return a_int, b_int
    _fail("claim condition_5a: a net entry could not be enclosed at the precision cap")


def _refine_line(lo, hi):
    """6 intervals -> the 7 of fine indices 2..8 (old 1, new, old 2, new, old 3, new, old 4)."""
    out_lo, out_hi = [], []
    for t in range(1, 5):
        out_lo.append(lo[t])
        out_hi.append(hi[t])
        if t < 4:
            a, b, c, d = t - 1, t, t + 1, t + 2
            out_lo.append((9 * (lo[b] + lo[c]) - hi[a] - hi[d]) // 16)
            out_hi.append(-((lo[a] + lo[d] - 9 * (hi[b] + hi[c])) // 16))
    return out_lo, out_hi


def refine_children(lo, hi):
    """The four child nets (child order of :data:`certify.regularity.CHILD_ORDER`).

    lo, hi: 6x6 lists of ints (row m, column n).  Rows are refined along n, then columns
    along m, to the 7x7 fine window 2..8; child 2r + s is fine rows 2+r..7+r, columns 2+s..7+s.
    """
    rows = [_refine_line(lo[m], hi[m]) for m in range(6)]            # 6 x 7
    cols = [_refine_line([rows[m][0][n] for m in range(6)], [rows[m][1][n] for m in range(6)])
            for n in range(7)]                                        # per column n: 7 values along m
    f_lo = [[cols[n][0][m] for n in range(7)] for m in range(7)]
    f_hi = [[cols[n][1][m] for n in range(7)] for m in range(7)]
    return [([row[s:s + 6] for row in f_lo[r:r + 6]], [row[s:s + 6] for row in f_hi[r:r + 6]])
            for r in (0, 1) for s in (0, 1)]


def _le_K(a, b):
    """a <= (3 + 2 sqrt 2) b for integers, exactly (b >= 0 here)."""
    d = a - 3 * b
    return d <= 0 or d * d <= 8 * b * b


def net_passes(lo, hi):
    """Condition 5.a (i)-(iii) (NOTES section 3) for every net in the integer box [lo, hi].

    Interval bounds: s = 2 z[m][n] - z[m][n-1] - z[m][n+1] lies in [s_lo, s_hi], so
    c_m = max_n |s| lies in [max(0, max s_lo, -min s_hi), max(max s_hi, -min s_lo)]; the
    differences z[m+1][n] - z[m][n] (n = 2, 3) likewise, then Delta = max and delta = min.
    Each inequality must hold for the worst endpoints; a ratio needs num > 0 and den > 0.
    """
    c_lo, c_hi = [], []
    for L, H in zip(lo, hi):
        s_lo = [2 * L[n] - H[n - 1] - H[n + 1] for n in (1, 2, 3, 4)]
        s_hi = [2 * H[n] - L[n - 1] - L[n + 1] for n in (1, 2, 3, 4)]
        c_hi.append(max(max(s_hi), -min(s_lo)))
        c_lo.append(max(0, max(s_lo), -min(s_hi)))
    D_lo, D_hi, d_lo, d_hi = [], [], [], []
    for m in range(5):
        a2, a3 = lo[m + 1][2] - hi[m][2], lo[m + 1][3] - hi[m][3]      # lower bounds of the differences
        b2, b3 = hi[m + 1][2] - lo[m][2], hi[m + 1][3] - lo[m][3]      # upper bounds
        D_lo.append(max(a2, a3))
        D_hi.append(max(b2, b3))
        d_lo.append(min(a2, a3))
        d_hi.append(min(b2, b3))
    for m in range(5):                                                     # (i)
        if not c_hi[m + 1] + c_hi[m] < 4 * d_lo[m]:
            return False
    for m in range(4):
        num2 = (4 * d_lo[m + 1] - c_hi[m + 2] - c_hi[m + 1], 4 * d_hi[m + 1] - c_lo[m + 2] - c_lo[m + 1])
        den2 = (4 * D_lo[m] + c_lo[m + 1] + c_lo[m], 4 * D_hi[m] + c_hi[m + 1] + c_hi[m])
        num3 = (4 * D_lo[m + 1] + c_lo[m + 2] + c_lo[m + 1], 4 * D_hi[m + 1] + c_hi[m + 2] + c_hi[m + 1])
        den3 = (4 * d_lo[m] - c_hi[m + 1] - c_hi[m], 4 * d_hi[m] - c_lo[m + 1] - c_lo[m])
        for num, den in ((num2, den2), (num3, den3)):                     # (ii), (iii)
            if not (den[0] > 0 and num[0] > 0 and _le_K(den[1], num[0]) and _le_K(num[1], den[0])):
                return False
    return True


def _check_recorded_net(fixed_point, q, values, part, lo, hi, label):
    """The producer's recorded initial net q (units 2^-P) must enclose the exact net entries
    `values`: checked by containing the checker's own enclosure (units 2^-Q_BITS) or, failing
    that, exactly (:func:`_coordinate_in`)."""
    P = fixed_point["P"]
    shift = Q_BITS - P
    rec_lo, rec_hi = fixed_point["initial_nets"]["lo"][q], fixed_point["initial_nets"]["hi"][q]
    for m in range(6):
        for n in range(6):
            a, b = rec_lo[m][n], rec_hi[m][n]
            if not (a << shift <= lo[m][n] and hi[m][n] <= b << shift) and \
                    not _coordinate_in(values[m][n], part, Fraction(a, 1 << P), Fraction(b, 1 << P)):
                _fail(f"claim condition_5a: {label}: the recorded initial net does not enclose entry ({m},{n})")


def _walk(tree, lo, hi):
    """Follow a preorder quadtree string; returns (all leaves '0' verified, depth, leaves)."""
    pos, passed, depth, leaves = 0, True, 0, 0
    stack = [(lo, hi, 0)]
    while stack:
        if pos >= len(tree):
            raise _Failure("the quadtree string ends early")
        lo, hi, d = stack.pop()
        symbol = tree[pos]
        pos += 1
        if symbol == "1":
            children = refine_children(lo, hi)
            stack.extend((c_lo, c_hi, d + 1) for c_lo, c_hi in reversed(children))
            continue
        if symbol not in "0x":
            raise _Failure(f"bad quadtree symbol {symbol!r}")
        leaves += 1
        depth = max(depth, d)
        if symbol == "x":
            passed = False
        elif not net_passes(lo, hi):
            raise _Failure(f"a leaf marked as passing (depth {d}) fails Condition 5.a")
    if pos != len(tree):
        raise _Failure("the quadtree string continues after its root is complete")
    return passed, depth, leaves


def replay_condition_5a(r, claim):
    """Rebuild the 24 nets and follow every recorded quadtree; True iff every check passes."""
    eig = _eigenvector(r)
    data = r.content["regularity"]
    if not eig.ok:
        return False
    checks = data.get("checks", [])
    if len(checks) != len(CHECKS):
        _fail(f"claim condition_5a: {len(checks)} checks recorded, {len(CHECKS)} required")
    F, N = r.F, r.N
    points, intervals = {}, {}                              # (k, index) -> exact; (k, index, coordinate) -> ints
    all_passed, depth_max, leaf_total = True, 0, 0
    for q, (((a, b), coord), entry) in enumerate(zip(CHECKS, checks)):
        label = f"patch ({a},{b}) {coord}"
        if entry["patch"] != [a, b] or entry["coordinate"] != coord:
            _fail(f"claim condition_5a: check {label} is missing or out of order")
        lo = [[0] * 6 for _ in range(6)]
        hi = [[0] * 6 for _ in range(6)]
        values = [[None] * 6 for _ in range(6)]
        for m, row in enumerate(net_layout(a, b)):
            for n, (k, idx) in enumerate(row):
                if (k, idx) not in points:                 # omega^k v_idx (the centre is 0)
                    points[(k, idx)] = F.zeta(F.M // N * k) * eig.values[idx - 1] if idx else F.zero
                x = values[m][n] = points[(k, idx)]
                if (k, idx, coord) not in intervals:
                    intervals[(k, idx, coord)] = (0, 0) if x.is_zero() else _grid_interval(x, coord)
                lo[m][n], hi[m][n] = intervals[(k, idx, coord)]
        _check_recorded_net(data["fixed_point"], q, values, "re" if coord == "x" else "im", lo, hi, label)
        try:
            passed, depth, leaves = _walk(entry["tree"], lo, hi)
        except _Failure as exc:
            _fail(f"claim condition_5a: {label}: {exc}")
        if (passed, depth, leaves) != (entry["passed"], entry["depth"], entry["leaves"]):
            _fail(f"claim condition_5a: {label}: recorded (passed, depth, leaves) = "
                  f"{(entry['passed'], entry['depth'], entry['leaves'])}, replay gives {(passed, depth, leaves)}")
        all_passed = all_passed and passed
        depth_max, leaf_total = max(depth_max, depth), leaf_total + leaves
    r.cache["regularity_counts"] = (depth_max, leaf_total)
    return all_passed


def replay_regularity(r, claim):
    """Regular characteristic map iff eigenvector and Condition 5.a replayed True and the rules
    are exactly reflection-symmetric (replayed as claim 'symmetry')."""
    proven = all(r.results.get(name) is True for name in ("eigenvector", "condition_5a", "symmetry"))
    return True if proven else "not proven"


REPLAY_REGULARITY = {
    "eigenvector": replay_eigenvector,
    "condition_5a": replay_condition_5a,
    "regularity": replay_regularity,
}
