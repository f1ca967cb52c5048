"""Direct tests of the checker's interval primitives (certify.check.intervals) against exact arithmetic.

Oracles: exact Fractions for Box arithmetic and square roots; for cos / sin of 2 pi k / M an mpmath
``iv`` enclosure at a much higher precision (a far tighter interval that must lie inside the checker's),
exact identities (zeta^M = 1) and known values (cos(pi/3) = 1/2, sqrt(3)/2 via squares, ...); for
``enclose`` exact elements of certify.model.field with known values.
"""

import os
from fractions import Fraction
from math import ceil, floor, gcd, isqrt

import pytest
from hypothesis import HealthCheck, given, settings, strategies as st
from mpmath import iv

from certify.check import intervals as I
from certify.check.intervals import (PRECISIONS, Box, enclose, enclose_grid, real_interval, sqrt_lower,
                                     sqrt_upper, zeta_box)
from certify.model.field import field

SCALE = int(os.environ.get("CHECK_PRIMITIVES_SCALE", "1"))       # more examples for a stress run


def examples(n):
    return settings(max_examples=n * SCALE, deadline=None, database=None,
                    suppress_health_check=[HealthCheck.too_slow])   # a shared, loaded machine


FAST = examples(60)

# ------------------------------------------------------------------------------------------ oracles


def _raw(t):
    """An mpmath raw number (sign, man, exp, bc) as an exact Fraction (finite only)."""
    sign, man, exp, _ = t
    return (-1) ** sign * Fraction(man) * (Fraction(2) ** exp)


def _iv_pair(v):
    lo, hi = v._mpi_
    return _raw(lo), _raw(hi)


def tight(x, prec):
    """Re and Im of the exact cyclotomic number x as intervals ((lo, hi), (lo, hi)), from mpmath iv at
    prec bits, computed here independently of the checker: x = (n_0 + sum_k n_k zeta^k) / D with
    integers n_k; the rational part n_0 / D is kept exact."""
    coeffs = x.coefficients()
    D = 1
    for c in coeffs:
        D = D * c.denominator // gcd(D, c.denominator)
    nums = [int(c * D) for c in coeffs]
    old = iv.prec
    iv.prec = prec
    try:
        M = x.field.M
        re, im = iv.mpf(0), iv.mpf(0)
        for k, n in enumerate(nums):
            if n and k:
                angle = 2 * iv.pi * k / M
                re, im = re + n * iv.cos(angle), im + n * iv.sin(angle)
        (a, b), (c, d) = _iv_pair(re), _iv_pair(im)
    finally:
        iv.prec = old
    n0 = nums[0] if nums else 0
    return ((n0 + a) / D, (n0 + b) / D), (c / D, d / D)


def inside(inner, outer):
    return outer[0] <= inner[0] and inner[1] <= outer[1]


def box_contains_tight(box, x, prec):
    """The box contains the exact value of x: a far tighter rigorous enclosure lies inside it."""
    for extra in (4, 8, 16):
        t_re, t_im = tight(x, extra * prec + 64)
        if inside(t_re, box.re) and inside(t_im, box.im):
            return True
    return False


def in_box(box, re, im=Fraction(0)):
    return box.re[0] <= re <= box.re[1] and box.im[0] <= im <= box.im[1]


fractions = st.fractions(min_value=-10 ** 4, max_value=10 ** 4, max_denominator=1000)
nonneg_fractions = st.fractions(min_value=0, max_value=10 ** 12, max_denominator=10 ** 12)


@st.composite
def intervals(draw):
    a, b = draw(fractions), draw(fractions)
    return (min(a, b), max(a, b))


@st.composite
def boxes_with_point(draw):
    """(Box, a point re + i im inside it): the point is a rational convex combination of the endpoints."""
    re, im = draw(intervals()), draw(intervals())
    s = draw(st.fractions(min_value=0, max_value=1, max_denominator=1000))
    t = draw(st.fractions(min_value=0, max_value=1, max_denominator=1000))
    return Box(re, im), re[0] + s * (re[1] - re[0]), im[0] + t * (im[1] - im[0])


