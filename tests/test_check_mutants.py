"""Tests written to kill the mutants of certify/check/ that survived a mutmut 3.8.1 run (issue 8, item 8c).

Each test states the property it pins; the mutants it kills are named in the comment.  Surviving
mutants judged equivalent are listed in the report of 8c, not here.
"""

import pytest

from certify.check import decode as dc
from certify.check.errors import CheckFailure


def _message(fn, *args, **kwargs):
    with pytest.raises(CheckFailure) as info:
        fn(*args, **kwargs)
    return str(info.value)


@pytest.mark.parametrize("n", [2 ** 127, 2 ** 128 - 1, -(2 ** 128 - 1)])
def test_out_of_range_integer_up_to_128_bits_is_written_in_digits(n):
    """An integer of at most 128 bits is shown exactly in a rejection (kills _show: '<= 128' -> '< 128')."""
    assert abs(n).bit_length() <= 128
    msg = _message(dc.integer, n, "x", lo=0, hi=0)
    assert msg == f"x: {n} is outside 0..0"
    msg = _message(dc.dyadic, [-(2 ** 128 - 1), 0], "r", nonnegative=True)
    assert msg == f"r: negative radius {-(2 ** 128 - 1)} 2^0"


@pytest.mark.parametrize("n, bits", [(2 ** 128, 129), (-(2 ** 128), 129), (2 ** 4000, 4001)])
def test_out_of_range_integer_over_128_bits_is_written_by_its_size(n, bits):
    """An integer of more than 128 bits is shown by its bit length, so a message stays short
    (kills _show: '<= 128' -> '<= 129')."""
    msg = _message(dc.integer, n, "x", lo=0, hi=0)
    assert msg == f"x: an integer of {bits} bits is outside 0..0" and str(abs(n)) not in msg
    msg = _message(dc.dyadic, [-(2 ** 128), 3], "r", nonnegative=True)
    assert msg == "r: negative radius an integer of 129 bits 2^3"
