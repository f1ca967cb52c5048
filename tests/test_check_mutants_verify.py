"""Tests written to kill the mutants of certify/check/verify.py, replay.py and pool.py that survived a mutmut 3.8.1 run
(issue 13; docs/mutation-testing.md lists the run and the mutants shown equivalent).

Each forgery is a genuine certificate of the archive with one datum changed and re-hashed (tests/forgery.py),
so only the replay can catch it; it must be rejected with the whole one-line message that names the datum.
The comment of each test names the mutants it kills: mutmut's numbers of run 2 (commit e508897) for
verify.py and replay.py, except the tests of the summary, the regularity hypotheses, the scheme-file note,
the verbose words and the FAIL line names, written first, whose numbers are those of run 1 (commit 56b2a60,
an earlier verify.py); pool.py's numbers are those of run 1.
"""

import copy
from types import SimpleNamespace
from fractions import Fraction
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
    # the summary's fields are exactly the documented ones, its reason the replayed one (_expect_keys' name)
    (_set("summary", "forged", 1), "summary: unknown field(s) ['forged']"),
    (lambda content: content["summary"].pop("reason"), "summary: missing 'reason'"),
    (_set("summary", "reason", "forged"), "summary: reason is not the first unproven claim's (decisions.summary_reason)"),
]


def _definition(edit):
    """Edit the embedded scheme definition and record its true sha256 (only the definition itself is wrong)."""
    def forge(content):
        from certify.model.canonical import content_hash
        edit(content["scheme"]["definition"])
        content["scheme"]["sha256"] = content_hash(content["scheme"]["definition"])
    return forge


SCHEME = [
    # _weights: the records' names (3, 6, 7, 11, 12, 59, 62, 63, 67, 68, 83, 84, 87) and messages (24-28, 31, 37,
    # 38, 40, 47, 48, 50)
    (lambda content: content["scheme"].pop("sha256"), "scheme: missing 'sha256'"),
    (_set("scheme", "sha256", "0" * 64), "scheme: recorded sha256 is not that of the definition"),
    (_set("scheme", "name", "li-ma-bao"), "scheme: the recorded name is not the definition's"),
    (_definition(lambda d: d.update(format=99)), "scheme: certified definition: 'format = 1' is required"),
    (_definition(lambda d: d["valence"].pop("general")), "scheme: the definition gives no weights for N=6"),
    (lambda content: content["weights"].pop("gamma"), "weights: missing 'gamma'"),
    (_set("weights", []), "weights: expected an object, found list"),
    (lambda content: content["weights"]["alpha"].pop(), "weights: alpha: 5 entries, 6 required"),
    (_set("weights", "beta", "159/512"), "weights: beta: expected a list, found str"),
]


from certify.check.verify import MAX_DEPTH_OPTION, MAX_NETS_OPTION, TOOL_VERSIONS    # noqa: E402

TOOL = [
    # _check_tool_and_options: names (3, 6, 7, 11, 12, 45, 48, 49, 53, 54, 67, 76, 77, 80, 89, 90), ranges (68, 69,
    # 73, 81, 82, 86), messages quoted in 40 characters (18, 26, 29, 31, 39, 42, 56); verify_content 22
    (lambda content: content["tool"].pop("version"), "tool: missing 'version'"),
    (_set("tool", "name", "x" * 60), f"tool: {'x' * 40!r} is not certify"),
    (_set("tool", "version", "9" * 60),
     f"tool: version {'9' * 40!r} is not one whose certificates this checker reads ({TOOL_VERSIONS.pattern})"),
    (lambda content: content["options"].pop("max_nets"), "options: missing 'max_nets'"),
    (_set("options", "forged", 1), "options: unknown option(s) ['forged']"),
    (_set("options", "max_nets", 0), f"options.max_nets: 0 is outside 1..{MAX_NETS_OPTION}"),
    (_set("options", "max_nets", MAX_NETS_OPTION + 1),
     f"options.max_nets: {MAX_NETS_OPTION + 1} is outside 1..{MAX_NETS_OPTION}"),
    (_set("options", "max_depth", -1), f"options.max_depth: -1 is outside 0..{MAX_DEPTH_OPTION}"),
    (_set("options", "max_depth", MAX_DEPTH_OPTION + 1),
     f"options.max_depth: {MAX_DEPTH_OPTION + 1} is outside 0..{MAX_DEPTH_OPTION}"),
    (_set("forged", 1), "certificate: unknown field(s) ['forged']"),
    # verify_content: field (42, 45, 46, 50, 51, 56-59), claims (63, 69, 70, 120), summary (123, 129, 130)
    (_set("field", {}), "field: missing 'M'"),
    (_set("field", "M", 0), "field.M: 0 is outside 1..inf"),
    (_set("field", "M", 1), "field: recorded M is not that of the weights (Q(zeta_6))"),
    (_set("claims", {}), "claims: expected a list, found dict"),
    (lambda content: content["claims"].__delitem__(slice(0, 2)),       # the claims 1.a and 2.a
     "claims: missing 1.a, 2.a"),
    (_set("summary", []), "summary: expected an object, found list"),
]


