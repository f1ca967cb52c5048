"""The command line.

    certify --scheme NAME --N 3..50 [--out DIR] [--jobs J] [--max-depth D] [--max-nets M] [--force] [--json]
            [--executor E]
    certify verify PATH... [-v] [--schemes DIR | --scheme FILE] [--strict] [--jobs J] [--executor E]
    certify diff OLD NEW [--json]
    certify check --scheme FILE_OR_NAME --N ... --against DIR [--max-depth D] [--max-nets M] [--json]
    certify report DIR [--format md|tex|csv|json|html] [-o FILE]
    certify plot CERTIFICATE_OR_DIR --kind charmap|spectrum|quadtree|trends -o FILE
    certify threshold [-o FILE] [--verify FILE] [--figure FILE]
    certify --version

Exit codes: 0 every requested valence certified (every certificate verified; nothing regressed),
1 some valence not certified (some certificate rejected; something regressed), 2 bad input (a
one-line error; for a valence whose weights cannot be evaluated the other valences still run).
"""

import argparse
import json
import signal
import sys
import tempfile
import time
from pathlib import Path

from . import __version__
from .archive import existing_certificate, known_rows, planned_certificate, remove_stale_temporaries, weight_changes, write_index
from .regularity import DEFAULT_MAX_NETS
from .certificate import build_certificate, certificate_path, certificate_text, write_atomic_text
from .check.errors import CheckFailure
from .check.pool import fewer_collections
from .check.verify import MAX_DEPTH_OPTION, MAX_NETS_OPTION, collect, verify_content, verify_paths
from .executor import (ExecutorError, ExecutorSpec, Lost, check_available, map_unordered, open_executor,
                       parse_executor)
from .frontier import FrontierError
from .model.numtheory import prime_factors
from .model.scheme import MAX_VALENCE, SchemeError, available_schemes, load_scheme, scheme_from_data
from .valences import skip_notes

__all__ = ["main", "parse_valences", "format_table", "run_valences"]


class UsageError(ValueError):
    pass


def parse_valences(text):
    """'3..50', '3,5,7' or a mix ('3..6,10') -> sorted list of distinct integers in 3..MAX_VALENCE.

    >>> parse_valences("3..6,10")
    [3, 4, 5, 6, 10]
    """
    out = set()
    for part in text.split(","):
        part = part.strip()
        try:
            if ".." in part:
                a, b = part.split("..")
                lo, hi = int(a), int(b)
            else:
                lo = hi = int(part)
        except ValueError:
            raise UsageError(f"--N: cannot read {part!r} (use a..b or a,b,c)") from None
        if lo > hi:
            raise UsageError(f"--N: empty range {part!r} ({lo} > {hi})")
        if lo < 3:
            raise UsageError(f"--N: valence {lo} < 3 is not a valence of a closed quad mesh")
        if hi > MAX_VALENCE:
            raise UsageError(f"--N: valence {hi} exceeds the limit {MAX_VALENCE}")
        out.update(range(lo, hi + 1))
    return sorted(out)


# ------------------------------------------------------------------------ work (in worker processes)

_LOADED = {}  # scheme path -> Scheme, filled before the workers fork (they inherit its weights)


def _scheme_of(path):
    return _LOADED.get(path) or load_scheme(path)


def _certify(scheme, N, max_depth, max_nets, existing):
    """(how, summary, seconds, claims, text) for one valence: the existing certificate's content if the
    checker replays it (text None), else a new certificate (text = the file to write)."""
    t0 = time.perf_counter()
    if existing is not None:
        try:
            _, summary = verify_content(existing)
            return "replayed", summary, time.perf_counter() - t0, existing["claims"], None
        except CheckFailure:
            pass                    # an existing certificate that does not replay is recomputed
    content, timings = build_certificate(scheme, N, max_depth, max_nets)
    timings["total"] = time.perf_counter() - t0
    return "computed", content["summary"], timings["total"], content["claims"], certificate_text(content, timings)


