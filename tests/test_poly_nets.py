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