@pytest.mark.parametrize("k", range(len(TOOL)))
def test_forged_tool_or_options_are_rejected_by_name(genuine, tmp_path, k):
    edit, expected = TOOL[k]
    assert _rejection(genuine, edit, tmp_path) == expected


def test_valence_of_the_content_is_range_checked(genuine):
    """verify_content on its own (the API's entry) checks N (mutants 13, 14)."""
    from certify.check.verify import MAX_N, verify_content
    content = copy.deepcopy(genuine["certificate"])
    content["N"] = 2
    with pytest.raises(CheckFailure) as info:
        verify_content(content)
    assert str(info.value) == f"N: 2 is outside 3..{MAX_N}"


@pytest.mark.parametrize("k", range(len(SCHEME)))
def test_forged_scheme_or_weights_are_rejected_by_name(genuine, tmp_path, k):
    edit, expected = SCHEME[k]
    assert _rejection(genuine, edit, tmp_path) == expected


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


def test_collector_setting_during_verification_and_restored(tmp_path):
    """verify_paths checks under fewer_collections (GC_THRESHOLD, objects frozen) and restores the
    collector's thresholds and freeze count afterwards, also when the run fails (a FAIL line)."""
    import gc
    from certify.check import verify as V
    from certify.check.pool import GC_THRESHOLD, fewer_collections
    before, frozen = gc.get_threshold(), gc.get_freeze_count()
    seen, real = [], V._verify_one

    def spy(task):
        seen.append((gc.get_threshold(), gc.get_freeze_count()))
        return real(task)
    V._verify_one = spy
    try:
        bad = tmp_path / "N005.json"
        bad.write_text("{")
        assert verify_paths([str(bad)], out=io.StringIO()) == 1
    finally:
        V._verify_one = real
    assert seen == [(GC_THRESHOLD, seen[0][1])] and seen[0][1] >= frozen
    assert gc.get_threshold() == before and gc.get_freeze_count() == frozen
    with pytest.raises(ZeroDivisionError):
        with fewer_collections():
            assert gc.get_threshold() == GC_THRESHOLD
            1 / 0
    assert gc.get_threshold() == before and gc.get_freeze_count() == frozen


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


# ------------------------------------------------------------------ Condition 4 (replay_condition4)

class _Condition4:
    """The part of a Replay that Condition 4 reads: C_nu = 25/64 - sigma_nu (1 + cos(2 pi nu/N)) for the given
    sigma_nu (C_nu itself where 'C' gives it), recorded as computed unless 'forged' replaces a value."""

    def __init__(self, N, M, sigma, C=None, forged=None):
        from certify.model.field import field
        self.F, self.N = field(M), N
        self.C = {nu: (C or {}).get(nu, Fraction(25, 64) - s * (1 + self.F.cos_turns(Fraction(nu, N))))
                  for nu, s in sigma.items()}
        self.values = {f"C_{nu}": c for nu, c in self.C.items()} | {f"sigma_{nu}": s for nu, s in sigma.items()}
        self.values.update(forged or {})

    def fourier(self, family, nu):
        assert family == "gamma"
        return self.F(0) + self.C[nu]

    def value(self, claim, label):
        return self.F(0) + self.values[label]