def _work(task):
    """('computed' | 'replayed', scheme name, N, summary, seconds, claims) for one valence, or
    ('error', scheme name, N, message) if its weights cannot be evaluated (nothing is written).

    The local executor: the worker reads the existing certificate and writes the new one itself
    (atomically, :func:`certify.certificate.write_atomic_text`)."""
    kind, path, N, max_depth, max_nets, out_dir = task
    scheme = _scheme_of(path)
    target = certificate_path(out_dir, scheme.name, N)
    existing = existing_certificate(target) if kind == "replay" else None
    try:
        how, summary, seconds, claims, text = _certify(scheme, N, max_depth, max_nets, existing)
    except SchemeError as exc:      # the weights at N do not evaluate (see _plan): nothing is written
        return "error", scheme.name, N, str(exc)
    if text is not None:
        write_atomic_text(target, text)
    return how, scheme.name, N, summary, seconds, claims


def _ship_valence(task):
    """The Dask payload of a task, made in the client: the scheme definition and, for a replay, the
    existing certificate's content (workers need no access to the scheme file or to --out)."""
    kind, path, N, max_depth, max_nets, out_dir = task
    scheme = _scheme_of(path)
    existing = existing_certificate(certificate_path(out_dir, scheme.name, N)) if kind == "replay" else None
    return path, scheme.data, N, max_depth, max_nets, existing


def _work_remote(payload):
    """:func:`_work` on a Dask worker: the same computation (:func:`_certify`), but the certificate's text
    is returned and the client writes it (atomically, like the local executor), so a worker that dies
    mid-task leaves no file at all."""
    path, data, N, max_depth, max_nets, existing = payload
    scheme = scheme_from_data(data, path)
    try:
        how, summary, seconds, claims, text = _certify(scheme, N, max_depth, max_nets, existing)
    except SchemeError as exc:
        return "error", scheme.name, N, str(exc)
    return how, scheme.name, N, summary, seconds, claims, text


class Progress:
    """A progress bar on a terminal, plain lines otherwise; silent without a stream."""

    def __init__(self, total, stream=None):
        self.total, self.done, self.stream = total, 0, stream
        self.tty = stream is not None and stream.isatty()

    def skip(self, name, N):
        """A valence whose weights could not be evaluated (its error is printed at the end)."""
        self.done += 1
        if self.stream is None:
            return
        if self.tty:
            self.stream.write(f"\r{self.done}/{self.total} {name} N={N}: weights not evaluated\033[K"
                              + ("\n" if self.done == self.total else ""))
        else:
            self.stream.write(f"{self.done}/{self.total} {name} N={N}: weights not evaluated (valence skipped)\n")
        self.stream.flush()

    def step(self, name, N, summary, seconds, replayed):
        self.done += 1
        if self.stream is None:
            return
        status = "certified" if summary["certified"] else "NOT certified"
        how = f"replayed, {seconds:.2f} s" if replayed else f"{seconds:.2f} s"
        if self.tty:
            width = 30
            filled = width * self.done // self.total
            self.stream.write(f"\r[{'#' * filled}{'.' * (width - filled)}] {self.done}/{self.total} "
                              f"{name} N={N} {status} ({how})\033[K")
            if self.done == self.total:
                self.stream.write("\n")
        else:
            self.stream.write(f"{self.done}/{self.total} {name} N={N}: {status} ({how})\n")
        self.stream.flush()


# ------------------------------------------------------------------------ the table


def _mark(value):
    return "yes" if value else "NO"


def _condition4_mark(claims):
    """yes / NO / 'n/a nu=N/2' (the sigma form of Condition 4 does not exist at nu = N/2 only)."""
    c4 = next((c for c in claims if c["name"].startswith("4.")), None)
    if c4 is None:
        return "?"
    if c4["result"] is True:
        return "yes"
    per_nu = set(c4.get("values", {}).get("per_nu", {}).values())
    return "n/a nu=N/2" if per_nu == {"holds", "undefined"} else "NO"


_ROUTE = {"both": "5.a + J", "condition_5a": "5.a", "jacobian": "J", "none": "-"}


