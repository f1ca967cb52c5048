"""The command line: ``certify --scheme NAME --N 3..50`` and ``certify verify PATH...``.

Exit codes: 0 every requested valence certified (or every certificate verified),
1 some valence not certified (or some certificate rejected), 2 bad input (one-line error).
"""

import argparse
import contextlib
import signal
import sys
import time
from pathlib import Path

from .archive import existing_matches, remove_stale_temporaries, write_index
from .certificate import build_certificate, certificate_path, certificate_text, write_atomic_text
from .checker import verify_paths
from .parallel import process_pool
from .scheme import SchemeError, available_schemes, load_scheme

__all__ = ["main", "parse_valences"]


class UsageError(ValueError):
    pass


def parse_valences(text):
    """'3..50', '3,5,7' or a mix ('3..6,10') -> sorted list of distinct integers.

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
                if lo > hi:
                    raise UsageError(f"--N: empty range {part!r}")
                out.update(range(lo, hi + 1))
            else:
                out.add(int(part))
        except ValueError:
            raise UsageError(f"--N: cannot read {part!r} (use a..b or a,b,c)") from None
    bad = sorted(n for n in out if n < 3)
    if bad:
        raise UsageError(f"--N: valence {bad[0]} < 3 is not a valence of a closed quad mesh")
    return sorted(out)


_LOADED = {}  # scheme path -> Scheme, filled before the workers fork (they inherit its weights)


def _work(task):
    path, N, max_depth, out_dir = task
    scheme = _LOADED.get(path) or load_scheme(path)
    t0 = time.perf_counter()
    content, timings = build_certificate(scheme, N, max_depth)
    timings["total"] = time.perf_counter() - t0
    write_atomic_text(certificate_path(out_dir, scheme.name, N), certificate_text(content, timings))
    return scheme.name, N, content["summary"], timings["total"]


class Progress:
    """A progress bar on a terminal, plain lines otherwise (on stderr)."""

    def __init__(self, total, stream=None):
        self.total, self.done, self.stream = total, 0, stream or sys.stderr
        self.tty = self.stream.isatty()

    def step(self, name, N, summary, seconds, cached):
        self.done += 1
        status = "certified" if summary["certified"] else "NOT certified"
        how = "cached" if cached else f"{seconds:.2f} s"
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


def _mark(value):
    return "yes" if value else "NO"


def format_table(rows):
    """The per-valence table of results (rows: (scheme, N, summary))."""
    head = ("scheme", "N", "T3 1-3", "4", "sym", "lambda", "m", "m(1/4)", "max|other|",
            "5.a depth", "leaves", "C1", "curv", "status")
    lines = []
    for name, N, s in rows:
        c = s["conditions"]
        first = all(v for k, v in c.items() if not k.startswith("4"))
        fourth = next(v for k, v in c.items() if k.startswith("4"))
        reg = s["regularity"]
        lines.append((name, str(N), _mark(first), _mark(fourth), _mark(s["symmetry"]), s["subdominant"],
                      str(s["subdominant_multiplicity"]), str(s["eta_multiplicity"]),
                      s["max_other_modulus"], str(reg["max_depth"]), str(reg["leaves"]),
                      _mark(s["c1"]), _mark(s["bounded_curvature"]),
                      "certified" if s["certified"] else "not certified: " + s["reason"]))
    widths = [max(len(r[i]) for r in lines + [head]) for i in range(len(head) - 1)]
    fmt = "  ".join(f"{{:<{w}}}" for w in widths) + "  {}"
    return "\n".join([fmt.format(*head)] + [fmt.format(*r) for r in lines])


def run(args):
    valences = parse_valences(args.N)
    names = available_schemes() if args.scheme == "all" else [args.scheme]
    schemes = [load_scheme(n) for n in names]
    _LOADED.update((scheme.path, scheme) for scheme in schemes)
    tasks, rows, notes = [], [], []
    for scheme in schemes:
        for N in valences:
            if N == 4 and 4 not in scheme.explicit_valences():
                notes.append(f"{scheme.name}: N = 4 is the regular valence; skipped")
                continue
            if not scheme.defines(N):
                notes.append(f"{scheme.name}: no weights for N = {N}; skipped")
                continue
            degree = scheme.weights(N).field.degree  # fail fast on a bad weight, before any file is written
            path = certificate_path(args.out, scheme.name, N)
            cached = None if args.force else existing_matches(path, scheme, N, args.max_depth)
            if cached is not None:
                rows.append((scheme.name, N, cached))
            else:
                tasks.append((degree * N, (scheme.path, N, args.max_depth, args.out)))
    tasks = [task for _, task in sorted(tasks, key=lambda t: -t[0])]  # costly valences first: balanced jobs
    for note in notes:
        print(f"note: {note}", file=sys.stderr)
    for scheme in schemes:
        folder = Path(args.out) / scheme.name
        try:
            folder.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise UsageError(f"--out: cannot create {folder} ({exc.strerror or exc})") from None
        remove_stale_temporaries(folder)
    if not tasks and not rows:
        raise UsageError("nothing to do: no requested valence is defined by the scheme")
    progress = Progress(len(tasks) + len(rows))
    for name, N, summary in rows:
        progress.step(name, N, summary, 0.0, True)
    t0 = time.perf_counter()
    parallel = args.jobs > 1 and len(tasks) > 1
    with process_pool(args.jobs) if parallel else contextlib.nullcontext() as pool:
        for name, N, summary, seconds in (pool.imap_unordered(_work, tasks) if parallel else map(_work, tasks)):
            rows.append((name, N, summary))
            progress.step(name, N, summary, seconds, False)
    wall = time.perf_counter() - t0
    write_index(args.out, [scheme.name for scheme in schemes])
    rows.sort(key=lambda r: (r[0], r[1]))
    print(format_table(rows))
    ok = sum(1 for r in rows if r[2]["certified"])
    print(f"\n{ok} of {len(rows)} valences certified; {len(tasks)} computed in {wall:.1f} s "
          f"with {args.jobs} job(s), {len(rows) - len(tasks)} unchanged")
    return 0 if ok == len(rows) else 1


def run_verify(args):
    if args.jobs < 1:
        raise UsageError("--jobs must be >= 1")
    return verify_paths(args.paths, verbose=args.verbose, schemes_dir=args.schemes, jobs=args.jobs)


def _parser():
    p = argparse.ArgumentParser(prog="certify", description=(
        "Prove Table 3, the spectrum and Condition 5.a of Novara-Romani (CAGD 2015) for a scheme, "
        "and write one certificate per valence. `certify verify PATH...` replays certificates."))
    p.add_argument("--scheme", required=True, help="a name in schemes/ (or 'all') or a path to a scheme file")
    p.add_argument("--N", required=True, help="valences: a..b, a,b,c or a mix")
    p.add_argument("--out", default="certificates", help="output folder (default: certificates)")
    p.add_argument("--jobs", type=int, default=1, help="valences computed in parallel (default 1)")
    p.add_argument("--max-depth", type=int, default=10, help="subdivision depth cap for Condition 5.a")
    p.add_argument("--force", action="store_true", help="recompute even if a matching certificate exists")
    return p


def _verify_parser():
    p = argparse.ArgumentParser(prog="certify verify", description=(
        "Replay certificates without searching: exact claims in exact arithmetic, inequalities in an "
        "interval arithmetic independent of python-flint."))
    p.add_argument("paths", nargs="+", help="certificate files or folders")
    p.add_argument("-v", "--verbose", action="store_true", help="one line per claim")
    p.add_argument("--schemes", default=None, help="folder of scheme files (default: schemes/)")
    p.add_argument("--jobs", type=int, default=1, help="certificates checked in parallel (default 1)")
    return p


def _terminate(signum, frame):
    raise KeyboardInterrupt


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    try:
        if argv and argv[0] == "verify":
            args = _verify_parser().parse_args(argv[1:])
            return run_verify(args)
        args = _parser().parse_args(argv)
        if args.jobs < 1 or args.max_depth < 0:
            raise UsageError("--jobs must be >= 1 and --max-depth >= 0")
        signal.signal(signal.SIGTERM, _terminate)  # unwind, so temporary files are removed
        return run(args)
    except (SchemeError, UsageError) as exc:
        print(f"certify: error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"certify: error: {exc.filename or ''}: {exc.strerror or exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("certify: interrupted; finished certificates are kept, rerun to complete", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
