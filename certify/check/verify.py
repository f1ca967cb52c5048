"""The independent checker: ``certify verify PATH...`` replays certificates without searching.

What it does, per certificate file (each step fails closed with a one-line reason):

1. envelope (:mod:`certify.check.envelope`): bounded size and nesting, valid JSON, known schema,
   ``content_sha256`` equal to the SHA-256 of the canonical content;
2. place: the file is ``<folder>/<scheme name>/NXXX.json`` with XXX the content's N and the
   folder named after the certificate's scheme (a certificate copied under another scheme's or
   valence's name fails);
3. scheme: the definition embedded in the certificate is a valid scheme (safe name, whitelist
   grammar) whose SHA-256 is the recorded one; the weights are re-derived from it exactly and
   must equal the recorded ones.  Whether a scheme file of that name is found (``schemes_dir``, or
   ``scheme_file``) and holds the same definition is reported beside the result (with
   ``strict``, anything but a match fails);
4. the content holds exactly the documented fields (:data:`CONTENT_KEYS`) and each claim exactly
   :data:`CLAIM_KEYS`; its prose (checks, method, reason) is bounded text that people read and the
   checker does not (a claim's evidence is its result and values: Table 3's recorded values must be
   exactly the replayed ones);
5. every claim of :func:`certify.check.decisions.required_claims` is replayed, in the checker's own
   dependency order (:data:`certify.check.decisions.REPLAY_ORDER`), each by its own rule: exact claims
   in exact arithmetic (Q(zeta_M)), every inequality in an interval arithmetic that does not use
   python-flint (:mod:`certify.check.intervals`); quadtrees of Condition 5.a are followed as
   recorded, never searched; the recorded list must hold exactly these claims, in any order;
6. the summary is recomputed from the replayed claims by the decision rules of
   :mod:`certify.check.decisions` and compared.

It trusts: the model (:mod:`certify.model`), mpmath's interval arithmetic, Python's integers and
fractions, and the theorems cited in the README.  It does not trust any number, multiplicity,
ball or tree written in the certificate: each is validated (:mod:`certify.check.decode`) before use.
"""

import contextlib
import re
import sys
from fractions import Fraction
from pathlib import Path

from ..model.canonical import canonical_json, content_hash
from ..model.scheme import MAX_VALENCE, SCHEMES_DIR, SchemeError, load_scheme, scheme_from_data
from .decisions import (REPLAY_ORDER, condition_names, properties, regularity_skipped, regularity_verdict,
                        required_claims, summary_reason)
from .decode import array, integer, mapping, string
from .envelope import read_envelope
from .errors import CheckFailure, expect as _expect
from .intervals import sign
from .pool import fewer_collections, process_pool
from .replay import Replay, decode_element
from .replay_jacobian import REPLAY_JACOBIAN
from .replay_regularity import MAX_TREE_DEPTH, REPLAY_REGULARITY
from .replay_spectrum import REPLAY_SPECTRUM, check_spectrum_summary
from .replay_threshold import verify_threshold_file

__all__ = ["verify_file", "try_verify", "collect", "verify_paths", "VerifyResult", "CheckFailure", "MAX_N",
           "MAX_DEPTH_OPTION", "MAX_NETS_OPTION"]

MAX_N = MAX_VALENCE           # the largest valence a certificate may claim
MAX_DEPTH_OPTION = MAX_TREE_DEPTH   # the largest depth cap a certificate may record (quadtrees are bounded by it)
MAX_NETS_OPTION = 1 << 30     # the largest Condition 5.a net budget (nets per level) a certificate may record
OPTIONS = ("max_depth", "max_nets")
CONTENT_KEYS = ("N", "claims", "field", "jacobian", "options", "regularity", "schema", "scheme", "spectrum", "summary",
                "tool", "weights")          # exactly these: no unreplayed datum rides along in a certificate
CLAIM_KEYS = ("name", "checks", "method", "result", "values", "reason")
SUMMARY_KEYS = ("N", "bounded_curvature", "bounded_curvature_spectrum", "c1", "c1_spectrum", "certified", "conditions",
                "convergence", "eta_multiplicity", "max_other_modulus", "reason", "regularity", "scheme", "subdominant",
                "subdominant_multiplicity", "symmetry")