def format_table(rows):
    """The per-valence table of results (rows: (scheme, N, summary, claims, how))."""
    head = ("scheme", "N", "T3 1-3", "4", "sym", "lambda", "m", "m(1/4)", "max|other|",
            "5.a depth", "leaves", "J depth", "regular by", "C1", "curv", "status")
    lines = []
    for name, N, s, claims, how in rows:
        c = s["conditions"]
        first = all(v for k, v in c.items() if not k.startswith("4"))
        reg = s["regularity"]
        status = "certified" if s["certified"] else "not certified: " + s["reason"]
        lines.append((name, str(N), _mark(first), _condition4_mark(claims), _mark(s["symmetry"]), s["subdominant"],
                      str(s["subdominant_multiplicity"]), str(s["eta_multiplicity"]),
                      s["max_other_modulus"], str(reg["max_depth"]), str(reg["leaves"]),
                      str(reg.get("jacobian_max_depth", "-")), _ROUTE.get(reg.get("route"), "-"),
                      _mark(s["c1"]), _mark(s["bounded_curvature"]), f"{status} ({how})"))
    widths = [max(len(r[i]) for r in lines + [head]) for i in range(len(head) - 1)]
    fmt = "  ".join(f"{{:<{w}}}" for w in widths) + "  {}"
    return "\n".join([fmt.format(*head)] + [fmt.format(*r) for r in lines])


def _json_rows(rows, errors):
    return {"tool": {"name": "certify", "version": __version__},
            "valences": [{"scheme": name, "N": N, "how": how, "certified": s["certified"], "c1": s["c1"],
                          "bounded_curvature": s["bounded_curvature"], "reason": s["reason"],
                          "subdominant": s["subdominant"], "max_other_modulus": s["max_other_modulus"],
                          "eta_multiplicity": s["eta_multiplicity"], "regularity": s["regularity"]}
                         for name, N, s, claims, how in rows],
            "errors": errors}


# ------------------------------------------------------------------------ the main job


def _plan(schemes, valences, args, notes, errors):
    """The tasks of a run: ('compute' | 'replay', path, N, max_depth, max_nets, out) per defined valence.
    An existing certificate is replayed only if it was made by this version with the same options.

    Raises UsageError if an existing certificate of the same scheme name was made from another
    definition (unless --force)."""
    tasks = []
    for scheme in schemes:
        first = True
        kept, skipped = skip_notes(scheme, valences)
        notes += skipped
        for N in kept:
            if first:
                # the first valence's weights here, before any file is written (an error in a weight of
                # every valence stops the scheme now); the others' in the workers that certify them (once,
                # in parallel), where a SchemeError skips that valence (:func:`_work`)
                try:
                    scheme.weights(N)
                except SchemeError as exc:
                    errors.append(str(exc))
                    continue
                first = False
            path = certificate_path(args.out, scheme.name, N)
            existing = None if args.force else planned_certificate(path)   # parsed; the worker checks it
            kind = "compute"
            if existing is not None and _scheme_sha256(existing) != scheme.sha256():
                existing = existing_certificate(path)     # refused only if its envelope is intact
                if existing is not None:
                    raise UsageError(_overwrite_message(path, existing, scheme, N))
            if existing is not None and _same_run(existing, N, args):
                kind = "replay"
            tasks.append((_cost(N), (kind, scheme.path, N, args.max_depth, args.max_nets, args.out)))
    return [task for _, task in sorted(tasks, key=lambda t: -t[0])]   # costly valences first: balanced jobs


def _scheme_sha256(content):
    scheme = content.get("scheme")
    return scheme.get("sha256") if isinstance(scheme, dict) else None


def _same_run(content, N, args):
    """The certificate was made by this version, for N, with this run's options (replay it, else recompute)."""
    tool = content.get("tool")
    return (isinstance(tool, dict) and tool.get("version") == __version__ and content.get("N") == N
            and content.get("options") == {"max_depth": args.max_depth, "max_nets": args.max_nets})


def _cost(N):
    """An estimate of a valence's cost for ordering the tasks only: N blocks over a field of degree
    about phi(N) (the weights' field Q(zeta_M) has N | M)."""
    phi = N
    for q in prime_factors(N):
        phi = phi // q * (q - 1)
    return N * phi


def _overwrite_message(path, existing, scheme, N):
    """Refusal to overwrite a certificate of the same scheme name made from another definition."""
    changes = weight_changes(existing, scheme.weights(N))
    what = ", ".join(changes[:4]) + (f" and {len(changes) - 4} more" if len(changes) > 4 else "") if changes \
        else "the definition differs (weights at this N unchanged)"
    return (f"{path} holds a certificate of scheme {scheme.name!r} from another definition ({what}); "
            f"use --out DIR for a new folder, `certify check --against {Path(path).parent.parent}` to compare, "
            f"or --force to overwrite")


