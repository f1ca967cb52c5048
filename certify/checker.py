"""The independent checker: ``certify verify PATH...`` replays certificates without searching.

What it does, per certificate file:

1. envelope: valid JSON, known schema, ``content_sha256`` equal to the SHA-256 of the
   canonical content, file name ``NXXX.json`` equal to the content's N;
2. scheme: the scheme file (looked up by name in ``schemes/``) has the recorded SHA-256
   and definition, and re-derives exactly the recorded weights;
3. every claim is replayed, each by its own rule (see :data:`REPLAY`):
   exact claims in exact arithmetic (Q(zeta_M), :mod:`certify.field`), every
   inequality in an interval arithmetic that does not use python-flint (mpmath's
   ``iv`` and exact rationals, :mod:`certify.intervals`); quadtrees of Condition 5.a are
   followed as recorded, never searched;
4. the summary is recomputed from the replayed claims and compared.

It trusts: the model (:mod:`certify.topology`, :mod:`certify.blocks`, the weight parser),
the exact field, mpmath's interval arithmetic, and the theorems cited in the README.
It does not trust: any number, multiplicity, ball or tree written in the certificate.
"""

import contextlib
import sys
from fractions import Fraction
from pathlib import Path

from .certificate import CertificateError, certified_from, read_certificate
from .encode import exact
from .intervals import real_interval
from .replay import CheckFailure, Replay, expect as _expect
from .replay_regularity import REPLAY_REGULARITY
from .replay_spectrum import REPLAY_SPECTRUM, check_spectrum_summary
from .parallel import process_pool
from .scheme import SCHEMES_DIR, SchemeError, load_scheme

__all__ = ["verify_file", "verify_paths", "CheckFailure", "Replay"]

# ------------------------------------------------------------------------ Table 3 (exact + intervals)


def _replay_equalities(r, claim, targets):
    """Each recorded value must equal its definition (3.2) exactly; result = all equal targets."""
    ok = True
    for label, (family, nu, target) in targets.items():
        recomputed = (r.fourier("beta", 0) + r.fourier("gamma", 0)) if family == "B+C" else r.fourier(family, nu)
        _expect(r.value(claim, label) == recomputed, f"claim {claim['name']}: recorded {label} is wrong")
        ok = ok and recomputed == target
    return ok


def replay_condition(r, claim):
    number = claim["name"].split(".")[0]
    N = r.N
    half, five8 = Fraction(1, 2), Fraction(5, 8)
    if number == "1":
        return _replay_equalities(r, claim, {"A_0": ("alpha", 0, half), "B_0+C_0": ("B+C", 0, Fraction(13, 16))})
    if number == "2":
        return _replay_equalities(r, claim, {"A_1": ("alpha", 1, five8), f"A_{N - 1}": ("alpha", N - 1, five8)})
    if number == "3":
        nus = [0] if N == 3 else [0] + list(range(2, N - 1))
        return _replay_equalities(r, claim, {f"A_{nu}": ("alpha", nu, half) for nu in nus})
    return replay_condition4(r, claim)


def replay_condition4(r, claim):
    """Condition 4: sigma_nu (1 + cos) = 25/64 - C_nu exactly; sigma_nu >= 29/2^10 by intervals."""
    F, N = r.F, r.N
    ok = True
    for nu in range(N):
        C = r.fourier("gamma", nu)
        _expect(r.value(claim, f"C_{nu}") == C, f"claim {claim['name']}: recorded C_{nu} is wrong")
        if C != C.conj():
            ok = False
            continue
        one_plus_cos = 1 + F.cos_turns(Fraction(nu, N))
        if one_plus_cos == F.zero:
            ok = ok and C == Fraction(25, 64)
            continue
        s = r.value(claim, f"sigma_{nu}")
        _expect(s * one_plus_cos == Fraction(25, 64) - C, f"claim {claim['name']}: recorded sigma_{nu} is wrong")
        diff = s - Fraction(29, 2 ** 10)
        if diff == F.zero:
            continue
        lo, hi = real_interval(diff)
        _expect(lo > 0 or hi < 0, f"claim {claim['name']}: sign of sigma_{nu} - 29/2^10 undecided by intervals")
        ok = ok and lo > 0
    return ok


def replay_symmetry(r, claim):
    """Mirror pairs of NOTES section 1, exactly."""
    N, ok = r.N, True
    for family, shift in (("alpha", 2), ("beta", 3), ("gamma", 2)):
        vals = r.weights.values[family]
        for j in range(1, N + 1):
            jm = (shift - j - 1) % N + 1
            ok = ok and vals[j - 1] == vals[jm - 1]
    return ok


def replay_real(r, claim):
    return all(w == w.conj() for fam in ("alpha", "beta", "gamma") for w in r.weights.values[fam])


REPLAY = {
    "1": replay_condition, "2": replay_condition, "3": replay_condition, "4": replay_condition,
    "symmetry": replay_symmetry, "real_weights": replay_real,
    **REPLAY_SPECTRUM,
    **REPLAY_REGULARITY,
}


def _replay_rule(name):
    return REPLAY.get(name.split(".")[0]) if "." in name else REPLAY.get(name)


# ------------------------------------------------------------------------ certificate level


def _load(path):
    """The content of a certificate whose envelope (JSON, schema, content hash) is intact."""
    try:
        return read_certificate(path)["certificate"]
    except CertificateError as exc:
        raise CheckFailure(str(exc).split(": ", 1)[-1]) from None


