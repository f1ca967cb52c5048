"""Tests written to kill the mutants of certify/check/intervals.py and decode.py that survived mutmut 3.8.1
(run 5, commit 5f0445d, partial: docs/mutation-testing.md), with exact expected values."""

from fractions import Fraction

import mpmath
import pytest

from certify.check import intervals


@pytest.mark.parametrize("value", [mpmath.mpf(3) * 2 ** 70, mpmath.mpf(-5) * 2 ** 3, mpmath.mpf(7),
                                   mpmath.mpf(-3) / 2 ** 40, mpmath.mpf(0)])
def test_fraction_of_raw_binary_numbers(value):
    """An mpmath raw number (sign, man, exp, bc) is (-1)^sign man 2^exp exactly, for exp > 0, = 0 and < 0
    (kills intervals._fraction 3, 6; 7 and 8 differ only at exp = 0, where both branches give man: equivalent)."""
    raw = value._mpf_
    expected = Fraction(int(value)) if value == int(value) else Fraction(-3, 1 << 40)
    assert intervals._fraction(raw) == expected
    sign, man, exp, bc = raw
    assert intervals._fraction(raw) == (-1) ** sign * Fraction(man) * Fraction(2) ** exp


def test_fraction_refuses_infinities_and_nan():
    for value in (mpmath.inf, -mpmath.inf, mpmath.nan):
        with pytest.raises(ArithmeticError, match="infinite or NaN"):
            intervals._fraction(value._mpf_)