def corners(box):
    return [(x, y) for x in box.re for y in box.im]


# ------------------------------------------------------------------------------------------ Box


def test_box_point_and_default_imaginary_part():
    b = Box.point(Fraction(3, 4), -2)
    assert b.re == (Fraction(3, 4), Fraction(3, 4)) and b.im == (-2, -2)
    assert all(isinstance(t, Fraction) for t in b.re + b.im)
    c = Box((Fraction(1), Fraction(2)))
    assert c.im == (0, 0)
    assert Box.point(5).im == (0, 0) and Box.point(5).re == (5, 5)


@FAST
@given(boxes_with_point(), boxes_with_point())
def test_box_add_sub_mul_contain_the_exact_results(p, q):
    (A, x, y), (B, u, v) = p, q
    s, d, m = A + B, A - B, A * B
    assert in_box(s, x + u, y + v)
    assert in_box(d, x - u, y - v)
    assert in_box(m, x * u - y * v, x * v + y * u)


@FAST
@given(intervals(), intervals(), intervals(), intervals())
def test_box_add_sub_mul_are_the_exact_hulls(r1, i1, r2, i2):
    """Each coordinate of +, -, * is the exact range over the two boxes (its endpoints are attained at
    corners: Re(zw) = xu - yv and Im(zw) = xv + yu pair independent variables)."""
    A, B = Box(r1, i1), Box(r2, i2)
    pairs = [(p, q) for p in corners(A) for q in corners(B)]
    for box, f in ((A + B, lambda p, q: (p[0] + q[0], p[1] + q[1])),
                   (A - B, lambda p, q: (p[0] - q[0], p[1] - q[1])),
                   (A * B, lambda p, q: (p[0] * q[0] - p[1] * q[1], p[0] * q[1] + p[1] * q[0]))):
        values = [f(p, q) for p, q in pairs]
        assert box.re == (min(v[0] for v in values), max(v[0] for v in values))
        assert box.im == (min(v[1] for v in values), max(v[1] for v in values))


def test_box_mul_known_values():
    i = Box.point(0, 1)
    assert (i * i).re == (-1, -1) and (i * i).im == (0, 0)
    m = Box((Fraction(1), Fraction(2)), (Fraction(-1), Fraction(3))) * Box((Fraction(-2), Fraction(1)),
                                                                          (Fraction(0), Fraction(1)))
    # Re = xu - yv, x in [1,2], u in [-2,1], y in [-1,3], v in [0,1]: xu in [-4, 2], yv in [-1, 3]
    assert m.re == (-7, 3)
    # Im = xv + yu: xv in [0, 2], yu in [-6, 3]
    assert m.im == (-6, 5)


@FAST
@given(boxes_with_point(), fractions)
def test_box_scale(p, q):
    A, x, y = p
    s = A.scale(q)
    assert in_box(s, q * x, q * y)
    assert s.re == (min(q * A.re[0], q * A.re[1]), max(q * A.re[0], q * A.re[1]))
    assert s.im == (min(q * A.im[0], q * A.im[1]), max(q * A.im[0], q * A.im[1]))
    assert A.scale(int(q.numerator)).re[0] <= A.scale(int(q.numerator)).re[1]


@FAST
@given(intervals(), intervals())
def test_box_abs_upper_and_lower_bound_the_modulus_tightly(re, im):
    A = Box(re, im)
    up, low = A.abs_upper(), A.abs_lower()
    max2 = max(x * x + y * y for x, y in corners(A))                   # |z|^2 is convex: max at a corner
    dx = 0 if re[0] <= 0 <= re[1] else min(abs(re[0]), abs(re[1]))
    dy = 0 if im[0] <= 0 <= im[1] else min(abs(im[0]), abs(im[1]))
    min2 = dx * dx + dy * dy                                            # distance of the box to 0, squared
    ulp = Fraction(1, 2 ** 64)
    assert up * up > max2 or up == max2 == 0
    assert up == 0 or (up - ulp) ** 2 <= max2
    assert low * low <= min2 and (low + ulp) ** 2 > min2
    assert low <= up


