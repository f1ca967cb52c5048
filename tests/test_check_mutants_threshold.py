"""Tests written to kill the mutants of certify/check/replay_threshold.py that survived mutmut 3.8.1
(run 6, docs/mutation-testing.md lists the run and the mutants shown equivalent).

Each test pins the documented behaviour of one function of the checker's replay of the Condition 4.a
threshold certificate, with exact expected values or whole messages; its docstring names the
mutants it kills (mutmut's numbers of run 6).
"""

import copy
import json
from fractions import Fraction
from pathlib import Path

import pytest

from certify.check import replay_threshold as R
from certify.check.errors import CheckFailure
from certify.model.canonical import content_hash

ROOT = Path(__file__).resolve().parent.parent
ARCHIVED = ROOT / "certificates" / "condition4" / "threshold.json"
F = Fraction


def _doc():
    return json.loads(ARCHIVED.read_text())


def _content():
    return _doc()["certificate"]


def _file_failure(path):
    with pytest.raises(CheckFailure) as info:
        R.verify_threshold_file(path)
    return str(info.value)


def _failure(content):
    with pytest.raises(CheckFailure) as info:
        R.verify_threshold_content(content)
    return str(info.value)


# ------------------------------------------------------------------ the file and the result line


def test_threshold_result_line_in_full():
    """The OK line of the archived certificate, every note joined by '; ' and the region's polynomials
    written term by term (kills ThresholdResult.line 3, _show_poly 2-4)."""
    assert R.verify_threshold_file(ARCHIVED).line() == (
        "OK condition 4.a threshold: sigma in (9/320, 19/48) exactly (paper: sigma >= 29/1024); the paper's "
        "29/1024 is inside it; at c = -1 (C = 25/64) lambda = 1/4 is a simple root and the other three have "
        "modulus < 1/4; the admissible C at c in [-1, 1] is below (349/960) + (-9/320) c^1 + (-1/960) c^2 "
        "(lambda = 1/4) and above (-143/320) + (3/64) c^1 + (-1/960) c^2 (lambda = -1/4) for c >= c_x, above "
        "the smaller root of D3 (a complex pair on |lambda| = 1/4) for c <= c_x, c_x in [17867/65536, "
        "4467/16384]")
    assert R._show_poly((F(0), F(2), F(0), F(-1, 3))) == "(2) c^1 + (-1/3) c^3"


def test_threshold_file_is_read_by_the_envelope_reader(tmp_path):
    """verify_threshold_file reads through envelope.read_document with the threshold schema: a valence
    certificate, a non-JSON file, an edited file and a missing one are refused by their whole messages."""
    valence = ROOT / "certificates" / "novara-romani" / "N005.json"
    assert _file_failure(valence) == "unknown schema 'certify-certificate/1' (expected certify-threshold/1)"
    bad = tmp_path / "threshold.json"
    bad.write_text("{")
    assert _file_failure(bad).startswith("not a JSON file (truncated or corrupted): ")
    doc = _doc()
    doc["certificate"]["claim"]["sigma_upper"] = "19/49"
    bad.write_text(json.dumps(doc))
    assert _file_failure(bad) == "content_sha256 does not match the content (the file was edited or corrupted)"
    assert _file_failure(tmp_path / "absent.json") == "cannot read (No such file or directory)"
    doc["content_sha256"] = content_hash(doc["certificate"])
    bad.write_text(json.dumps(doc))
    assert _file_failure(bad) == "claim sigma_upper: 19/49 is not the exact root of point 10"