def _prepare_folders(schemes, out, need_write):
    for scheme in schemes:
        folder = Path(out) / scheme.name
        if not need_write:
            continue
        try:
            folder.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise UsageError(f"--out: cannot create {folder} ({exc.strerror or exc})") from None
        remove_stale_temporaries(folder)


def run_valences(schemes, valences, out, jobs=1, max_depth=10, force=False, progress_stream=None,
                 executor="local", max_nets=DEFAULT_MAX_NETS):
    """Certify (or replay) every valence of every scheme into ``out``; returns (rows, notes, errors,
    computed, wall seconds).  rows: (scheme, N, summary, claims, "computed" | "replayed").

    ``executor``: 'local' (a pool of ``jobs`` processes), 'dask', 'dask://HOST:PORT' or an
    :class:`certify.executor.ExecutorSpec`.  With Dask the plan, the replay decision, the progress
    and the writing of every file happen here as with the local pool; the workers compute
    (:func:`_work_remote`) and the client writes each returned certificate atomically.  A valence whose
    Dask workers died is an error ("no certificate written"), the others are kept."""
    spec = executor if isinstance(executor, ExecutorSpec) else parse_executor(executor, jobs)
    args = argparse.Namespace(out=out, jobs=jobs, max_depth=max_depth, max_nets=max_nets, force=force)
    _LOADED.update((scheme.path, scheme) for scheme in schemes)
    notes, errors = [], []
    tasks = _plan(schemes, valences, args, notes, errors)
    if not tasks and not errors:
        raise UsageError("nothing to do: " + ("; ".join(notes) or "no requested valence is defined by the scheme"))
    _prepare_folders(schemes, out, any(t[0] == "compute" for t in tasks))
    progress = Progress(len(tasks), progress_stream)
    rows, computed = [], 0
    with fewer_collections(), open_executor(spec) as client:
        t0 = time.perf_counter()       # the executor's start-up (a Dask cluster: seconds) is not counted
        fn = _work if spec.local else _work_remote
        for i, outcome in map_unordered(fn, tasks, spec, client, ship=_ship_valence,
                                        key=lambda t: f"{Path(t[1]).stem}-N{t[2]}"):
            if isinstance(outcome, Lost):
                _, path, N, *_ = tasks[i]
                errors.append(f"{_scheme_of(path).name} N={N}: {outcome.reason}; no certificate written")
                continue
            if outcome[0] == "error":                    # the weights of this valence do not evaluate
                _, name, N, message = outcome
                errors.append(message)
                progress.skip(name, N)
                continue
            how, name, N, summary, seconds, claims, *text = outcome
            if text and text[0] is not None:            # Dask: the client writes what the worker computed
                write_atomic_text(certificate_path(out, name, N), text[0])
            rows.append((name, N, summary, claims, how))
            computed += how == "computed"
            progress.step(name, N, summary, seconds, how == "replayed")
    if computed:
        written = [(name, N, summary) for name, N, summary, _, how in rows if how == "computed"]
        write_index(out, sorted({name for name, _, _ in written}), known_rows(out, written))
    rows.sort(key=lambda r: (r[0], r[1]))
    return rows, notes, errors, computed, time.perf_counter() - t0


def run(args):
    from .family_cli import UsageError as FamilyUsage, family_data, run_family_file
    data = family_data(args.scheme) if args.scheme != "all" else None
    if data is not None:                                              # a [family] file: certify.family
        from .family import FamilyError
        try:
            return run_family_file(args, data)
        except (FamilyUsage, FamilyError) as exc:          # outside the family classes, or a bad file: one line
            raise UsageError(str(exc)) from None
    spec = check_available(parse_executor(args.executor, args.jobs))
    valences = parse_valences(args.N)
    names = available_schemes() if args.scheme == "all" else [args.scheme]
    schemes = [load_scheme(n) for n in names]
    rows, notes, errors, computed, wall = run_valences(
        schemes, valences, args.out, args.jobs, args.max_depth, args.force, sys.stderr, spec, args.max_nets)
    for note in notes:
        print(f"note: {note}", file=sys.stderr)
    for error in errors:
        print(f"certify: error: {error} (valence skipped)", file=sys.stderr)
    ok = sum(1 for r in rows if r[2]["certified"])
    if args.json:
        print(json.dumps(_json_rows(rows, errors), indent=1, sort_keys=True))
    elif errors and not rows:                   # nothing was computed: the one-line errors are the whole answer
        return 2
    else:
        print(format_table(rows))
        print(f"\n{ok} of {len(rows)} valences certified; {computed} computed in {wall:.1f} s "
              f"with {spec.describe()}, {len(rows) - computed} replayed from existing certificates by the checker")
    return 2 if errors else (0 if ok == len(rows) else 1)