def test_box_abs_known_values():
    assert Box.point(3, 4).abs_lower() == 5 - Fraction(0) and Box.point(3, 4).abs_upper() == 5 + Fraction(1, 2 ** 64)
    straddle = Box((Fraction(-1), Fraction(2)), (Fraction(3), Fraction(4)))
    assert straddle.abs_lower() == 3                                  # nearest point 3i
    assert Box((Fraction(-1), Fraction(1)), (Fraction(-1), Fraction(1))).abs_lower() == 0
    assert Box.point(0).abs_upper() == 0


# ------------------------------------------------------------------------------------------ square roots


@FAST
@given(nonneg_fractions, st.sampled_from([1, 8, 32, 64, 100]))
def test_sqrt_bounds_are_adjacent_grid_points_around_the_root(q, bits):
    up, low = sqrt_upper(q, bits), sqrt_lower(q, bits)
    if q == 0:
        assert up == low == 0
        return
    unit = Fraction(1, 2 ** bits)
    assert low * low <= q < up * up                                   # strict above: r^2 > q 4^bits
    assert (low + unit) ** 2 > q
    assert up - low == unit
    assert (low / unit).denominator == 1 and (up / unit).denominator == 1


def test_sqrt_known_values():
    assert sqrt_lower(4) == 2 and sqrt_upper(4) == 2 + Fraction(1, 2 ** 64)
    assert sqrt_lower(Fraction(9, 16)) == Fraction(3, 4)
    assert sqrt_lower(2, 10) == Fraction(isqrt(2 * 4 ** 10), 2 ** 10) == Fraction(1448, 1024)
    assert sqrt_upper(2, 10) == Fraction(1449, 1024)
    assert sqrt_upper(0) == 0 and sqrt_lower(0) == 0 and isinstance(sqrt_upper(0), Fraction)
    # the default is 64 bits
    assert sqrt_upper(2) == sqrt_upper(2, 64) and sqrt_lower(2) == sqrt_lower(2, 64)
    assert sqrt_upper(2) - sqrt_lower(2) == Fraction(1, 2 ** 64)
    # tiny q: the error is absolute (2^-bits), not relative (docstring of sqrt_upper says 'relative')
    assert sqrt_lower(Fraction(1, 10 ** 40)) == 0 and sqrt_upper(Fraction(1, 10 ** 40)) == Fraction(1, 2 ** 64)


# ------------------------------------------------------------------------------------------ zeta_box


@examples(40)
@given(st.integers(1, 60), st.integers(-130, 130), st.sampled_from([64, 128, 256]))
def test_zeta_box_contains_a_far_tighter_enclosure(M, k, prec):
    box = zeta_box(k, M, prec)
    old = iv.prec
    iv.prec = 4 * prec
    try:
        angle = 2 * iv.pi * k / M
        t_re, t_im = _iv_pair(iv.cos(angle)), _iv_pair(iv.sin(angle))
    finally:
        iv.prec = old
    assert inside(t_re, box.re) and inside(t_im, box.im)
    w = (16 + 64 * Fraction(abs(k), M)) / 2 ** prec                # the angle's own width grows with |k|/M
    assert box.re[1] - box.re[0] <= w and box.im[1] - box.im[0] <= w
    assert iv.prec == old                                             # the precision is restored


