"""Checker replay of the claim 'jacobian' (docs/derivative-enclosure.md): the characteristic map is regular
and injective, proven by an interval Jacobian on recorded subdivision trees and a winding number.

Pure Python integers and Fractions; nothing of the producer, no numpy, no python-flint intervals.

What is replayed
----------------
- the constants (section 3): sigma_k = ||S_c^k||_inf for k = 0..L by iterating the second-difference
  rule (2.3) on a unit impulse in integers (:func:`difference_norms`), and K_0, K_1 exactly
  (:func:`enclosure_constants`); the recorded ones must be these;
- the 12 patch nets, rebuilt from the checker's own exact eigenvector (the one the claim
  'eigenvector' checks, :func:`certify.model.linalg.half_eigenvector`) as integer intervals in units
  of 2^-:data:`Q_BITS` (:func:`certify.check.intervals.enclose`, precision raised until each interval
  is at most 2 units wide);
- each patch tree is followed exactly as recorded: a node '1' is refined by the 4-point rule with
  floor / ceiling rounding (:func:`certify.check.replay_regularity.refine_children`), a leaf '0' must
  have det(f_x, f_y) > 0 and a leaf 'n' det < 0 over its whole sub-patch by Theorem 1 with the exact
  K_0, K_1 (:func:`det_sign`), a leaf 'x' is a recorded undecided leaf;
- each of the 8 edge trees likewise (1D halves, Lemma F boxes, :func:`ray_avoids` for the recorded
  ray e at every leaf '0'), and the cone condition (C) from enclosures of the exact z_0 = v_13 and
  omega z_0 (:func:`cone_condition`);
- the result (:func:`jacobian_verdict`), the counts and the claim's values, which must all be the
  recorded ones.

Validation: ``content["jacobian"]`` holds ``constants`` {L integer 2..:data:`MAX_L`, sigma_L, K0, K1
rationals}, ``P`` (integer 1..Q_BITS), ``max_depth_option`` (0..:data:`MAX_DEPTH_OPTION`), ``patches``
(exactly 12, in the order of :data:`certify.model.nets.PATCHES`: integer ``patch``, a ``tree`` over
0, 1, n, x of at most :data:`MAX_TREE_CHARS` characters, integers ``depth``, ``leaves``, ``negative``,
``undecided``) and ``winding`` {``ray``: two integers, |e| <= :data:`MAX_RAY`, not both 0; ``cone``:
boolean; ``edges``: exactly the 8 of :data:`EDGES` in order, each with ``patch``, ``edge``, a ``tree``
over 0, 1, x, ``depth``, ``leaves``, ``undecided``; ``winding_number``: 1 or null}.  A tree deeper
than :data:`MAX_TREE_DEPTH` is refused while it is followed, before the refinement below that depth.
Every rejection is a one-line CheckFailure naming the claim and the datum.
"""

from fractions import Fraction
from functools import lru_cache

from ..model.canonical import canonical_json
from ..model.linalg import half_eigenvector
from ..model.nets import PATCHES, net_layout
from ..model.topology import INDEX
from .decode import array, boolean, integer, mapping, rational, string
from .errors import CheckFailure
from .intervals import enclose
from .replay_regularity import refine_children

__all__ = ["REPLAY_JACOBIAN", "EDGES", "SYMBOLS", "Q_BITS", "MAX_L", "MAX_TREE_CHARS", "MAX_TREE_DEPTH",
           "MAX_RAY", "MAX_DEPTH_OPTION", "jacobian_verdict", "difference_norms", "enclosure_constants",
           "derivative_box", "det_sign", "value_box", "ray_avoids", "halves", "cone_condition",
           "replay_jacobian"]

Q_BITS = 64
MAX_L = 12                    # contraction steps a record may name (the producer uses 10)
MAX_TREE_CHARS = 1 << 20      # characters of one recorded tree
MAX_TREE_DEPTH = 40           # depth of a recorded tree
MAX_RAY = 1 << 20             # |e_x|, |e_y| of the recorded ray direction
MAX_DEPTH_OPTION = 64
EDGES = [((3, b), "x = 4") for b in range(4)] + [((a, 3), "y = 4") for a in (3, 2, 1, 0)]
SYMBOLS = {"0": "leaf: proven (det > 0 / the box avoids the ray)", "n": "leaf: det < 0 on the whole sub-patch",
           "1": "split (4 children in child order; 2 halves on an edge)", "x": "leaf: undecided (a cap)"}