def run_check(args):
    """certify check: re-certify into a temporary folder, then diff against --against (never touched)."""
    from .diff import diff_paths
    against = Path(args.against)
    if not against.is_dir():
        raise UsageError(f"--against: {against} is not a folder of certificates")
    spec = check_available(parse_executor(args.executor, args.jobs))
    valences = parse_valences(args.N)
    scheme = load_scheme(args.scheme)
    with tempfile.TemporaryDirectory(prefix="certify-check-") as tmp:
        new, old = Path(tmp) / "new", Path(tmp) / "old" / scheme.name
        rows, notes, errors, computed, wall = run_valences([scheme], valences, new, args.jobs, args.max_depth,
                                                           True, sys.stderr, spec, args.max_nets)
        for error in errors:
            print(f"certify: error: {error} (valence skipped)", file=sys.stderr)
        old.mkdir(parents=True)
        for _, N, _, _, _ in rows:        # the certificates of DIR for the valences re-certified (read only)
            source = certificate_path(against, scheme.name, N)
            if source.is_file():
                (old / source.name).symlink_to(source.resolve())
        result = diff_paths(old, new / scheme.name)
        text = result.to_json() if args.json else result.text()
        text = text.replace(str(old), str(against / scheme.name)).replace(str(new / scheme.name),
                                                                          f"{scheme.path} (re-certified)")
    print(text)
    return 2 if errors else (1 if result.regressed else 0)


def run_verify(args):
    if args.jobs < 1:
        raise UsageError("--jobs must be >= 1")
    if args.scheme and args.schemes:
        raise UsageError("give --scheme FILE or --schemes DIR, not both")
    spec = check_available(parse_executor(args.executor, args.jobs))
    if spec.local:
        return verify_paths(args.paths, verbose=args.verbose, schemes_dir=args.schemes, jobs=args.jobs,
                            scheme_file=args.scheme, strict=args.strict)
    return _verify_dask(args, spec)


def _read_bounded(path, limit):
    """The bytes of path if it is a file of at most limit bytes, else None."""
    try:
        with Path(path).open("rb") as handle:
            data = handle.read(limit + 1)
    except OSError:
        return None
    return data if len(data) <= limit else None


def _shippable(path):
    """A file the Dask executor sends to a worker: a regular file within the checker's size bound (any other
    path is verified by the client itself, where the checker's own bounds fail it fast)."""
    from .check.envelope import MAX_FILE_BYTES
    try:
        return path.is_file() and path.stat().st_size <= MAX_FILE_BYTES
    except OSError:
        return False


def _ship_certificate(path, args):
    """The Dask payload of one certificate file: its bytes (read here, in the client), the scheme file it is
    compared with (bytes, or None if there is none) and the options."""
    from .check.envelope import MAX_FILE_BYTES
    from .model.scheme import MAX_SCHEME_BYTES, SCHEMES_DIR
    scheme_path = Path(args.scheme) if args.scheme else Path(args.schemes or SCHEMES_DIR) / f"{path.parent.name}.toml"
    return (path.parent.name, path.name, _read_bounded(path, MAX_FILE_BYTES), str(path), str(scheme_path),
            _read_bounded(scheme_path, MAX_SCHEME_BYTES + 1) if scheme_path.is_file() else None, bool(args.scheme),
            args.verbose, args.strict)


