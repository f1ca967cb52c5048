"""certify diff: exact weight changes, changed claims, moved figures, regressions, exit codes 0 / 1 / 2.

The certificates are made here (Deng-Ma variants at N = 3, 5, 6, all named "dm" so that
(scheme, N) match across the two sides); every expected change is either known from the
mathematics (e.g. an edited gamma changes C_0 = sum of the gammas, so Condition 1.a, but not the
alpha-only Conditions 2.a and 3.a) or read independently from the two files.
"""

import json
import re
import shutil
from fractions import Fraction

import pytest

from certify.certificate import certificate_text
from certify.cli import main
from certify.diff import InputError, diff_contents, diff_main, diff_paths
from certify.report import read_content
from helpers import write_variant

VALENCES = "3,5,6"
GAMMA_3 = (r'"3" = "1/512"', '"3" = "1/256"')                                  # gamma_6 (j=3) alone
COMPENSATED = [(r'"1" = "81/256", "2" = "-9/256"', '"1" = "163/512", "2" = "-9/256"'),
               (r'"3" = "1/512", "N-1" = "1/512"', '"3" = "1/1024", "N-1" = "1/1024"')]   # C_0 kept
BETA_1 = (r'"1" = "153/512 \+', '"1" = "77/256 +')                                   # beta_1 (j=1) alone
ZERO_SINE = (r'alpha = \{ default = "cos\(2\*pi\*\(j-1\)/N\)/\(4\*N\)"',
             'alpha = { default = "cos(2*pi*(j-1)/N)/(4*N) + 0*sin(2*pi/N)"')       # same values, M = lcm(N, 4) N


@pytest.fixture(scope="module")
def archives(tmp_path_factory):
    """name -> output folder of one variant (certificates in <folder>/dm/NXXX.json)."""
    root = tmp_path_factory.mktemp("diff")
    variants = {"old": ([], []), "gamma3": ([GAMMA_3], []), "compensated": (COMPENSATED, []),
                "beta1": ([BETA_1], []), "zero_sine": ([ZERO_SINE], []), "depth0": ([], ["--max-depth", "0"])}
    out = {}
    for tag, (edits, options) in variants.items():
        folder = root / tag
        folder.mkdir()
        scheme = write_variant(folder, "deng-ma", edits, name="dm")
        main(["--scheme", str(scheme), "--N", VALENCES, "--out", str(folder / "out")] + options)
        out[tag] = folder / "out"
    return out


def cert(folder, N):
    return folder / "dm" / f"N{N:03d}.json"


def run(capsys, *args):
    code = diff_main([str(a) for a in args])
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def by_N(result):
    return {v.N: v for v in result.valences}


def summary_changes(a, b):
    """The summary fields that differ between two contents, read directly from the files."""
    sa, sb = a["summary"], b["summary"]
    keys = {k for k in ("subdominant", "subdominant_multiplicity", "max_other_modulus", "eta_multiplicity")
            if sa[k] != sb[k]}
    keys |= {f"condition_5a_{k.replace('max_', '')}" for k in ("max_depth", "leaves")
             if sa["regularity"][k] != sb["regularity"][k]}
    return keys


def test_identical_folders_no_change(archives, capsys, tmp_path):
    copy = tmp_path / "copy"
    shutil.copytree(archives["old"], copy)
    code, out, err = run(capsys, archives["old"], copy)
    assert code == 0 and err == ""
    assert "no change: dm N = 3, 5, 6\n" in out
    assert "3 valences: 0 changed, 3 unchanged, 0 only in OLD, 0 only in NEW; no regression" in out
    result = diff_paths(archives["old"], copy)
    assert not result.regressed and all(not v.changed and v.content_identical for v in result.valences)