MAX_TEXT = 1 << 20            # prose of a claim (checks, method, reason): read by people, never by the checker
TOOL_VERSIONS = re.compile(r"0\.3\.[0-9]+")    # certify versions whose certificate format this checker reads

# ------------------------------------------------------------------------ Table 3 (exact + intervals)


def _expect_value_labels(claim, labels):
    """The claim records exactly these values (no unchecked extra value a report could show)."""
    values = mapping(claim.get("values"), f"claim {claim['name']}: values")
    extra, missing = set(values) - set(labels), set(labels) - set(values)
    _expect(not extra and not missing, f"claim {claim['name']}: values "
            + (f"not replayed: {sorted(extra)[:4]}" if extra else f"missing: {sorted(missing)[:4]}"))


def _replay_equalities(r, claim, targets, shown=()):
    """Each recorded value must equal its definition (3.2) exactly; result = all equal targets.
    ``shown``: further values recorded for the reader, (label, family, nu), also checked exactly."""
    _expect_value_labels(claim, list(targets) + [label for label, _, _ in shown])
    ok = True
    for label, (family, nu, target) in targets.items():
        recomputed = (r.fourier("beta", 0) + r.fourier("gamma", 0)) if family == "B+C" else r.fourier(family, nu)
        _expect(r.value(claim, label) == recomputed, f"claim {claim['name']}: recorded {label} is wrong")
        ok = ok and recomputed == target
    for label, family, nu in shown:
        _expect(r.value(claim, label) == r.fourier(family, nu), f"claim {claim['name']}: recorded {label} is wrong")
    return ok


def replay_condition(r, claim):
    number = claim["name"].split(".")[0]
    N = r.N
    half, five8 = Fraction(1, 2), Fraction(5, 8)
    if number == "1":
        return _replay_equalities(r, claim, {"A_0": ("alpha", 0, half), "B_0+C_0": ("B+C", 0, Fraction(13, 16))},
                                  shown=[("B_0", "beta", 0), ("C_0", "gamma", 0)])
    if number == "2":
        return _replay_equalities(r, claim, {"A_1": ("alpha", 1, five8), f"A_{N - 1}": ("alpha", N - 1, five8)})
    if number == "3":
        nus = [0] if N == 3 else [0] + list(range(2, N - 1))
        return _replay_equalities(r, claim, {f"A_{nu}": ("alpha", nu, half) for nu in nus})
    return replay_condition4(r, claim)


def _condition4_at(r, claim, nu):
    """(verdict at nu: "holds" | "fails" | "undefined", whether sigma_nu is recorded) of Condition 4:
    sigma_nu (1 + cos) = 25/64 - C_nu exactly; sigma_nu >= 29/2^10 by intervals."""
    F = r.F
    C = r.fourier("gamma", nu)
    _expect(r.value(claim, f"C_{nu}") == C, f"claim {claim['name']}: recorded C_{nu} is wrong")
    if C != C.conj():
        return "fails", False
    one_plus_cos = 1 + F.cos_turns(Fraction(nu, r.N))
    if one_plus_cos == F.zero:
        return ("holds" if C == Fraction(25, 64) else "undefined"), False
    s = r.value(claim, f"sigma_{nu}")
    _expect(s * one_plus_cos == Fraction(25, 64) - C, f"claim {claim['name']}: recorded sigma_{nu} is wrong")
    side = sign(s - Fraction(29, 2 ** 10))        # 0 exactly, else decided by intervals
    _expect(side is not None, f"claim {claim['name']}: sign of sigma_{nu} - 29/2^10 undecided by intervals")
    return ("holds" if side >= 0 else "fails"), True


def replay_condition4(r, claim):
    """Condition 4 at every nu (:func:`_condition4_at`); the recorded per-nu verdicts must be these."""
    per_nu, labels = {}, ["per_nu"]
    for nu in range(r.N):
        labels.append(f"C_{nu}")
        per_nu[str(nu)], has_sigma = _condition4_at(r, claim, nu)
        labels += [f"sigma_{nu}"] if has_sigma else []
    _expect_value_labels(claim, labels)
    _expect(claim["values"]["per_nu"] == per_nu, f"claim {claim['name']}: recorded per_nu verdicts are not the "
                                                 f"replayed ones")
    return all(v == "holds" for v in per_nu.values())