_PRECS = (128, 256, 512, 1024, 2048, 4096, 8192)
_CJ = "claim jacobian"
V13 = INDEX[(4, 0)]


class _Failure(Exception):
    pass


def _fail(message):
    raise CheckFailure(message)


def jacobian_verdict(negative, undecided, edge_undecided, cone):
    """The claim's result (docs/derivative-enclosure.md section 10), for producer and checker alike:
    False with a leaf 'n' (Theorem 3), True with no undecided leaf and (C) (Theorem 2), else
    "inconclusive" (a cap was hit)."""
    if negative:
        return False
    if undecided or edge_undecided or cone is not True:
        return "inconclusive"
    return True


# ------------------------------------------------------------------ section 3: the constants


def difference_norms(L):
    """[sigma_0, ..., sigma_L] (Fractions): y = S_c^k delta_0 by the rows of (2.3), in integers scaled by
    8^k (S_c delta_l = (-delta_{2l-1} + 2 delta_{2l} + 6 delta_{2l+1} + 2 delta_{2l+2} - delta_{2l+3}) / 8);
    sigma_k is the largest sum of |y_j| over a residue class of j mod 2^k, divided by 8^k."""
    y, out = {0: 1}, [Fraction(1)]
    for k in range(1, L + 1):
        z = {}
        for l, v in y.items():
            for j, c in ((2 * l - 1, -1), (2 * l, 2), (2 * l + 1, 6), (2 * l + 2, 2), (2 * l + 3, -1)):
                z[j] = z.get(j, 0) + c * v
        y = z
        period, sums = 1 << k, {}
        for j, v in y.items():
            sums[j % period] = sums.get(j % period, 0) + abs(v)
        out.append(Fraction(max(sums.values()), 8 ** k))
    return out


def enclosure_constants(L):
    """{"L", "sigma_L", "K0", "K1"} exactly (section 3); CheckFailure unless sigma_L < 1.  They depend on
    L only, so one computation per L serves every certificate of a run (a fresh dict each call)."""
    return dict(_constants(L))


@lru_cache(maxsize=None)
def _constants(L):
    sigma = difference_norms(L)
    if not sigma[L] < 1:
        _fail(f"{_CJ}: constants L = {L}: sigma_L = {sigma[L]} is not < 1")
    s1, s0 = Fraction(0), Fraction(0)
    for r in range(L):
        s1 += sigma[r]
        s0 += sigma[r] / (1 << r)
    return tuple({"L": L, "sigma_L": sigma[L], "K1": s1 / 4 / (1 - sigma[L]),
                  "K0": s0 / 8 / (1 - sigma[L] / (1 << L))}.items())


# ------------------------------------------------------------------ sections 4-5: boxes and the sign


def _abs_diff(a, b):
    """An upper bound of |y - x| for x in the interval a, y in b."""
    return max(b[1] - a[0], a[1] - b[0])


def derivative_box(lo, hi, K0, K1):
    """Theorem 1 for f_s (s along the columns) of the interval net [lo, hi] (6x6 lists of integers):
    (box_lo, box_hi) scaled by Q = denominator(K0) denominator(K1) > 0; f_s times Q lies in it at every
    point of the cell, for every net in the box."""
    p0, q0, p1, q1 = K0.numerator, K0.denominator, K1.numerator, K1.denominator
    G = [[(lo[m][n + 1] - hi[m][n], hi[m][n + 1] - lo[m][n]) for n in range(5)] for m in range(6)]
    D = [max(_abs_diff(G[m][n], G[m][n + 1]) for n in range(4)) for m in range(6)]
    inner = 0                                                # q1 max_m (|Y_m[2]| + K1 Z_m)
    for m in range(1, 5):
        Y = [(G[m - 1][n][0] - 2 * G[m][n][1] + G[m + 1][n][0], G[m - 1][n][1] - 2 * G[m][n][0] + G[m + 1][n][1])
             for n in range(5)]
        Z = max(_abs_diff(Y[n], Y[n + 1]) for n in range(4))
        inner = max(inner, q1 * max(-Y[2][0], Y[2][1]) + p1 * Z)
    QB = q0 * p1 * max(D[2], D[3]) + p0 * inner              # Q B_s
    Q = q0 * q1
    return Q * min(G[2][2][0], G[3][2][0]) - QB, Q * max(G[2][2][1], G[3][2][1]) + QB