def test_zeta_box_known_values():
    one = zeta_box(0, 7, 64)
    assert one.re == (1, 1) and one.im == (0, 0)
    i = zeta_box(1, 4, 64)
    assert i.re[0] <= 0 <= i.re[1] and i.im[0] <= 1 <= i.im[1] and i.im[0] > Fraction(1, 2)
    z6 = zeta_box(1, 6, 128)                                          # cos(pi/3) = 1/2, sin = sqrt(3)/2
    assert z6.re[0] <= Fraction(1, 2) <= z6.re[1]
    assert 0 < z6.im[0] and z6.im[0] ** 2 <= Fraction(3, 4) <= z6.im[1] ** 2
    z8 = zeta_box(3, 8, 128)                                          # (-1 + i) / sqrt 2
    assert z8.re[1] < 0 and z8.re[1] ** 2 <= Fraction(1, 2) <= z8.re[0] ** 2
    assert z8.im[0] > 0 and z8.im[0] ** 2 <= Fraction(1, 2) <= z8.im[1] ** 2
    m1 = zeta_box(5, 10, 64)
    assert m1.re[0] <= -1 <= m1.re[1] and m1.im[0] <= 0 <= m1.im[1]
    conj = zeta_box(-1, 6, 128)
    assert conj.im[1] < 0 and conj.im[1] ** 2 <= Fraction(3, 4) <= conj.im[0] ** 2
    for k in (1, 13, -11, 25):                                        # cos(2 pi k / 12) = sqrt(3)/2
        b = zeta_box(k, 12, 64)
        assert 0 < b.re[0] and b.re[0] ** 2 <= Fraction(3, 4) <= b.re[1] ** 2
        assert b.im[0] <= Fraction(1, 2) <= b.im[1]


@pytest.mark.parametrize("M", [3, 5, 6, 7, 12])
def test_zeta_box_to_the_power_M_contains_one(M):
    for k in range(M):
        z = zeta_box(k, M, 128)
        acc = Box.point(1)
        for _ in range(M):
            acc = acc * z
        assert in_box(acc, 1, 0)
        assert acc.re[1] - acc.re[0] < Fraction(1, 2 ** 100)


def test_zeta_box_sharpens_with_precision():
    widths = [zeta_box(1, 7, p).re[1] - zeta_box(1, 7, p).re[0] for p in (64, 128, 256)]
    assert widths[0] > widths[1] > widths[2] > 0 and widths[2] < Fraction(1, 2 ** 250)


def test_iv_endpoint_conversion_rejects_infinity():
    with pytest.raises(ArithmeticError):
        I._iv_bounds(iv.mpf([0, iv.inf]))
    assert I._iv_bounds(iv.mpf(0)) == (0, 0)
    assert I._iv_bounds(iv.mpf([-3, 0.5])) == (-3, Fraction(1, 2))


def test_iv_precision_is_restored_after_an_error():
    old = iv.prec
    with pytest.raises(KeyError):
        with I._iv_precision(old + 17):
            assert iv.prec == old + 17
            raise KeyError
    assert iv.prec == old


# ------------------------------------------------------------------------------------------ enclose


def _element(F, coeffs):
    return F.element([Fraction(c) for c in coeffs])


@FAST
@given(st.fractions(min_value=-10 ** 9, max_value=10 ** 9, max_denominator=10 ** 9),
       st.sampled_from([1, 4, 5, 12]), st.sampled_from([64, 128, 300]))
def test_enclose_of_a_rational_is_the_exact_point(q, M, prec):
    box = enclose(field(M)(q), prec)
    assert box.re == (q, q) and box.im == (0, 0)


@examples(50)
@given(st.sampled_from([3, 5, 7, 8, 12, 20, 24]),
       st.lists(st.fractions(min_value=-1000, max_value=1000, max_denominator=1000), min_size=1, max_size=12),
       st.sampled_from([64, 128, 256]))
def test_enclose_contains_the_exact_value_and_is_tight(M, coeffs, prec):
    F = field(M)
    x = _element(F, coeffs[:F.degree])
    box = enclose(x, prec)
    assert box_contains_tight(box, x, prec)
    nums, D = x.integer_coefficients()
    w = Fraction(64 * sum(abs(n) for n in nums), D << prec)          # some grid units per coefficient
    assert box.re[1] - box.re[0] <= w and box.im[1] - box.im[0] <= w


