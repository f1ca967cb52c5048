"""Checker replay of the characteristic map and Condition 5.a (claims 'eigenvector',
'condition_5a', 'regularity'), without searching and without python-flint intervals.

- eigenvector: the subdominant eigenvector of M-hat_1 is recomputed exactly (a linear
  solve over Q(zeta_M), :func:`certify.model.linalg.half_eigenvector`); the checker
  itself verifies M-hat_1 v = v/2 and v_37 = 1 entry by entry, exactly, and that every
  recorded ball contains the exact entry (enclosures by :mod:`certify.check.intervals`).
- condition_5a: the 24 control nets are rebuilt from the exact eigenvector and enclosed in
  integer intervals in units of 2^-Q (Q = :data:`Q_BITS`, Python integers, a different
  engine from the producer's numpy int64 grid 2^-44); each recorded quadtree is followed
  exactly as written: a node '1' is refined by the 4-point rule with floor / ceiling
  rounding, a leaf '0' must satisfy all of Condition 5.a (i)-(iii) for every point of its
  intervals (exact integer comparisons, K = 3 + 2 sqrt 2 by the exact square test), a leaf
  'x' is a recorded failure.  Depths and leaf counts are recomputed, and the claim's values
  (P, max_depth, leaves) must be the replayed ones.  Without an eigenvector the claim is
  "not proven" (the method does not apply), as the producer records it.
- regularity: decided by :func:`certify.check.decisions.regularity_verdict` (in
  :mod:`certify.check.verify`).

Every recorded datum is validated (:mod:`certify.check.decode`) before use, each rejection a
one-line CheckFailure naming the claim and the datum: the eigenvector record names the field's M
and holds exactly 42 complex balls (dyadic mid and rad within the decoder's bounds, rad >= 0),
and the eigenvector claim's values are the replayed ones (eigenvalue, normalisation, source
block, components of M-hat_1); ``regularity.checks`` holds exactly the 24 checks in the order of
:data:`certify.model.nets.CHECKS`, each with integer ``patch``, ``coordinate`` "x" or "y", boolean
``passed``, integers ``depth`` and ``leaves``, and a ``tree`` of the symbols 0, 1, x of at most
:data:`MAX_TREE_CHARS` characters (:data:`MAX_TREES_CHARS` for the 24 together) whose depth is at
most :data:`MAX_TREE_DEPTH` (refused while it is followed, before any refinement below that
depth); the fixed-point scale is an integer 1 <= P <= Q_BITS (the nets are compared through the
shift Q_BITS - P); the initial nets are 24 x 6 x 6 integers with |entry| < 2^:data:`MAX_NET_BITS`
and lo <= hi entrywise, whose SHA-256 (int64 little-endian, lo then hi, as
:func:`certify.regularity.nets_sha256`) is the recorded one.  The failure details of a check that
does not pass (``failed_leaves``, ``failures``) and the text fields (``rounding``,
``inequalities``, ``child_order``, ``checks_order``, ``index``, ``normalisation``) are
informational and not read.
"""

import hashlib
import struct
from fractions import Fraction
from functools import partial

from ..model.canonical import canonical_json
from ..model.linalg import half_eigenvector
from ..model.nets import CHECKS, N_POINTS, net_layout
from ..model.poly import dot
from ..model.topology import POINTS
from .decode import array, boolean, cball, integer, mapping, string
from .errors import CheckFailure
from .intervals import enclose_ints, zeta_grid

__all__ = ["REPLAY_REGULARITY", "Q_BITS", "MAX_TREE_CHARS", "MAX_TREES_CHARS", "MAX_TREE_DEPTH", "MAX_NET_BITS",
           "net_passes", "bounds_pass", "refine_children", "grid_interval", "replay_tree"]