def symmetric(weights, N):
    """The mirror pairs of docs/reading-notes.md section 1 are equal, exactly (weights at valence N)."""
    ok = True
    for family, shift in (("alpha", 2), ("beta", 3), ("gamma", 2)):
        vals = weights.values[family]
        for j in range(1, N + 1):
            jm = (shift - j - 1) % N + 1
            ok = ok and vals[j - 1] == vals[jm - 1]
    return ok


def real(weights):
    """Every weight is real, exactly."""
    return all(w == w.conj() for fam in ("alpha", "beta", "gamma") for w in weights.values[fam])


def replay_symmetry(r, claim):
    """Mirror pairs of docs/reading-notes.md section 1, exactly (:func:`symmetric`)."""
    return symmetric(r.weights, r.N)


def replay_real(r, claim):
    return real(r.weights)


def replay_regularity(r, claim):
    """The decision rule of :func:`certify.check.decisions.regularity_verdict` on the replayed claims;
    the recorded values (which hypotheses hold) must be the replayed ones."""
    result, values, _ = regularity_verdict(r.results, r.N)
    _expect(canonical_json(claim.get("values")) == canonical_json(values),
            f"claim regularity: recorded hypotheses {claim.get('values')!r}, "
                                           f"replay gives {values!r}")
    return result


REPLAY = {
    "1": replay_condition, "2": replay_condition, "3": replay_condition, "4": replay_condition,
    "symmetry": replay_symmetry, "real_weights": replay_real,
    **REPLAY_SPECTRUM,
    **REPLAY_REGULARITY,
    **REPLAY_JACOBIAN,
    "regularity": replay_regularity,
}


def _replay_rule(name):
    return REPLAY[name.split(".")[0]] if "." in name else REPLAY[name]


def _replay_order(N):
    """Claim names in the checker's dependency order."""
    out = []
    for group in REPLAY_ORDER:
        out += condition_names(N) if group == "table3" else [group]
    return out


# ------------------------------------------------------------------------ certificate level


class VerifyResult:
    """What one verified certificate says: scheme, N, summary and the scheme-file note."""

    def __init__(self, scheme, N, summary, scheme_file):
        self.scheme, self.N, self.summary, self.scheme_file = scheme, N, summary, scheme_file


def _check_place(path, name, N):
    """The file must be <folder named after the scheme>/NXXX.json with XXX = N."""
    path = Path(path)
    _expect(path.name == f"N{N:03d}.json", f"file name {path.name} does not match the certificate's valence "
                                           f"N={N} (expected N{N:03d}.json)")
    _expect(path.resolve().parent.name == name,
            f"a certificate of scheme {name!r} must be in a folder named {name}/ (found in "
            f"{path.resolve().parent.name}/)")


def _scheme_file_note(name, definition, schemes_dir, scheme_file):
    """'matches', 'differs (path)' or 'not found' for the scheme file of this name."""
    path = Path(scheme_file) if scheme_file else Path(schemes_dir or SCHEMES_DIR) / f"{name}.toml"
    if not path.is_file():
        return f"no scheme file {path}"
    try:
        scheme = load_scheme(path)
    except SchemeError as exc:
        return f"scheme file {path} is invalid ({str(exc)[:80]})"
    if scheme.name != name or scheme.data != definition:
        return f"scheme file {path} differs from the certified definition"
    return "matches"


def _weights(content, N):
    """The scheme rebuilt from the embedded definition and its exact weights at N, checked against
    the recorded ones."""
    scheme_rec = mapping(content.get("scheme"), "scheme", ("name", "sha256", "definition"))
    definition = scheme_rec["definition"]
    try:
        scheme = scheme_from_data(definition, "certified definition")
    except SchemeError as exc:
        raise CheckFailure(f"scheme: {exc}") from None
    _expect(scheme.name == scheme_rec["name"], "scheme: the recorded name is not the definition's")
    _expect(content_hash(definition) == scheme_rec["sha256"], "scheme: recorded sha256 is not that of the definition")
    _expect(scheme.defines(N), f"scheme: the definition gives no weights for N={N}")
    try:
        weights = scheme.weights(N)
    except SchemeError as exc:
        raise CheckFailure(f"scheme: {exc}") from None
    recorded = mapping(content.get("weights"), "weights", ("alpha", "beta", "gamma"))
    for family in ("alpha", "beta", "gamma"):
        values = array(recorded[family], f"weights: {family}", length=N)
        for j, (w, x) in enumerate(zip(weights.values[family], values), start=1):
            _expect(decode_element(x, weights.field, f"weights: {family}[{j}]") == w,
                    f"weights: recorded {family}[{j}] differs from the scheme's exact weight")
    return scheme, weights


