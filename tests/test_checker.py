"""The independent checker: genuine certificates replay; every kind of tampering is caught and named."""

import json
import shutil
from pathlib import Path

import pytest

from certify.check.verify import verify_paths
from certify.cli import main
from certify.model.canonical import content_hash
from certify.model.scheme import SCHEMES_DIR
from helpers import write_variant

ARCHIVE = Path(__file__).resolve().parent.parent / "certificates"


@pytest.fixture(scope="module")
def certs(tmp_path_factory):
    out = tmp_path_factory.mktemp("certs")
    assert main(["--scheme", "novara-romani", "--N", "3,5", "--out", str(out)]) == 0
    assert main(["--scheme", "deng-ma", "--N", "6", "--out", str(out)]) == 0
    return out


def verify(path, capsys, schemes=None, verbose=False):
    code = verify_paths([str(path)], verbose=verbose, schemes_dir=schemes)
    return code, capsys.readouterr().out


def tampered(certs, tmp_path, rel, edit, rehash=True):
    """Copy certificate rel, apply edit(content) and (optionally) recompute its content hash."""
    src = certs / rel
    dst = tmp_path / rel
    dst.parent.mkdir(parents=True, exist_ok=True)
    doc = json.loads(src.read_text())
    edit(doc["certificate"])
    if rehash:
        doc["content_sha256"] = content_hash(doc["certificate"])
    dst.write_text(json.dumps(doc))
    return dst


def test_genuine_certificates_verify(certs, capsys):
    code, out = verify(certs, capsys, verbose=True)
    assert code == 0, out
    assert "3 of 3 certificates verified" in out
    assert out.count("OK ") == 3 and "condition_5a: Condition 5.a (i)-(iii), Section 5.3 -> replayed: holds" in out
    assert "\n  c1_spectrum: " in out and "[scheme file: matches]" in out


def claim(content, name):
    return next(c for c in content["claims"] if c["name"] == name)


def first_disc(content):
    for block in content["spectrum"]["blocks"]:
        for factor in block.get("factors", []):
            if factor.get("discs"):
                return factor["discs"][0]
    raise AssertionError("no disc recorded")


def bump_digit(pair):
    """Change a leading binary digit of a dyadic mantissa (a change far beyond the radius)."""
    m = int(pair[0])
    pair[0] = m + (1 << max(abs(m).bit_length() - 3, 0)) if m else 1


EDITS = {
    "an exact value": (lambda c: claim(c, "2.a")["values"].__setitem__("A_1", "5/9"), "claim 2.a"),
    "a claim result": (lambda c: claim(c, "1.a").__setitem__("result", False), "claim 1.a"),
    "a quadtree leaf removed": (lambda c: c["regularity"]["checks"][5].__setitem__(
        "tree", c["regularity"]["checks"][5]["tree"][:-1] if len(c["regularity"]["checks"][5]["tree"]) > 1
        else "10000"), "claim condition_5a"),
    "an eigenvector ball": (lambda c: bump_digit(c["regularity"]["eigenvector"]["balls"][3]["re"]["mid"]),
                            "claim eigenvector"),
    "a recorded initial net": (lambda c: c["regularity"]["fixed_point"]["initial_nets"]["lo"][3][2].__setitem__(
        4, c["regularity"]["fixed_point"]["initial_nets"]["lo"][3][2][4] + 5), "claim condition_5a"),
    "a weight": (lambda c: c["weights"]["beta"].__setitem__(0, "81/255"), "weights"),
    "the summary": (lambda c: c["summary"].__setitem__("symmetry", False), "summary"),
}


@pytest.mark.parametrize("what", sorted(EDITS))
def test_tampering_is_caught_and_named(certs, tmp_path, capsys, what):
    edit, name = EDITS[what]
    path = tampered(certs, tmp_path, "novara-romani/N005.json", edit)
    code, out = verify(path, capsys)
    assert code == 1 and "FAIL" in out and name in out, out
    # without recomputing the hash, the envelope check catches it first
    path = tampered(certs, tmp_path, "novara-romani/N005.json", edit, rehash=False)
    code, out = verify(path, capsys)
    assert code == 1 and "content_sha256 does not match" in out


def test_spectrum_tampering_is_caught(certs, tmp_path, capsys):
    def change_multiplicity(c):
        block = c["spectrum"]["blocks"][1]
        block["exact_roots"][0]["multiplicity"] += 1
    path = tampered(certs, tmp_path, "deng-ma/N006.json", change_multiplicity)
    code, out = verify(path, capsys)
    assert code == 1 and "claim" in out and "multiplicit" in out, out

    def change_ball(c):
        bump_digit(first_disc(c)["centre"]["re"]["mid"] if "centre" in first_disc(c) else first_disc(c)["mid"])
    path = tampered(certs, tmp_path, "deng-ma/N006.json", change_ball)
    code, out = verify(path, capsys)
    assert code == 1 and "claim" in out, out