Q_BITS = 64
MAX_TREE_CHARS = 1 << 20     # characters of one recorded quadtree (genuine ones: under 3,000 at N <= 50,
#                              a few hundred thousand at most); bounds the work of one check
MAX_TREES_CHARS = 1 << 22    # characters of the 24 quadtrees together (bounds the work of the claim)
MAX_TREE_DEPTH = 40          # depth of a recorded quadtree (genuine ones: at most 12)
MAX_NET_BITS = 62            # |initial net entry| < 2^62 (int64, as hashed; genuine ones are < 2^48)
_PRECS = (128, 256, 512, 1024, 2048, 4096, 8192)
_C5 = "claim condition_5a"


class _Failure(Exception):
    pass


def _fail(message):
    raise CheckFailure(message)


def _eigenvector(r):
    if "eigenvector" not in r.cache:
        r.cache["eigenvector"] = half_eigenvector(r.block(1))
    return r.cache["eigenvector"]


def _eigenvector_values(eig):
    """The eigenvector claim's values as the producer writes them (:mod:`certify.charmap`), from
    the checker's own solve: {} when there is no eigenvector."""
    if eig.values is None:
        return {}
    return {"eigenvalue": "1/2", "normalisation": "v_37 = 1 (grid point (6, 6))",
            "source_block": [list(p) for p in eig.source],
            "components": [[list(POINTS[i - 1]) for i in c] for c in eig.components if len(c) > 1]}


def replay_eigenvector(r, claim):
    """True iff an exact v with M-hat_1 v = v/2, v_37 = 1 exists; recorded balls must contain it."""
    eig = _eigenvector(r)
    values = mapping(claim.get("values", {}), "claim eigenvector: values")
    if canonical_json(values) != canonical_json(_eigenvector_values(eig)):
        _fail(f"claim eigenvector: recorded values {canonical_json(values)[:160]} are not the replayed ones "
              f"{canonical_json(_eigenvector_values(eig))[:160]}")
    if eig.values is None:
        return False
    B, F = r.block(1), r.F
    v = [F.zero] + list(eig.values)                     # 43-vector, centre entry 0 (nu = 1)
    for i in range(1, 43):
        lhs = dot(F, ((B.entry(i, j), v[j]) for j in B.support[i] if j and not v[j].is_zero()))
        if lhs * 2 != v[i]:
            _fail(f"claim eigenvector: (M-hat_1 v)_{i} != v_{i}/2")
    if v[37] != F.one:
        _fail("claim eigenvector: v_37 != 1")
    data = mapping(r.content.get("regularity"), "claim eigenvector: regularity", ("eigenvector",))
    record = mapping(data["eigenvector"], "claim eigenvector: regularity.eigenvector", ("M", "balls"))
    if integer(record["M"], "claim eigenvector: regularity.eigenvector M") != F.M:
        _fail(f"claim eigenvector: the recorded eigenvector is not in Q(zeta_{F.M})")
    recorded = array(record["balls"], "claim eigenvector: regularity.eigenvector balls")
    if len(recorded) != N_POINTS:
        _fail("claim eigenvector: recorded eigenvector does not have 42 entries")
    for i, (x, obj) in enumerate(zip(eig.values, recorded), start=1):
        if not _ball_contains(x, cball(obj, f"claim eigenvector: ball of v_{i}"), partial(_eigen_ints, r, i)):
            _fail(f"claim eigenvector: recorded ball of v_{i} does not contain the exact eigenvector")
    return True


def _ball_contains(x, bounds, ints=None):
    """The exact complex number x lies in the rectangle ((re_lo, re_hi), (im_lo, im_hi)): a part that
    is a point interval exactly (:func:`_coordinate_in`), the others by one enclosure of x per
    precision (:func:`_enclosure`; ``ints(prec)``, if given, is :func:`enclose_ints` of x, kept),
    sharpened until both fit (or the cap)."""
    parts = [(lo, hi, part) for (lo, hi), part in zip(bounds, ("re", "im"))]
    if not all(_coordinate_in(x, part, lo, hi) for lo, hi, part in parts if lo == hi):
        return False
    todo = [(lo, hi, part) for lo, hi, part in parts if lo != hi]
    for prec in _PRECS:
        if not todo:
            return True
        box = _enclosure(x, prec, ints)
        todo = [(lo, hi, part) for lo, hi, part in todo if not _within(lo, hi, box[part], box["scale"])]
    return not todo


