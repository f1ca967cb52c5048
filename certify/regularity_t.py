"""Condition 5.a on nets that are polynomials in tau in [0, 1] (issue 11, nu = +-1 directions; the producer's
side, numpy int64, independent of certify.check.poly_nets; used by certify.family for families whose block 1
moves).

Nets are int64 arrays (count, K, 6, 6) of coefficient boxes, z(tau) = sum_k z_k tau^k.  Every quantity of
Condition 5.a is a linear form of the net; its per-coefficient interval bounds are those of
:func:`certify.regularity._quantities`, and over tau in [0, 1] a form lies in
[L_lo(0) + sum_{k>=1} min(0, L_lo(k)), L_hi(0) + sum_{k>=1} max(0, L_hi(k))].  The inequalities are then
those of :func:`certify.regularity.inequalities_of`.
"""

import numpy as np

from .regularity import _check_magnitude, inequalities_of, refine

__all__ = ["poly_condition_5a", "poly_refine"]


def _over_tau(f_lo, f_hi):
    """Bounds over tau of forms with per-coefficient bounds, arrays (count, K, ...)."""
    return (f_lo[:, 0] + np.minimum(f_lo[:, 1:], 0).sum(axis=1),
            f_hi[:, 0] + np.maximum(f_hi[:, 1:], 0).sum(axis=1))


def _poly_quantities(lo, hi):
    s_lo, s_hi = _over_tau(2 * lo[..., 1:5] - hi[..., 0:4] - hi[..., 2:6], 2 * hi[..., 1:5] - lo[..., 0:4] - lo[..., 2:6])
    abs_hi = np.maximum(s_hi, -s_lo)
    abs_lo = np.maximum(np.maximum(s_lo, -s_hi), 0)
    d_lo, d_hi = _over_tau(lo[:, :, 1:, 2:4] - hi[:, :, :-1, 2:4], hi[:, :, 1:, 2:4] - lo[:, :, :-1, 2:4])
    return abs_lo.max(axis=2), abs_hi.max(axis=2), d_lo.max(axis=2), d_hi.max(axis=2), d_lo.min(axis=2), d_hi.min(axis=2)


def poly_condition_5a(lo, hi):
    """passes[b]: every inequality of Condition 5.a holds for every tau in [0, 1] and every net in the boxes."""
    lo = np.asarray(lo, dtype=np.int64)
    hi = np.asarray(hi, dtype=np.int64)
    _check_magnitude(lo, hi)
    return inequalities_of(*_poly_quantities(lo, hi)).all(axis=1)


def poly_refine(lo, hi):
    """The 4 children of each polynomial net: (4 count, K, 6, 6), children of net b at 4b..4b+3."""
    count, K = lo.shape[:2]
    c_lo, c_hi = refine(lo.reshape(count * K, 6, 6), hi.reshape(count * K, 6, 6))      # (4 count K, 6, 6)
    order = lambda x: x.reshape(count, K, 4, 6, 6).transpose(0, 2, 1, 3, 4).reshape(4 * count, K, 6, 6)  # noqa: E731
    return order(c_lo), order(c_hi)


# ------------------------------------------------------------------ nets of a t-interval and their quadtrees

def poly_initial_nets(coeffs, P=44, prec=160):
    """int64 (24, K, 6, 6) lo, hi on the grid 2^-P enclosing the exact coefficients ``coeffs`` (K per key:
    :func:`certify.model.charmap_t.tau_nets`, or the monomials of :func:`certify.model.charmap_t.box_nets`):
    Arb enclosures rounded outward (floor / ceiling).  The grid 2^-(44 - e) for coefficients of scale 0 is
    the grid 2^-44 for the same times 2^-e."""
    from .model.nets import CHECKS, layout
    from .regularity import _scaled_bounds
    table = {}
    for key, cs in coeffs.items():
        balls = [c.to_acb(prec) for c in cs]
        for coord in ("x", "y"):
            table[(key, coord)] = [(0, 0) if key[1] == 0 else _scaled_bounds(b.real if coord == "x" else b.imag, P)[0:4:3]
                                   for b in balls]                  # (floor of the lower end, ceiling of the upper)
    K = len(next(iter(coeffs.values())))
    lo = np.empty((len(CHECKS), K, 6, 6), dtype=np.int64)
    hi = np.empty((len(CHECKS), K, 6, 6), dtype=np.int64)
    for q, ((a, b), coord) in enumerate(CHECKS):
        for m, row in enumerate(layout(a, b)):
            for n, key in enumerate(row):
                for j, (x, y) in enumerate(table[(key, coord)]):
                    lo[q, j, m, n], hi[q, j, m, n] = x, y
    _check_magnitude(lo, hi)
    return lo, hi