def _check_tool_and_options(content):
    """The producing tool is certify of a version whose format this checker knows; the options are exactly
    the documented ones: ``max_depth``, the depth cap of Condition 5.a (0..MAX_DEPTH_OPTION), and
    ``max_nets``, its budget of nets per level (1..MAX_NETS_OPTION).  The replay follows the recorded
    quadtrees, so max_nets does not influence it; max_depth bounds their depth.  Returns max_depth."""
    tool = mapping(content.get("tool"), "tool", ("name", "version"))
    _expect(tool["name"] == "certify", f"tool: {str(tool['name'])[:40]!r} is not certify")
    _expect(isinstance(tool["version"], str) and TOOL_VERSIONS.fullmatch(tool["version"]) is not None,
            f"tool: version {str(tool['version'])[:40]!r} is not one whose certificates this checker reads "
            f"({TOOL_VERSIONS.pattern})")
    options = mapping(content.get("options"), "options", OPTIONS)
    _expect(set(options) == set(OPTIONS), f"options: unknown option(s) {sorted(set(options) - set(OPTIONS))}")
    integer(options["max_nets"], "options.max_nets", 1, MAX_NETS_OPTION)
    return integer(options["max_depth"], "options.max_depth", 0, MAX_DEPTH_OPTION)


def verify_content(content, log=None):
    """Replay the claims of a certificate's content; returns its summary or raises CheckFailure."""
    N = integer(content.get("N"), "N", 3, MAX_N)
    _expect_keys(content, CONTENT_KEYS, "certificate")
    max_depth = _check_tool_and_options(content)
    scheme, weights = _weights(content, N)
    _expect(integer(mapping(content.get("field"), "field", ("M",))["M"], "field.M", 1) == weights.field.M,
            f"field: recorded M is not that of the weights (Q(zeta_{weights.field.M}))")
    claims = array(content.get("claims"), "claims")
    by_name = {}
    for k, claim in enumerate(claims):
        _expect_keys(claim, CLAIM_KEYS, f"claims[{k}]")
        name = string(claim["name"], f"claims[{k}].name", required_claims(N))
        for key in ("checks", "method", "reason"):
            string(claim[key], f"claim {name}: {key}", max_len=MAX_TEXT)
        _expect(name not in by_name, f"claims: claim {name} is listed twice")
        by_name[name] = claim
    missing = required_claims(N) - set(by_name)
    _expect(not missing, "claims: missing " + ", ".join(sorted(missing)))
    mapping(content.get("summary"), "summary")
    r = Replay(content, weights)
    for name in _replay_order(N):
        claim = by_name[name]
        try:
            skipped = name in ("eigenvector", "condition_5a", "jacobian") and regularity_skipped(r.results)
            result = "not proven" if skipped else _replay_rule(name)(r, claim)
        except CheckFailure:
            raise
        except (MemoryError, RecursionError):
            raise CheckFailure(f"claim {name}: the recorded data exceed the checker's resources") from None
        except Exception as exc:       # fail closed: a malformed datum is a failure of this claim
            raise CheckFailure(f"claim {name}: malformed certificate data ({type(exc).__name__}: "
                               f"{str(exc)[:120]})") from None
        _expect(result == claim["result"] and type(result) is type(claim["result"]),
                f"claim {name}: recorded result {claim['result']!r}, replay gives {result!r}")
        r.results[name] = result
        if log:
            log(f"  {name}: {claim.get('checks', '')} -> replayed: {_verdict_words(result)}")
    jacobian_option = mapping(content.get("jacobian"), "jacobian", ("max_depth_option",))["max_depth_option"]
    _expect(jacobian_option == max_depth and type(jacobian_option) is int,
            f"jacobian: max_depth_option {str(jacobian_option)[:20]} is not options.max_depth {max_depth}")
    depth, _ = r.cache.get("regularity_counts", (0, 0))
    _expect(depth <= max_depth, f"condition_5a: a quadtree of depth {depth} exceeds the recorded max_depth {max_depth}")
    try:
        _check_summary(content, r)
    except CheckFailure:
        raise
    except Exception as exc:
        raise CheckFailure(f"summary: malformed ({type(exc).__name__}: {str(exc)[:120]})") from None
    return scheme, content["summary"]


