"""The checker's schema is closed (issue 8, item 1): a certificate holds exactly the documented fields,
a claim exactly its six keys, the values of Table 3's claims exactly the ones replayed (the B_0, C_0 shown
beside 1.a and Condition 4's per-nu verdicts included), and the Jacobian's depth cap is the run's.
Each forgery below verified before this was checked; each must now be one FAIL line naming the datum."""

import copy

import pytest

import forgery as fg
from certify.check.errors import CheckFailure
from certify.check.verify import verify_file
from test_forgeries import assert_rejected


def _claim(name):
    return lambda c: next(x for x in c["claims"] if x["name"] == name)


def _set(path, value):
    def edit(c):
        obj = c
        for key in path[:-1]:
            obj = obj[key] if not callable(key) else key(obj)
        obj[path[-1]] = value
    return edit


def _pop(getter, key):
    return lambda c: getter(c).pop(key)


def _per_nu(c):
    _claim("4.a")(c)["values"]["per_nu"]["2"] = "fails"


FORGERIES = {
    "unknown top-level field": (_set(["notes"], {"certified": True}), ["certificate", "unknown field", "notes"]),
    "unknown claim field": (_set([_claim("regularity"), "proof"], "trust me"), ["claims[", "unknown field", "proof"]),
    "claim without reason": (_pop(_claim("1.a"), "reason"), ["claims[", "reason"]),
    "non-text method": (_set([_claim("jacobian"), "method"], 7), ["jacobian", "method", "string"]),
    "unreplayed value in 1.a": (_set([_claim("1.a"), "values", "A_1"], "5/8"), ["1.a", "not replayed", "A_1"]),
    "B_0 shown wrong": (_set([_claim("1.a"), "values", "B_0"], "1/2"), ["1.a", "B_0", "wrong"]),
    "C_0 missing": (_pop(lambda c: _claim("1.a")(c)["values"], "C_0"), ["1.a", "missing", "C_0"]),
    "Condition 4 per-nu verdict edited": (_per_nu, ["4.a", "per_nu"]),
    "Condition 4 extra sigma": (_set([_claim("4.a"), "values", "sigma_99"], "1/2"), ["4.a", "sigma_99"]),
    "Jacobian depth cap not the run's": (_set(["jacobian", "max_depth_option"], 0),
                                         ["jacobian", "max_depth_option", "options.max_depth"]),
}


@pytest.fixture(scope="module")
def genuine():
    return fg.load("deng-ma", 6)


@pytest.mark.parametrize("what", sorted(FORGERIES))
def test_closed_schema_forgery_is_rejected(genuine, tmp_path, what):
    edit, words = FORGERIES[what]
    path = fg.write(fg.forge(genuine, edit), tmp_path)
    assert_rejected(path, *words)
    with pytest.raises(CheckFailure):
        verify_file(path)


def test_genuine_and_complete_values_verify(genuine, tmp_path):
    """The control: the untouched certificate, and one re-hashed without change, verify."""
    path = fg.write(fg.forge(genuine, lambda c: None), tmp_path)
    assert verify_file(path).summary["certified"] is True


def test_condition4_per_nu_at_the_half_turn(tmp_path):
    """Novara-Romani at even N: 1 + cos = 0 at nu = N/2 and C_{N/2} != 25/64, so sigma_{N/2} is undefined
    (the table's "n/a at nu = N/2"): per_nu says "undefined" there and the recorded values have no
    sigma_{N/2}; a forged sigma_3 at N = 6 is an unreplayed value, a per-nu "holds" a wrong verdict."""
    doc = fg.load("novara-romani", 6)
    values = next(x for x in doc["certificate"]["claims"] if x["name"] == "4.a")["values"]
    assert values["per_nu"]["3"] == "undefined" and "sigma_3" not in values and "C_3" in values
    forged = fg.forge(doc, _set([_claim("4.a"), "values", "sigma_3"], "1/64"))
    assert_rejected(fg.write(forged, tmp_path), "4.a", "sigma_3")
    def holds(c):
        _claim("4.a")(c)["values"]["per_nu"]["3"] = "holds"
    assert_rejected(fg.write(fg.forge(doc, holds), tmp_path / "b"), "4.a", "per_nu")
    assert verify_file(fg.write(fg.forge(copy.deepcopy(doc), lambda c: None), tmp_path / "ok")).summary is not None


def test_summary_is_closed_and_its_reason_is_the_first_unproven_claims(genuine, tmp_path):
    forged = fg.forge(genuine, _set(["summary", "verified_by"], "a reviewer"))
    assert_rejected(fg.write(forged, tmp_path / "a"), "summary", "unknown field", "verified_by")
    forged = fg.forge(genuine, _set(["summary", "reason"], "see the paper"))
    assert_rejected(fg.write(forged, tmp_path / "b"), "summary", "reason")


def test_reason_of_a_negative_certificate_is_replayed(tmp_path):
    """The divergent Novara-Romani variant (N = 6, not certified): its summary names convergence's
    reason; a forged reason that blames a cap instead (a reader would raise --max-depth) is rejected."""
    from certify.cli import main
    scheme = fg.divergent_scheme(tmp_path)
    out = tmp_path / "out"
    assert main(["--scheme", str(scheme), "--N", "6", "--out", str(out)]) == 1
    doc = fg.load("divergent", 6, out)
    reason = doc["certificate"]["summary"]["reason"]
    assert reason.startswith("convergence: ") and verify_file(out / "divergent" / "N006.json").summary is not None
    forged = fg.forge(doc, _set(["summary", "reason"], "regularity: Condition 5.a not verified within max_depth 10"))
    assert_rejected(fg.write(forged, tmp_path / "f"), "summary", "reason")
