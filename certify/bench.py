"""Benchmarks: ``python -m certify.bench [--runs R] [--quick]`` and ``python -m certify.bench --pipeline``.

Prints

1. the sweep: all 141 valences (Li-Ma-Bao, Deng-Ma, Novara-Romani at N = 3, 5..50), with 1 and
   2 processes (multiprocessing over valences, a warm fork pool); per configuration the
   median over R runs of the wall time (each task builds its weights and S-hat_1, "model",
   then runs :func:`certify.regularity.check_regularity`), and the median of the summed
   in-task seconds of the regularity part alone;
2. the time per valence at N = 50 for each scheme (median of R runs; model and regularity);
3. leaves, maximal depth, certified and seconds at N = 10, 20, 50, 100 for each scheme;
4. with ``--pipeline`` (instead of 1-3): the model (weights, all Fourier blocks, Table 3) for N = 3..50 per
   scheme; the whole main job ``certify --scheme all --N 3..50 --force`` and ``certify verify``
   of its output, with 1 and 2 jobs (medians of R runs).

Timings only; nothing here decides a result.  Not collected by pytest.
"""

import argparse
import contextlib
import io
import os
import statistics
import tempfile
import time
from functools import lru_cache

from .blocks import fourier_block, fourier_blocks
from .checker import verify_paths
from .cli import main as certify_main
from .conditions import table3
from .parallel import process_pool
from .regularity import check_regularity
from .scheme import load_scheme

SCHEMES = ("li-ma-bao", "deng-ma", "novara-romani")
VALENCES = [3] + list(range(5, 51))


@lru_cache(maxsize=None)
def _scheme(name):
    return load_scheme(name)


def run_one(task):
    """(name, N, max_depth) -> (name, N, model seconds, regularity seconds, leaves, depth, certified)."""
    name, N, max_depth = task
    t0 = time.perf_counter()
    w = _scheme(name).weights(N)
    block = fourier_block(w, 1)
    t1 = time.perf_counter()
    r = check_regularity(w, block, max_depth=max_depth)
    t2 = time.perf_counter()
    s = r.summary
    return name, N, t1 - t0, t2 - t1, s["leaves"], s["max_depth"], s["certified"]


def _tasks(max_depth):
    tasks = [(name, N, max_depth) for name in SCHEMES for N in VALENCES]
    # the costly valences first (high field degree), for a balanced pool
    cost = {}
    for name, N, _ in tasks:
        cost[(name, N)] = _scheme(name).weights(N).field.degree * N
    return sorted(tasks, key=lambda t: -cost[(t[0], t[1])])


def sweep(processes, runs, max_depth=10):
    """[(wall seconds, summed regularity seconds, summed model seconds, results)] for each run."""
    tasks = _tasks(max_depth)
    out = []
    if processes == 1:
        for _ in range(runs):
            t0 = time.perf_counter()
            results = [run_one(t) for t in tasks]
            out.append((time.perf_counter() - t0, sum(r[3] for r in results), sum(r[2] for r in results), results))
        return out
    with process_pool(processes) as pool:
        pool.map(run_one, tasks[:processes], chunksize=1)          # warm the workers
        for _ in range(runs):
            t0 = time.perf_counter()
            results = list(pool.imap_unordered(run_one, tasks, chunksize=1))
            out.append((time.perf_counter() - t0, sum(r[3] for r in results), sum(r[2] for r in results), results))
    return out


def _timed(fn, runs):
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def pipeline(runs):
    """Section 4 of the report: model, main job and checker."""
    print("\n4. model: weights, the N Fourier blocks and Table 3 for N = 3..50 (median)")
    for name in SCHEMES:
        def model():
            for N in VALENCES:
                w = load_scheme(name).weights(N)
                list(fourier_blocks(w))
                table3(w)
        print(f"  {name:14s} {_timed(model, runs):6.2f} s")
    print("\n   main job `certify --scheme all --N 3..50 --force` and `certify verify` of its output (median)")
    with tempfile.TemporaryDirectory() as out:
        for jobs in (1, 2):
            argv = ["--scheme", "all", "--N", "3..50", "--force", "--out", out, "--jobs", str(jobs)]
            with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
                produce = _timed(lambda: certify_main(argv), runs)
                check = _timed(lambda: verify_paths([out], out=io.StringIO(), jobs=jobs), runs)
            print(f"  --jobs {jobs}: produce 142 certificates {produce:6.2f} s, verify them {check:6.2f} s")


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m certify.bench", description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=5, help="runs per configuration (median reported)")
    ap.add_argument("--max-depth", type=int, default=10)
    ap.add_argument("--processes", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--quick", action="store_true", help="3 runs, skip N = 100")
    ap.add_argument("--pipeline", action="store_true", help="time the model, the main job and the checker instead")
    args = ap.parse_args(argv)
    runs = 3 if args.quick else args.runs
    print(f"certify.bench: {os.cpu_count()} CPUs, {runs} runs per figure, max_depth {args.max_depth}")
    if args.pipeline:
        pipeline(runs)
        return

    print("\n1. regularity for all 141 valences (3 schemes x N in 3, 5..50)")
    for p in args.processes:
        res = sweep(p, runs, args.max_depth)
        wall = statistics.median(r[0] for r in res)
        reg = statistics.median(r[1] for r in res)
        model = statistics.median(r[2] for r in res)
        results = res[0][3]
        certified = sum(1 for r in results if r[6])
        depth = {name: max(r[5] for r in results if r[0] == name) for name in SCHEMES}
        print(f"  {p} process{'es' if p > 1 else '  '}: median wall {wall:6.2f} s "
              f"(in-task sums: regularity {reg:5.2f} s, model {model:5.2f} s); "
              f"certified {certified}/{len(results)}; max depth {depth}")

    print("\n2. per valence at N = 50 (median)")
    for name in SCHEMES:
        times = [run_one((name, 50, args.max_depth)) for _ in range(runs)]
        reg = statistics.median(t[3] for t in times) * 1000
        model = statistics.median(t[2] for t in times) * 1000
        print(f"  {name:14s} regularity {reg:7.1f} ms, model {model:6.1f} ms, "
              f"leaves {times[0][4]}, depth {times[0][5]}")

    print("\n3. leaves and seconds (regularity part, median)")
    Ns = [10, 20, 50] if args.quick else [10, 20, 50, 100]
    print(f"  {'scheme':14s} " + " ".join(f"{'N=' + str(N):>26s}" for N in Ns))
    for name in SCHEMES:
        cells = []
        for N in Ns:
            times = [run_one((name, N, args.max_depth)) for _ in range(runs)]
            t = times[0]
            cells.append(f"{t[4]:6d} lv d{t[5]:<2d}{'ok' if t[6] else 'NO':>3s} "
                         f"{statistics.median(x[3] for x in times):7.3f} s")
        print(f"  {name:14s} " + " ".join(f"{c:>26s}" for c in cells))


if __name__ == "__main__":
    main()
