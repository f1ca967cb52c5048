"""Regularity and injectivity of the characteristic map, proven directly (claim 'jacobian'; issue 13).

The derivation, line by line, is docs/derivative-enclosure.md; the section numbers below are its own.

What is proven
--------------
For the characteristic map chi (x = Re, y = Im of the normalised eigenvector of M-hat_1 for 1/2,
sector k = omega^k times sector 0) the claim is True only when

1. on each of the 12 patches of sector 0 (:data:`certify.model.nets.PATCHES`) every leaf of a
   recorded subdivision tree has det(f_x, f_y) > 0 at every point of its closed sub-patch, where
   f_x, f_y are enclosed by Theorem 1 (section 4: boxes from the 6x6 net, with the exact constants
   K_0, K_1 of section 3) in integer interval arithmetic (section 5); and
2. the image of the sector-0 piece of the ring's outer boundary (the edges x = 4 of the patches
   (3, b) and y = 4 of the patches (a, 3)) avoids a closed ray {r e : r >= 0}, every edge enclosed by
   Lemma F on a recorded binary subdivision, and e lies outside the cone from z_0 = v_13 to
   omega z_0 (section 6): the winding number is 1.

Then chi is regular and injective (Theorem 2), without reflection symmetry or Condition 5.a.  A leaf
with det < 0 on its whole sub-patch makes the claim False: chi is then not both regular and injective
(Theorem 3).  A cap (depth, net budget) gives "inconclusive", never a disproof.

Rigour
------
The nets are the integer interval nets of :func:`certify.regularity.initial_nets` (units 2^-P,
floor / ceiling of the exact coordinates) and are refined by :func:`certify.regularity.refine`
(directed rounding).  Every bound below is an exact int64 formula on interval endpoints: the
magnitudes are checked (|net| <= 2^47 units, by ``initial_nets`` / ``refine``), K_0 and K_1 are replaced
by dyadic upper bounds ceil(2^8 K)/2^8, and before the determinant's products the four boxes of a node
are rounded outward to a coarser grid (a shift of r bits, floor for lower and ceiling for upper ends)
so that every product stays below 2^61.  No float decides anything; floats only choose the ray
direction e (:func:`approx_ray_direction`), which is then proven to satisfy the cone condition with
Arb balls.
"""

from dataclasses import dataclass, field as dc_field
from fractions import Fraction
from functools import lru_cache
from math import gcd

import numpy as np
from flint import acb, acb_poly, arb, ctx, fmpq

from .check.replay_jacobian import EDGES, SYMBOLS, jacobian_verdict
from .conditions import Claim
from .model.nets import PATCHES
from .model.topology import INDEX
from .regularity import CHILD_ORDER, MAG_BITS, P_DEFAULT, initial_nets, refine

__all__ = ["L_DEFAULT", "K_BITS", "DEFAULT_MAX_NODES", "difference_norms", "enclosure_constants",
           "dyadic_upper", "derivative_boxes", "det_bounds", "value_boxes_1d", "refine_1d", "edge_nets",
           "run_patch_trees", "run_edge_trees", "ray_avoids", "cone_condition", "approx_ray_direction",
           "check_jacobian", "skipped_jacobian", "CHECKS_TEXT"]

L_DEFAULT = 10               # steps of the second-difference scheme: sigma_10 = 11/1024 < 1
K_BITS = 8                   # K_0, K_1 rounded up to multiples of 2^-8 in int64
DEFAULT_MAX_NODES = 1 << 15  # sub-patches per level, all 12 patches together (two nets each)
DET_BITS = 30                # the boxes' ends are shifted below 2^30 before the determinant
CHECKS_TEXT = ("regular and injective characteristic map: det(f_x, f_y) > 0 on the 12 patches of sector 0 "
               "and winding number 1 of the ring boundary (docs/derivative-enclosure.md)")
POS, NEG, SPLIT, UNDECIDED = 0, 1, 2, 3
_SYMBOL = {POS: "0", NEG: "n", SPLIT: "1", UNDECIDED: "x"}
V13 = INDEX[(4, 0)]          # z_0 = chi(4, 0) = v_13


# ------------------------------------------------------------------ section 3: the constants

