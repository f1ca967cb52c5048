"""Tests written to kill the mutants of certify/check/verify.py (and replay.py) that survived a mutmut 3.8.1 run
(issue 13; docs/mutation-testing.md lists the run and the mutants shown equivalent).

Each forgery is a genuine certificate of the archive with one datum changed and re-hashed (tests/forgery.py),
so only the replay can catch it; it must be rejected with the whole one-line message that names the datum.
The comment of each test names the mutants it kills.
"""

import copy
import io
import json

import pytest

from certify.check.errors import CheckFailure
from certify.check.verify import try_verify, verify_file, verify_paths
from certify.cli import main
from certify.model.scheme import SchemeError, load_scheme

import forgery as fg

BASE = ("deng-ma", 6)


@pytest.fixture(scope="module")
def genuine():
    return fg.load(*BASE)


def _rejection(doc, edit, tmp_path):
    path = fg.write(fg.forge(doc, edit), tmp_path)
    with pytest.raises(CheckFailure) as info:
        verify_file(path)
    return str(info.value)


def _set(*path_and_value):
    *path, key, value = path_and_value

    def edit(content):
        for p in path:
            content = content[p]
        content[key] = value(content[key]) if callable(value) else value
    return edit


# ------------------------------------------------------------------ the summary (_check_summary)

SUMMARY = [
    # mutant 38 ('and' -> 'or': a forged N or scheme alone passed), 35, 53-55 (message)
    (_set("summary", "N", 7), "summary: scheme or N disagrees"),
    (_set("summary", "scheme", "li-ma-bao"), "summary: scheme or N disagrees"),
    # 58, 64, 65 and 104, 110, 111 (the record's name)
    (_set("summary", "conditions", []), "summary.conditions: expected an object, found list"),
    (_set("summary", "regularity", "certified"), "summary.regularity: expected an object, found str"),
    # 68, 87 (message)
    (_set("summary", "conditions", "2.a", lambda v: not v), "summary: condition 2.a disagrees with its claim"),
    (_set("summary", "symmetry", False), "summary: symmetry disagrees with its claim"),
    # 150, 156, 157 (message)
    (_set("summary", "regularity", "leaves", lambda v: v + 1),
     "summary: regularity disagrees with the replayed quadtrees and routes"),
]


@pytest.mark.parametrize("k", range(len(SUMMARY)))
def test_forged_summary_is_rejected_by_name(genuine, tmp_path, k):
    edit, expected = SUMMARY[k]
    assert _rejection(genuine, edit, tmp_path) == expected


def test_forged_hypotheses_of_the_regularity_claim_are_shown(genuine, tmp_path):
    """The claim 'regularity' records which hypotheses hold; a forged record is rejected and quoted
    (replay_regularity mutants 7: no message; 16-18: the recorded values not shown)."""
    def edit(content):
        fg.claim(content, "regularity")["values"]["route"] = "forged"
    forged = fg.forge(genuine, edit)["certificate"]
    recorded = fg.claim(forged, "regularity")["values"]
    message = _rejection(genuine, edit, tmp_path)
    assert message.startswith(f"claim regularity: recorded hypotheses {recorded!r}, replay gives {{")
    assert "'route': 'forged'" in message and "forged" not in message.split("replay gives")[1]


# ------------------------------------------------------------------ the scheme file note (_scheme_file_note)

def test_scheme_file_note_for_a_given_file(genuine, tmp_path):
    """--scheme FILE is the file compared, whatever the schemes folder holds (mutants 2: the file ignored;
    4: Path(None)); an invalid file is reported with the first 80 characters of its error (11, 12)."""
    path = fg.write(genuine, tmp_path / "certs")
    missing = tmp_path / "nowhere" / "deng-ma.toml"
    res, why = try_verify(path, scheme_file=missing)
    assert why is None and res.scheme_file == f"no scheme file {missing}"
    bad = tmp_path / ("a-long-folder-name-so-that-the-error-message-is-long-" * 2) / "deng-ma.toml"
    bad.parent.mkdir(parents=True)
    bad.write_text("format = 1\nname = [\n")
    with pytest.raises(SchemeError) as info:
        load_scheme(bad)
    error = str(info.value)
    assert len(error) > 81
    res, why = try_verify(path, scheme_file=bad)
    assert why is None and res.scheme_file == f"scheme file {bad} is invalid ({error[:80]})"
    res, why = try_verify(path, scheme_file=fg.SCHEMES_DIR / "deng-ma.toml")
    assert why is None and res.scheme_file == "matches"