def test_one_gamma_weight_regresses(archives, capsys):
    old, new = archives["old"], archives["gamma3"]
    result = diff_paths(old, new)
    v = by_N(result)
    assert result.regressed and [v[N].regressed for N in (3, 5, 6)] == [False, True, True]
    # N = 3 has its own weights ([valence.3]): only the definition's hash changed
    assert [c.section for c in v[3].changes] == ["scheme"]
    for N in (5, 6):
        d = v[N].as_dict()
        assert d["weights"] == [{"family": "gamma", "j": 3, "label": "gamma_6 (j=3)", "old": "1/512", "new": "1/256",
                                 "old_text": "1/512", "new_text": "1/256"}]
        claims = {c["name"]: c for c in d["claims"]}
        assert claims["1.a"] == {"name": "1.a", "old": True, "new": False, "reason": "B_0+C_0 != 13/16"}
        assert claims["symmetry"]["reason"] == f"gamma_6 != gamma_{2 * (N - 1)}"   # the mirror of j=3 is j=N-1
        assert claims["regularity"]["new"] == "not proven"
        assert "2.a" not in claims and "3.a" not in claims           # alpha only: unchanged
        a, b = read_content(cert(old, N)), read_content(cert(new, N))
        expected = {c["name"] for c in b["claims"]
                    if c["result"] != next(x["result"] for x in a["claims"] if x["name"] == c["name"])}
        assert set(claims) == expected
        assert {f["key"] for f in d["figures"]} == summary_changes(a, b)
        assert d["status"] == {"old": "certified", "new": "not certified: 1.a: B_0+C_0 != 13/16"}
        assert d["scheme_sha256"] == {"old": a["scheme"]["sha256"], "new": b["scheme"]["sha256"]}
    # at N = 6 the 1/4 multiplicity drops from 2N-3 to 2N-4 (the extra 1/4 of K3 at nu = N/2 is lost)
    eta = next(f for f in v[6].as_dict()["figures"] if f["key"] == "eta_multiplicity")
    assert (eta["old"], eta["new"]) == (9, 8)
    code, out, err = run(capsys, old, new)
    assert code == 1 and err == ""
    lines = out.splitlines()
    assert "dm: 3 valences changed (N = 3, 5, 6); REGRESSED at N = 5, 6" in lines
    assert re.search(r"^  weight  gamma_6 \(j=3\) +N = 5, 6 +1/512 -> 1/256$", out, re.M)
    assert re.search(r"^  scheme  sha256 +N = 3, 5, 6 +", out, re.M)
    assert re.search(r"^  claim   1\.a +N = 5, 6 +true -> false: B_0\+C_0 != 13/16$", out, re.M)
    assert re.search(r"^  figure  multiplicity of 1/4 +N = 6 +9 -> 8$", out, re.M)
    assert re.search(r"^  status +N = 5, 6 +certified -> not certified: 1\.a: B_0\+C_0 != 13/16$", out, re.M)
    # one line per changed item in kind: the claims changed somewhere, each once
    changed_claims = {c.key for v in result.valences for c in v.section("claim")}
    assert sum(line.startswith("  claim ") for line in lines) == len(changed_claims)
    code, verbose, _ = run(capsys, old, new, "-v")
    assert "dm N = 5  REGRESSED" in verbose and "dm N = 6  REGRESSED" in verbose and "dm N = 3\n" in verbose
    assert "2 regressed (certified in OLD, not certified or missing in NEW)" in out


def test_json_output_is_the_documented_structure(archives, capsys):
    code, out, _ = run(capsys, archives["old"], archives["gamma3"], "--json")
    doc = json.loads(out)
    assert code == 1 and doc["format"] == "certify-diff/1" and doc["regressed"] is True
    assert doc["old"] == {"path": str(archives["old"]), "certificates": 3}
    assert doc["counts"] == {"valences": 3, "changed": 3, "unchanged": 0, "regressed": 2, "only_old": 0, "only_new": 0}
    assert [(v["scheme"], v["N"], v["presence"]) for v in doc["valences"]] == [("dm", N, "both") for N in (3, 5, 6)]
    keys = {"scheme", "N", "presence", "old_file", "new_file", "changed", "regressed", "content_identical",
            "old_status", "new_status", "weights", "scheme_sha256", "claims", "figures", "status"}
    assert all(set(v) == keys for v in doc["valences"])
    assert doc["valences"][0]["status"] is None and doc["valences"][0]["weights"] == []
    assert doc["valences"][1]["new_status"] == {"certified": False, "reason": "1.a: B_0+C_0 != 13/16",
                                                "text": "not certified: 1.a: B_0+C_0 != 13/16"}


def test_improvement_is_exit_0(archives, capsys):
    code, out, _ = run(capsys, archives["gamma3"], archives["old"])
    assert code == 0 and "REGRESSED" not in out and "no regression" in out
    assert "not certified: 1.a: B_0+C_0 != 13/16 -> certified" in out
    assert "false -> true" in out