def _polymul_sparse(p, q):
    """p(z) q(z) for an integer coefficient list p and q given as {exponent: integer}."""
    out = [0] * (len(p) + max(q))
    for j, b in q.items():
        for i, a in enumerate(p):
            if a:
                out[i + j] += a * b
    return out


@lru_cache(maxsize=None)
def difference_norms(L=L_DEFAULT):
    """(sigma_0, ..., sigma_L), sigma_k = ||S_c^k||_inf exactly (Fractions), section 3.

    The mask of S_c^k is c(z) c(z^2) ... c(z^(2^(k-1))) with c = (-1, 2, 6, 2, -1)/8 (numerators kept
    as integers over 8^k), and the norm is the largest sum of |coefficients| over a residue class mod 2^k.
    """
    c = (-1, 2, 6, 2, -1)
    mask, out = [1], [Fraction(1)]
    for k in range(L):
        step = 1 << k
        mask = _polymul_sparse(mask, {i * step: x for i, x in enumerate(c)})      # times 8 c(z^(2^k))
        period = step << 1
        out.append(Fraction(max(sum(abs(x) for x in mask[r::period]) for r in range(period)), 8 ** (k + 1)))
    return tuple(out)


def enclosure_constants(L=L_DEFAULT):
    """{"L", "sigma_L", "K0", "K1"} (exact Fractions): the constants of Lemmas F and D (section 3).

    K_1 = (1/4) (sum_{r<L} sigma_r) / (1 - sigma_L), K_0 = (1/8) (sum_{r<L} 2^-r sigma_r) / (1 - 2^-L sigma_L);
    raises ValueError unless sigma_L < 1 (L >= 2).  A function of L only: formed once per L, a new dict
    per call.
    """
    return dict(_enclosure_constants(L))


@lru_cache(maxsize=16)
def _enclosure_constants(L):
    sigma = difference_norms(L)
    if not sigma[L] < 1:
        raise ValueError(f"sigma_{L} = {sigma[L]} is not < 1: no contraction in {L} steps")
    K1 = Fraction(1, 4) * sum(sigma[:L]) / (1 - sigma[L])
    K0 = Fraction(1, 8) * sum(s / 2 ** r for r, s in enumerate(sigma[:L])) / (1 - sigma[L] / 2 ** L)
    return {"L": L, "sigma_L": sigma[L], "K0": K0, "K1": K1}


