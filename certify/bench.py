"""The benchmark: ``python -m certify.bench [--runs R] [--jobs J] [--quick] [--N VALENCES]``.

In one run, on this machine, R times each (interleaved, so that the load of other programs falls on
all of them alike), and reported as the median with the spread (min..max) of the wall time and of
the processes' CPU time (user + sys of the child processes):

(a) **0.2.0**: the tree of git commit :data:`BASELINE` (0.2.0's last commit) extracted into a
    temporary folder (``git archive``) and run there with this Python,
    ``PYTHONPATH=tmp python -m certify.cli --scheme all --N VALENCES --jobs J --force --out DIR``
    (the main job) and ``... -m certify.cli verify DIR --jobs J`` (its checker on its own output);
(b) **now**: the same two commands with this tree's certify;
(c) **float64 reference, NOT RIGOROUS**: the same checks in floating point (functions ``approx_*``):
    the weights from the scheme's expressions as float64, the Fourier blocks S-hat_nu in float64,
    their eigenvalues by numpy, the spectral conditions with tolerances, the eigenvector of
    M-hat_1 for 1/2 by a singular value decomposition, and Condition 5.a on the same 24 control nets
    with the same 4-point subdivision down to the same depth, in float64; J processes.  It decides
    nothing and proves nothing: it is the speed a floating-point implementation of the paper's checks
    has here.

Printed ratios: now / 0.2.0 for the main job and for verification, verification / main job (now),
and the rigorous main job / the float64 reference.  ``--quick`` uses a few valences (N = 3, 5, 6, 7)
and one run unless ``--runs`` is given.  Timings only; nothing here decides a result.
"""

import argparse
import io
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tarfile
import tempfile
import time
from pathlib import Path

import numpy as np

BASELINE = "398708e"                       # the last commit of certify 0.2.0
SCHEMES = ("li-ma-bao", "deng-ma", "novara-romani")
FULL_N = "3..50"
QUICK_N = "3,5..7"
K = 3 + 2 * np.sqrt(2.0)
ROOT = Path(__file__).resolve().parent.parent


# ------------------------------------------------------------------ running the two CLIs


def extract_baseline(dest, commit=BASELINE, repo=ROOT):
    """The tree of ``commit`` extracted into ``dest`` (git archive); returns dest, or None if this is
    not a git checkout that has the commit."""
    try:
        tar = subprocess.run(["git", "-C", str(repo), "archive", "--format=tar", commit], capture_output=True,
                             check=True, timeout=120).stdout
    except (OSError, subprocess.SubprocessError):
        return None
    with tarfile.open(fileobj=io.BytesIO(tar)) as archive:
        archive.extractall(dest, filter="data")
    return dest