def test_compensated_edit_stays_certified(archives, capsys):
    """gamma_2 + 1/512, gamma_6 and gamma_{2N-2} - 1/1024 each: C_0 is kept, every valence stays certified."""
    old, new = archives["old"], archives["compensated"]
    result = diff_paths(old, new)
    assert not result.regressed
    for N in (5, 6):
        d = by_N(result)[N].as_dict()
        assert [(w["family"], w["j"], w["old"], w["new"]) for w in d["weights"]] == [
            ("gamma", 1, "81/256", "163/512"), ("gamma", 3, "1/512", "1/1024"), ("gamma", N - 1, "1/512", "1/1024")]
        assert d["claims"] == [] and d["status"] is None
        a, b = read_content(cert(old, N)), read_content(cert(new, N))
        bound = next(f for f in d["figures"] if f["key"] == "max_other_modulus")
        assert (bound["old"], bound["new"]) == (a["summary"]["max_other_modulus"], b["summary"]["max_other_modulus"])
        assert bound["old"] != bound["new"]
    code, out, _ = run(capsys, old, new)
    assert code == 0
    # N = 5 and 6 change in the same way (j = 1, 3, N-1): one line per item
    assert "dm: 3 valences changed (N = 3, 5, 6)\n" in out
    assert re.search(r"^  weight  gamma_8 \(j=4\) \.\. gamma_10 \(j=5\)  N = 5, 6 +1/512 -> 1/1024$", out, re.M)
    assert re.search(r"^  figure  bound on the rest +N = 5, 6 +(\S+) -> (\S+) \(N=5\) \.\. (\S+) -> (\S+) \(N=6\)$",
                     out, re.M)
    assert out.count("gamma_2 (j=1)") == 1
    code, verbose, _ = run(capsys, old, new, "-v")
    assert "dm N = 5\n" in verbose and "dm N = 6\n" in verbose and verbose.count("gamma_2 (j=1)") == 2


def test_cyclotomic_weights_shown_by_approx_and_field(archives, capsys):
    """beta_1 = 153/512 + 9/(128 N) (1 + cos(2 pi/N)) + 1/512: in Q(zeta_5) at N = 5, rational at N = 6."""
    old, new = archives["old"], archives["beta1"]
    result = by_N(diff_paths(old, new))
    for N in (5, 6):
        (w,) = result[N].as_dict()["weights"]
        a, b = read_content(cert(old, N))["weights"]["beta"][0], read_content(cert(new, N))["weights"]["beta"][0]
        assert (w["family"], w["j"], w["label"], w["old"], w["new"]) == ("beta", 1, "beta_1 (j=1)", a, b)
    a, b = result[5].as_dict()["weights"][0]["old"], result[5].as_dict()["weights"][0]["new"]
    assert result[5].changes[0].old_text == f"{a['approx']} (exact in Q(zeta_5))"
    assert result[5].changes[0].new_text == f"{b['approx']} (exact in Q(zeta_5))"
    # the edit adds exactly 154/512 - 153/512 = 1/512 to the rational coefficient
    ca, cb = ([Fraction(c) for c in x["coeffs"]] for x in (a, b))
    assert cb[0] - ca[0] == Fraction(1, 512) and ca[1:] == cb[1:]
    c6 = result[6].changes[0]
    assert Fraction(c6.new) - Fraction(c6.old) == Fraction(1, 512) and (c6.old_text, c6.new_text) == (c6.old, c6.new)
    assert c6.old == str(Fraction(153, 512) + Fraction(9, 128 * 6) * Fraction(3, 2))   # cos(pi/3) = 1/2
    code, out, _ = run(capsys, cert(old, 5), cert(new, 5))
    assert code == 1 and "  weight  beta_1 (j=1)" in out and f"{a['approx']} (exact in Q(zeta_5)) -> " in out


def test_weights_reencoded_in_a_larger_field_are_no_change(archives):
    """+ 0*sin(2 pi/N) moves the weights from Q(zeta_N) to Q(zeta_lcm(4, N)): the values are the same."""
    old, new = archives["old"], archives["zero_sine"]
    a = read_content(cert(old, 5))["weights"]["alpha"][1]
    b = read_content(cert(new, 5))["weights"]["alpha"][1]
    assert (a["M"], b["M"]) == (5, 20) and a["coeffs"] != b["coeffs"]    # cos(2 pi/5)/20, two encodings
    for N in (5, 6):
        a, b = read_content(cert(old, N)), read_content(cert(new, N))
        d = by_N(diff_paths(old, new))[N].as_dict()
        assert d["weights"] == [] and d["claims"] == []
        assert [(f["key"], f["old"], f["new"]) for f in d["figures"]] == [("field_M", a["field"]["M"], b["field"]["M"])]


