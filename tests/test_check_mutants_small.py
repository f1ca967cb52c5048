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


# ------------------------------------------------------------------ certify.check.decisions (run 5)

from certify.check import decisions as dc


def test_bounded_curvature_verdict_lambda_found_matters_only_off_one_half():
    """lambda exactly 1/2 decides the lambda part even if lambda_found is False; lambda not 1/2 and not found
    is undecided (kills bounded_curvature_verdict 27; 26 differs only for c1_spectrum False, which is
    disproven first: equivalent)."""
    ok = dict(eta_indices=[0, 2, 3], eta_multiplicity=6, below_quarter=[True, True])
    assert dc.bounded_curvature_verdict(5, True, True, False, **ok) is True
    assert dc.bounded_curvature_verdict(5, True, True, True, **ok) is True
    assert dc.bounded_curvature_verdict(5, True, False, False, **ok) == "inconclusive"
    assert dc.bounded_curvature_verdict(5, True, False, True, **ok) is False
    assert dc.bounded_curvature_verdict(5, False, True, True, **ok) is False


def _all_true(N, **changes):
    results = {name: True for name in set(dc.required_claims(N)) | {"regularity"}}
    results.update(changes)
    return results


def test_regularity_verdict_reasons_name_the_route_and_theorems():
    """The claim's reason names the route(s) that prove regularity and Peters-Reif's injectivity theorem
    (kills regularity_verdict 49-68; 4, 6, 15 pass None for N to functions whose names do not depend on N
    beyond Table 3's labels, which the Jacobian route does not use: equivalent)."""
    tail = "; injective with the Fourier indices 1, N-1 (Peters-Reif 2008, Thm 5.25)"
    both = dc.regularity_verdict(_all_true(5), 5)
    assert both[0] is True and both[1]["route"] == "both"
    assert both[2] == ("lambda = 1/2 with its eigenvector; regular by Condition 5.a (with Conditions 1-3 and "
                       "reflection symmetry, Remark 5.3) and the interval Jacobian" + tail)
    only_5a = dc.regularity_verdict(_all_true(5, jacobian="inconclusive"), 5)
    assert only_5a[2] == ("lambda = 1/2 with its eigenvector; regular by Condition 5.a (with Conditions 1-3 and "
                          "reflection symmetry, Remark 5.3)" + tail)
    only_j = dc.regularity_verdict(_all_true(5, symmetry=False), 5)
    assert only_j[2] == ("lambda = 1/2 with its eigenvector; regular by the interval Jacobian (det > 0 on every "
                         "patch, winding number 1)" + tail)
    none = dc.regularity_verdict(_all_true(3, jacobian=False, condition_5a="inconclusive"), 3)
    assert none[0] == "not proven" and none[1]["route"] == "none"
    assert none[2] == ("Condition 5.a route: Condition 5.a is not verified; direct route: the interval Jacobian "
                       "is not proven positive")


def test_summary_reason_for_regularity_lists_both_routes():
    """The first unproven gating claim with its reason; for regularity the reasons of condition_5a and
    jacobian follow, in that order (kills summary_reason 9-19)."""
    reasons = {"regularity": "R", "condition_5a": "A", "jacobian": "J", "convergence": "C"}
    results = _all_true(5, regularity="not proven")
    assert dc.summary_reason(results, reasons, 5) == "regularity: R [condition_5a: A] [jacobian: J]"
    results = _all_true(5, convergence=False, regularity="not proven")
    assert dc.summary_reason(results, reasons, 5) == "convergence: C"
    assert dc.summary_reason(_all_true(5), reasons, 5) == ""


# ------------------------------------------------------------------ certify.check.envelope (run 5)

import json as _json

from certify.check import envelope
from certify.check.errors import CheckFailure


def _envelope_failure(path):
    with pytest.raises(CheckFailure) as info:
        envelope.read_envelope(path)
    return str(info.value)


def test_read_envelope_reads_at_most_the_limit_from_an_endless_file(monkeypatch):
    """/dev/zero has size 0 for stat; the reader stops one byte past the limit (kills read_envelope 10, which
    reads without a bound and never returns; 12 reads one byte more: equivalent)."""
    monkeypatch.setattr(envelope, "MAX_FILE_BYTES", 1000)
    assert _envelope_failure("/dev/zero") == "file exceeds the limit of 1000 bytes"


def test_read_envelope_messages(tmp_path):
    """Each rejection of the envelope by its whole message (kills read_envelope 14, 24, 25, 34, 48, 55; 21
    names the same codec: equivalent)."""
    assert _envelope_failure(tmp_path / "missing.json") == "cannot read (No such file or directory)"
    p = tmp_path / "a.json"
    p.write_text("{")
    assert _envelope_failure(p) == ("not a JSON file (truncated or corrupted): Expecting property name enclosed in "
                                    "double quotes: line 1 column 2 (char 1)")
    p.write_text("[" + "7" * 5000 + "]")
    message = _envelope_failure(p)
    assert message.startswith("not a JSON file (truncated or corrupted): ")
    assert len(message) == len("not a JSON file (truncated or corrupted): ") + 120
    p.write_text(_json.dumps({"x": 1}))
    assert _envelope_failure(p) == "not a certify certificate (no 'certificate' object)"
    p.write_text(_json.dumps({"certificate": {"schema": "s" * 100}}))
    assert _envelope_failure(p) == f"unknown schema {'s' * 60!r} (expected {envelope.SCHEMA})"
    p.write_text(_json.dumps({"certificate": {"schema": envelope.SCHEMA}, "content_sha256": "0" * 64}))
    assert _envelope_failure(p) == "content_sha256 does not match the content (the file was edited or corrupted)"