def _condition4(r):
    """The per-nu verdicts of Condition 4 ("holds" / "fails" / "undefined")."""
    from certify.check.verify import _condition4_at
    return [_condition4_at(r, {"name": "4.a"}, nu)[0] for nu in range(r.N)]


def _condition4_failure(r):
    with pytest.raises(CheckFailure) as info:
        _condition4(r)
    return str(info.value)


T = Fraction(29, 2 ** 10)       # the threshold of Condition 4.a


def test_condition4_threshold_is_29_over_2_to_the_10():
    """sigma_nu >= 29/2^10 for every nu, decided exactly at the threshold (mutants 72: 30/2^10; 75: 29/2^11;
    77: the nu after an exact tie not examined)."""
    ok, H, F = Fraction(1, 16), "holds", "fails"
    assert _condition4(_Condition4(3, 3, {0: T, 1: ok, 2: ok})) == [H, H, H]
    from certify.check.verify import _condition4_at
    assert _condition4_at(_Condition4(3, 3, {0: T}), {"name": "4.a"}, 0) == ("holds", True)   # sigma_0 recorded
    assert _condition4(_Condition4(3, 3, {0: T + Fraction(1, 2 ** 11), 1: ok, 2: ok})) == [H, H, H]
    assert _condition4(_Condition4(3, 3, {0: T - Fraction(1, 2 ** 11), 1: ok, 2: ok})) == [F, H, H]
    assert _condition4(_Condition4(3, 3, {0: Fraction(20, 2 ** 10), 1: ok, 2: ok})) == [F, H, H]
    assert _condition4(_Condition4(3, 3, {0: T, 1: T - Fraction(1, 2 ** 30), 2: ok})) == [H, F, H]


def test_condition4_examines_every_nu():
    """A non-real C_nu makes the condition fail, and the later nu are still checked (mutants 24, 25: the
    result; 26: break); so are the nu after one with 1 + cos = 0 (45); messages name the value (13, 52)."""
    ok = Fraction(1, 16)
    from certify.model.field import field
    z = field(3).zeta(1)
    r = _Condition4(3, 3, {0: ok, 1: ok, 2: ok}, C={0: Fraction(1, 8) + z / 100})
    assert _condition4(r) == ["fails", "holds", "holds"]
    from certify.check.verify import _condition4_at
    assert _condition4_at(r, {"name": "4.a"}, 0) == ("fails", False)        # no sigma_0 is recorded then
    r = _Condition4(3, 3, {0: ok, 1: ok, 2: ok}, C={0: Fraction(1, 8) + z / 100}, forged={"C_2": Fraction(1, 3)})
    assert _condition4_failure(r) == "claim 4.a: recorded C_2 is wrong"
    r = _Condition4(4, 4, {0: ok, 1: ok, 2: ok, 3: ok}, C={2: Fraction(25, 64)}, forged={"sigma_3": ok / 2})
    assert _condition4_failure(r) == "claim 4.a: recorded sigma_3 is wrong"
    assert _condition4(_Condition4(4, 4, {0: ok, 1: ok, 2: ok, 3: ok}, C={2: Fraction(25, 64)})) == ["holds"] * 4
    assert _condition4(_Condition4(4, 4, {0: ok, 1: ok, 2: ok, 3: T / 2}, C={2: Fraction(99, 256)})) == [
        "holds", "holds", "undefined", "fails"]