def test_depth_cap_makes_condition_5a_inconclusive(archives):
    """--max-depth 0: N = 5 passes Condition 5.a at depth 0, N = 3 and 6 need depth 1 (inconclusive at
    the cap); all three stay certified: the interval Jacobian proves regularity at depth 0."""
    v = by_N(diff_paths(archives["old"], archives["depth0"]))
    assert [v[N].regressed for N in (3, 5, 6)] == [False, False, False]
    assert [(c.key, c.old, c.new) for c in v[5].changes] == [("max_depth_option", 10, 0)]
    d = v[6].as_dict()
    assert d["weights"] == [] and d["scheme_sha256"] is None
    assert [(c["name"], c["old"], c["new"]) for c in d["claims"]] == [("condition_5a", True, "inconclusive")]
    figures = {f["key"]: (f["old"], f["new"]) for f in d["figures"]}
    assert figures["condition_5a_depth"] == (1, 0) and figures["max_depth_option"] == (10, 0)


def test_valences_on_one_side_only(archives, capsys, tmp_path):
    partial = tmp_path / "partial"
    shutil.copytree(archives["old"], partial)
    cert(partial, 6).unlink()
    code, out, _ = run(capsys, archives["old"], partial)
    assert code == 1 and "dm N = 6: only in OLD (certified)  REGRESSED" in out.splitlines()
    assert "no change: dm N = 3, 5" in out
    code, out, _ = run(capsys, partial, archives["old"])
    assert code == 0 and "dm N = 6: only in NEW (certified)" in out
    doc = diff_paths(partial, archives["old"]).as_dict()
    assert doc["counts"]["only_new"] == 1 and doc["valences"][2]["old_file"] is None


def test_diff_contents_one_pair(archives):
    a, b = read_content(cert(archives["old"], 5)), read_content(cert(archives["gamma3"], 5))
    vd = diff_contents(a, b)
    assert (vd.scheme, vd.N, vd.regressed) == ("dm", 5, True)
    assert [(c.key, c.old, c.new) for c in vd.section("weight")] == [("gamma[3]", "1/512", "1/256")]
    assert not diff_contents(a, a).changed
    broken = {k: v for k, v in b.items() if k != "weights"}
    with pytest.raises(InputError, match=r"^NEW: certificate: missing .weights.$"):
        diff_contents(a, broken)


def one_line_error(code, out, err, *needles):
    assert code == 2 and out == "" and "Traceback" not in err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("certify diff: error: "), err
    for needle in needles:
        assert needle in lines[0], (needle, lines[0])


def test_bad_input_exit_2(archives, capsys, tmp_path):
    old = archives["old"]
    one_line_error(*run(capsys, old, tmp_path / "missing"), "NEW", "no such file or folder")
    one_line_error(*run(capsys, old, cert(old, 5)), "is a folder", "is a file")
    empty = tmp_path / "empty"
    empty.mkdir()
    one_line_error(*run(capsys, old, empty), "no certificate files")
    one_line_error(*run(capsys, old), "required")
    one_line_error(*run(capsys, old, old, "--bogus"), "unrecognized arguments")
    # a corrupted file: one digit changed, so the content hash no longer matches
    corrupt = tmp_path / "corrupt"
    shutil.copytree(old, corrupt)
    text = cert(corrupt, 5).read_text()
    cert(corrupt, 5).write_text(text.replace('"81/256"', '"82/256"', 1))
    one_line_error(*run(capsys, old, corrupt), str(cert(corrupt, 5)), "content_sha256 does not match")
    cert(corrupt, 5).write_text(text[: len(text) // 2])
    one_line_error(*run(capsys, cert(old, 5), cert(corrupt, 5)), "not a JSON file")
    # intact hash, but a content without weights (not a file this tool writes)
    content = read_content(cert(old, 5))
    del content["weights"]
    cert(corrupt, 5).write_text(certificate_text(content, {}))
    one_line_error(*run(capsys, cert(old, 5), cert(corrupt, 5)), str(cert(corrupt, 5)), "weights")
    # the same (scheme, N) twice on one side
    twice = tmp_path / "twice"
    shutil.copytree(old, twice)
    (twice / "copy").mkdir()
    shutil.copy(cert(old, 5), twice / "copy" / "N005.json")
    one_line_error(*run(capsys, twice, old), "OLD", "dm N=5 is certified twice")