def test_enclose_known_values():
    F8 = field(8)
    s2 = F8.zeta(1) + F8.zeta(-1)                                     # sqrt 2
    b = enclose(s2, 128)
    assert 0 < b.re[0] and b.re[0] ** 2 < 2 < b.re[1] ** 2 and b.im[0] <= 0 <= b.im[1]
    assert b.re[1] - b.re[0] < Fraction(1, 2 ** 120)
    F12 = field(12)
    s3 = F12.sqrt_rational(3)
    b = enclose(s3 / 2 + F12.zeta(3) / 2, 128)                        # sqrt(3)/2 + i/2 = zeta_12
    assert b.re[0] ** 2 < Fraction(3, 4) < b.re[1] ** 2 and in_box(b, b.re[0], Fraction(1, 2))
    F5 = field(5)
    c = F5.cos_turns(Fraction(1, 5))                                  # (sqrt 5 - 1) / 4
    b = enclose(c, 128)
    assert (4 * b.re[0] + 1) ** 2 < 5 < (4 * b.re[1] + 1) ** 2 and b.im[0] <= 0 <= b.im[1]
    b = enclose(-F12.zeta(3), 64)                                     # -i
    assert b.re[0] <= 0 <= b.re[1] and b.im[0] <= -1 <= b.im[1] and b.im[1] < 0
    b = enclose(F12.zero, 64)
    assert b.re == (0, 0) and b.im == (0, 0)


@pytest.mark.parametrize("M,j", [(5, 2), (7, 3), (12, 5), (8, 3)])
def test_enclose_powers_of_a_scaled_root_of_unity(M, j):
    """x = q zeta^j: the box power box^M contains q^M exactly (zeta^M = 1)."""
    F, q = field(M), Fraction(-3, 7)
    box = enclose(F(q) * F.zeta(j), 256)
    acc = Box.point(1)
    for _ in range(M):
        acc = acc * box
    assert in_box(acc, q ** M, 0)


def test_enclose_sums_signed_coefficients_outward():
    """A negative coefficient uses the other end of the zeta enclosure (n b, n a for n < 0)."""
    F = field(7)
    for x in (F.zeta(1) * (-5), F.zeta(2) * 3 - F.zeta(1) * 4, -F.zeta(3) + F.zeta(4) * Fraction(-2, 3)):
        assert box_contains_tight(enclose(x, 64), x, 64)


@pytest.mark.parametrize("M", [3, 5, 7, 12, 16])
@pytest.mark.parametrize("prec", [64, 128])
def test_enclose_of_a_root_of_unity_rounds_zeta_box_outward(M, prec):
    """enclose(zeta^k) is zeta_box(k) rounded outward to the grid 2^-prec: it contains zeta_box and
    exceeds it by less than one grid unit at each end."""
    F, unit = field(M), Fraction(1, 2 ** prec)
    for k in range(F.degree):
        b, z = enclose(F.zeta(k), prec), zeta_box(k, M, prec)
        for outer, inner in ((b.re, z.re), (b.im, z.im)):
            assert outer[0] <= inner[0] < outer[0] + unit and outer[1] - unit < inner[1] <= outer[1]
            assert (outer[0] / unit).denominator == 1 and (outer[1] / unit).denominator == 1


# ------------------------------------------------------------------------------------------ enclose_grid


@examples(40)
@given(st.sampled_from([4, 5, 8, 12]),
       st.lists(st.fractions(min_value=-100, max_value=100, max_denominator=100), min_size=1, max_size=8),
       st.sampled_from([10, 40, 64, 100]))
def test_enclose_grid_contains_the_value_on_its_grid(M, coeffs, P):
    F = field(M)
    x = _element(F, coeffs[:F.degree])
    rl, rh, il, ih = enclose_grid(x, P)
    assert all(isinstance(t, int) for t in (rl, rh, il, ih))
    s = Fraction(1, 1 << P)
    assert box_contains_tight(Box((rl * s, rh * s), (il * s, ih * s)), x, P)
    box, scale = enclose(x, P + 8), 1 << P                            # enclose at P + 8 bits, rounded outward
    assert (rl, rh, il, ih) == (floor(box.re[0] * scale), ceil(box.re[1] * scale),
                                floor(box.im[0] * scale), ceil(box.im[1] * scale))
    nums, D = x.integer_coefficients()
    slack = 3 + ceil(Fraction(8 * sum(abs(n) for n in nums), D << 8))   # outward rounding at both ends: +1 found by hypothesis (width only; containment is asserted above)
    assert rh - rl <= slack and ih - il <= slack