# ------------------------------------------------------------------ verbose lines (_verdict_words)

def test_verbose_lines_name_each_replayed_verdict(tmp_path):
    """-v prints 'holds', 'does not hold', or the replayed word itself (mutants 2-4: None for a word;
    9, 10: the text of False)."""
    lines = []
    verify_file(fg.ARCHIVE / "novara-romani" / "N006.json", log=lines.append)
    assert any(line.startswith("  4.a: ") and line.endswith(" -> replayed: does not hold") for line in lines)
    assert any(line.startswith("  1.a: ") and line.endswith(" -> replayed: holds") for line in lines)
    out = tmp_path / "shallow"
    assert main(["--scheme", "deng-ma", "--N", "7", "--max-depth", "1", "--out", str(out)]) == 0
    lines = []
    verify_file(out / "deng-ma" / "N007.json", log=lines.append)
    assert any(line.startswith("  condition_5a: ") and line.endswith(" -> replayed: inconclusive") for line in lines)


# ------------------------------------------------------------------ FAIL lines (_who)

@pytest.mark.parametrize("folder, name, who", [
    ("foo", "N123.json", "foo N=123 "),      # mutants 4, 6, 8, 9, 11: the valence is read from NXXX
    ("foo", "x12.json", ""),                 # 5: only a name starting with N gives a valence
    ("foo", "Nabc.json", ""),                # 12, 14: digits only
])
def test_fail_line_names_scheme_and_valence_from_the_file_name(tmp_path, folder, name, who):
    path = fg.write_text(tmp_path, folder, name, "{}")
    out = io.StringIO()
    assert verify_paths([str(path)], out=out) == 1
    first = out.getvalue().splitlines()[0]
    assert first.startswith(f"FAIL {who}{path}: "), first


# ------------------------------------------------------------------ the process pool (certify/check/pool.py)

def _sigterm_is_default(_):
    import signal
    return signal.getsignal(signal.SIGTERM) == signal.SIG_DFL


def test_pool_workers_die_on_sigterm():
    """A worker of the checker's pool has the default SIGTERM action even when its parent installed a handler,
    so a pool that stops its workers is not left with a worker unwinding under a queue lock (pool mutants
    process_pool 2, 4: no initializer; _default_sigterm 1-4: the initializer fails, no worker starts)."""
    import signal
    from certify.check.pool import process_pool
    previous = signal.signal(signal.SIGTERM, lambda *args: None)
    try:
        with process_pool(2) as pool:
            assert pool.map_async(_sigterm_is_default, range(4)).get(timeout=30) == [True] * 4
    finally:
        signal.signal(signal.SIGTERM, previous)


# ------------------------------------------------------------------ result lines (_verify_one)

def test_ok_line_of_a_certificate_that_is_not_certified(tmp_path):
    """An honest negative certificate (the divergent N = 6 variant) verifies and its OK line says it is not
    certified, with the recorded reason (mutants 30, 33, 34); without -v nothing but the result lines is
    printed (15); --scheme FILE reaches the note (7)."""
    scheme = fg.divergent_scheme(tmp_path)
    assert main(["--scheme", str(scheme), "--N", "6", "--out", str(tmp_path / "out")]) == 1
    path = tmp_path / "out" / "divergent" / "N006.json"
    reason = json.loads(path.read_text())["certificate"]["summary"]["reason"]
    assert reason
    out = io.StringIO()
    assert verify_paths([str(path)], out=out, scheme_file=scheme) == 0
    assert out.getvalue().splitlines() == [
        f"OK   divergent N=6 {path}: replayed, NOT certified: {reason} [scheme file: matches]",
        "1 of 1 certificates verified"]
