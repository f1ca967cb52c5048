"""Process pools for independent valences or certificates (``--jobs``), and the garbage collector's
setting for such runs (speed only: no result depends on either)."""

import contextlib
import gc
import multiprocessing
import signal

__all__ = ["process_pool", "fewer_collections", "GC_THRESHOLD"]

GC_THRESHOLD = (50_000, 20, 100)
"""The garbage collector's thresholds while valences are certified or certificates checked (Python's
default is (700, 10, 10)).  Exact arithmetic and replays allocate millions of short-lived acyclic
objects, which reference counting frees; the default makes the collector scan the young generation
every 700 allocations for cycles that are rare here (about 6 % of the producer's time, 6-10 % of the
checker's)."""


def _default_sigterm():
    """In a worker: die on SIGTERM, which is how a pool stops its workers (a worker that
    unwound instead could leave the pool's queue locked)."""
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def process_pool(jobs):
    """A fork-based pool of `jobs` worker processes."""
    return multiprocessing.get_context("fork").Pool(jobs, initializer=_default_sigterm)


@contextlib.contextmanager
def fewer_collections():
    """GC_THRESHOLD during a run (inherited by forked workers), the objects made so far frozen (never
    scanned again, nor copied by the workers' collections); both restored afterwards, also when the run
    raises."""
    old = gc.get_threshold()
    gc.freeze()
    gc.set_threshold(*GC_THRESHOLD)
    try:
        yield
    finally:
        gc.set_threshold(*old)
        gc.unfreeze()
