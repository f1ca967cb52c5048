"""The command line: valence parsing, one-line errors, runs, reuse, atomic files, interruption."""

import json
import os
import signal
import subprocess
import sys
import time

import pytest

from certify.cli import main, parse_valences
from certify.model.canonical import content_hash
from helpers import write_variant


def run_cli(*args):
    return subprocess.run([sys.executable, "-m", "certify.cli", *args], capture_output=True, text=True)


def test_parse_valences():
    assert parse_valences("3..6") == [3, 4, 5, 6]
    assert parse_valences("3,5,7") == [3, 5, 7]
    assert parse_valences("5,3..4") == [3, 4, 5]


@pytest.mark.parametrize("text", ["2", "1..5", "0,3", "x", "5..3", "3..", ""])
def test_bad_valences_exit_2_with_one_line(text, tmp_path):
    r = run_cli("--scheme", "novara-romani", "--N", text, "--out", str(tmp_path))
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert lines[-1].startswith("certify: error:") and "Traceback" not in r.stderr
    assert not any(tmp_path.iterdir())


def test_unwritable_output_folder_is_a_one_line_error(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    r = run_cli("--scheme", "novara-romani", "--N", "5", "--out", str(blocker / "sub"))
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert r.stderr.strip().splitlines()[-1].startswith("certify: error: --out: cannot create")


def test_only_n4_is_nothing_to_do(tmp_path):
    r = run_cli("--scheme", "deng-ma", "--N", "4", "--out", str(tmp_path))
    assert r.returncode == 2 and "N = 4 is the regular valence" in r.stderr


def test_malformed_scheme_exit_2_names_file_and_weight(tmp_path):
    path = write_variant(tmp_path, "novara-romani",
                         [(r'^beta = \{ default = "-9/\(128\*\(N-2\)\)"', 'beta = { default = "-9/(128*(N-9))"')])
    out = tmp_path / "out"
    r = run_cli("--scheme", str(path), "--N", "3,5..12", "--out", str(out))
    assert r.returncode == 2 and "Traceback" not in r.stderr
    lines = r.stderr.strip().splitlines()
    bad = [line for line in lines if line.startswith("certify: error:")]
    assert len(bad) == 1 and str(path) in bad[0] and "beta_7 (j=4) at N=9: division by zero" in bad[0]
    assert "(valence skipped)" in bad[0]
    # the other valences still ran; nothing was written for N = 9
    written = sorted(f.name for f in (out / "variant").glob("N*.json"))
    assert written == [f"N{n:03d}.json" for n in (3, 5, 6, 7, 8, 10, 11, 12)]


@pytest.mark.parametrize("edit, message", [
    ((r'^alpha = \["7/12", "-1/24", "-1/24"\]', 'alpha = ["7/12", "-1/24"]'), "alpha has 2 weights, valence 3 needs 3"),
    ((r'"1" = "81/256", "2" = "81/256"', '"1" = "81/256", "2" = "81/256 + delta"'), "beta[2]: unknown name 'delta'"),
])
def test_malformed_scheme_variants_exit_2(tmp_path, edit, message):
    path = write_variant(tmp_path, "novara-romani", [edit])
    r = run_cli("--scheme", str(path), "--N", "3..6", "--out", str(tmp_path / "o"))
    assert r.returncode == 2 and "Traceback" not in r.stderr
    line = r.stderr.strip().splitlines()[-1]
    assert str(path) in line and message in line and not (tmp_path / "o").exists()


def test_code_in_scheme_is_rejected(tmp_path):
    path = write_variant(tmp_path, "novara-romani", [(r'"2" = "81/256", "3"', '"2" = "__import__(\'os\').getcwd()", "3"')])
    r = run_cli("--scheme", str(path), "--N", "5", "--out", str(tmp_path / "o"))
    assert r.returncode == 2 and "unknown name '__import__'" in r.stderr and "beta" in r.stderr


def test_run_writes_certificates_and_reuses_them(tmp_path, capsys):
    out = tmp_path / "certs"
    assert main(["--scheme", "novara-romani", "--N", "3,5", "--out", str(out)]) == 0
    table = capsys.readouterr().out
    assert "certified" in table and "2 of 2 valences certified" in table
    files = sorted((out / "novara-romani").glob("N*.json"))
    assert [f.name for f in files] == ["N003.json", "N005.json"]
    assert (out / "novara-romani" / "INDEX.md").exists()
    first = json.loads(files[1].read_text())
    s = first["certificate"]["summary"]
    assert s["certified"] and s["scheme"] == "novara-romani" and s["N"] == 5
    assert set(s["conditions"]) == {"1.a", "2.a", "3.a", "4.a"}
    # a second run replays both with the checker (nothing is reported certified unreplayed)
    assert main(["--scheme", "novara-romani", "--N", "3,5", "--out", str(out)]) == 0
    table = capsys.readouterr().out
    assert "0 computed" in table and "2 replayed from existing certificates by the checker" in table
    assert table.count("certified (replayed)") == 2
    # a certificate edited by hand (summary flipped, hash recomputed) is not believed: it is recomputed
    doc = json.loads(files[0].read_text())
    doc["certificate"]["summary"]["reason"] = "edited"
    doc["certificate"]["claims"][0]["result"] = False
    doc["content_sha256"] = content_hash(doc["certificate"])
    files[0].write_text(json.dumps(doc))
    assert main(["--scheme", "novara-romani", "--N", "3,5", "--out", str(out)]) == 0
    table = capsys.readouterr().out
    assert "1 computed" in table and "1 replayed" in table
    assert json.loads(files[0].read_text())["certificate"]["claims"][0]["result"] is True
    # --force recomputes, and the hashed content is byte-identical
    assert main(["--scheme", "novara-romani", "--N", "5", "--out", str(out), "--force"]) == 0
    again = json.loads(files[1].read_text())
    assert again["content_sha256"] == first["content_sha256"]
    assert again["certificate"] == first["certificate"]


def test_interrupted_run_is_completed_without_redoing(tmp_path):
    out = tmp_path / "certs"
    args = [sys.executable, "-m", "certify.cli", "--scheme", "deng-ma", "--N", "5..14", "--out", str(out)]
    proc = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    folder = out / "deng-ma"
    deadline = time.time() + 120
    while time.time() < deadline and len(list(folder.glob("N*.json"))) < 2:
        time.sleep(0.05)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    done = sorted(f.name for f in folder.glob("N*.json"))
    assert 2 <= len(done) < 10
    for f in done:                                       # every certificate present is complete
        assert json.loads((folder / f).read_text())["certificate"]["N"] == int(f[1:4])
    mtimes = {f: os.stat(folder / f).st_mtime_ns for f in done}
    r = subprocess.run(args, capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    assert len(list(folder.glob("N*.json"))) == 10
    assert all(os.stat(folder / f).st_mtime_ns == t for f, t in mtimes.items())
    assert f"{len(done)} replayed from existing certificates" in r.stdout
    assert not [f for f in folder.iterdir() if f.name.startswith(".")]  # no partial file left


def test_failing_valence_exits_1(tmp_path, capsys):
    path = write_variant(tmp_path, "novara-romani", [(r'"1" = "1/2 \+ 1/\(4\*N\)"', '"1" = "1/2 + 1/(4*N) + 2^-60"')])
    assert main(["--scheme", str(path), "--N", "5", "--out", str(tmp_path / "o")]) == 1
    assert "not certified" in capsys.readouterr().out


NR_BETA = r'"1" = "81/256", "2" = "81/256", "3" = "\(N-38\)/\(512\*\(N-2\)\)", "N" = "\(N-38\)/\(512\*\(N-2\)\)"'


@pytest.mark.parametrize("edits, valences, reason", [
    # Fig. 3's sigma = 13/2^10 (betas adjusted so that B_0 + C_0 = 13/16): an eigenvalue above 1/4
    ([(r'gamma = \{ default = "0", "1" = "81/256", "2" = "-9/256", "N" = "-9/256" \}',
       'gamma = { default = "0", "1" = "387/1024", "2" = "-13/2048", "N" = "-13/2048" }'),
      (r'"1" = "81/256", "2" = "81/256"', '"1" = "263/1024", "2" = "263/1024"')], "5,7", "1/4"),
    # lambda no longer exactly 1/2 (A_1 = A_{N-1} = 5/8 + 2^-60, A_0 unchanged)
    ([(r'alpha = \{ default = "cos\(2\*pi\*\(j-1\)/N\)/\(4\*N\)", "1" = "1/2 \+ 1/\(4\*N\)" \}',
       'alpha = { default = "cos(2*pi*(j-1)/N)/(4*N) + 2^-60*cos(2*pi*(j-1)/N)", '
       '"1" = "1/2 + 1/(4*N) + 2^-60" }')], "5", "2.a: A_1 != 5/8"),
    # the eigenvector moves (B_0 unchanged, betas by 1/5): the characteristic map folds at N = 5, so
    # neither Condition 5.a nor the interval Jacobian proves regularity; the spectrum is still proven
    ([(NR_BETA, '"1" = "81/256 - 1/5", "2" = "81/256 - 1/5", "3" = "(N-38)/(512*(N-2)) + 1/5", '
                '"N" = "(N-38)/(512*(N-2)) + 1/5"')], "5", "regularity: Condition 5.a route"),
])
def test_negative_controls_are_not_certified(tmp_path, capsys, edits, valences, reason):
    path = write_variant(tmp_path, "novara-romani", edits)
    out = tmp_path / "o"
    assert main(["--scheme", str(path), "--N", valences, "--out", str(out)]) == 1
    table = capsys.readouterr().out
    rows = [line for line in table.splitlines() if line.startswith("variant")]
    assert rows and all("not certified" in row and reason in row for row in rows), table
    for f in (out / "variant").glob("N*.json"):
        s = json.loads(f.read_text())["certificate"]["summary"]
        assert s["certified"] is False and reason in s["reason"]


def test_progress_bar_on_a_terminal_and_plain_lines_otherwise():
    import io

    from certify.cli import Progress

    class Terminal(io.StringIO):
        def isatty(self):
            return True

    summary = {"certified": True}
    tty, plain = Terminal(), io.StringIO()
    for stream in (tty, plain):
        bar = Progress(2, stream)
        bar.step("deng-ma", 5, summary, 0.1, False)
        bar.step("deng-ma", 6, {"certified": False}, 0.2, True)
    assert "\r[###############...............] 1/2 deng-ma N=5 certified" in tty.getvalue()
    assert tty.getvalue().endswith("\n") and "NOT certified (replayed, 0.20 s)" in tty.getvalue()
    assert plain.getvalue().splitlines() == ["1/2 deng-ma N=5: certified (0.10 s)",
                                             "2/2 deng-ma N=6: NOT certified (replayed, 0.20 s)"]


@pytest.mark.parametrize("name", ["../../x", "a/b", "Upper", "-dash", "x" * 65, "", "name with space"])
def test_unsafe_scheme_name_is_refused_and_nothing_written(tmp_path, name):
    path = write_variant(tmp_path, "novara-romani", [])
    path.write_text(path.read_text().replace('name = "variant"', f'name = {json.dumps(name)}'))
    out = tmp_path / "o" / "p"
    r = run_cli("--scheme", str(path), "--N", "5", "--out", str(out))
    assert r.returncode == 2 and "Traceback" not in r.stderr, r.stderr
    assert r.stderr.strip().splitlines()[-1].startswith("certify: error:") and "not a safe name" in r.stderr
    assert not (tmp_path / "o").exists() and not (tmp_path / "x").exists()


def test_no_silent_overwrite_of_another_definition(tmp_path, capsys):
    out = tmp_path / "certs"
    orig = write_variant(tmp_path, "deng-ma", [], name="dm")
    assert main(["--scheme", str(orig), "--N", "5,6", "--out", str(out)]) == 0
    before = {f.name: f.read_bytes() for f in (out / "dm").glob("N*.json")}
    edited = tmp_path / "edited" / "dm.toml"
    edited.parent.mkdir()
    edited.write_text(orig.read_text().replace('"2" = "-9/256"', '"2" = "-5/256"', 1))   # gamma_4, N >= 5
    assert edited.read_text() != orig.read_text()
    capsys.readouterr()
    assert main(["--scheme", str(edited), "--N", "5,6", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    line = err.strip().splitlines()[-1]
    assert "another definition" in line and "gamma_4 (j=2): -9/256 -> -5/256" in line and "--out" in line
    assert {f.name: f.read_bytes() for f in (out / "dm").glob("N*.json")} == before     # untouched
    assert main(["--scheme", str(edited), "--N", "5", "--out", str(out), "--force"]) == 1
    assert (out / "dm" / "N005.json").read_bytes() != before["N005.json"]


def test_plan_reads_parsed_content_and_refuses_only_intact_other_definitions(tmp_path, capsys):
    """_plan decides from the parsed content (archive.planned_certificate, envelope not checked); a file of
    another definition is refused only if its envelope is intact (a corrupted one is recomputed, as a broken
    envelope always was); malformed fields of a parsed file mean 'compute', never a traceback."""
    from certify import cli
    from certify.archive import planned_certificate
    from certify.model.scheme import load_scheme
    import argparse
    out = tmp_path / "certs"
    assert main(["--scheme", "deng-ma", "--N", "5,6", "--out", str(out)]) == 0
    args = argparse.Namespace(out=out, force=False, max_depth=10, max_nets=cli.DEFAULT_MAX_NETS)
    scheme = load_scheme("deng-ma")
    assert [t[0] for t in cli._plan([scheme], [5, 6], args, [], [])] == ["replay", "replay"]
    path = out / "deng-ma" / "N005.json"
    doc = json.loads(path.read_text())
    doc["certificate"]["scheme"]["sha256"] = "0" * 64          # another definition, hash not recomputed
    path.write_text(json.dumps(doc))
    assert planned_certificate(path)["scheme"]["sha256"] == "0" * 64
    assert {t[2]: t[0] for t in cli._plan([scheme], [5, 6], args, [], [])} == {5: "compute", 6: "replay"}
    doc["content_sha256"] = content_hash(doc["certificate"])   # now an intact certificate of another definition
    path.write_text(json.dumps(doc))
    with pytest.raises(cli.UsageError, match="another definition"):
        cli._plan([scheme], [5, 6], args, [], [])
    for bad in ({"certificate": {"tool": [], "scheme": {"sha256": scheme.sha256()}}}, {"certificate": []}, [1]):
        path.write_text(json.dumps(bad))
        assert {t[2]: t[0] for t in cli._plan([scheme], [5], args, [], [])} == {5: "compute"}
    for text in ("{", "[" * 100000 + "]" * 100000, ""):
        path.write_text(text)
        assert planned_certificate(path) is None
    assert planned_certificate(tmp_path / "missing.json") is None
    assert main(["--scheme", "deng-ma", "--N", "5,6", "--out", str(out)]) == 0     # recomputed, then certified
    assert "1 replayed from existing certificates" in capsys.readouterr().out


def test_version_and_json_summary(tmp_path):
    r = run_cli("--version")
    assert r.returncode == 0 and r.stdout.strip() == f"certify {__import__('certify').__version__}"
    r = run_cli("--scheme", "novara-romani", "--N", "5,6", "--out", str(tmp_path), "--json")
    assert r.returncode == 0, r.stderr
    doc = json.loads(r.stdout)
    assert [(v["N"], v["certified"], v["subdominant"]) for v in doc["valences"]] == [(5, True, "1/2"), (6, True, "1/2")]
    assert doc["errors"] == [] and doc["tool"]["name"] == "certify"


def test_novara_romani_condition4_is_na_at_half_turn(tmp_path, capsys):
    assert main(["--scheme", "novara-romani", "--N", "5,6", "--out", str(tmp_path)]) == 0
    rows = {line.split()[1]: line for line in capsys.readouterr().out.splitlines() if line.startswith("novara")}
    assert "n/a nu=N/2" in rows["6"] and "n/a" not in rows["5"]


def test_check_against_names_the_weight_and_the_first_reason(tmp_path):
    """The CI command: an edited copy of deng-ma (same name) is re-certified in a temporary folder and
    compared with the shipped archive, which is not touched."""
    from pathlib import Path
    archive = Path(__file__).resolve().parent.parent / "certificates"
    before = (archive / "deng-ma" / "N005.json").read_bytes()
    same = tmp_path / "same" / "deng-ma.toml"
    same.parent.mkdir()
    same.write_text((archive.parent / "schemes" / "deng-ma.toml").read_text())
    r = run_cli("check", "--scheme", str(same), "--N", "5,6", "--against", str(archive))
    assert r.returncode == 0, r.stdout + r.stderr
    assert "no change: deng-ma N = 5, 6" in r.stdout
    edited = tmp_path / "edited" / "deng-ma.toml"
    edited.parent.mkdir()
    edited.write_text(same.read_text().replace('"3" = "1/512"', '"3" = "1/256"'))
    r = run_cli("check", "--scheme", str(edited), "--N", "5,6", "--against", str(archive))
    assert r.returncode == 1, r.stdout + r.stderr
    assert "gamma_6 (j=3)" in r.stdout and "1/512 -> 1/256" in r.stdout
    assert "certified -> not certified: 1.a: B_0+C_0 != 13/16" in r.stdout and "REGRESSED" in r.stdout
    assert str(archive / "deng-ma") in r.stdout and "/tmp/certify-check-" not in r.stdout
    r = run_cli("check", "--scheme", str(edited), "--N", "5", "--against", str(archive), "--json")
    doc = json.loads(r.stdout)
    assert r.returncode == 1 and doc["regressed"] is True
    assert [w["label"] for w in doc["valences"][0]["weights"]] == ["gamma_6 (j=3)"]
    assert (archive / "deng-ma" / "N005.json").read_bytes() == before


def test_max_nets_caps_condition_5a_and_is_an_inconclusive_result(tmp_path, capsys):
    """--max-nets (issues 9, 10): a budget of 100 nets per level is too small for Condition 5.a at N = 50,
    which becomes inconclusive (not false) with the cap named and the hint to raise it; regularity is
    then proven by the other route (the interval Jacobian).  The option is recorded, the checker replays
    the certificate, and a run with another budget recomputes instead of replaying."""
    out = tmp_path / "c"
    assert main(["--scheme", "novara-romani", "--N", "50", "--out", str(out), "--max-nets", "100", "--json"]) == 0
    row = json.loads(capsys.readouterr().out)["valences"][0]
    assert row["certified"] and row["regularity"]["route"] == "jacobian"
    cert = json.loads((out / "novara-romani" / "N050.json").read_text())["certificate"]
    assert cert["options"] == {"max_depth": 10, "max_nets": 100}
    claim = next(c for c in cert["claims"] if c["name"] == "condition_5a")
    assert claim["result"] == "inconclusive" and "max_nets 100" in claim["reason"] and "--max-nets" in claim["reason"]
    assert main(["verify", str(out)]) == 0 and "OK" in capsys.readouterr().out
    assert main(["--scheme", "novara-romani", "--N", "50", "--out", str(out), "--max-nets", "100"]) == 0
    assert "0 computed" in capsys.readouterr().out                                     # same options: replayed
    assert main(["--scheme", "novara-romani", "--N", "50", "--out", str(out)]) == 0    # default budget: recomputed
    assert "1 computed" in capsys.readouterr().out
    cert = json.loads((out / "novara-romani" / "N050.json").read_text())["certificate"]
    assert cert["options"]["max_nets"] == 65536
    assert next(c for c in cert["claims"] if c["name"] == "condition_5a")["result"] is True


@pytest.mark.parametrize("option", [["--max-nets", "0"], ["--max-nets", str((1 << 30) + 1)], ["--max-depth", "41"],
                                    ["--jobs", "0"]])
def test_option_out_of_range_is_a_one_line_error(tmp_path, option):
    r = run_cli("--scheme", "novara-romani", "--N", "5", "--out", str(tmp_path / "c"), *option)
    assert r.returncode == 2 and "Traceback" not in r.stderr and not (tmp_path / "c").exists()
    assert r.stderr.strip().splitlines()[-1].startswith("certify: error: " + option[0])
    r = run_cli("check", "--scheme", "novara-romani", "--N", "5", "--against", str(tmp_path), *option)
    assert r.returncode == 2 and "Traceback" not in r.stderr