def _verify_remote(payload):
    """:func:`certify.check.verify._verify_one` on a Dask worker, on a private copy of the shipped files:
    ``<tmp>/c/<folder>/<file>`` (the folder and file names are what the checker's place check reads) and
    the scheme file; the lines name the client's paths."""
    from .check.verify import _verify_one
    folder, name, data, original, scheme_original, scheme, is_file, verbose, strict = payload
    if data is None:
        return False, [f"FAIL {original}: the file could not be read or changed size while it was sent to Dask"]
    with tempfile.TemporaryDirectory(prefix="certify-verify-") as tmp:
        cert = Path(tmp) / "c" / folder / name
        cert.parent.mkdir(parents=True)
        cert.write_bytes(data)
        schemes = Path(tmp) / "s"
        schemes.mkdir()
        scheme_copy = schemes / (Path(scheme_original).name if is_file else f"{folder}.toml")
        if scheme is not None:
            scheme_copy.write_bytes(scheme)
        ok, lines = _verify_one((cert, None if is_file else schemes, verbose, scheme_copy if is_file else None,
                                 strict))
    return ok, [line.replace(str(cert), original).replace(str(scheme_copy), scheme_original) for line in lines]


def _verify_dask(args, spec):
    """certify verify through Dask: the same lines, in the same (file) order, as the local executor."""
    from .check.verify import _verify_one
    out = sys.stdout
    files = collect(args.paths)
    if not files:
        print("certify verify: no certificate files found", file=sys.stderr)
        return 2
    results, shipped = [None] * len(files), []
    for i, path in enumerate(files):
        if _shippable(path):
            shipped.append(i)
        else:                        # the checker's own (fast) failure, here
            results[i] = _verify_one((path, args.schemes, args.verbose, args.scheme, args.strict))
    printed = bad = 0

    def flush():
        nonlocal printed, bad
        while printed < len(files) and results[printed] is not None:
            ok, lines = results[printed]
            bad += not ok
            for line in lines:
                print(line, file=out)
            printed += 1

    with open_executor(spec) as client:
        for j, outcome in map_unordered(_verify_remote, shipped, spec, client,
                                        ship=lambda i: _ship_certificate(files[i], args),
                                        key=lambda i: f"verify-{files[i].parent.name}-{files[i].stem}"):
            i = shipped[j]
            if isinstance(outcome, Lost):
                outcome = (False, [f"FAIL {files[i]}: not verified: {outcome.reason}"])
            results[i] = outcome
            flush()
    flush()
    print(f"{len(files) - bad} of {len(files)} certificates verified", file=out)
    return 0 if bad == 0 else 1


# ------------------------------------------------------------------------ parsers


EXECUTOR_HELP = ("where the tasks run: local (default: --jobs processes), dask (a local Dask cluster of --jobs "
                 "workers on 127.0.0.1) or dask://HOST:PORT (an existing Dask scheduler); Dask needs "
                 "pip install 'certify[dask]'")
MAX_NETS_HELP = (f"Condition 5.a's budget of nets per subdivision level, all 24 checks together (default "
                 f"{DEFAULT_MAX_NETS}, about 40 MB; memory grows with it); a run that needs more is inconclusive")


def _parser():
    p = argparse.ArgumentParser(prog="certify", description=(
        "Prove Table 3, the spectrum and Condition 5.a of Novara-Romani (CAGD 2015) for a scheme, and write "
        "one certificate per valence. Subcommands: verify, diff, check, report, plot, frontier, threshold, family "
        "(certify SUBCOMMAND -h)."))
    p.add_argument("--version", action="version", version=f"certify {__version__}")
    p.add_argument("--scheme", required=True, help="a name in schemes/ (or 'all') or a path to a scheme file")
    p.add_argument("--N", required=True, help=f"valences: a..b, a,b,c or a mix (3 <= N <= {MAX_VALENCE})")
    p.add_argument("--out", default="certificates", help="output folder (default: certificates)")
    p.add_argument("--jobs", type=int, default=1, help="valences computed in parallel (default 1)")
    p.add_argument("--max-depth", type=int, default=10, help="subdivision depth cap for Condition 5.a")
    p.add_argument("--max-nets", type=int, default=DEFAULT_MAX_NETS, help=MAX_NETS_HELP)
    p.add_argument("--executor", default="local", help=EXECUTOR_HELP)
    p.add_argument("--force", action="store_true",
                   help="recompute even if a matching certificate exists (and overwrite one of another definition)")
    p.add_argument("--json", action="store_true", help="a machine-readable summary on stdout instead of the table")
    return p


