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