def test_condition4_sign_undecided_by_intervals_fails_closed():
    """sigma_0 - 29/2^10 = F_2500 (zeta_5 + zeta_5^4) - F_2499 (Fibonacci numbers), about 2^-1735, is not 0
    but no enclosure up to the precision cap (2048 bits) decides its sign: the claim fails, it is not counted as
    'does not hold' (mutants 81: message; 88: hi < 1)."""
    from certify.model.field import field
    F = field(5)
    fib = [0, 1]
    while len(fib) <= 2500:
        fib.append(fib[-1] + fib[-2])
    sigma0 = F(T) + fib[2500] * (F.zeta(1) + F.zeta(4)) - fib[2499]
    from certify.check.intervals import real_interval
    lo, hi = real_interval(sigma0 - T)
    assert sigma0 != F(T) and lo < 0 < hi < 1          # undecided at the cap, and narrow
    ok = Fraction(1, 16)
    r = _Condition4(5, 5, {0: ok, 1: ok, 2: ok, 3: ok, 4: ok}, C={0: Fraction(25, 64) - 2 * sigma0},
                    forged={"sigma_0": sigma0})
    assert _condition4_failure(r) == "claim 4.a: sign of sigma_0 - 29/2^10 undecided by intervals"


# ------------------------------------------------------------------ the threshold certificate in a folder run

def _threshold_folder(tmp_path):
    import shutil
    folder = tmp_path / "archive" / "condition4"
    shutil.copytree(fg.ARCHIVE / "condition4", folder)
    return folder / "threshold.json"


def _run(path):
    out = io.StringIO()
    code = verify_paths([str(path.parent.parent)], out=out)
    return code, out.getvalue().splitlines()


def test_threshold_certificate_lines(tmp_path, monkeypatch):
    """threshold.json in a folder run: one OK line with the replayed interval (_verify_one 4,
    _verify_threshold_one 1-7), a FAIL line and exit 1 for an edited file (8) and for a checker error, whose
    type and first 120 characters are shown (9-12)."""
    from certify.check import verify as V
    from certify.check.replay_threshold import verify_threshold_file
    path = _threshold_folder(tmp_path)
    line = verify_threshold_file(path).line()
    assert line.startswith("OK condition 4.a threshold: sigma in (9/320, 19/48) exactly")
    assert _run(path) == (0, [f"OK   condition4 threshold {path}: {line[3:]}", "1 of 1 certificates verified"])
    path.write_text(path.read_text().replace('"9/320"', '"9/330"', 1))
    assert _run(path) == (1, [f"FAIL condition4 threshold {path}: content_sha256 does not match the content "
                              "(the file was edited or corrupted)", "0 of 1 certificates verified"])

    def crash(p):
        raise ValueError("x" * 200)
    monkeypatch.setattr(V, "verify_threshold_file", crash)
    assert _run(path) == (1, [f"FAIL condition4 threshold {path}: checker error (ValueError: {'x' * 120})",
                              "0 of 1 certificates verified"])


# ------------------------------------------------------------------ folder runs (collect, verify_paths)

def test_parallel_run_prints_what_the_serial_run_prints(tmp_path, capsys):
    """--jobs 2 over several paths: the same lines, in the order of the files, as one process (verify_paths
    mutants of the parallel branch: no order, no results, no map); every path given is collected (collect 6:
    '=' for '+='); no file at all is exit 2 with a message on stderr (9-15)."""
    import shutil
    folder = tmp_path / "a"
    for scheme, N in (("deng-ma", 5), ("li-ma-bao", 3), ("novara-romani", 6)):
        (folder / scheme).mkdir(parents=True)
        shutil.copy(fg.ARCHIVE / scheme / f"N{N:03d}.json", folder / scheme)
    bad = fg.write_text(tmp_path / "b", "foo", "N123.json", "{}")
    paths = [str(folder), str(bad)]
    serial, parallel = io.StringIO(), io.StringIO()
    assert verify_paths(paths, out=serial) == 1
    assert verify_paths(paths, out=parallel, jobs=2) == 1
    lines = serial.getvalue().splitlines()
    assert parallel.getvalue().splitlines() == lines
    assert [line.split()[1] for line in lines[:4]] == ["deng-ma", "li-ma-bao", "novara-romani", "foo"]
    assert lines[4] == "3 of 4 certificates verified"
    capsys.readouterr()
    empty = tmp_path / "empty"
    empty.mkdir()
    out = io.StringIO()
    assert verify_paths([str(empty)], out=out) == 2 and out.getvalue() == ""
    assert capsys.readouterr().err == "certify verify: no certificate files found\n"


# ------------------------------------------------------------------ symmetry, checker errors