def dyadic_upper(q, bits=K_BITS):
    """The integer ceil(2^bits q): q <= result / 2^bits."""
    q = Fraction(q) * (1 << bits)
    return -((-q.numerator) // q.denominator)


# ------------------------------------------------------------------ section 4: the boxes

def _abs_hi(lo, hi):
    """An upper bound of |z| for z in [lo, hi] (lo <= hi): max(-lo, hi) >= 0."""
    return np.maximum(-lo, hi)


def _diff(lo, hi, axis):
    """Interval differences z[i+1] - z[i] along axis: [lo[i+1] - hi[i], hi[i+1] - lo[i]]."""
    n = lo.shape[axis]
    a = [slice(None)] * lo.ndim
    b = [slice(None)] * lo.ndim
    a[axis], b[axis] = slice(1, n), slice(0, n - 1)
    a, b = tuple(a), tuple(b)
    return lo[a] - hi[b], hi[a] - lo[b]


def _ceil_shift(x, bits):
    """ceil(x / 2^bits) for int64 arrays."""
    return -((-x) >> bits)


def derivative_boxes(lo, hi, k0, k1, bits=K_BITS):
    """Theorem 1 for the derivative along the columns (s = grid x) of interval nets (count, 6, 6).

    Returns int64 (box_lo, box_hi), shape (count,), in the nets' units: for every net in the box
    [lo, hi] and every (s, t) of the cell, f_s(s, t) lies in [box_lo, box_hi].  k0 / 2^bits >= K_0 and
    k1 / 2^bits >= K_1.  For f_t pass the transposed nets.  Magnitudes: |lo|, |hi| <= 2^47 give
    intermediate values below 2^60.
    """
    G_lo, G_hi = _diff(lo, hi, 2)                                  # (count, 6, 5): G[m][n]
    e_lo, e_hi = _diff(G_lo, G_hi, 2)                              # (count, 6, 4)
    D = _abs_hi(e_lo, e_hi).max(axis=2)                            # D_m, m = 0..5
    A = np.maximum(D[:, 2], D[:, 3])
    Y_lo = G_lo[:, 0:4] - 2 * G_hi[:, 1:5] + G_lo[:, 2:6]          # Y_m[n], m = 1..4
    Y_hi = G_hi[:, 0:4] - 2 * G_lo[:, 1:5] + G_hi[:, 2:6]
    Ye_lo, Ye_hi = _diff(Y_lo, Y_hi, 2)
    Z = _abs_hi(Ye_lo, Ye_hi).max(axis=2)                          # max_n |Y_m[n+1] - Y_m[n]|
    Y2 = _abs_hi(Y_lo[:, :, 2], Y_hi[:, :, 2])
    inner = _ceil_shift((Y2 << bits) + k1 * Z, bits).max(axis=1)   # >= max_m (|Y_m[2]| + K_1 Z_m)
    B = _ceil_shift(k1 * A + k0 * inner, bits)
    return (np.minimum(G_lo[:, 2, 2], G_lo[:, 3, 2]) - B, np.maximum(G_hi[:, 2, 2], G_hi[:, 3, 2]) + B)


def _coarsen(boxes):
    """Round the 8 ends of each node outward by a common shift r so that all lie within 2^DET_BITS."""
    m = np.max(np.stack([np.abs(b) for b in boxes]), axis=0)
    r = np.zeros(m.shape, dtype=np.int64)
    while True:
        over = (m >> r) >= (1 << DET_BITS)
        if not over.any():
            break
        r += over
    out = []
    for k, b in enumerate(boxes):
        out.append(b >> r if k % 2 == 0 else _ceil_shift(b, r))   # even: lower end (floor); odd: upper (ceil)
    return out


def _imul(a_lo, a_hi, b_lo, b_hi):
    p = np.stack([a_lo * b_lo, a_lo * b_hi, a_hi * b_lo, a_hi * b_hi])
    return p.min(axis=0), p.max(axis=0)


def _check_magnitude(*arrays):
    """|entry| <= 2^MAG_BITS units, so that every bound of this module stays below 2^61 (OverflowError)."""
    for a in arrays:
        if a.size and max(int(a.max()), -int(a.min())) > (1 << MAG_BITS):
            raise OverflowError(f"net entries exceed 2^{MAG_BITS} units; use a smaller fixed-point scale P")


def det_bounds(x_lo, x_hi, y_lo, y_hi, k0, k1, bits=K_BITS):
    """(det_lo, det_hi): bounds of det(f_s, f_t) = X_s Y_t - X_t Y_s over the sub-patch, for every net in
    the boxes (x net [x_lo, x_hi], y net [y_lo, y_hi]; arrays (count, 6, 6)), in a positive unit."""
    _check_magnitude(x_lo, x_hi, y_lo, y_hi)
    xs = derivative_boxes(x_lo, x_hi, k0, k1, bits)
    xt = derivative_boxes(x_lo.transpose(0, 2, 1), x_hi.transpose(0, 2, 1), k0, k1, bits)
    ys = derivative_boxes(y_lo, y_hi, k0, k1, bits)
    yt = derivative_boxes(y_lo.transpose(0, 2, 1), y_hi.transpose(0, 2, 1), k0, k1, bits)
    xs0, xs1, xt0, xt1, ys0, ys1, yt0, yt1 = _coarsen([*xs, *xt, *ys, *yt])
    a_lo, a_hi = _imul(xs0, xs1, yt0, yt1)
    b_lo, b_hi = _imul(xt0, xt1, ys0, ys1)
    return a_lo - b_hi, a_hi - b_lo


# ------------------------------------------------------------------ section 5: the patch trees

@dataclass
class TreeRun:
    """Per root: the preorder string, maximal leaf depth, leaf counts and the first leaves of note."""

    trees: list
    depth: list
    leaves: list
    negative: list
    undecided: list
    first_negative: list = dc_field(default_factory=list)    # per root: (depth, path) or None
    first_undecided: list = dc_field(default_factory=list)
    positive_leaves: int = 0
    budget_depth: object = None
    nodes: int = 0


def _path_string(path, depth, base):
    digits = []
    for _ in range(depth):
        path, d = divmod(path, base)
        digits.append(str(d))
    return "".join(reversed(digits))


def _collect(levels, roots, base):
    """TreeRun from the per-level (status, root, path) arrays of a breadth-first search."""
    below = []
    for status, _, _ in reversed(levels):
        strings, p = [], 0
        for st in status.tolist():
            if st == SPLIT:
                strings.append("1" + "".join(below[p:p + base]))
                p += base
            else:
                strings.append(_SYMBOL[st])
        below = strings
    run = TreeRun(below, [0] * roots, [0] * roots, [0] * roots, [0] * roots, [None] * roots, [None] * roots)
    for d, (status, root, path) in enumerate(levels):
        for st, r, pth in zip(status.tolist(), root.tolist(), path.tolist()):
            run.nodes += 1
            if st == SPLIT:
                continue
            run.leaves[r] += 1
            run.depth[r] = max(run.depth[r], d)
            if st == POS:
                run.positive_leaves += 1
            elif st == NEG:
                run.negative[r] += 1
                run.first_negative[r] = run.first_negative[r] or (d, _path_string(pth, d, base))
            else:
                run.undecided[r] += 1
                run.first_undecided[r] = run.first_undecided[r] or (d, _path_string(pth, d, base))
    return run


def run_patch_trees(lo, hi, constants, max_depth=10, max_nodes=DEFAULT_MAX_NODES, stop_at_negative=True):
    """Breadth-first adaptive subdivision of the 12 patches (section 5).

    lo, hi: the 24 initial nets of :func:`certify.regularity.initial_nets` (x net of PATCHES[p] at 2p,
    y net at 2p + 1).  A node is a leaf '0' when det_lo > 0, 'n' when det_hi < 0; otherwise it is split,
    unless the depth is max_depth, the next level would exceed max_nodes, or (``stop_at_negative``) a leaf
    'n' has been found (the claim is then disproved): then it is a leaf 'x'.
    """
    k0, k1 = dyadic_upper(constants["K0"]), dyadic_upper(constants["K1"])
    x_lo, x_hi = np.asarray(lo[0::2], dtype=np.int64), np.asarray(hi[0::2], dtype=np.int64)
    y_lo, y_hi = np.asarray(lo[1::2], dtype=np.int64), np.asarray(hi[1::2], dtype=np.int64)
    roots = x_lo.shape[0]
    root, path = np.arange(roots), np.zeros(roots, dtype=np.int64)
    levels, depth, negative_seen, budget_depth = [], 0, False, None
    while True:
        d_lo, d_hi = det_bounds(x_lo, x_hi, y_lo, y_hi, k0, k1)
        status = np.full(d_lo.shape, SPLIT, dtype=np.int8)
        status[d_lo > 0] = POS
        status[d_hi < 0] = NEG
        negative_seen = stop_at_negative and (negative_seen or bool((status == NEG).any()))
        split = status == SPLIT
        if split.any() and (depth >= max_depth or negative_seen or 4 * int(split.sum()) > max_nodes):
            if depth < max_depth and not negative_seen:
                budget_depth = depth
            status[split] = UNDECIDED
            split[:] = False
        levels.append((status, root, path))
        if not split.any():
            break
        x_lo, x_hi = refine(x_lo[split], x_hi[split])
        y_lo, y_hi = refine(y_lo[split], y_hi[split])
        count = int(split.sum())
        root = np.repeat(root[split], 4)
        path = np.repeat(path[split], 4) * 4 + np.tile(np.arange(4, dtype=np.int64), count)
        depth += 1
    run = _collect(levels, roots, 4)
    run.budget_depth = budget_depth
    return run


# ------------------------------------------------------------------ section 6: the winding number

def edge_nets(lo, hi):
    """The 8 boundary edges of :data:`EDGES` as 1D interval data: (x_lo, x_hi, y_lo, y_hi), each (8, 6).

    The edge x = 4 of patch (3, b) is column 3 of its net (rows 0..5); the edge y = 4 of patch (a, 3)
    is row 3 (columns 0..5).
    """
    out = [[], [], [], []]
    for patch, edge in EDGES:
        p = PATCHES.index(tuple(patch))
        for k, (arr, q) in enumerate(((lo, 2 * p), (hi, 2 * p), (lo, 2 * p + 1), (hi, 2 * p + 1))):
            out[k].append(arr[q][:, 3] if edge == "x = 4" else arr[q][3, :])
    return tuple(np.array(v, dtype=np.int64) for v in out)


def refine_1d(lo, hi):
    """The two halves of 1D interval data (count, 6): fine windows 2..7 and 3..8 of one 4-point step,
    floor / ceiling rounding; returns (2 count, 6) arrays, the halves of node i at 2i, 2i + 1."""
    _check_magnitude(lo, hi)
    a_lo, b_lo, c_lo, d_lo = lo[:, 0:3], lo[:, 1:4], lo[:, 2:5], lo[:, 3:6]
    a_hi, b_hi, c_hi, d_hi = hi[:, 0:3], hi[:, 1:4], hi[:, 2:5], hi[:, 3:6]
    f_lo = np.empty((lo.shape[0], 7), dtype=np.int64)
    f_hi = np.empty((lo.shape[0], 7), dtype=np.int64)
    f_lo[:, 0::2], f_hi[:, 0::2] = lo[:, 1:5], hi[:, 1:5]
    f_lo[:, 1::2] = (9 * (b_lo + c_lo) - a_hi - d_hi) >> 4
    f_hi[:, 1::2] = -((a_lo + d_lo - 9 * (b_hi + c_hi)) >> 4)
    out_lo = np.stack([f_lo[:, 0:6], f_lo[:, 1:7]], axis=1).reshape(-1, 6)
    out_hi = np.stack([f_hi[:, 0:6], f_hi[:, 1:7]], axis=1).reshape(-1, 6)
    return out_lo, out_hi


def value_boxes_1d(lo, hi, k0, bits=K_BITS):
    """Lemma F on 1D interval data (count, 6): [box_lo, box_hi] holds the limit on the cell [2, 3]."""
    _check_magnitude(lo, hi)
    s_lo = lo[:, 0:4] - 2 * hi[:, 1:5] + lo[:, 2:6]
    s_hi = hi[:, 0:4] - 2 * lo[:, 1:5] + hi[:, 2:6]
    B = _ceil_shift(k0 * _abs_hi(s_lo, s_hi).max(axis=1), bits)
    return np.minimum(lo[:, 2], lo[:, 3]) - B, np.maximum(hi[:, 2], hi[:, 3]) + B


def ray_avoids(box, e):
    """The box [x0, x1] x [y0, y1] (integers) does not meet the closed ray {r e : r >= 0}: the form
    cross(e, z) = e_x y - e_y x is > 0 on all corners or < 0 on all, or e . z < 0 on all (section 6)."""
    x0, x1, y0, y1 = box
    ex, ey = e
    cross = [ex * y - ey * x for x in (x0, x1) for y in (y0, y1)]
    dot = [ex * x + ey * y for x in (x0, x1) for y in (y0, y1)]
    return min(cross) > 0 or max(cross) < 0 or max(dot) < 0


def run_edge_trees(lo, hi, constants, e, max_depth=10, max_nodes=DEFAULT_MAX_NODES):
    """Binary subdivision of the 8 boundary edges until each piece's box avoids the ray e (section 6)."""
    k0 = dyadic_upper(constants["K0"])
    x_lo, x_hi, y_lo, y_hi = edge_nets(lo, hi)
    roots = x_lo.shape[0]
    root, path = np.arange(roots), np.zeros(roots, dtype=np.int64)
    levels, depth = [], 0
    while True:
        bx, by = value_boxes_1d(x_lo, x_hi, k0), value_boxes_1d(y_lo, y_hi, k0)
        ok = [ray_avoids(b, e) for b in zip(bx[0].tolist(), bx[1].tolist(), by[0].tolist(), by[1].tolist())]
        status = np.where(np.array(ok, dtype=bool), POS, SPLIT).astype(np.int8)
        split = status == SPLIT
        if split.any() and (depth >= max_depth or 2 * int(split.sum()) > max_nodes):
            status[split] = UNDECIDED
            split[:] = False
        levels.append((status, root, path))
        if not split.any():
            break
        x_lo, x_hi = refine_1d(x_lo[split], x_hi[split])
        y_lo, y_hi = refine_1d(y_lo[split], y_hi[split])
        count = int(split.sum())
        root = np.repeat(root[split], 2)
        path = np.repeat(path[split], 2) * 2 + np.tile(np.arange(2, dtype=np.int64), count)
        depth += 1
    return _collect(levels, roots, 2)


def _z0_balls(eig, prec):
    """Arb balls of z_0 = v_13 and omega z_0."""
    with ctx.workprec(prec):
        s, c = arb.sin_cos_pi_fmpq(fmpq(2, eig.field.M))
        z0 = acb_poly(eig.values[V13 - 1].poly)(acb(c, s))
        s, c = arb.sin_cos_pi_fmpq(fmpq(2, eig.N))
        return z0, acb(c, s) * z0


def approx_ray_direction(eig):
    """Integers (e_x, e_y) close to -(z_0/|z_0| + omega z_0/|z_0|) (a float guide; proven by
    :func:`cone_condition`)."""
    z0, z1 = _z0_balls(eig, 64)
    u0 = complex(float(z0.real.mid()), float(z0.imag.mid()))
    u1 = complex(float(z1.real.mid()), float(z1.imag.mid()))
    d = -(u0 / abs(u0) + u1 / abs(u1))
    scale = 1024 / max(abs(d.real), abs(d.imag))
    ex, ey = round(d.real * scale), round(d.imag * scale)
    g = gcd(ex, ey) or 1
    return ex // g, ey // g


def cone_condition(eig, e, precs=(128, 256, 512, 1024, 2048, 4096, 8192)):
    """(C): cross(z_0, e) < 0 or cross(e, omega z_0) < 0, proven with Arb balls; False if not proven at the
    precision cap (the checker's rule, :func:`certify.check.replay_jacobian.cone_condition`)."""
    ex, ey = e
    for prec in precs:
        z0, z1 = _z0_balls(eig, prec)
        with ctx.workprec(prec):
            first = z0.real * ey - z0.imag * ex          # cross(z_0, e)
            second = z1.imag * ex - z1.real * ey         # cross(e, omega z_0)
            if first < 0 or second < 0:
                return True
    return False


# ------------------------------------------------------------------ the claim

def _patch_label(p):
    a, b = PATCHES[p]
    return f"patch ({a},{b})"


def _record(patches, edges, e, cone, constants, P, max_depth):
    """The JSON data of the claim (content["jacobian"])."""
    return {
        "method": "docs/derivative-enclosure.md",
        "constants": {"L": constants["L"], "sigma_L": str(constants["sigma_L"]), "K0": str(constants["K0"]),
                      "K1": str(constants["K1"])},
        "P": P, "max_depth_option": max_depth, "child_order": list(CHILD_ORDER),
        "symbols": dict(SYMBOLS),
        "orientation": "det(f_x, f_y), x = grid x = net column, y = grid y = net row; coordinates Re, Im",
        "patches": [{"patch": list(PATCHES[p]), "tree": patches.trees[p], "depth": patches.depth[p],
                     "leaves": patches.leaves[p], "negative": patches.negative[p],
                     "undecided": patches.undecided[p]} for p in range(len(PATCHES))],
        "winding": {"ray": list(e), "cone": cone,
                    "edges": [{"patch": list(patch), "edge": edge, "tree": edges.trees[q], "depth": edges.depth[q],
                               "leaves": edges.leaves[q], "undecided": edges.undecided[q]}
                              for q, (patch, edge) in enumerate(EDGES)],
                    "winding_number": 1 if cone and not any(edges.undecided) else None},
    }


def _values(patches, edges, winding, constants, P):
    return {"max_depth": max(patches.depth), "leaves": sum(patches.leaves), "negative_leaves": sum(patches.negative),
            "undecided_leaves": sum(patches.undecided), "edge_max_depth": max(edges.depth),
            "edge_leaves": sum(edges.leaves), "winding_number": 1 if winding else "not proven",
            "P": P, "L": constants["L"], "K0": constants["K0"], "K1": constants["K1"]}


def _reason(result, patches, edges, cone, e, max_depth, max_nodes):
    leaves, depth = sum(patches.leaves), max(patches.depth)
    if result is True:
        return (f"det(f_x, f_y) > 0 on every leaf of the 12 patches (maximal depth {depth}, {leaves} leaves); "
                f"the boundary image avoids the ray {tuple(e)} and (C) holds: winding number 1; the characteristic "
                f"map is regular and injective (docs/derivative-enclosure.md, Theorem 2)")
    winding = ("winding number 1" if cone and not any(edges.undecided)
               else "winding number 1 not proven")
    if result is False:
        p = next(q for q in range(len(PATCHES)) if patches.negative[q])
        d, path = patches.first_negative[p]
        sign = (f"; det > 0 on {patches.positive_leaves} other sub-patches: the Jacobian changes sign"
                if patches.positive_leaves else "; the search stopped there, before any sub-patch with det > 0 "
                                                "was found")
        return (f"det(f_x, f_y) < 0 on {_patch_label(p)}, sub-patch '{path}' (depth {d}){sign}; {winding}: "
                f"the characteristic map is not regular and injective (docs/derivative-enclosure.md, Theorem 3)")
    if any(patches.undecided):
        p = next(q for q in range(len(PATCHES)) if patches.undecided[q])
        d, path = patches.first_undecided[p]
        limit = (f"the node budget ({max_nodes} sub-patches per level) at depth {patches.budget_depth}"
                 if patches.budget_depth is not None else f"max_depth {max_depth}")
        return f"the sign of det(f_x, f_y) is not decided within {limit}: {_patch_label(p)}, sub-patch '{path}'"
    if any(edges.undecided):
        q = next(q for q in range(len(EDGES)) if edges.undecided[q])
        (a, b), edge = EDGES[q]
        return (f"det(f_x, f_y) > 0 on every leaf, but the image of the boundary edge {edge} of patch ({a},{b}) is "
                f"not proven to avoid the ray {tuple(e)} within max_depth {max_depth}: {winding}")
    return f"det(f_x, f_y) > 0 on every leaf, but the cone condition (C) for the ray {tuple(e)} is not proven"


def skipped_jacobian(reason, max_depth=10):
    """The claim when the spectrum already rules C1 out (or there is no eigenvector): "not proven"."""
    claim = Claim("jacobian", CHECKS_TEXT, "not computed", "not proven", {}, reason)
    return claim, {"skipped": reason, "max_depth_option": max_depth}


def check_jacobian(weights, eig, max_depth=10, P=P_DEFAULT, max_nodes=DEFAULT_MAX_NODES, L=L_DEFAULT):
    """The claim 'jacobian' for the characteristic map of eig (= certify.charmap.subdominant_eigenvector
    of block 1 of weights): (Claim, JSON data for content["jacobian"]).  See the module docstring."""
    if not eig.ok:
        return skipped_jacobian(f"no characteristic mesh: {eig.claim.reason}", max_depth)
    if eig.N != weights.N:
        raise ValueError("the eigenvector is not of this valence")
    constants = enclosure_constants(L)
    e = approx_ray_direction(eig)
    while True:                          # a coarser grid if the magnitudes need it (as check_regularity)
        try:
            lo, hi = initial_nets(eig, P)
            patches = run_patch_trees(lo, hi, constants, max_depth, max_nodes)
            edges = run_edge_trees(lo, hi, constants, e, max_depth, max_nodes)
            break
        except OverflowError:
            if P <= 20:
                raise
            P -= 8
    cone = cone_condition(eig, e)
    winding = cone and not any(edges.undecided)
    result = jacobian_verdict(sum(patches.negative), sum(patches.undecided), sum(edges.undecided), cone)
    method = (f"interval enclosures of f_x, f_y from the 6x6 nets (Theorem 1: L = {L}, K0 = {constants['K0']}, "
              f"K1 = {constants['K1']}, exact); fixed-point integer intervals (units 2^-{P}, directed rounding) "
              f"on the exact eigenvector; adaptive 4-point subdivision to depth {max_depth}; winding number by "
              f"a ray that the boundary image avoids")
    claim = Claim("jacobian", CHECKS_TEXT, method, result, _values(patches, edges, winding, constants, P),
                  _reason(result, patches, edges, cone, e, max_depth, max_nodes))
    return claim, _record(patches, edges, e, cone, constants, P, max_depth)