def _enclosure(x, prec, ints=None):
    """{"re": (a, b), "im": (c, d), "scale": S}: x in [a, b] / S + i [c, d] / S, integers, S > 0
    (:func:`certify.check.intervals.enclose_ints`, or ``ints(prec)``, the same tuple kept; S = D 2^prec)."""
    re_lo, re_hi, im_lo, im_hi, D = enclose_ints(x, prec) if ints is None else ints(prec)
    return {"re": (re_lo, re_hi), "im": (im_lo, im_hi), "scale": D << prec}


def _within(lo, hi, ends, scale):
    """lo <= ends[0] / scale and ends[1] / scale <= hi, exactly (rationals lo, hi: Fractions or ints;
    integers ends; scale > 0)."""
    return (lo.numerator * scale <= ends[0] * lo.denominator
            and ends[1] * hi.denominator <= hi.numerator * scale)


def _coordinate_in(x, part, lo, hi):
    """lo <= Re x <= hi (part "re") or lo <= Im x <= hi (part "im"), for rationals lo <= hi.

    A point interval is decided exactly in Q(zeta_M): Re x = q iff x + conj x = 2q; Im x = q
    iff x = conj x for q = 0, else (x - conj x)^2 = -4 q^2 and Im x has the sign of q (from an
    enclosure).  Otherwise an enclosure of x, sharpened until it fits or the precision cap is
    reached, must lie inside [lo, hi].
    """
    if lo == hi:
        c = x.conj()
        if part == "re":
            return x + c == 2 * lo
        d = x - c
        if d != 0 if lo == 0 else d * d != -4 * lo * lo:
            return False
        if lo == 0:
            return True
    for prec in _PRECS:
        box = _enclosure(x, prec)
        low, high = box[part]                            # the signs of low / scale and high / scale
        if lo == hi and ((low > 0) if lo > 0 else (high < 0)):
            return True                                  # the sign of the exact Im x
        if lo != hi and _within(lo, hi, box[part], box["scale"]):
            return True
    return False


# ------------------------------------------------------------------ integer interval nets