def _weights(N, **values):
    base = {family: [Fraction(1, 7)] * N for family in ("alpha", "beta", "gamma")}
    return SimpleNamespace(N=N, weights=SimpleNamespace(values=base | values))


def test_symmetry_checks_every_mirror_pair():
    """The mirror pairs of docs/reading-notes.md section 1 (alpha and gamma: j <-> 2 - j, beta: j <-> 3 - j,
    mod N); one broken pair breaks the symmetry (replay_symmetry mutants 16: no pair; 18: the pairs of the last
    two j at N = 3; 28: 'or')."""
    from certify.check.verify import replay_symmetry
    third = Fraction(1, 3)
    assert replay_symmetry(_weights(3), {}) is True
    assert replay_symmetry(_weights(3, alpha=[third, 1, 2]), {}) is False          # alpha_2 != alpha_3
    assert replay_symmetry(_weights(3, gamma=[1, 2, third]), {}) is False          # gamma_2 != gamma_3
    assert replay_symmetry(_weights(3, beta=[1, 2, 5]), {}) is False               # beta_1 != beta_2
    assert replay_symmetry(_weights(3, beta=[1, 1, 5]), {}) is True                # beta_3 is its own mirror
    assert replay_symmetry(_weights(5, beta=[1, 1, 4, 6, 4]), {}) is True          # beta_3 = beta_5
    assert replay_symmetry(_weights(5, beta=[1, 1, 4, 6, 5]), {}) is False


def test_checker_error_is_named_by_type_and_first_120_characters(monkeypatch):
    """Any error but a CheckFailure while checking a file is that file's reason (try_verify mutants 13-15)."""
    from certify.check import verify as V

    def crash(*args, **kwargs):
        raise ValueError("y" * 200)
    monkeypatch.setattr(V, "verify_file", crash)
    assert V.try_verify("N005.json") == (None, f"checker error (ValueError: {'y' * 120})")


# ------------------------------------------------------------------ exact values (replay.py), Table 3 (replay_condition)

def test_decode_element_embeds_every_coefficient():
    """{"M": 2, "coeffs": [a, b]} is a + b zeta_2 = a - b in any Q(zeta_{2k}) (decode_element mutant 9: only a);
    a number of a field that does not divide F's M is refused by name (13)."""
    from certify.check.replay import decode_element
    from certify.model.field import field
    F = field(4)
    assert decode_element({"M": 2, "coeffs": ["3", "1"]}, F, "x") == F(2)
    assert decode_element({"M": 4, "coeffs": ["0", "1"]}, F, "x") == F.zeta(1)
    with pytest.raises(CheckFailure) as info:
        decode_element({"M": 5, "coeffs": ["0", "1"]}, F, "x")
    assert str(info.value) == "x: lives in Q(zeta_5), not in Q(zeta_4)"


def test_a_missing_value_is_named():
    """Replay.value: a label the claim does not record is a CheckFailure naming claim and label, also when the
    claim has no values at all (mutants 3, 5, 8-10)."""
    from certify.check.replay import Replay
    for claim in ({"name": "2.a", "values": {"A_1": "5/8"}}, {"name": "2.a"}):
        with pytest.raises(CheckFailure) as info:
            Replay.value(None, claim, "A_4")
        assert str(info.value) == "claim 2.a: value A_4 is missing"


class _Table3:
    """The part of a Replay that Table 3 reads: A_nu, B_nu, C_nu (periodic in nu), recorded values from the claim."""

    def __init__(self, N, A, B=(), C=()):
        from certify.model.field import field
        self.F, self.N = field(4), N
        self.sums = {"alpha": list(A), "beta": list(B) or [0] * N, "gamma": list(C) or [0] * N}

    def fourier(self, family, nu):
        return self.F(0) + self.sums[family][nu % self.N]

    def value(self, claim, label):
        return self.F(0) + claim["values"][label]


def _table3(r, name, values):
    from certify.check.verify import replay_condition
    return replay_condition(r, {"name": name, "values": values})