def _transpose(net):
    return [list(col) for col in zip(*net)]


def _imul(a, b):
    p = (a[0] * b[0], a[0] * b[1], a[1] * b[0], a[1] * b[1])
    return min(p), max(p)


def det_sign(x_lo, x_hi, y_lo, y_hi, K0, K1):
    """+1 if det(f_s, f_t) > 0 on the whole sub-patch for every net in the boxes, -1 if < 0, else 0."""
    xs, ys = derivative_box(x_lo, x_hi, K0, K1), derivative_box(y_lo, y_hi, K0, K1)
    xt = derivative_box(_transpose(x_lo), _transpose(x_hi), K0, K1)
    yt = derivative_box(_transpose(y_lo), _transpose(y_hi), K0, K1)
    a, b = _imul(xs, yt), _imul(xt, ys)          # det = a - b with a in [a0, a1], b in [b0, b1]
    if a[0] > b[1]:
        return 1
    if a[1] < b[0]:
        return -1
    return 0


# ------------------------------------------------------------------ section 6: edges and the ray


def halves(lo, hi):
    """The two halves of 1D interval data (6 integers each): fine windows 2..7 and 3..8 of one 4-point
    step with floor / ceiling rounding."""
    f_lo, f_hi = [], []
    for t in range(1, 5):
        f_lo.append(lo[t])
        f_hi.append(hi[t])
        if t < 4:
            a, b, c, d = t - 1, t, t + 1, t + 2
            f_lo.append((9 * (lo[b] + lo[c]) - hi[a] - hi[d]) // 16)
            f_hi.append(-((lo[a] + lo[d] - 9 * (hi[b] + hi[c])) // 16))
    return (f_lo[0:6], f_hi[0:6]), (f_lo[1:7], f_hi[1:7])


def value_box(lo, hi, K0):
    """Lemma F on 1D interval data: (box_lo, box_hi), scaled by denominator(K0), holds the limit on [2, 3]."""
    p0, q0 = K0.numerator, K0.denominator
    S = max(max(-(lo[m - 1] - 2 * hi[m] + lo[m + 1]), hi[m - 1] - 2 * lo[m] + hi[m + 1]) for m in range(1, 5))
    return q0 * min(lo[2], lo[3]) - p0 * S, q0 * max(hi[2], hi[3]) + p0 * S


def ray_avoids(bx, by, e):
    """The box bx x by does not meet the closed ray {r e : r >= 0} (the test of section 6)."""
    ex, ey = e
    corners = [(x, y) for x in bx for y in by]
    cross = [ex * y - ey * x for x, y in corners]
    dot = [ex * x + ey * y for x, y in corners]
    return min(cross) > 0 or max(cross) < 0 or max(dot) < 0


def _upper_form(a, b, p, q):
    """An upper bound of p x + q y for x in the interval a and y in b (p, q integers): the largest corner."""
    return max(p * a[0], p * a[1]) + max(q * b[0], q * b[1])


def cone_condition(z0, z1, e):
    """(C) for exact z0 and z1 = omega z0: cross(z0, e) = e_y Re z0 - e_x Im z0 < 0 or
    cross(e, z1) = e_x Im z1 - e_y Re z1 < 0, proven by an upper bound below 0 from enclosures of raised
    precision; False when neither is proven at the precision cap."""
    ex, ey = e
    for prec in _PRECS:
        b0, b1 = enclose(z0, prec), enclose(z1, prec)
        if _upper_form(b0.re, b0.im, ey, -ex) < 0 or _upper_form(b1.im, b1.re, ex, -ey) < 0:
            return True
    return False


# ------------------------------------------------------------------ the nets


def _eigenvector(r):
    if "eigenvector" not in r.cache:
        r.cache["eigenvector"] = half_eigenvector(r.block(1))
    return r.cache["eigenvector"]


def _grid(x):
    """(re_lo, re_hi, im_lo, im_hi): integers in units 2^-Q_BITS around the exact x, each pair at most 2 apart."""
    scale = 1 << Q_BITS
    for prec in _PRECS:
        box = enclose(x, prec)
        out = []
        for lo, hi in (box.re, box.im):
            a, b = lo * scale, hi * scale
            out += [a.numerator // a.denominator, -((-b.numerator) // b.denominator)]
        if out[1] - out[0] <= 2 and out[3] - out[2] <= 2:
            return tuple(out)
    _fail(f"{_CJ}: a net entry could not be enclosed at the precision cap")


def _patch_nets(r, eig):
    """Per patch of PATCHES: (x_lo, x_hi, y_lo, y_hi), 6x6 integer lists (units 2^-Q_BITS)."""
    F, N = r.F, r.N
    grid, out = {}, []
    for a, b in PATCHES:
        nets = [[[0] * 6 for _ in range(6)] for _ in range(4)]
        for m, row in enumerate(net_layout(a, b)):
            for n, (k, idx) in enumerate(row):
                if (k, idx) not in grid:
                    x = F.zeta(F.M // N * k) * eig.values[idx - 1] if idx else F.zero
                    grid[(k, idx)] = _grid(x)
                for t in range(4):
                    nets[t][m][n] = grid[(k, idx)][t]
        out.append(tuple(nets))
    return out


# ------------------------------------------------------------------ following the trees


def _walk_patch(tree, nets, K0, K1):
    """Follow a patch tree; returns (depth, leaves, negative, undecided) or raises _Failure."""
    pos, depth, leaves, negative, undecided = 0, 0, 0, 0, 0
    stack = [(nets, 0)]
    while stack:
        if pos >= len(tree):
            raise _Failure("the tree string ends early")
        (x_lo, x_hi, y_lo, y_hi), d = stack.pop()
        symbol = tree[pos]
        pos += 1
        if symbol == "1":
            if d >= MAX_TREE_DEPTH:
                raise _Failure(f"the tree is deeper than {MAX_TREE_DEPTH}")
            xs, ys = refine_children(x_lo, x_hi), refine_children(y_lo, y_hi)
            stack.extend(((cx[0], cx[1], cy[0], cy[1]), d + 1) for cx, cy in reversed(list(zip(xs, ys))))
            continue
        leaves += 1
        depth = max(depth, d)
        if symbol == "x":
            undecided += 1
            continue
        sign = det_sign(x_lo, x_hi, y_lo, y_hi, K0, K1)
        if symbol == "0" and sign != 1:
            raise _Failure(f"a leaf marked '0' (depth {d}, leaf {leaves}) does not have det(f_x, f_y) > 0")
        if symbol == "n":
            if sign != -1:
                raise _Failure(f"a leaf marked 'n' (depth {d}, leaf {leaves}) does not have det(f_x, f_y) < 0")
            negative += 1
    if pos != len(tree):
        raise _Failure("the tree string continues after its root is complete")
    return depth, leaves, negative, undecided


def _walk_edge(tree, data, K0, e):
    """Follow an edge tree on (x_lo, x_hi, y_lo, y_hi) 1D data; returns (depth, leaves, undecided)."""
    pos, depth, leaves, undecided = 0, 0, 0, 0
    stack = [(data, 0)]
    while stack:
        if pos >= len(tree):
            raise _Failure("the tree string ends early")
        (x_lo, x_hi, y_lo, y_hi), d = stack.pop()
        symbol = tree[pos]
        pos += 1
        if symbol == "1":
            if d >= MAX_TREE_DEPTH:
                raise _Failure(f"the tree is deeper than {MAX_TREE_DEPTH}")
            (xa, xb), (ya, yb) = halves(x_lo, x_hi), halves(y_lo, y_hi)
            stack.extend([((xb[0], xb[1], yb[0], yb[1]), d + 1), ((xa[0], xa[1], ya[0], ya[1]), d + 1)])
            continue
        leaves += 1
        depth = max(depth, d)
        if symbol == "x":
            undecided += 1
        elif not ray_avoids(value_box(x_lo, x_hi, K0), value_box(y_lo, y_hi, K0), e):
            raise _Failure(f"a leaf marked '0' (depth {d}, leaf {leaves}) is not proven to avoid the ray {tuple(e)}")
    if pos != len(tree):
        raise _Failure("the tree string continues after its root is complete")
    return depth, leaves, undecided


def _edge_data(nets, patch, edge):
    x_lo, x_hi, y_lo, y_hi = nets[PATCHES.index(patch)]
    if edge == "x = 4":
        return tuple([row[3] for row in net] for net in (x_lo, x_hi, y_lo, y_hi))
    return tuple(list(net[3]) for net in (x_lo, x_hi, y_lo, y_hi))


# ------------------------------------------------------------------ validated reading of the record


def _read_constants(obj):
    rec = mapping(obj, f"{_CJ}: constants", ("L", "sigma_L", "K0", "K1"))
    L = integer(rec["L"], f"{_CJ}: constants L", 2, MAX_L)
    own = enclosure_constants(L)
    for key in ("sigma_L", "K0", "K1"):
        if rational(rec[key], f"{_CJ}: constants {key}") != own[key]:
            _fail(f"{_CJ}: constants {key} = {str(rec[key])[:40]} is not the exact value {own[key]} for L = {L}")
    return own


def _counts(entry, what, keys):
    return tuple(integer(entry[k], f"{what} {k}", 0, MAX_TREE_CHARS) for k in keys)


def _read_patch(entry, p):
    a, b = PATCHES[p]
    what = f"{_CJ}: patch ({a},{b})"
    mapping(entry, what, ("patch", "tree", "depth", "leaves", "negative", "undecided"))
    patch = [integer(t, f"{what} patch", 0, 3) for t in array(entry["patch"], f"{what} patch", length=2)]
    if patch != [a, b]:
        _fail(f"{what} is missing or out of order")
    tree = string(entry["tree"], f"{what} tree", max_len=MAX_TREE_CHARS, alphabet="01nx")
    return tree, _counts(entry, what, ("depth", "leaves", "negative", "undecided"))


def _read_edge(entry, q):
    (a, b), edge = EDGES[q]
    what = f"{_CJ}: edge {edge} of patch ({a},{b})"
    mapping(entry, what, ("patch", "edge", "tree", "depth", "leaves", "undecided"))
    patch = [integer(t, f"{what} patch", 0, 3) for t in array(entry["patch"], f"{what} patch", length=2)]
    if patch != [a, b] or string(entry["edge"], f"{what} edge", allowed=("x = 4", "y = 4")) != edge:
        _fail(f"{what} is missing or out of order")
    tree = string(entry["tree"], f"{what} tree", max_len=MAX_TREE_CHARS, alphabet="01x")
    return tree, _counts(entry, what, ("depth", "leaves", "undecided"))


def _read_winding(obj):
    rec = mapping(obj, f"{_CJ}: winding", ("ray", "cone", "edges", "winding_number"))
    ray = tuple(integer(t, f"{_CJ}: winding ray", -MAX_RAY, MAX_RAY)
                for t in array(rec["ray"], f"{_CJ}: winding ray", length=2))
    if ray == (0, 0):
        _fail(f"{_CJ}: winding ray is the zero vector")
    cone = boolean(rec["cone"], f"{_CJ}: winding cone")
    edges = [_read_edge(entry, q) for q, entry in
             enumerate(array(rec["edges"], f"{_CJ}: winding edges", length=len(EDGES)))]
    w = rec["winding_number"]
    if w is not None:
        integer(w, f"{_CJ}: winding winding_number", 1, 1)
    return ray, cone, edges, w


# ------------------------------------------------------------------ the claim


def _replay_patches(nets, records, consts, max_depth):
    counts = []
    for p, (tree, recorded) in enumerate(records):
        a, b = PATCHES[p]
        try:
            replayed = _walk_patch(tree, nets[p], consts["K0"], consts["K1"])
        except _Failure as exc:
            _fail(f"{_CJ}: patch ({a},{b}): {exc}")
        if replayed != recorded:
            _fail(f"{_CJ}: patch ({a},{b}): recorded (depth, leaves, negative, undecided) = {recorded}, "
                  f"replay gives {replayed}")
        if replayed[0] > max_depth:
            _fail(f"{_CJ}: patch ({a},{b}): depth {replayed[0]} exceeds max_depth_option {max_depth}")
        counts.append(replayed)
    return counts


def _replay_edges(nets, records, consts, ray, max_depth):
    counts = []
    for q, (tree, recorded) in enumerate(records):
        (a, b), edge = EDGES[q]
        try:
            replayed = _walk_edge(tree, _edge_data(nets, (a, b), edge), consts["K0"], ray)
        except _Failure as exc:
            _fail(f"{_CJ}: edge {edge} of patch ({a},{b}): {exc}")
        if replayed != recorded or replayed[0] > max_depth:
            _fail(f"{_CJ}: edge {edge} of patch ({a},{b}): recorded (depth, leaves, undecided) = {recorded}, "
                  f"replay gives {replayed} (max_depth_option {max_depth})")
        counts.append(replayed)
    return counts


def replay_jacobian(r, claim):
    """Replay the claim 'jacobian' (module docstring): its result, True / False / "inconclusive", or
    "not proven" without an eigenvector; the recorded values must be the replayed ones."""
    eig = _eigenvector(r)
    values = mapping(claim.get("values", {}), f"{_CJ}: values")
    if eig.values is None:
        if values:
            _fail(f"{_CJ}: values recorded although there is no eigenvector")
        return "not proven"
    data = mapping(r.content.get("jacobian"), f"{_CJ}: jacobian",
                   ("constants", "P", "max_depth_option", "patches", "winding"))
    consts = _read_constants(data["constants"])
    P = integer(data["P"], f"{_CJ}: P", 1, Q_BITS)
    max_depth = integer(data["max_depth_option"], f"{_CJ}: max_depth_option", 0, MAX_DEPTH_OPTION)
    patches = [_read_patch(entry, p) for p, entry in
               enumerate(array(data["patches"], f"{_CJ}: patches", length=len(PATCHES)))]
    ray, cone_recorded, edges, w_recorded = _read_winding(data["winding"])
    nets = _patch_nets(r, eig)
    counts = _replay_patches(nets, patches, consts, max_depth)
    edge_counts = _replay_edges(nets, edges, consts, ray, max_depth)
    F = r.F
    z0 = eig.values[V13 - 1]
    cone = cone_condition(z0, F.zeta(F.M // r.N) * z0, ray)
    if cone != cone_recorded:
        _fail(f"{_CJ}: winding cone: recorded {cone_recorded}, replay gives {cone}")
    edge_undecided = sum(c[2] for c in edge_counts)
    winding = cone and not edge_undecided
    if w_recorded != (1 if winding else None):
        _fail(f"{_CJ}: winding winding_number: recorded {w_recorded}, replay gives {1 if winding else None}")
    negative, undecided = sum(c[2] for c in counts), sum(c[3] for c in counts)
    expected = {"max_depth": max(c[0] for c in counts), "leaves": sum(c[1] for c in counts),
                "negative_leaves": negative, "undecided_leaves": undecided,
                "edge_max_depth": max(c[0] for c in edge_counts), "edge_leaves": sum(c[1] for c in edge_counts),
                "winding_number": 1 if winding else "not proven", "P": P, "L": consts["L"],
                "K0": str(consts["K0"]), "K1": str(consts["K1"])}
    if canonical_json(values) != canonical_json(expected):
        _fail(f"{_CJ}: recorded values {canonical_json(values)[:160]} are not the replayed ones "
              f"{canonical_json(expected)[:160]}")
    r.cache["jacobian_counts"] = (expected["max_depth"], expected["leaves"])
    return jacobian_verdict(negative, undecided, edge_undecided, cone)


REPLAY_JACOBIAN = {"jacobian": replay_jacobian}
