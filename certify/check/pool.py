"""Process pools for independent valences or certificates (``--jobs``)."""

import multiprocessing
import signal

__all__ = ["process_pool"]


def _default_sigterm():
    """In a worker: die on SIGTERM, which is how a pool stops its workers (a worker that
    unwound instead could leave the pool's queue locked)."""
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def process_pool(jobs):
    """A fork-based pool of `jobs` worker processes."""
    return multiprocessing.get_context("fork").Pool(jobs, initializer=_default_sigterm)