def _timed_run(argv, pythonpath, cwd):
    """(wall seconds, CPU seconds of the child, return code) of ``python -m certify.cli argv``."""
    env = dict(os.environ, PYTHONPATH=str(pythonpath))
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    done = subprocess.run([sys.executable, "-m", "certify.cli", *argv], cwd=cwd, env=env,
                          stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu, done.returncode


def main_job(root, out, valences, jobs):
    """The main job of the certify tree at ``root`` (with its own schemes/), writing into ``out``."""
    shutil.rmtree(out, ignore_errors=True)
    return _timed_run(["--scheme", "all", "--N", valences, "--jobs", str(jobs), "--force", "--out", str(out)],
                      root, root)


def verification(root, out, jobs):
    """``certify verify out --jobs J`` of the certify tree at ``root``."""
    return _timed_run(["verify", str(out), "--jobs", str(jobs)], root, root)


# ------------------------------------------------------------------ the float64 reference (NOT RIGOROUS)


def approx_weights(scheme, N):
    """{family: complex float64 array} of the weights at N, from the scheme's expression trees (53-bit
    ball midpoints: a floating-point evaluation)."""
    from .model.field import evaluate_ball

    trees = scheme.trees(N)
    return {family: np.array([complex(evaluate_ball(tree, {"N": N, "j": j}, 53).mid())
                              for j, tree in enumerate(trees[family], start=1)]) for family in trees}


def approx_blocks(scheme, N):
    """The N Fourier blocks S-hat_nu as a float64 array (N, 43, 43) (eq. (3.1): sum_k R_k omega^(k nu))."""
    from .model.topology import CENTRE, INDEX, POINTS, stencil

    w = approx_weights(scheme, N)
    omega = np.exp(2j * np.pi * np.outer(np.arange(N), np.arange(N)) / N)        # omega[nu, k]
    S = np.zeros((N, 43, 43), dtype=complex)
    S[0, 0, 0] = 1
    for i, (x, y) in enumerate(POINTS, start=1):
        for weight, (k, p) in stencil(x, y, N):
            value = w[weight[0]][weight[1] - 1] if isinstance(weight, tuple) else float(weight)
            if p == CENTRE:
                S[0, i, 0] += value
            else:
                S[:, i, INDEX[p]] += value * omega[:, k % N]
    return S, w


def approx_fourier(w, family, N):
    """A_nu, B_nu or C_nu of (3.2) for nu = 0..N-1, float64."""
    return np.exp(2j * np.pi * np.outer(np.arange(N), np.arange(N)) / N) @ w[family]


def approx_table3(w, N, tol=1e-9):
    """Conditions 1-4 of Table 3 with a tolerance (4.a: sigma_nu >= 29/2^10 where 1 + cos != 0)."""
    A, B, C = (approx_fourier(w, f, N) for f in ("alpha", "beta", "gamma"))
    nus = [0] if N == 3 else [0] + list(range(2, N - 1))
    c1 = abs(A[0] - 0.5) < tol and abs(B[0] + C[0] - 13 / 16) < tol
    c2 = abs(A[1 % N] - 5 / 8) < tol and abs(A[(N - 1) % N] - 5 / 8) < tol
    c3 = all(abs(A[nu] - 0.5) < tol for nu in nus)
    opc = 1 + np.cos(2 * np.pi * np.arange(N) / N)
    ok = opc > tol
    c4 = bool(np.all((25 / 64 - C[ok].real) / opc[ok] >= 29 / 2 ** 10 - tol))
    return c1 and c2 and c3, c4


def approx_spectrum(S, N, tol=1e-7):
    """The spectral conditions of Section 5.1 on numpy eigenvalues (a tolerance instead of a proof):
    (convergence, C1 spectrum with lambda = 1/2, bounded-curvature spectrum, eta multiplicity)."""
    ev = [e for e in np.linalg.eigvals(S)]                          # N arrays of 43
    for nu in range(1, N):                                          # S^[N]: one centre zero less per nu != 0
        ev[nu] = np.delete(ev[nu], np.argmin(np.abs(ev[nu])))
    flat = np.concatenate(ev)
    ones = np.abs(flat - 1) < tol
    convergence = ones.sum() == 1 and np.abs(ev[0] - 1).min() < tol and np.all(np.abs(flat[~ones]) < 1 - tol)
    b1 = ev[1 % N][np.abs(ev[1 % N] - 1) > tol]
    lam = b1[np.argmax(np.abs(b1))]
    halves = np.abs(flat - lam) < tol
    c1 = (abs(lam.imag) < tol and abs(lam.real - 0.5) < tol and halves.sum() == 2
          and np.all(np.abs(flat[~(ones | halves)]) < abs(lam) - tol))
    quarter = np.abs(flat - 0.25) < tol
    rest = ~(ones | halves | quarter)
    bc = c1 and (N == 3 or quarter.sum() >= 3) and np.all(np.abs(flat[rest]) < 0.25 - tol)   # Remark 5.4
    return convergence, c1, bc, int(quarter.sum())


def approx_eigenvector(S):
    """The eigenvector of M-hat_1 (block 1 without the centre) for 1/2, v_37 = 1 (SVD null vector)."""
    Mh = S[1, 1:, 1:] - 0.5 * np.eye(42)
    v = np.linalg.svd(Mh)[2][-1].conj()
    return v / v[36]


def approx_nets(v, N):
    """The 24 control nets (x and y of the 12 patches, :data:`certify.model.nets.CHECKS`), float64 (24, 6, 6)."""
    from .model.nets import CHECKS, layout

    vals = np.concatenate([[0], v])
    omega = np.exp(2j * np.pi / N)
    out = np.empty((len(CHECKS), 6, 6))
    for q, ((a, b), coord) in enumerate(CHECKS):
        z = np.array([[omega ** k * vals[idx] for k, idx in row] for row in layout(a, b)])
        out[q] = z.real if coord == "x" else z.imag
    return out


def approx_refine(z):
    """The 4 children of each float net (count, 6, 6) -> (4 count, 6, 6), child order of the producer."""
    def axis(a):
        new = (9 * (a[:, 1:4] + a[:, 2:5]) - a[:, 0:3] - a[:, 3:6]) / 16
        out = np.empty((a.shape[0], 7) + a.shape[2:])
        out[:, 0::2], out[:, 1::2] = a[:, 1:5], new
        return out
    f = axis(axis(z).transpose(0, 2, 1)).transpose(0, 2, 1)          # rows, then columns: (count, 7, 7)
    kids = np.stack([f[:, r:r + 6, s:s + 6] for r in (0, 1) for s in (0, 1)], axis=1)
    return kids.reshape(-1, 6, 6)


def approx_condition_5a(z):
    """Condition 5.a (i)-(iii) on float point nets (count, 6, 6): a boolean per net."""
    c = np.abs(2 * z[:, :, 1:5] - z[:, :, 0:4] - z[:, :, 2:6]).max(axis=2)
    d = z[:, 1:, 2:4] - z[:, :-1, 2:4]
    D, dl = d.max(axis=2), d.min(axis=2)
    ok = np.all(c[:, 1:] + c[:, :-1] < 4 * dl, axis=1)
    for m in range(4):
        r2 = (4 * dl[:, m + 1] - c[:, m + 2] - c[:, m + 1]) / (4 * D[:, m] + c[:, m + 1] + c[:, m])
        r3 = (4 * D[:, m + 1] + c[:, m + 2] + c[:, m + 1]) / (4 * dl[:, m] - c[:, m + 1] - c[:, m])
        ok &= (r2 >= 1 / K) & (r2 <= K) & (r3 >= 1 / K) & (r3 <= K)
    return ok


def approx_subdivision(z, max_depth=10):
    """The adaptive subdivision of the 24 nets to max_depth in float64: (all leaves pass, depth, leaves)."""
    depth, leaves = 0, 0
    while True:
        ok = approx_condition_5a(z)
        leaves += int(ok.sum())
        if ok.all():
            return True, depth, leaves
        if depth == max_depth:
            return False, depth, leaves + int((~ok).sum())
        z, depth = approx_refine(z[~ok]), depth + 1


def approx_valence(task):
    """All the float64 checks of one valence (NOT RIGOROUS): (scheme, N, certified?, depth, leaves, seconds)."""
    from .model.scheme import load_scheme

    name, N, max_depth = task
    t0 = time.perf_counter()
    S, w = approx_blocks(load_scheme(name), N)
    table3, _ = approx_table3(w, N)
    conv, c1, bc, _ = approx_spectrum(S, N)
    passed, depth, leaves = approx_subdivision(approx_nets(approx_eigenvector(S), N), max_depth)
    return name, N, bool(table3 and conv and c1 and bc and passed), depth, leaves, time.perf_counter() - t0


def float_reference(valences, jobs, max_depth=10):
    """(wall seconds, CPU seconds, results) of :func:`approx_valence` over the schemes and valences."""
    from .check.pool import process_pool

    tasks = [(name, N, max_depth) for name in SCHEMES for N in valences if N != 4]
    t0, c0 = time.perf_counter(), _cpu_self_and_children()
    if jobs > 1:
        with process_pool(jobs) as pool:
            results = pool.map(approx_valence, tasks, chunksize=1)
    else:
        results = [approx_valence(t) for t in tasks]
    return time.perf_counter() - t0, _cpu_self_and_children() - c0, results


def _cpu_self_and_children():
    s, c = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return s.ru_utime + s.ru_stime + c.ru_utime + c.ru_stime


# ------------------------------------------------------------------ the report


def parse_n(text):
    """'3..50' or '3,5..7' -> sorted valences (N = 4 is dropped, as the main job skips it)."""
    out = set()
    for part in text.split(","):
        a, _, b = part.partition("..")
        out.update(range(int(a), int(b or a) + 1))
    return sorted(n for n in out if n != 4)


def _stat(values):
    return statistics.median(values), min(values), max(values)


def _line(label, walls, cpus):
    m, lo, hi = _stat(walls)
    c, clo, chi = _stat(cpus)
    return f"  {label:34s} wall {m:7.2f} s ({lo:6.2f}..{hi:6.2f})   CPU {c:7.2f} s ({clo:6.2f}..{chi:6.2f})"


def run_benchmark(valences_text, runs, jobs, out=sys.stdout, baseline=True):
    """Run (a), (b), (c) ``runs`` times each, interleaved; print the medians and the ratios.  Returns the
    measurements {name: (walls, cpus)}."""
    valences = parse_n(valences_text)
    print(f"certify.bench: {os.cpu_count()} CPUs, load {os.getloadavg()[0]:.2f}, {runs} run(s), --jobs {jobs}, "
          f"N = {valences_text} ({len(valences) * len(SCHEMES)} valences of the 3 schemes, + 'regular' in the "
          "main jobs)", file=out)
    times = {k: ([], []) for k in ("0.2.0 main job", "0.2.0 verify", "now main job", "now verify", "float64 reference")}
    with tempfile.TemporaryDirectory(prefix="certify-bench-") as tmp:
        tmp = Path(tmp)
        old = extract_baseline(tmp / "v020") if baseline else None
        if baseline and old is None:
            print(f"  (0.2.0 baseline unavailable: not a git checkout with commit {BASELINE})", file=out)
        for _ in range(runs):
            for tag, root in (("0.2.0", old), ("now", ROOT)):
                if root is None:
                    continue
                wall, cpu, code = main_job(root, tmp / f"out-{tag}", valences_text, jobs)
                times[f"{tag} main job"][0].append(wall)
                times[f"{tag} main job"][1].append(cpu)
                wall, cpu, vcode = verification(root, tmp / f"out-{tag}", jobs)
                times[f"{tag} verify"][0].append(wall)
                times[f"{tag} verify"][1].append(cpu)
                if vcode != 0:
                    print(f"  warning: {tag}: verification exited with {vcode} (main job {code})", file=out)
            wall, cpu, results = float_reference(valences, jobs)
            times["float64 reference"][0].append(wall)
            times["float64 reference"][1].append(cpu)
    print("\nmedian (min..max) over the runs", file=out)
    for label, (walls, cpus) in times.items():
        if walls:
            note = "  NOT RIGOROUS" if label.startswith("float") else ""
            print(_line(label, walls, cpus) + note, file=out)
    agreed = sum(1 for r in results if r[2])
    print(f"  (float64 reference: {agreed} of {len(results)} valences pass its float checks; it proves nothing)",
          file=out)
    med = {k: (statistics.median(v[0]), statistics.median(v[1])) for k, v in times.items() if v[0]}
    print("\nratios of the medians (wall; CPU)", file=out)

    def ratio(label, a, b):
        if a in med and b in med:
            print(f"  {label:44s} {med[a][0] / med[b][0]:6.2f}   {med[a][1] / med[b][1]:6.2f}", file=out)
    ratio("main job: now / 0.2.0", "now main job", "0.2.0 main job")
    ratio("verification: now / 0.2.0", "now verify", "0.2.0 verify")
    ratio("verification / main job (now)", "now verify", "now main job")
    ratio("main job (rigorous) / float64 reference", "now main job", "float64 reference")
    return times


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m certify.bench", description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=None, help="runs of each measurement (median reported; default 3, "
                                                             "1 with --quick)")
    ap.add_argument("--jobs", type=int, default=2, help="--jobs of the main jobs, verifications and the reference")
    ap.add_argument("--quick", action="store_true", help=f"a few valences (N = {QUICK_N})")
    ap.add_argument("--N", default=None, help=f"valences (default {FULL_N}, {QUICK_N} with --quick)")
    ap.add_argument("--no-baseline", action="store_true", help="skip the 0.2.0 baseline")
    args = ap.parse_args(argv)
    runs = args.runs or (1 if args.quick else 3)
    if runs < 1 or args.jobs < 1:
        ap.error("--runs and --jobs must be >= 1")
    run_benchmark(args.N or (QUICK_N if args.quick else FULL_N), runs, args.jobs, baseline=not args.no_baseline)
    return 0


if __name__ == "__main__":
    sys.exit(main())