def _expect_keys(obj, keys, what):
    """obj is a dict with exactly the keys ``keys``."""
    mapping(obj, what, keys)
    extra = sorted(set(obj) - set(keys))
    _expect(not extra, f"{what}: unknown field(s) {[str(k)[:30] for k in extra[:4]]}")


def _verdict_words(result):
    return {True: "holds", False: "does not hold"}.get(result, result)


def verify_file(path, schemes_dir=None, log=None, scheme_file=None, strict=False):
    """Replay one certificate; returns a :class:`VerifyResult`, raises CheckFailure naming what fails."""
    content = read_envelope(path)["certificate"]
    N = integer(content.get("N"), "N", 3, MAX_N)
    name = mapping(content.get("scheme"), "scheme", ("name",))["name"]
    string(name, "scheme name", max_len=64)
    _check_place(path, name, N)
    scheme, summary = verify_content(content, log)
    note = _scheme_file_note(scheme.name, scheme.data, schemes_dir, scheme_file)
    _expect(not strict or note == "matches", f"scheme: {note} (--strict)")
    return VerifyResult(scheme.name, N, summary, note)


def _check_summary(content, r):
    s, N, results = content["summary"], r.N, r.results
    p = properties(results)
    _expect(s.get("c1") is p["c1"] and s.get("bounded_curvature") is p["bounded_curvature"]
            and s.get("certified") is p["certified"],
            f"summary: certified/c1/bounded_curvature disagree with the replayed claims "
            f"(replay: c1 {p['c1']}, certified {p['certified']})")
    _expect(s.get("scheme") == content["scheme"]["name"] and canonical_json(s.get("N")) == canonical_json(N),
            "summary: scheme or N disagrees")
    conditions = mapping(s.get("conditions"), "summary.conditions")
    for key in condition_names(N):
        _expect(conditions.get(key) is (results[key] is True), f"summary: condition {key} disagrees with its claim")
    _expect(s.get("symmetry") is (results["symmetry"] is True), "summary: symmetry disagrees with its claim")
    _expect_keys(s, SUMMARY_KEYS, "summary")
    reasons = {c["name"]: c["reason"] for c in content["claims"]}
    _expect(s["reason"] == summary_reason(results, reasons, N),
            "summary: reason is not the first unproven claim's (decisions.summary_reason)")
    check_spectrum_summary(content, results)
    depth, leaves = r.cache.get("regularity_counts", (0, 0))
    reg = mapping(s.get("regularity"), "summary.regularity")
    jdepth, jleaves = r.cache.get("jacobian_counts", (0, 0))
    route = regularity_verdict(results, N)[1]["route"]
    expected = {"certified": results["regularity"] is True, "max_depth": depth, "leaves": leaves, "checks": 24,
                "route": route, "jacobian_max_depth": jdepth, "jacobian_leaves": jleaves}
    _expect(canonical_json(reg) == canonical_json(expected),
            "summary: regularity disagrees with the replayed quadtrees and routes")


def try_verify(path, schemes_dir=None, log=None, scheme_file=None, strict=False):
    """(VerifyResult, None) if the certificate replays, else (None, the one-line reason).

    Never raises (fail closed): whatever goes wrong while checking this file is its reason."""
    return _fail_closed(verify_file, path, schemes_dir, log, scheme_file, strict)