def poly_tree(lo, hi, max_depth):
    """(closed, preorder tree of '0' / '1' / 'x', leaves) of one check's polynomial net (K, 6, 6): '0' a leaf
    where :func:`poly_condition_5a` holds, '1' refined, 'x' a leaf that fails at ``max_depth`` (the search
    stops there)."""
    out, leaves = [], 0

    def walk(l, h, depth):
        nonlocal leaves
        if poly_condition_5a(l[None], h[None])[0]:
            out.append("0")
            leaves += 1
            return True
        if depth == max_depth:
            out.append("x")
            leaves += 1
            return False
        out.append("1")
        c_lo, c_hi = poly_refine(l[None], h[None])
        return all(walk(c_lo[c], c_hi[c], depth + 1) for c in range(4))
    closed = walk(lo, hi, 0)
    return closed, "".join(out), leaves


def approx_scale_exponent(coeffs):
    """approx_: e >= 0 with every |coefficient| below 2^(e - 1), from float values (it chooses the positive
    factor 2^-e that keeps the int64 nets small; any e is sound, the checker replays with the recorded one)."""
    import math
    sizes = [abs(complex(float(a.real.mid()), float(a.imag.mid())))
             for cs in coeffs.values() for a in (c.to_acb(53) for c in cs)]
    biggest = max(sizes, default=0.0)
    return max(0, math.ceil(math.log2(biggest)) + 2) if biggest > 0 else 0


def charmap_trees(coeffs, max_depth):
    """(scale_exp, trees): the 24 closed quadtrees of Condition 5.a on the polynomial nets of the exact
    coefficients ``coeffs`` (at scale 0), or None for trees where one check does not close at ``max_depth``."""
    e = approx_scale_exponent(coeffs)
    lo, hi = poly_initial_nets(coeffs, P=44 - e)      # the grid 2^-44 for the coefficients times 2^-e
    trees = []
    for q in range(lo.shape[0]):
        closed, tree, _ = poly_tree(lo[q], hi[q], max_depth)
        if not closed:
            return e, None
        trees.append(tree)
    return e, trees


def charmap_pieces(P, N, lo_t, hi_t, max_depth=12, min_width=None):
    """Condition 5.a for every t of [lo_t, hi_t], piece by piece: bisection until every check's quadtree
    closes on a piece (or the piece is min_width wide).  Returns [(a, b, scale_exp, trees or None)] in order
    of t; trees (24 strings) where 5.a is proven on [a, b], None where it is not."""
    from fractions import Fraction
    from .model.charmap_t import tau_nets
    min_width = Fraction(1, 1 << 12) if min_width is None else Fraction(min_width)
    stack, out = [(Fraction(lo_t), Fraction(hi_t))], []
    while stack:
        a, b = stack.pop()
        e, trees = charmap_trees(tau_nets(P, N, a, b - a, 0), max_depth)
        if trees is not None or b - a <= min_width:
            out.append((a, b, e, trees))
        else:
            m = (a + b) / 2
            stack += [(m, b), (a, m)]
    return sorted(out, key=lambda p: p[0])


def box_trees(P, N, sub, max_depth):
    """(scale_exp, trees or None): :func:`charmap_trees` on the sub-box (t0, t1, u0, u1) of a two-parameter
    family whose block 1 moves (P of :func:`certify.model.charmap_t.box_half_eigenvector`)."""
    from .model.charmap_t import box_nets
    t0, t1, u0, u1 = sub
    return charmap_trees(box_nets(P, N, {"t": (t0, t1), "u": (u0, u1)}, 0)[1], max_depth)
