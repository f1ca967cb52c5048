"""Condition 5.a for nets that are polynomials in a parameter (issue 11, nu = +-1 directions;
README "When block 1 moves"; used by :func:`certify.check.replay_family._charmap`).

A net z(tau) = sum_k z_k tau^k, tau in [0, 1] (t = a + w tau on a t-interval [a, a + w]), is given by
integer boxes of its coefficient nets, lo[k][m][n] <= z_k[m][n] <= hi[k][m][n] (units 2^-Q).  A linear form L
of the net (a second difference along n, a first difference along m) has, per coefficient, the interval
[L_lo(k), L_hi(k)] of :func:`certify.check.replay_regularity.net_passes`, and over tau in [0, 1]

    L_lo(0) + sum_{k >= 1} min(0, L_lo(k))  <=  L(z(tau))  <=  L_hi(0) + sum_{k >= 1} max(0, L_hi(k))

(tau^k in [0, 1]).  With these bounds of c_m, Delta_m and delta_m the inequalities are those of net_passes;
so :func:`poly_net_passes` proves Condition 5.a (i)-(iii) for every tau in [0, 1] and every net of the boxes.
The 4-point refinement is linear, so a child's coefficient nets are the refined coefficient nets
(:func:`certify.check.replay_regularity.refine_children`, applied to each k).
"""

from .replay_regularity import bounds_pass, refine_children

__all__ = ["poly_net_passes", "poly_refine_children"]


def _over_tau(lows, highs):
    """(lower, upper) over tau in [0, 1] of a form with per-coefficient bounds lows[k] <= . <= highs[k]."""
    return lows[0] + sum(min(0, x) for x in lows[1:]), highs[0] + sum(max(0, x) for x in highs[1:])


def poly_net_passes(lo, hi):
    """Condition 5.a (i)-(iii) for every tau in [0, 1] and every net in the coefficient boxes (module
    docstring): the bounds of c_m, delta_m and Delta_m over tau, decided by
    :func:`certify.check.replay_regularity.bounds_pass`.  lo, hi: lists over k of 6x6 integer nets."""
    K = range(len(lo))
    c_hi = []
    for m in range(6):
        ends = [_over_tau([2 * lo[k][m][n] - hi[k][m][n - 1] - hi[k][m][n + 1] for k in K],
                          [2 * hi[k][m][n] - lo[k][m][n - 1] - lo[k][m][n + 1] for k in K]) for n in range(1, 5)]
        c_hi.append(max(max(s_hi, -s_lo) for s_lo, s_hi in ends))
    d = [[_over_tau([lo[k][m + 1][n] - hi[k][m][n] for k in K], [hi[k][m + 1][n] - lo[k][m][n] for k in K])
          for n in (2, 3)] for m in range(5)]
    return bounds_pass(c_hi, [min(x for x, _ in dm) for dm in d], [max(y for _, y in dm) for dm in d])


def poly_refine_children(lo, hi):
    """The four children (child order of certify.regularity.CHILD_ORDER), each (lo, hi) lists over k."""
    per_k = [refine_children(l, h) for l, h in zip(lo, hi)]
    return [([per_k[k][c][0] for k in range(len(lo))], [per_k[k][c][1] for k in range(len(lo))]) for c in range(4)]