# ------------------------------------------------------------------ certify.check.decode (run 5)

from certify.check import decode


def _decode_failure(fn, *args, **kw):
    with pytest.raises(CheckFailure) as info:
        fn(*args, **kw)
    return str(info.value)


def test_decode_messages_show_40_characters():
    """A rejected text is shown by its first 40 characters (kills ratio 18, 43, decimal 31, index_key 19,
    string 19)."""
    long = "x" * 50
    assert _decode_failure(decode.ratio, long, "w") == f"w: {'x' * 40!r} is not a rational 'p' or 'p/q'"
    zero = "1" * 45 + "/0"
    assert _decode_failure(decode.ratio, zero, "w") == f"w: {zero[:40]!r} has a zero denominator"
    neg = "-0." + "1" * 45
    assert _decode_failure(decode.decimal, neg, "w", nonnegative=True) == f"w: {neg[:40]} is negative"
    assert _decode_failure(decode.index_key, long, "w", 5) == f"w: {'x' * 40!r} is not an index written as 0, 1, 2, ..."
    assert _decode_failure(decode.string, long, "w", allowed=("a", "b")) == f"w: {'x' * 40!r} is not one of ['a', 'b']"


def test_decimal_of_exactly_max_digits():
    """A decimal of exactly MAX_DIGITS characters is read as a decimal (kills decimal 4; 8 splits at the
    only '.' the pattern allows: equivalent)."""
    n = decode.MAX_DIGITS - 2
    text = "0." + "1" * n                                  # 0.11...1 = (10^n - 1) / (9 10^n)
    assert decode.decimal(text, "w") == Fraction(10 ** n - 1, 9 * 10 ** n)


def test_integers_bounds_lengths_and_messages():
    """integers(): every entry an int within lo..hi (either bound may be absent), the list of the given length
    and at most max_len long, each rejection by name (kills integers 2, 3, 7, 8, 13, 14, 16; 11, 15, 18 only
    send more entries to integer(), which decides the same: equivalent)."""
    assert decode.integers([1, -7], "w") == [1, -7]
    assert decode.integers([1, 2], "w", lo=0) == [1, 2]
    assert decode.integers([1, 2], "w", hi=5) == [1, 2]
    assert _decode_failure(decode.integers, [-1], "w", 0, 5) == "w: -1 is outside 0..5"
    assert _decode_failure(decode.integers, [6], "w", 0, 5) == "w: 6 is outside 0..5"
    assert _decode_failure(decode.integers, [1, 2, 3], "w", length=2) == "w: 3 entries, 2 required"
    assert _decode_failure(decode.integers, [1, 2, 3], "w", max_len=2).startswith("w: ")
    assert _decode_failure(decode.integers, "12", "w").startswith("w: ")


# ------------------------------------------------------------------ certify.check.intervals (run 5)


def test_raw_check_message():
    """Kills _raw_check 8-11 (the message of an infinite or NaN endpoint)."""
    with pytest.raises(ArithmeticError, match=r"^interval endpoint is infinite or NaN$"):
        intervals._raw_check(mpmath.inf._mpf_)


def test_real_interval_stops_at_the_first_precision_that_excludes_zero():
    """x = sqrt 2 - q with a rational q within 2^-80 of sqrt 2: the 64-bit enclosure contains 0, the
    128-bit one does not, and real_interval returns that one, not a later one (kills real_interval 9), with
    enclose at its default precision 128 (kills enclose 1).  real_interval 8 and 10 differ only when an
    enclosure ends exactly at 0: not analysed (run 5 is partial)."""
    from math import isqrt
    from certify.model.field import field
    F8 = field(8)
    q = Fraction(isqrt(2 << 160), 1 << 80)
    for s in (1, -1):
        x = ((F8.zeta(1) + F8.zeta(-1)) - q) * s
        lo64, hi64 = intervals.enclose(x, 64).re
        assert lo64 < 0 < hi64
        assert intervals.real_interval(x) == intervals.enclose(x, 128).re
        lo, hi = intervals.real_interval(x)
        assert (lo > 0) if s > 0 else (hi < 0)
    assert (intervals.enclose(x).re, intervals.enclose(x).im) == (intervals.enclose(x, 128).re, intervals.enclose(x, 128).im)


def test_real_interval_refines_an_enclosure_that_ends_exactly_at_zero():
    """x = sqrt 2 - r with r the lower (upper) end of the 64-bit enclosure of sqrt 2: x > 0 (x < 0) and its
    64-bit enclosure is [0, h] ([-h, 0]) exactly, which does not decide the sign; real_interval must go on
    to 128 bits (kills real_interval 8: lo >= 0, and 10: hi <= 0, which stop at the closed end)."""
    from certify.model.field import field
    F8 = field(8)
    s2 = F8.zeta(1) + F8.zeta(-1)
    lo64, hi64 = intervals.enclose(s2, 64).re
    for r, positive in ((lo64, True), (hi64, False)):
        x = s2 - F8(r)
        e_lo, e_hi = intervals.enclose(x, 64).re
        assert (e_lo == 0 < e_hi) if positive else (e_lo < 0 == e_hi)
        lo, hi = intervals.real_interval(x)
        assert (lo, hi) == intervals.enclose(x, 128).re
        assert (0 < lo) if positive else (hi < 0)