def test_table3_conditions_from_the_fourier_sums():
    """Condition 2 needs A_1 = A_{N-1} = 5/8, both (mutants _replay_equalities 46: 'or'; replay_condition 74:
    A_{N+1} for A_{N-1}); Condition 3 at N = 4 reads A_0 and A_2 (83: N == 4 taken for N == 3)."""
    h, f = Fraction(1, 2), Fraction(5, 8)
    r = _Table3(5, [h, f, h, h, Fraction(3, 8)])
    assert _table3(r, "2.a", {"A_1": f, "A_4": Fraction(3, 8)}) is False
    r = _Table3(5, [h, f, h, h, f])
    assert _table3(r, "2.a", {"A_1": f, "A_4": f}) is True
    r = _Table3(4, [h, f, h, f])
    assert _table3(r, "3.a", {"A_0": h, "A_2": h}) is True
    r = _Table3(4, [h, f, Fraction(1, 4), f])
    assert _table3(r, "3.a", {"A_0": h, "A_2": Fraction(1, 4)}) is False


def test_recorded_value_labels_are_exactly_the_replayed_ones():
    """Extra or missing values are named, the first four in order (_expect_value_labels 3, 31, 33)."""
    h, f = Fraction(1, 2), Fraction(5, 8)
    r = _Table3(5, [h, f, h, h, f])
    extra = {"A_1": f, "A_4": f} | {f"x{k}": 0 for k in range(5)}
    with pytest.raises(CheckFailure) as info:
        _table3(r, "2.a", extra)
    assert str(info.value) == "claim 2.a: values not replayed: ['x0', 'x1', 'x2', 'x3']"
    r = _Table3(8, [h] * 8)
    with pytest.raises(CheckFailure) as info:
        _table3(r, "3.a", {"A_0": h})                     # A_2 .. A_6 missing: four are named
    assert str(info.value) == "claim 3.a: values missing: ['A_2', 'A_3', 'A_4', 'A_5']"
    with pytest.raises(CheckFailure) as info:
        _table3(r, "3.a", [h])
    assert str(info.value) == "claim 3.a: values: expected an object, found list"


def test_forged_claim_name_is_named(genuine, tmp_path):
    """A claim of no known name is refused by its place in the list (verify_content 81, 82, 84, 85)."""
    message = _rejection(genuine, lambda content: content["claims"][0].update(name="forged"), tmp_path)
    assert message.startswith("claims[0].name: 'forged' is not one of ['1.a', ")


@pytest.mark.parametrize("error, expected", [
    (RecursionError, "claim symmetry: the recorded data exceed the checker's resources"),
    (ValueError, f"claim symmetry: malformed certificate data (ValueError: {'z' * 120})"),
])
def test_an_error_inside_a_replay_fails_that_claim(genuine, tmp_path, monkeypatch, error, expected):
    """Any error of a replay rule is a one-line failure of its claim (verify_content 158-162)."""
    from certify.check import verify as V

    def crash(r, claim):
        raise error("z" * 200)
    monkeypatch.setitem(V.REPLAY, "symmetry", crash)
    assert _rejection(genuine, lambda content: None, tmp_path) == expected


def test_net_budget_one_is_a_valid_option(genuine, tmp_path):
    """max_nets is 1..2^30 and does not influence the replay (the recorded quadtrees are followed): the genuine
    content with max_nets = 1 verifies (_check_tool_and_options 78: the range starting at 2)."""
    path = fg.write(fg.forge(genuine, _set("options", "max_nets", 1)), tmp_path)
    assert verify_file(path).summary["certified"] is True


def _rejection_at(doc, edit, tmp_path, folder):
    path = fg.write_text(tmp_path, folder, "N006.json", json.dumps(fg.forge(doc, edit)))
    with pytest.raises(CheckFailure) as info:
        verify_file(path)
    return str(info.value)