def _grid_interval(value, coord):
    """[floor(2^Q t), ceil(2^Q t)] containing t = Re or Im of an exact number (adaptive precision)."""
    for prec in _PRECS:
        box = _enclosure(value, prec)
        lo, hi = box["re" if coord == "x" else "im"]
        a_int = (lo << Q_BITS) // box["scale"]
        b_int = -((-hi << Q_BITS) // box["scale"])
        if b_int - a_int <= 2:
            return a_int, b_int
    _fail("claim condition_5a: a net entry could not be enclosed at the precision cap")


def _refine_line(lo, hi):
    """6 intervals -> the 7 of fine indices 2..8 (old 1, new, old 2, new, old 3, new, old 4); a new
    value (-a + 9b + 9c - d)/16 has the lower end floor((9 (b_lo + c_lo) - a_hi - d_hi) / 16) and the
    upper end ceil((9 (b_hi + c_hi) - a_lo - d_lo) / 16) (>> 4 is floor division by 16)."""
    L0, L1, L2, L3, L4, L5 = lo
    H0, H1, H2, H3, H4, H5 = hi
    return ([L1, (9 * (L1 + L2) - H0 - H3) >> 4, L2, (9 * (L2 + L3) - H1 - H4) >> 4,
             L3, (9 * (L3 + L4) - H2 - H5) >> 4, L4],
            [H1, -((L0 + L3 - 9 * (H1 + H2)) >> 4), H2, -((L1 + L4 - 9 * (H2 + H3)) >> 4),
             H3, -((L2 + L5 - 9 * (H3 + H4)) >> 4), H4])


def refine_children(lo, hi):
    """The four child nets (child order of :data:`certify.regularity.CHILD_ORDER`).

    lo, hi: 6x6 lists of ints (row m, column n).  Rows are refined along n (:func:`_refine_line`), then
    columns along m (the same rule on whole rows: the new rows 1, 3, 5 of the 7 are formed entrywise from
    rows 0-3, 1-4, 2-5), to the 7x7 fine window 2..8; child 2r + s is fine rows 2+r..7+r, columns 2+s..7+s.
    """
    rows = [_refine_line(a, b) for a, b in zip(lo, hi)]                       # 6 x 7
    L0, L1, L2, L3, L4, L5 = [r[0] for r in rows]
    H0, H1, H2, H3, H4, H5 = [r[1] for r in rows]
    f_lo = [L1, [(9 * (b + c) - a - d) >> 4 for a, b, c, d in zip(H0, L1, L2, H3)],
            L2, [(9 * (b + c) - a - d) >> 4 for a, b, c, d in zip(H1, L2, L3, H4)],
            L3, [(9 * (b + c) - a - d) >> 4 for a, b, c, d in zip(H2, L3, L4, H5)], L4]           # 7 x 7, f[m][n]
    f_hi = [H1, [-((a + d - 9 * (b + c)) >> 4) for a, b, c, d in zip(L0, H1, H2, L3)],
            H2, [-((a + d - 9 * (b + c)) >> 4) for a, b, c, d in zip(L1, H2, H3, L4)],
            H3, [-((a + d - 9 * (b + c)) >> 4) for a, b, c, d in zip(L2, H3, H4, L5)], H4]
    return [([row[s:s + 6] for row in f_lo[r:r + 6]], [row[s:s + 6] for row in f_hi[r:r + 6]])
            for r in (0, 1) for s in (0, 1)]


def _le_K(a, b):
    """a <= (3 + 2 sqrt 2) b for integers, exactly (b >= 0 here)."""
    d = a - 3 * b
    return d <= 0 or d * d <= 8 * b * b


def net_passes(lo, hi):
    """Condition 5.a (i)-(iii) (NOTES section 3) for every net in the integer box [lo, hi].

    Interval bounds: s = 2 z[m][n] - z[m][n-1] - z[m][n+1] lies in [s_lo, s_hi], so
    c_m = max_n |s| <= c_hi = max(max s_hi, -min s_lo); the differences z[m+1][n] - z[m][n] (n = 2, 3)
    likewise, then Delta = max and delta = min.  With P_m = 4 delta_m - c_{m+1} - c_m (the margin of
    (i)) and Q_m = 4 Delta_m + c_{m+1} + c_m, (ii) at m is P_{m+1} / Q_m and (iii) at m is
    Q_{m+1} / P_m.  Checked, for the worst ends: (i) with delta_lo > 0 (so P_lo >= 1 and every ratio
    below has positive terms), (ii) >= 1/K and (iii) <= K.  The other two inequalities follow for every
    net of the box: P_m <= Q_m and P_{m+1} <= Q_{m+1} give (ii) <= (iii), so (ii) <= (iii) <= K and
    (iii) >= (ii) >= 1/K (docs/mutation-testing.md, run 3); the paper's four ratio bounds hold.  (The same
    decision as :func:`bounds_pass`: (i) and the bounds written out here because this is the checker's
    hottest loop, the ratios (ii), (iii) by the shared :func:`_ratios_pass`; tests/test_poly_nets.py asserts
    that they decide alike.)
    """
    c_hi, l2, l3, h2, h3 = [], [], [], [], []
    for (L0, L1, L2, L3, L4, L5), (H0, H1, H2, H3, H4, H5) in zip(lo, hi):
        c_hi.append(max(2 * H1 - L0 - L2, 2 * H2 - L1 - L3, 2 * H3 - L2 - L4, 2 * H4 - L3 - L5,
                        H0 + H2 - 2 * L1, H1 + H3 - 2 * L2, H2 + H4 - 2 * L3, H3 + H5 - 2 * L4))
        l2.append(L2)
        l3.append(L3)
        h2.append(H2)
        h3.append(H3)
    P_lo, Q_hi = [], []                  # per m = 0..4, with S = c_hi[m+1] + c_hi[m]
    for m in range(5):
        a2, a3 = l2[m + 1] - h2[m], l3[m + 1] - h3[m]      # lower bounds of the differences
        low = a2 if a2 < a3 else a3                        # delta_lo
        S = c_hi[m + 1] + c_hi[m]
        if not (S < 4 * low and low > 0):                  # (i), and delta_lo > 0
            return False
        b2, b3 = h2[m + 1] - l2[m], h3[m + 1] - l3[m]      # upper bounds
        P_lo.append(4 * low - S)
        Q_hi.append(4 * (b2 if b2 > b3 else b3) + S)       # 4 Delta_hi + S
    return _ratios_pass(P_lo, Q_hi)


def _ratios_pass(P_lo, Q_hi):
    """(ii) >= 1/K and (iii) <= K of Condition 5.a from P_lo[m] <= P_m (>= 1) and Q_hi[m] >= Q_m, m = 0..4
    (:func:`bounds_pass`): Q_m <= K P_{m+1} and Q_{m+1} <= K P_m, K = 3 + 2 sqrt 2, exactly (as :func:`_le_K`)."""
    for m in range(4):                   # (ii) >= 1/K: Q_m <= K P_{m+1};  (iii) <= K: Q_{m+1} <= K P_m
        for a, b in ((Q_hi[m], P_lo[m + 1]), (Q_hi[m + 1], P_lo[m])):
            d = a - 3 * b                                              # a <= K b, as _le_K
            if d > 0 and d * d > 8 * b * b:
                return False
    return True


def bounds_pass(c_hi, low, high):
    """Condition 5.a (i)-(iii) from c_hi[m] >= c_m (m = 0..5), low[m] <= delta_m and high[m] >= Delta_m
    (m = 0..4).  With P_m = 4 delta_m - c_{m+1} - c_m (the margin of (i)) and Q_m = 4 Delta_m + c_{m+1} + c_m,
    (ii) at m is P_{m+1} / Q_m and (iii) at m is Q_{m+1} / P_m.  Checked, for the worst ends: (i) with
    delta_lo > 0 (so P_lo >= 1 and every ratio below has positive terms), (ii) >= 1/K and (iii) <= K.  The
    other two inequalities follow: P_m <= Q_m and P_{m+1} <= Q_{m+1} give (ii) <= (iii), so (ii) <= (iii) <= K
    and (iii) >= (ii) >= 1/K (docs/mutation-testing.md, run 3); the paper's four ratio bounds hold.
    """
    P_lo, Q_hi = [], []                  # per m = 0..4, with S = c_hi[m+1] + c_hi[m]
    for m in range(5):
        S = c_hi[m + 1] + c_hi[m]
        if not (S < 4 * low[m] and low[m] > 0):            # (i), and delta_lo > 0
            return False
        P_lo.append(4 * low[m] - S)
        Q_hi.append(4 * high[m] + S)                       # 4 Delta_hi + S
    return _ratios_pass(P_lo, Q_hi)


def _check_recorded_net(P, rec_lo, rec_hi, value, part, lo, hi, label):
    """The producer's recorded initial net [rec_lo, rec_hi] (units 2^-P, validated integers with
    rec_lo <= rec_hi, 1 <= P <= Q_BITS) must enclose the exact net entries: checked by containing
    the checker's own enclosure (units 2^-Q_BITS) or, failing that, exactly (:func:`_coordinate_in`
    on ``value(m, n)``, the exact entry)."""
    shift = Q_BITS - P
    for m in range(6):
        for n in range(6):
            a, b = rec_lo[m][n], rec_hi[m][n]
            if not (a << shift <= lo[m][n] and hi[m][n] <= b << shift) and \
                    not _coordinate_in(value(m, n), part, Fraction(a, 1 << P), Fraction(b, 1 << P)):
                _fail(f"{_C5}: {label}: the recorded initial net does not enclose entry ({m},{n})")


def _walk(tree, lo, hi, max_depth=MAX_TREE_DEPTH, passes=None, refine=None):
    """Follow a preorder quadtree string; returns (all leaves '0' verified, depth, leaves).
    A node '1' at depth ``max_depth`` is refused before it is refined.  ``passes`` and ``refine`` (default
    :func:`net_passes`, :func:`refine_children`) are the leaf test and the refinement (polynomial nets:
    :mod:`certify.check.poly_nets`)."""
    passes, refine = passes or net_passes, refine or refine_children
    pos, passed, depth, leaves = 0, True, 0, 0
    stack = [(lo, hi, 0)]
    while stack:
        if pos >= len(tree):
            raise _Failure("the quadtree string ends early")
        lo, hi, d = stack.pop()
        symbol = tree[pos]
        pos += 1
        if symbol == "1":
            if d >= max_depth:
                raise _Failure(f"the quadtree is deeper than {max_depth}")
            children = refine(lo, hi)
            stack.extend((c_lo, c_hi, d + 1) for c_lo, c_hi in reversed(children))
            continue
        if symbol not in "0x":
            raise _Failure(f"bad quadtree symbol {symbol!r}")
        leaves += 1
        depth = max(depth, d)
        if symbol == "x":
            passed = False
        elif not passes(lo, hi):
            raise _Failure(f"a leaf marked as passing (depth {d}) fails Condition 5.a")
    if pos != len(tree):
        raise _Failure("the quadtree string continues after its root is complete")
    return passed, depth, leaves


# ------------------------------------------------------------------ validated reading of the record


def _int_net(net, what):
    """A recorded 6x6 net of integers |x| < 2^MAX_NET_BITS (the message from :func:`integer`)."""
    bound, out = (1 << MAX_NET_BITS) - 1, []
    for m, row in enumerate(array(net, what, length=6)):
        for n, x in enumerate(array(row, what, length=6)):
            if type(x) is not int or not -bound <= x <= bound:           # not an int (a bool, a float) or too large
                integer(x, f"{what} entry ({m},{n})", -bound, bound)
        out.append(list(row))
    return out


def _nets_sha256(lo, hi):
    """SHA-256 of the nets as int64 little-endian, lo then hi (:func:`certify.regularity.nets_sha256`)."""
    flat = [x for nets in (lo, hi) for net in nets for row in net for x in row]
    return hashlib.sha256(struct.pack(f"<{len(flat)}q", *flat)).hexdigest()


def _read_fixed_point(data):
    """(P, lo, hi): the fixed-point scale and the 24 initial nets, validated (module docstring)."""
    fp = mapping(data["fixed_point"], f"{_C5}: fixed_point", ("P", "initial_nets", "initial_nets_sha256"))
    P = integer(fp["P"], f"{_C5}: fixed_point P", 1, Q_BITS)
    recorded = mapping(fp["initial_nets"], f"{_C5}: initial_nets", ("lo", "hi"))
    nets = {side: [_int_net(net, f"{_C5}: initial_nets {side}[{q}]") for q, net in
                   enumerate(array(recorded[side], f"{_C5}: initial_nets {side}", length=len(CHECKS)))]
            for side in ("lo", "hi")}
    for q, (net_lo, net_hi) in enumerate(zip(nets["lo"], nets["hi"])):
        for m in range(6):
            for n in range(6):
                if net_lo[m][n] > net_hi[m][n]:
                    _fail(f"{_C5}: initial_nets [{q}] entry ({m},{n}): lo {net_lo[m][n]} > hi {net_hi[m][n]}")
    digest = string(fp["initial_nets_sha256"], f"{_C5}: initial_nets_sha256", max_len=64)
    if digest != _nets_sha256(nets["lo"], nets["hi"]):
        _fail(f"{_C5}: initial_nets_sha256 is not the SHA-256 of the recorded initial nets")
    return P, nets["lo"], nets["hi"]


def _label(q):
    (a, b), coord = CHECKS[q]
    return f"patch ({a},{b}) {coord}"


def _read_check(entry, q):
    """Check q of ``regularity.checks``: in the order of CHECKS, with validated fields."""
    (a, b), coord = CHECKS[q]
    what = f"{_C5}: check {_label(q)}"
    mapping(entry, what, ("patch", "coordinate", "passed", "depth", "leaves", "tree"))
    patch = [integer(t, f"{what} patch", 0, 3) for t in array(entry["patch"], f"{what} patch", length=2)]
    if patch != [a, b] or string(entry["coordinate"], f"{what} coordinate", allowed=("x", "y")) != coord:
        _fail(f"{what} is missing or out of order")
    return (boolean(entry["passed"], f"{what} passed"), integer(entry["depth"], f"{what} depth", 0, MAX_TREE_DEPTH),
            integer(entry["leaves"], f"{what} leaves", 1, MAX_TREE_CHARS),
            string(entry["tree"], f"{what} tree", max_len=MAX_TREE_CHARS, alphabet="01x"))


# ------------------------------------------------------------------ the claim


def _point_grid(v_box, zeta, prec):
    """[floor, ceil] on the grid 2^-Q_BITS of Re and Im of omega^k v, from integer boxes at scale 2^-prec
    of v (``v_box``) and of omega^k (``zeta``): the product of two rectangles, in integers, lies in the
    rectangle of the extreme corner products; rounded outward."""
    a_lo, a_hi, b_lo, b_hi = v_box
    c_lo, c_hi, d_lo, d_hi = zeta
    ac, bd = (a_lo * c_lo, a_lo * c_hi, a_hi * c_lo, a_hi * c_hi), (b_lo * d_lo, b_lo * d_hi, b_hi * d_lo, b_hi * d_hi)
    ad, bc = (a_lo * d_lo, a_lo * d_hi, a_hi * d_lo, a_hi * d_hi), (b_lo * c_lo, b_lo * c_hi, b_hi * c_lo, b_hi * c_hi)
    s = 2 * prec - Q_BITS
    re = ((min(ac) - max(bd)) >> s, -((min(bd) - max(ac)) >> s))        # Re = ac - bd
    im = ((min(ad) + min(bc)) >> s, -((-max(ad) - max(bc)) >> s))       # Im = ad + bc
    return re, im


def _int_box(ints):
    """Integers (re_lo, re_hi, im_lo, im_hi) in units 2^-prec around the exact x of ``ints`` =
    :func:`certify.check.intervals.enclose_ints` (x, prec) (outward: floor and ceiling of its ends divided by D)."""
    re_lo, re_hi, im_lo, im_hi, D = ints
    return re_lo // D, -(-re_hi // D), im_lo // D, -(-im_hi // D)


def _eigen_ints(r, i, prec):
    """:func:`certify.check.intervals.enclose_ints` of the exact eigenvector entry v_i at prec bits, formed
    once per certificate (the eigenvector's balls and the nets of Condition 5.a use the same ones)."""
    cache = r.cache.setdefault("eigenvector_enclosures", {})
    if (i, prec) not in cache:
        cache[(i, prec)] = enclose_ints(_eigenvector(r).values[i - 1], prec)
    return cache[(i, prec)]


def _point_intervals(r, eig, key, prec=128):
    """{"x": [lo, hi], "y": [lo, hi]} on the grid 2^-Q_BITS for the net point omega^k v_idx (0 for the
    centre or a zero v_idx): products of enclosures, else (wide) the enclosure of the exact product."""
    k, idx = key
    if idx == 0 or eig.values[idx - 1].is_zero():
        return {"x": (0, 0), "y": (0, 0)}
    F = r.F
    re, im = _point_grid(_int_box(_eigen_ints(r, idx, prec)), zeta_grid(F.M // r.N * k % F.M, F.M, prec), prec)
    if re[1] - re[0] <= 2 and im[1] - im[0] <= 2:
        return {"x": re, "y": im}
    exact = F.zeta(F.M // r.N * k) * eig.values[idx - 1]
    return {"x": _grid_interval(exact, "x"), "y": _grid_interval(exact, "y")}


def _check_net(r, eig, q, points, intervals):
    """The checker's integer box [lo, hi] (units 2^-Q_BITS) of the net of check q, and its exact
    entries as a function value(m, n) (omega^k v_idx, the centre 0, formed when asked);
    ``points`` (exact values) and ``intervals`` are caches shared by the checks."""
    F, N = r.F, r.N
    (a, b), coord = CHECKS[q]
    layout = net_layout(a, b)
    lo = [[0] * 6 for _ in range(6)]
    hi = [[0] * 6 for _ in range(6)]
    for m, row in enumerate(layout):
        for n, key in enumerate(row):
            if key not in intervals:
                intervals[key] = _point_intervals(r, eig, key)
            lo[m][n], hi[m][n] = intervals[key][coord]

    def value(m, n):
        k, idx = key = layout[m][n]
        if key not in points:
            points[key] = F.zeta(F.M // N * k) * eig.values[idx - 1] if idx else F.zero
        return points[key]
    return lo, hi, value


def replay_condition_5a(r, claim):
    """Rebuild the 24 nets and follow every recorded quadtree: True iff every check passes,
    "inconclusive" if a recorded leaf fails (as the producer decides), "not proven" without an
    eigenvector; the claim's values must be the replayed (P, max_depth, leaves)."""
    eig = _eigenvector(r)
    values = mapping(claim.get("values", {}), f"{_C5}: values")
    if eig.values is None:
        if values:
            _fail(f"{_C5}: values recorded although there is no eigenvector")
        return "not proven"
    data = mapping(r.content.get("regularity"), f"{_C5}: regularity", ("checks", "fixed_point"))
    checks = array(data["checks"], f"{_C5}: checks")
    if len(checks) != len(CHECKS):
        _fail(f"{_C5}: {len(checks)} checks recorded, {len(CHECKS)} required")
    entries = [_read_check(entry, q) for q, entry in enumerate(checks)]
    total = sum(len(e[3]) for e in entries)
    if total > MAX_TREES_CHARS:
        _fail(f"{_C5}: the 24 quadtrees hold {total} characters, more than the limit {MAX_TREES_CHARS}")
    P, nets_lo, nets_hi = _read_fixed_point(data)
    points, intervals = {}, {}                              # (k, index) -> exact; (k, index, coordinate) -> ints
    all_passed, depth_max, leaf_total = True, 0, 0
    for q, recorded in enumerate(entries):
        lo, hi, exact = _check_net(r, eig, q, points, intervals)
        part = "re" if CHECKS[q][1] == "x" else "im"
        _check_recorded_net(P, nets_lo[q], nets_hi[q], exact, part, lo, hi, _label(q))
        try:
            replayed = _walk(recorded[3], lo, hi)
        except _Failure as exc:
            _fail(f"{_C5}: {_label(q)}: {exc}")
        if replayed != recorded[:3]:
            _fail(f"{_C5}: {_label(q)}: recorded (passed, depth, leaves) = {recorded[:3]}, replay gives {replayed}")
        all_passed = all_passed and replayed[0]
        depth_max, leaf_total = max(depth_max, replayed[1]), leaf_total + replayed[2]
    expected = {"P": P, "max_depth": depth_max, "leaves": leaf_total}
    if canonical_json(values) != canonical_json(expected):
        _fail(f"{_C5}: recorded values {canonical_json(values)[:160]} are not the replayed ones "
              f"{canonical_json(expected)}")
    r.cache["regularity_counts"] = (depth_max, leaf_total)
    return True if all_passed else "inconclusive"


REPLAY_REGULARITY = {
    "eigenvector": replay_eigenvector,
    "condition_5a": replay_condition_5a,
}


def grid_interval(value, coord):
    """[floor(2^Q_BITS t), ceil(2^Q_BITS t)] for t = Re (coord "x") or Im ("y") of an exact number, or a
    CheckFailure at the precision cap (:func:`_grid_interval`)."""
    return _grid_interval(value, coord)


def replay_tree(tree, lo, hi, passes, refine, what):
    """:func:`_walk` with the given leaf test and refinement; (passed, depth, leaves), each failure a
    CheckFailure naming ``what``."""
    try:
        return _walk(tree, lo, hi, passes=passes, refine=refine)
    except _Failure as exc:
        _fail(f"{what}: {exc}")
