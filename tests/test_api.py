"""The Python API (certify.api, re-exported by ``import certify``)."""

import json
import tomllib

import pytest

import certify
from certify.model.canonical import content_hash


def test_scheme_from_dict_and_text_are_the_file():
    text = (certify.SCHEMES_DIR / "deng-ma.toml").read_text()
    a, b = certify.scheme_from_text(text), certify.scheme_from_dict(tomllib.loads(text))
    assert a.sha256() == b.sha256() == certify.load_scheme("deng-ma").sha256()
    with pytest.raises(certify.SchemeError, match="not a valid TOML"):
        certify.scheme_from_text("format = ")
    with pytest.raises(certify.SchemeError, match="not a safe name"):
        certify.scheme_from_dict({**tomllib.loads(text), "name": "../x"})


def test_certify_verify_and_diff(tmp_path):
    s = certify.load_scheme("novara-romani")
    results = certify.certify_valences(s, "5..6", out=tmp_path)
    assert [(r.N, r.certified, r.how) for r in results] == [(5, True, "computed"), (6, True, "computed")]
    assert all(r.path.is_file() for r in results)
    again = certify.certify_valences(s, [5, 6], out=tmp_path)
    assert [r.how for r in again] == ["replayed", "replayed"]
    checked = certify.verify(tmp_path)
    assert [(v.ok, v.scheme, v.N, v.certified) for v in checked] == [(True, "novara-romani", 5, True),
                                                                      (True, "novara-romani", 6, True)]
    doc = json.loads(results[0].path.read_text())
    doc["certificate"]["summary"]["eta_multiplicity"] = 7
    doc["content_sha256"] = content_hash(doc["certificate"])
    results[0].path.write_text(json.dumps(doc))
    bad = certify.verify(results[0].path)
    assert not bad[0].ok and "eta_multiplicity" in bad[0].message
    d = certify.compare(tmp_path, tmp_path)
    assert not d.regressed


def test_api_names_do_not_collide_with_submodules():
    import certify.diff  # noqa: F401  (the module; the API's function is certify.compare)
    assert callable(certify.compare) and all(callable(getattr(certify, n)) or n in ("SCHEMES_DIR",)
                                             for n in certify.api.__all__ if n not in ("Result", "Verified"))


def test_in_memory_result_holds_the_content():
    r = certify.certify_valence("regular", 4)
    assert r.certified and r.subdominant == "1/2" and r.content["N"] == 4 and r.path is None
    with pytest.raises(AttributeError):
        certify.no_such_name