@pytest.mark.parametrize("edit, folder, expected", [
    # verify_file: what is read before the replay is named (mutants 8, 18, 23, 26, 31, 38, 42)
    (_set("N", "6"), "deng-ma", "N: expected an integer, found str"),
    (_set("scheme", []), "deng-ma", "scheme: expected an object, found list"),
    (_set("scheme", {}), "deng-ma", "scheme: missing 'name'"),                                 # 27
    (_set("scheme", "name", "x" * 65), "x", "scheme name: a string of 65 characters exceeds the limit 64"),
    (_set("scheme", "name", 5), "x", "scheme name: expected a string, found int"),
    # verify_content: the depth caps (212, 215, 219, 224)
    (lambda c: c["options"].update(max_depth=0) or c["jacobian"].update(max_depth_option=0), "deng-ma",
     "condition_5a: a quadtree of depth 1 exceeds the recorded max_depth 0"),
    (_set("jacobian", "max_depth_option", 9), "deng-ma", "jacobian: max_depth_option 9 is not options.max_depth 10"),
    # _expect_keys: four unknown names of at most 30 characters (18, 19)
    (lambda c: c.update({f"{k}" * 40: 0 for k in range(5)}), "deng-ma",
     f"certificate: unknown field(s) {[str(k) * 30 for k in range(4)]}"),
])
def test_forged_file_data_are_rejected_by_name(genuine, tmp_path, edit, folder, expected):
    assert _rejection_at(genuine, edit, tmp_path, folder) == expected


def test_strict_accepts_a_matching_scheme_file(genuine, tmp_path):
    """--strict verifies a certificate whose scheme file matches (verify_file 73, 74)."""
    path = fg.write(genuine, tmp_path)
    assert verify_file(path, strict=True).scheme_file == "matches"


def test_errors_of_the_scheme_and_summary_steps_are_named(genuine, tmp_path, monkeypatch):
    """A SchemeError while forming the weights and any error inside the summary check are one-line failures
    (_weights 56, verify_content 232)."""
    from certify.check import verify as V
    from certify.model.scheme import Scheme
    path = fg.write(genuine, tmp_path)

    def scheme_error(self, N):
        raise SchemeError("no weights today")
    with monkeypatch.context() as m:
        m.setattr(Scheme, "weights", scheme_error)
        with pytest.raises(CheckFailure) as info:
            verify_file(path)
    assert str(info.value) == "scheme: no weights today"

    def crash(content, results):
        raise ValueError("z" * 200)
    monkeypatch.setattr(V, "check_spectrum_summary", crash)
    with pytest.raises(CheckFailure) as info:
        verify_file(path)
    assert str(info.value) == f"summary: malformed (ValueError: {'z' * 120})"


# ------------------------------------------------------------------ a negative certificate (regularity skipped)

@pytest.fixture(scope="module")
def negative(tmp_path_factory):
    """The honest certificate of the divergent N = 6 variant: convergence fails, the claims of the characteristic
    map are skipped, and its 'jacobian' record only names the depth cap."""
    root = tmp_path_factory.mktemp("negative")
    scheme = fg.divergent_scheme(root)
    assert main(["--scheme", str(scheme), "--N", "6", "--out", str(root / "out")]) == 1
    doc = fg.load("divergent", 6, root / "out")
    assert set(doc["certificate"]["jacobian"]) == {"max_depth_option", "skipped"}
    return doc


@pytest.mark.parametrize("edit, expected", [
    (_set("jacobian", []), "jacobian: expected an object, found list"),                  # 190, 198, 199
    (_set("jacobian", {}), "jacobian: missing 'max_depth_option'"),                      # 193, 194
    (_set("jacobian", "max_depth_option", "x" * 30),                                     # 213
     f"jacobian: max_depth_option {'x' * 20} is not options.max_depth 10"),
])
def test_jacobian_record_of_a_negative_certificate_is_still_read(negative, tmp_path, edit, expected):
    """Where the claim 'jacobian' is skipped, its record is still validated, by name (verify_content mutants)."""
    assert _rejection(negative, edit, tmp_path) == expected


def test_negative_certificate_with_depth_cap_zero_verifies(negative, tmp_path):
    """No quadtree is followed when Condition 5.a is skipped, so the depth cap 0 is met (verify_content 221:
    a default depth of 1)."""
    def edit(content):
        content["options"]["max_depth"] = content["jacobian"]["max_depth_option"] = 0
    path = fg.write(fg.forge(negative, edit), tmp_path)
    assert verify_file(path).summary["certified"] is False
