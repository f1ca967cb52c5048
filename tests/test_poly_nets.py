"""WIP (branch wip/nu1-charmap): the polynomial-net leaf test of Condition 5.a."""

import random

from certify.check.poly_nets import poly_net_passes, poly_refine_children
from certify.check.replay_regularity import net_passes, refine_children


def _net(rng, scale=1 << 20):
    """A net growing along m (the direction Condition 5.a reads) with noise, so that some pass and some do
    not."""
    noise = rng.choice((scale // 64, scale // 16, scale // 4))
    base = [[m * scale + n * scale // 10 + rng.randint(-noise, noise) for n in range(6)] for m in range(6)]
    w = rng.randint(0, 4)
    return base, [[x + w for x in row] for row in base]


def test_a_constant_polynomial_is_the_ordinary_test():
    """With one coefficient (K = 1) the test and the refinement are those of net_passes and refine_children."""
    rng = random.Random(5)
    seen = set()
    for _ in range(400):
        lo, hi = _net(rng)
        seen.add(net_passes(lo, hi))
        assert poly_net_passes([lo], [hi]) == net_passes(lo, hi)
        assert poly_refine_children([lo], [hi]) == [([a], [b]) for a, b in refine_children(lo, hi)]
    assert seen == {True, False}


def test_a_higher_coefficient_only_weakens_the_bounds():
    """Adding a tau-coefficient that is 0 changes nothing; a nonzero one can only turn True into False
    (its contribution is bounded by min(0, .) below and max(0, .) above)."""
    rng = random.Random(6)
    zero = [[0] * 6 for _ in range(6)]
    for _ in range(200):
        lo, hi = _net(rng)
        assert poly_net_passes([lo, zero], [hi, zero]) == net_passes(lo, hi)
        bump = [[rng.randint(-1000, 1000) for _ in range(6)] for _ in range(6)]
        if poly_net_passes([lo, bump], [hi, bump]):
            assert net_passes(lo, hi)


def test_the_producers_polynomial_test_agrees_with_the_checkers():
    """certify.regularity_t (numpy, the producer's) and certify.check.poly_nets (pure Python, the checker's)
    decide the same on random polynomial nets (K = 3); their refinements (rows first or columns first, each
    with its own rounding) differ by at most one unit."""
    import numpy as np
    from certify.regularity_t import poly_condition_5a, poly_refine
    rng = random.Random(7)
    nets = []
    for _ in range(300):
        lo0, hi0 = _net(rng)
        extra = [[[rng.randint(-2 ** 14, 2 ** 14) for _ in range(6)] for _ in range(6)] for _ in range(2)]
        nets.append(([lo0] + extra, [hi0] + [[[x + rng.randint(0, 3) for x in row] for row in e] for e in extra]))
    lo = np.array([n[0] for n in nets], dtype=np.int64)
    hi = np.array([n[1] for n in nets], dtype=np.int64)
    mine = poly_condition_5a(lo, hi)
    theirs = [poly_net_passes(a, b) for a, b in nets]
    assert list(mine) == theirs and set(theirs) == {True, False}
    c_lo, c_hi = poly_refine(lo[:5], hi[:5])
    for b in range(5):
        for c, (x, y) in enumerate(poly_refine_children(*nets[b])):
            assert (abs(c_lo[4 * b + c] - np.array(x)) <= 1).all() and (abs(c_hi[4 * b + c] - np.array(y)) <= 1).all()


def test_bounds_over_tau():
    """lows[0] + sum of the negative parts of the other lower bounds; highs[0] + the positive parts."""
    from certify.check.poly_nets import _over_tau
    assert _over_tau([5, -3, 2], [7, 4, -1]) == (2, 11)
    assert _over_tau([5, 2], [7, -1]) == (5, 7)
    assert _over_tau([5], [7]) == (5, 7)


def test_bounds_pass_at_its_boundaries():
    """(i) strict: S = c_{m+1} + c_m < 4 delta_m; delta_m > 0 on its own; the ratio test a <= K b."""
    from certify.check.replay_regularity import bounds_pass
    assert bounds_pass([1] * 6, [1] * 5, [1] * 5)                 # S = 2 < 4, P = 2, Q = 6 <= K P
    assert not bounds_pass([2] * 6, [1] * 5, [1] * 5)             # S = 4, not < 4
    assert not bounds_pass([-10] * 6, [0] * 5, [0] * 5)           # S < 0 = 4 delta, but delta = 0
    assert bounds_pass([0] * 6, [1] * 5, [1] * 5)                 # P = Q = 4
    # Q_m = 4 high + S against K P_{m+1} = K (4 low): high/low = 5 passes (20 <= 23.3), 6 does not (24 > 23.3)
    assert bounds_pass([0] * 6, [1] * 5, [5] * 5) and not bounds_pass([0] * 6, [1] * 5, [6] * 5)
    assert not bounds_pass([2] * 6, [1] * 5, [-1] * 5)            # S = 4 delta: (i) fails though Q = 0 would pass
