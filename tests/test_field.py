"""Exact cyclotomic arithmetic: known values, exact decisions, and ball containment."""

from fractions import Fraction

import mpmath
import pytest

from certify.model.field import field
from certify.model.numtheory import sqrt_conductor


def contains(ball, value):
    """The complex ball contains the mpmath value (checked with generous decimal margins)."""
    re, im = ball.real, ball.imag
    return (float(re.lower()) - 1e-30 <= float(mpmath.re(value)) <= float(re.upper()) + 1e-30
            and float(im.lower()) - 1e-30 <= float(mpmath.im(value)) <= float(im.upper()) + 1e-30)


@pytest.mark.parametrize("M", [1, 2, 3, 4, 5, 7, 8, 12, 20, 50, 84])
def test_roots_of_unity(M):
    F = field(M)
    z = F.zeta(1)
    assert z ** M == F.one
    for d in range(1, M):
        if M % d == 0:
            assert z ** d != F.one  # primitive
    assert z.conj() == F.zeta(-1) == z.inverse()


def test_cos_known_values():
    F = field(20)
    s5 = F.sqrt_rational(5)
    assert F.cos_turns(Fraction(1, 5)) == (s5 - 1) / 4          # cos(2 pi/5)
    assert F.cos_turns(Fraction(1, 4)) == F.zero
    assert F.cos_turns(Fraction(1, 2)) == F(-1)
    assert F.sin_turns(Fraction(1, 4)) == F.one
    assert F.cos_turns(Fraction(1, 5)).is_real()
    assert not F.zeta(1).is_real()
    i = F.zeta(5)                                                 # zeta_20^5 = i
    assert i.is_imaginary() and (i * s5).is_imaginary() and not i.is_real()
    assert not (F.one + i).is_imaginary() and not F.one.is_imaginary()


@pytest.mark.parametrize("q", [2, 3, 5, 6, 7, Fraction(3, 4), Fraction(8, 3), 12, 15, -3, Fraction(-1, 2)])
def test_sqrt_rational_is_principal_root(q):
    F = field(sqrt_conductor(q))
    r = F.sqrt_rational(q)
    assert r * r == F(q)
    with mpmath.workdps(40):
        assert contains(r.to_acb(128), mpmath.sqrt(mpmath.mpf(Fraction(q).numerator) / Fraction(q).denominator))


def test_inverse_and_division():
    F = field(15)
    x = F.element([1, Fraction(2, 3), 0, -5, 7])
    assert x * x.inverse() == F.one
    assert (x / x) == F.one
    with pytest.raises(ZeroDivisionError):
        F.zero.inverse()


def test_exact_sign_and_rationality():
    F = field(12)
    s3 = F.sqrt_rational(3)
    assert (s3 - Fraction(17320508, 10 ** 7)).sign() == 1
    assert (s3 - Fraction(17320509, 10 ** 7)).sign() == -1
    assert (s3 * s3 - 3).sign() == 0
    assert (s3 * s3).is_rational() and not s3.is_rational()
    with pytest.raises(ValueError):
        F.zeta(1).sign()


def test_to_acb_contains_value():
    F = field(7)
    x = F.element([Fraction(1, 3), 2, 0, Fraction(-1, 7)])
    with mpmath.workdps(50):
        w = mpmath.exp(2j * mpmath.pi / 7)
        value = mpmath.mpf(1) / 3 + 2 * w - w ** 3 / 7
        for prec in (30, 64, 200):
            assert contains(x.to_acb(prec), value)
    assert x.to_acb(200).real.rad() < 1e-55


def test_zeta_takes_an_int_exponent_only():
    """zeta_M^k for an int k (negative and beyond M reduced); a float, even an integral one, a Fraction or a bool
    is a TypeError naming its type (a float exponent once reached it through `F.M / N`: mutation run 10)."""
    F = field(12)
    assert F.zeta(-1) == F.zeta(11) and F.zeta(25) == F.zeta(1) and F.zeta(3) * F.zeta(3) == F.zeta(6)
    for k, name in ((6.0, "float"), (Fraction(6), "Fraction"), (True, "bool")):
        with pytest.raises(TypeError) as info:
            F.zeta(k)
        assert str(info.value) == f"zeta: the exponent must be an int, not {name}"