@FAST
@given(st.fractions(min_value=-10 ** 6, max_value=10 ** 6, max_denominator=10 ** 6), st.integers(0, 80))
def test_enclose_grid_of_a_rational_is_floor_and_ceiling(q, P):
    assert enclose_grid(field(5)(q), P) == (floor(q * 2 ** P), ceil(q * 2 ** P), 0, 0)


def test_enclose_grid_known_value():
    s2 = field(8).zeta(1) + field(8).zeta(-1)
    rl, rh, il, ih = enclose_grid(s2, 10)
    assert (rl, rh) == (1448, 1449) and il <= 0 <= ih and ih - il <= 2


# ------------------------------------------------------------------------------------------ real_interval


def _sqrt2_convergents():
    p, q = 1, 1
    while True:
        yield p, q
        p, q = p + 2 * q, p + q


def _close_convergent(bits):
    """p/q with 0 < |sqrt 2 - p/q| < 2^-bits."""
    for p, q in _sqrt2_convergents():
        if 2 * q * q > 2 ** bits:              # |sqrt2 - p/q| < 1/(2 q^2)
            return p, q


def test_real_interval_known_values():
    F = field(8)
    s2 = F.zeta(1) + F.zeta(-1)
    lo, hi = real_interval(s2)
    assert 0 < lo and lo * lo < 2 < hi * hi and hi - lo < Fraction(1, 2 ** 60)
    assert hi - lo > Fraction(1, 2 ** 70)                              # the first precision (64 bits) that decides
    lo, hi = real_interval(-s2)
    assert hi < 0 and hi * hi < 2 < lo * lo
    assert Fraction(1, 2 ** 70) < hi - lo < Fraction(1, 2 ** 60)       # negative: it stops at 64 bits too
    lo, hi = real_interval(F(Fraction(-5, 3)))
    assert lo == hi == Fraction(-5, 3)


@pytest.mark.parametrize("bits", [80, 200, 600, 1500])
def test_real_interval_raises_the_precision_until_the_sign_is_clear(bits):
    F = field(8)
    s2 = F.zeta(1) + F.zeta(-1)
    p, q = _close_convergent(bits)
    x = s2 - F(Fraction(p, q))                                        # 0 < |x| < 2^-bits
    above = p * p > 2 * q * q                                          # p/q > sqrt 2: x < 0
    lo, hi = real_interval(x)
    assert (hi < 0) if above else (lo > 0)
    # exact containment: x + p/q = sqrt 2 lies in [lo + p/q, hi + p/q] (squares, both ends positive)
    assert (lo + Fraction(p, q)) ** 2 <= 2 <= (hi + Fraction(p, q)) ** 2
    assert hi - lo < Fraction(1, 2 ** (bits - 10))


def test_real_interval_returns_the_last_interval_at_the_cap():
    F = field(8)
    s2 = F.zeta(1) + F.zeta(-1)
    p, q = _close_convergent(PRECISIONS[-1] + 100)
    x = s2 - F(Fraction(p, q))
    lo, hi = real_interval(x)
    assert lo <= 0 <= hi                                              # undecided at 2048 bits
    assert (lo + Fraction(p, q)) ** 2 <= 2 <= (hi + Fraction(p, q)) ** 2
    nums, D = x.integer_coefficients()                                # the last (finest) enclosure
    assert hi - lo <= Fraction(3 * sum(abs(n) for n in nums), D << PRECISIONS[-1])
    assert real_interval(F.zero) == (0, 0)


def test_precisions_rise():
    assert list(PRECISIONS) == sorted(set(PRECISIONS)) and PRECISIONS[0] >= 64 and PRECISIONS[-1] >= 2048