def verify_file(path, schemes_dir=None, log=None):
    """Replay one certificate; returns its summary, raises CheckFailure naming what fails."""
    content = _load(path)
    N = content.get("N")
    _expect(Path(path).name == f"N{N:03d}.json" if isinstance(N, int) else False,
            f"file name {Path(path).name} does not match the certificate's valence N={N}")
    name = content["scheme"]["name"]
    folder = Path(schemes_dir) if schemes_dir else SCHEMES_DIR
    try:
        scheme = load_scheme(folder / f"{name}.toml")
    except SchemeError as exc:
        raise CheckFailure(f"scheme: {exc}") from None
    _expect(scheme.sha256() == content["scheme"]["sha256"] and scheme.data == content["scheme"]["definition"],
            f"scheme {name}: the scheme file differs from the one certified (edited after certification?)")
    weights = scheme.weights(N)
    for family in ("alpha", "beta", "gamma"):
        recorded = content["weights"][family]
        _expect(len(recorded) == N and all(exact(w) == x for w, x in zip(weights.values[family], recorded)),
                f"weights: recorded {family} differ from the scheme's exact weights")
    r = Replay(content, weights)
    names = [claim["name"] for claim in content["claims"]]
    required = _required_claims(N)
    _expect(len(names) == len(set(names)), "claims: a claim is listed twice")
    _expect(set(names) == required, "claims: missing " + ", ".join(sorted(required - set(names)))
            + ("; unexpected " + ", ".join(sorted(set(names) - required)) if set(names) - required else ""))
    for claim in content["claims"]:
        rule = _replay_rule(claim["name"])
        _expect(rule is not None, f"claim {claim['name']}: no replay rule for this claim")
        result = rule(r, claim)
        _expect(result == claim["result"],
                f"claim {claim['name']}: recorded result {claim['result']!r}, replay gives {result!r}")
        r.results[claim["name"]] = result
        if log:
            log(f"  ok {claim['name']}: {claim['checks']} -> {result}")
    _check_summary(content, r)
    return content["summary"]


def _required_claims(N):
    """Every claim a certificate of valence N must hold, by name."""
    conditions = {f"{number}.{'b' if N == 3 else 'a'}" for number in (1, 2, 3, 4)}
    return conditions | {"symmetry", "real_weights"} | set(REPLAY_SPECTRUM) | set(REPLAY_REGULARITY)


def _check_summary(content, r):
    s, N, results = content["summary"], content["N"], r.results
    c1, certified = certified_from(results)
    _expect(s["c1"] == c1 and s["bounded_curvature"] == certified and s["certified"] == certified,
            f"summary: certified/c1/bounded_curvature disagree with the replayed claims "
            f"(replay: c1 {c1}, certified {certified})")
    _expect(s["scheme"] == content["scheme"]["name"] and s["N"] == N, "summary: scheme or N disagrees")
    for number in (1, 2, 3, 4):
        key = f"{number}.{'b' if N == 3 else 'a'}"
        _expect(key in results, f"claim {key} is missing")
        _expect(s["conditions"].get(key) == (results[key] is True), f"summary: condition {key} disagrees with its claim")
    _expect(s["symmetry"] == (results.get("symmetry") is True), "summary: symmetry disagrees with its claim")
    check_spectrum_summary(content, results)
    for name in ("eigenvector", "condition_5a", "regularity"):
        _expect(name in results, f"claim {name} is missing")
    depth, leaves = r.cache.get("regularity_counts", (0, 0))
    reg = s["regularity"]
    _expect(reg["certified"] == (results["regularity"] is True) and reg["max_depth"] == depth
            and reg["leaves"] == leaves and reg["checks"] == 24,
            "summary: regularity disagrees with the replayed quadtrees")


def _verify_one(task):
    """(ok, lines) for one file: the result line first, then (verbose) one line per claim."""
    path, schemes_dir, verbose = task
    lines = []
    try:
        summary = verify_file(path, schemes_dir, lines.append if verbose else None)
        status = "certified" if summary["certified"] else "replayed, NOT certified: " + summary["reason"]
        # (verify_file has checked summary["certified"] against the replayed claims)
        return True, [f"OK   {path}: {status}"] + lines
    except CheckFailure as exc:
        return False, [f"FAIL {path}: {exc}"]
    except (KeyError, TypeError, ValueError, IndexError, AttributeError) as exc:
        return False, [f"FAIL {path}: malformed certificate ({type(exc).__name__}: {exc})"]


def _size(path):
    try:
        return path.stat().st_size
    except OSError:
        return 0


def verify_paths(paths, verbose=False, schemes_dir=None, out=None, jobs=1):
    """Verify files and folders (recursively, NXXX.json); prints one line per file; exit code."""
    out = out or sys.stdout
    files = []
    for p in map(Path, paths):
        files += sorted(p.rglob("N*.json")) if p.is_dir() else [p]
    if not files:
        print("certify verify: no certificate files found", file=sys.stderr)
        return 2
    tasks = [(f, schemes_dir, verbose) for f in files]
    parallel = jobs > 1 and len(tasks) > 1
    with process_pool(jobs) if parallel else contextlib.nullcontext() as pool:
        if parallel:   # largest files (the costly valences) first, for balanced jobs; report in order
            order = sorted(range(len(tasks)), key=lambda i: -_size(files[i]))
            done = pool.map(_verify_one, [tasks[i] for i in order], chunksize=1)
            results = [None] * len(tasks)
            for i, result in zip(order, done):
                results[i] = result
        else:
            results = map(_verify_one, tasks)
    bad = 0
    for ok, lines in results:
        bad += not ok
        for line in lines:
            print(line, file=out)
    print(f"{len(files) - bad} of {len(files)} certificates verified", file=out)
    return 0 if bad == 0 else 1
