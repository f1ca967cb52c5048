"""Condition 5.a on nets that are polynomials in tau in [0, 1] (issue 11, nu = +-1 directions; the producer's
side, numpy int64, independent of certify.check.poly_nets).  WORK IN PROGRESS (branch wip/nu1-charmap).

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