def _fail_closed(check, *args):
    """(check(*args), None), or (None, the one-line reason) for anything it raises but an interrupt:
    a CheckFailure's message, or the type and text of any other exception (MemoryError,
    RecursionError, ...)."""
    try:
        return check(*args), None
    except CheckFailure as exc:
        return None, str(exc)
    except KeyboardInterrupt:
        raise
    except BaseException as exc:       # MemoryError, RecursionError, anything: this file fails
        return None, f"checker error ({type(exc).__name__}: {str(exc)[:120]})"


def _verify_one(task):
    """(ok, lines) for one file: the result line first, then (verbose) one line per claim."""
    path, schemes_dir, verbose, scheme_file, strict = task
    if Path(path).name == THRESHOLD_FILE:
        return _verify_threshold_one(path)
    lines = []
    res, why = try_verify(path, schemes_dir, lines.append if verbose else None, scheme_file, strict)
    if res is None and why == _FAMILY_SCHEMA_MESSAGE:     # a family certificate: its own replay, its own place
        return _verify_family_one(path)
    if res is None:
        return False, [f"FAIL {_who(path)}{path}: {why}"]
    s = res.summary
    status = "certified" if s["certified"] is True else "replayed, NOT certified: " + str(s.get("reason", ""))
    return True, [f"OK   {res.scheme} N={res.N} {path}: {status} [scheme file: {res.scheme_file}]"] + lines


def _verify_threshold_one(path):
    """(ok, [line]) for the threshold certificate, fail closed like :func:`try_verify`."""
    res, why = _fail_closed(verify_threshold_file, path)
    if res is None:
        return False, [f"FAIL condition4 threshold {path}: {why}"]
    return True, [f"OK   condition4 threshold {path}: {res.line().removeprefix('OK ')}"]


def _verify_family_one(path):
    """(ok, [line]) for a family certificate (schema certify-family/1), fail closed; it must lie at
    <dir>/families/<scheme>-mode<k>/NXXX.json (beta: <scheme>-beta-mode<k>)."""
    from .replay_family import verify_family_file
    res, why = _fail_closed(verify_family_file, path)
    if res is None:
        return False, [f"FAIL family {_who(path)}{path}: {why}"]
    p = Path(path)
    if p.parent.parent.name != FAMILIES_DIR or p.parent.name != res.folder or p.name != f"N{res.N:03d}.json":
        return False, [f"FAIL family {_who(path)}{path}: the file is not where the family {res.folder} "
                       f"N={res.N} belongs ({FAMILIES_DIR}/{res.folder}/N{res.N:03d}.json)"]
    return True, [f"OK   {res.line().removeprefix('OK ')} {path}"]


def _who(path):
    """'scheme N=n ' as far as the file name and folder tell (for FAIL lines)."""
    p = Path(path)
    stem = p.stem[1:] if p.stem.startswith("N") else ""
    return f"{p.parent.name} N={int(stem)} " if stem.isdigit() else ""


def _size(path):
    try:
        return path.stat().st_size
    except OSError:
        return 0


THRESHOLD_FILE = "threshold.json"   # the Condition 4.a threshold certificate (certify.check.replay_threshold)
FAMILIES_DIR = "families"           # <dir>/families/<scheme>-mode<k>/NXXX.json: family certificates (replay_family)
_FAMILY_SCHEMA_MESSAGE = "unknown schema 'certify-family/1' (expected certify-certificate/1)"   # envelope's words


def collect(paths):
    """The certificate files named by paths: files as given, folders searched for NXXX.json and for the
    threshold certificate (``threshold.json``)."""
    files = []
    for p in map(Path, paths):
        files += sorted(list(p.rglob("N*.json")) + list(p.rglob(THRESHOLD_FILE))) if p.is_dir() else [p]
    return files


def verify_paths(paths, verbose=False, schemes_dir=None, out=None, jobs=1, scheme_file=None, strict=False):
    """Verify files and folders (recursively, NXXX.json); prints one line per file; exit code."""
    out = out or sys.stdout
    files = collect(paths)
    if not files:
        print("certify verify: no certificate files found", file=sys.stderr)
        return 2
    tasks = [(f, schemes_dir, verbose, scheme_file, strict) for f in files]
    parallel = jobs > 1 and len(tasks) > 1
    with fewer_collections(), process_pool(jobs) if parallel else contextlib.nullcontext() as pool:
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