def _check_parser():
    p = argparse.ArgumentParser(prog="certify check", description=(
        "Re-certify a (possibly edited) scheme into a temporary folder and compare with existing certificates "
        "(never modified). Exit 0: nothing certified became uncertified; 1: a regression; 2: bad input."))
    p.add_argument("--scheme", required=True, help="a scheme name or file")
    p.add_argument("--N", required=True, help="valences: a..b, a,b,c or a mix")
    p.add_argument("--against", required=True, help="folder of certificates to compare with (e.g. certificates/)")
    p.add_argument("--jobs", type=int, default=1)
    p.add_argument("--max-depth", type=int, default=10)
    p.add_argument("--max-nets", type=int, default=DEFAULT_MAX_NETS, help=MAX_NETS_HELP)
    p.add_argument("--executor", default="local", help=EXECUTOR_HELP)
    p.add_argument("--json", action="store_true", help="the diff as JSON")
    return p


def _verify_parser():
    p = argparse.ArgumentParser(prog="certify verify", description=(
        "Replay certificates without searching: exact claims in exact arithmetic, inequalities in an "
        "interval arithmetic independent of python-flint. Each certificate is verified against the scheme "
        "definition it embeds; whether a scheme file of that name matches is reported."))
    p.add_argument("paths", nargs="+", help="certificate files or folders (<folder>/<scheme>/NXXX.json)")
    p.add_argument("-v", "--verbose", action="store_true", help="one line per claim")
    p.add_argument("--schemes", default=None, help="folder of scheme files to compare with (default: schemes/)")
    p.add_argument("--scheme", default=None, help="one scheme file to compare with")
    p.add_argument("--strict", action="store_true", help="fail unless the scheme file matches the certified one")
    p.add_argument("--jobs", type=int, default=1, help="certificates checked in parallel (default 1)")
    p.add_argument("--executor", default="local", help=EXECUTOR_HELP)
    return p


def _check_options(args):
    """One-line errors for --jobs, --max-depth and --max-nets out of their documented ranges."""
    if args.jobs < 1:
        raise UsageError("--jobs must be >= 1")
    if not 0 <= args.max_depth <= MAX_DEPTH_OPTION:
        raise UsageError(f"--max-depth must be in 0..{MAX_DEPTH_OPTION}")
    if not 1 <= args.max_nets <= MAX_NETS_OPTION:
        raise UsageError(f"--max-nets must be in 1..{MAX_NETS_OPTION} (default {DEFAULT_MAX_NETS})")


def _terminate(signum, frame):
    raise KeyboardInterrupt


def _dispatch(argv):
    if argv and argv[0] == "verify":
        return run_verify(_verify_parser().parse_args(argv[1:]))
    if argv and argv[0] == "diff":
        from .diff import diff_main
        return diff_main(argv[1:])
    if argv and argv[0] == "plot":
        from .plot import plot_main
        return plot_main(argv[1:])
    if argv and argv[0] == "report":
        from .report import report_main
        return report_main(argv[1:])
    if argv and argv[0] == "threshold":
        from .threshold_cli import threshold_main
        return threshold_main(argv[1:])
    if argv and argv[0] == "family":
        from .family_cli import family_main
        return family_main(argv[1:])
    if argv and argv[0] == "frontier":
        from .frontier import frontier_main
        signal.signal(signal.SIGTERM, _terminate)
        return frontier_main(argv[1:])
    if argv and argv[0] == "check":
        args = _check_parser().parse_args(argv[1:])
        _check_options(args)
        signal.signal(signal.SIGTERM, _terminate)
        return run_check(args)
    args = _parser().parse_args(argv)
    _check_options(args)
    signal.signal(signal.SIGTERM, _terminate)  # unwind, so temporary files are removed
    return run(args)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    try:
        return _dispatch(argv)
    except (SchemeError, UsageError, ExecutorError, FrontierError) as exc:
        print(f"certify: error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        where = exc.filename or "output"
        print(f"certify: error: {where}: {exc.strerror or exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("certify: interrupted; finished certificates are kept, rerun to complete", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