def test_truncated_and_non_json(certs, tmp_path, capsys):
    text = (certs / "novara-romani/N005.json").read_text()
    (tmp_path / "N005.json").write_text(text[: len(text) // 2])
    code, out = verify(tmp_path / "N005.json", capsys)
    assert code == 1 and "not a JSON file" in out
    (tmp_path / "N005.json").write_text("hello")
    code, out = verify(tmp_path / "N005.json", capsys)
    assert code == 1 and "not a JSON file" in out


def test_copied_under_another_valence(certs, tmp_path, capsys):
    shutil.copy(certs / "novara-romani/N005.json", tmp_path / "N007.json")
    code, out = verify(tmp_path / "N007.json", capsys)
    assert code == 1 and "does not match the certificate's valence N=5" in out


def test_scheme_edited_after_certification(certs, tmp_path, capsys):
    schemes = tmp_path / "schemes"
    shutil.copytree(SCHEMES_DIR, schemes)
    f = schemes / "novara-romani.toml"
    f.write_text(f.read_text().replace('"79/256", "79/256"', '"80/256", "78/256"'))
    code, out = verify(certs / "novara-romani/N005.json", capsys, schemes=schemes)
    assert code == 0 and "differs from the certified definition" in out     # verified against the embedded one
    code = verify_paths([str(certs / "novara-romani/N005.json")], schemes_dir=schemes, strict=True)
    out = capsys.readouterr().out
    assert code == 1 and "FAIL" in out and "differs from the certified definition (--strict)" in out


def test_archive_sample_verifies(capsys):
    sample = [ARCHIVE / s / f"N{n:03d}.json" for s in ("li-ma-bao", "deng-ma", "novara-romani") for n in (3, 8, 50)]
    assert all(p.exists() for p in sample), "the archive certificates/ is incomplete"
    code, out = verify_many(sample, capsys)
    assert code == 0, out


def verify_many(paths, capsys):
    code = verify_paths([str(p) for p in paths])
    return code, capsys.readouterr().out


@pytest.mark.slow
def test_whole_archive_verifies(capsys):
    code, out = verify(ARCHIVE, capsys)
    assert code == 0, out
    assert "170 of 170 certificates verified" in out      # 142 valences, the threshold, 27 family certificates


def test_summary_cannot_claim_what_the_claims_do_not_prove(certs, tmp_path, capsys):
    """A not-certified certificate whose summary is flipped to certified (and re-hashed) fails."""
    path = write_variant(tmp_path, "novara-romani", [(r'"1" = "81/256", "2" = "81/256"', '"1" = "263/1024", "2" = "263/1024"'),
                                                     (r'gamma = \{ default = "0", "1" = "81/256", "2" = "-9/256", "N" = "-9/256" \}',
                                                      'gamma = { default = "0", "1" = "387/1024", "2" = "-13/2048", "N" = "-13/2048" }')])
    out = tmp_path / "out"
    assert main(["--scheme", str(path), "--N", "5", "--out", str(out)]) == 1
    capsys.readouterr()
    cert = out / "variant" / "N005.json"
    schemes = path.parent
    code, text = verify(cert, capsys, schemes=schemes)
    assert code == 0 and "NOT certified" in text            # an honest negative certificate replays

    for key in ("certified", "bounded_curvature"):
        doc = json.loads(cert.read_text())
        doc["certificate"]["summary"][key] = True
        doc["content_sha256"] = content_hash(doc["certificate"])
        forged = tmp_path / "forged" / "variant" / "N005.json"
        forged.parent.mkdir(parents=True, exist_ok=True)
        forged.write_text(json.dumps(doc))
        code, text = verify(forged, capsys, schemes=schemes)
        assert code == 1 and "summary: certified/c1/bounded_curvature disagree" in text, text


def test_removed_or_duplicated_claim_is_caught(certs, tmp_path, capsys):
    def remove(c):
        c["claims"] = [x for x in c["claims"] if x["name"] != "bounded_curvature_spectrum"]
    code, out = verify(tampered(certs, tmp_path, "novara-romani/N005.json", remove), capsys)
    assert code == 1 and "claims: missing bounded_curvature_spectrum" in out

    def duplicate(c):
        c["claims"].append(dict(claim(c, "1.a")))
    code, out = verify(tampered(certs, tmp_path, "novara-romani/N005.json", duplicate), capsys)
    assert code == 1 and "listed twice" in out


def test_condition_5a_skipped_when_the_spectrum_rules_c1_out(tmp_path, capsys):
    """The divergent variant (gamma_{2j} += (-1)^(j-1)/4 at N = 6: an eigenvalue ~1.863): convergence is
    disproven, Condition 5.a is not run, the certificate says why and replays; claiming 5.a fails."""
    path = write_variant(tmp_path, "novara-romani", [
        (r'gamma = \{ default = "0", "1" = "81/256", "2" = "-9/256", "N" = "-9/256" \}',
         'gamma = { default = "(-1)^(j-1)/4", "1" = "81/256 + 1/4", "2" = "-9/256 - 1/4", "N" = "-9/256 - 1/4" }')])
    out = tmp_path / "out"
    assert main(["--scheme", str(path), "--N", "6", "--out", str(out)]) == 1
    table = capsys.readouterr().out
    assert "not certified: convergence:" in table
    cert = out / "variant" / "N006.json"
    content = json.loads(cert.read_text())["certificate"]
    c5 = claim(content, "condition_5a")
    assert c5["result"] == "not proven" and c5["reason"].startswith("skipped: convergence does not hold")
    assert claim(content, "regularity")["result"] == "not proven"
    code, text = verify(cert, capsys)
    assert code == 0 and "NOT certified" in text
    forged = tampered(out, tmp_path / "f", "variant/N006.json", lambda c: claim(c, "condition_5a").__setitem__("result", True))
    code, text = verify(forged, capsys)
    assert code == 1 and "claim condition_5a: recorded result True, replay gives 'not proven'" in text
