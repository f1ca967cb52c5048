"""Where independent tasks run (``--executor``): the local process pool, or Dask.

    --executor local              the default: a fork-based pool of --jobs processes (no Dask needed)
    --executor dask               a Dask cluster on this machine: distributed.LocalCluster on 127.0.0.1,
                                  --jobs worker processes of one thread each, no dashboard
    --executor dask://HOST:PORT   an existing Dask scheduler (``dask scheduler``; workers started with
                                  ``dask worker tcp://HOST:PORT``); PORT defaults to 8786

:func:`map_unordered` is the one function that runs tasks: it yields ``(index, outcome)`` for
every task as it finishes, whatever the executor.  ``outcome`` is ``fn(task)``, or a :class:`Lost`
(the one-line reason) when Dask gave the task up because the workers running it died
(``distributed.KilledWorker``: Dask re-runs a task whose worker died, up to its
``distributed.scheduler.allowed-failures``, and re-runs a task that raised up to ``retries`` times).
An exception raised by ``fn`` itself (after the retries) is raised here, as with the local pool.

What the Dask executor guarantees, and what it needs:

- Dask is imported only when it is asked for; without it, :func:`open_executor` raises
  :class:`ExecutorError` "--executor dask needs dask[distributed]: pip install 'certify[dask]'".
- every worker runs certify of this client's version (checked when the executor opens, and again
  in every task by :func:`checked_call`; a mismatch is an :class:`ExecutorError`);
- the functions run on the workers are module-level functions of certify (pickled by reference),
  with their inputs shipped by value: ``ship(task)`` runs here, in the client, just before the task
  is submitted, and at most ``window`` tasks are in flight, so what is read and shipped stays bounded.
  Callers use it to send file contents, so workers need no shared file system (see
  :func:`certify.cli.run_valences` and :func:`certify.cli.run_verify`).

Nothing here decides a result: the executor only moves tasks and their outcomes.
"""

import contextlib
import re
import uuid
from dataclasses import dataclass

from . import __version__

__all__ = ["ExecutorSpec", "ExecutorError", "Lost", "parse_executor", "check_available", "open_executor",
           "map_unordered", "checked_call", "DASK_MISSING", "DEFAULT_PORT"]

DASK_MISSING = "--executor dask needs dask[distributed]: pip install 'certify[dask]'"
DEFAULT_PORT = 8786
_ADDRESS = re.compile(r"dask://(?P<host>[A-Za-z0-9][A-Za-z0-9.\-]*|\[[0-9A-Fa-f:]+\])(?::(?P<port>[0-9]{1,5}))?")
CONNECT_TIMEOUT = "10s"             # to reach a scheduler, or for its first worker


class ExecutorError(ValueError):
    """Bad --executor, Dask missing, an unreachable scheduler, workers of another version: one line."""


@dataclass(frozen=True)
class Lost:
    """A task Dask gave up on (its workers died): no result, and nothing was written for it."""

    reason: str


@dataclass(frozen=True)
class ExecutorSpec:
    """kind 'local' or 'dask'; address None (a local cluster) or 'tcp://HOST:PORT'; jobs = processes."""

    kind: str = "local"
    address: object = None
    jobs: int = 1

    @property
    def local(self):
        return self.kind == "local"

    def describe(self):
        if self.local:
            return f"{self.jobs} job(s)"
        return f"Dask scheduler {self.address}" if self.address else f"a local Dask cluster of {self.jobs} worker(s)"


def parse_executor(text, jobs=1):
    """'local' | 'dask' | 'dask://HOST[:PORT]' -> ExecutorSpec; ExecutorError otherwise.

    >>> parse_executor("dask://10.0.0.5:8786", 2)
    ExecutorSpec(kind='dask', address='tcp://10.0.0.5:8786', jobs=2)
    >>> parse_executor("dask://scheduler").address
    'tcp://scheduler:8786'
    """
    text = (text or "local").strip()
    if text == "local":
        return ExecutorSpec("local", None, jobs)
    if text == "dask":
        return ExecutorSpec("dask", None, jobs)
    m = _ADDRESS.fullmatch(text)
    if m is None:
        raise ExecutorError(f"--executor: cannot read {text[:80]!r} (use local, dask or dask://HOST:PORT)")
    port = int(m["port"]) if m["port"] else DEFAULT_PORT
    if not 1 <= port <= 65535:
        raise ExecutorError(f"--executor: port {port} is not in 1..65535")
    return ExecutorSpec("dask", f"tcp://{m['host']}:{port}", jobs)


# ------------------------------------------------------------------------ the local pool


def _local_results(fn, tasks, jobs):
    from .check.pool import process_pool
    if jobs > 1 and len(tasks) > 1:
        with process_pool(jobs) as pool:
            yield from pool.imap_unordered(_indexed, [(fn, i, t) for i, t in enumerate(tasks)])
    else:
        for i, task in enumerate(tasks):
            yield i, fn(task)


def _indexed(item):
    fn, i, task = item
    return i, fn(task)


# ------------------------------------------------------------------------ Dask


def _import_distributed():
    try:
        import distributed
    except ImportError:
        raise ExecutorError(DASK_MISSING) from None
    return distributed


def check_available(spec):
    """Raise ExecutorError (:data:`DASK_MISSING`) now, before any work, if spec needs Dask and it is missing."""
    if not spec.local:
        _import_distributed()
    return spec


def worker_version():
    """certify's version in this process (run on each Dask worker when the executor opens)."""
    return __version__


def checked_call(fn, task, version):
    """fn(task) on a worker, after checking that the worker runs certify ``version``."""
    if __version__ != version:
        raise ExecutorError(f"a Dask worker runs certify {__version__}, the client {version}")
    return fn(task)


def _check_workers(client):
    try:
        versions = client.run(worker_version)
    except Exception as exc:       # e.g. ModuleNotFoundError on a worker without certify
        raise ExecutorError(f"the Dask workers cannot run certify ({type(exc).__name__}: {str(exc)[:120]})") \
            from None
    other = {w: v for w, v in versions.items() if v != __version__}
    if other:
        w, v = sorted(other.items())[0]
        raise ExecutorError(f"Dask worker {w} runs certify {v}, this client {__version__}")


@contextlib.contextmanager
def open_executor(spec):
    """The Dask client of spec (a fresh LocalCluster or a connection), closed on exit; None for 'local'."""
    if spec.local:
        yield None
        return
    distributed = _import_distributed()
    import logging
    with contextlib.ExitStack() as stack:
        if spec.address is None:
            cluster = stack.enter_context(distributed.LocalCluster(
                n_workers=spec.jobs, threads_per_worker=1, processes=True, host="127.0.0.1",
                dashboard_address="127.0.0.1:0", silence_logs=logging.ERROR))
            client = stack.enter_context(distributed.Client(cluster))
        else:
            try:
                client = stack.enter_context(distributed.Client(spec.address, timeout=CONNECT_TIMEOUT))
            except (OSError, TimeoutError) as exc:
                raise ExecutorError(f"--executor dask://{spec.address[6:]}: cannot reach the Dask scheduler "
                                    f"({str(exc).splitlines()[0][:120] if str(exc) else type(exc).__name__})") \
                    from None
        if not client.scheduler_info().get("workers"):
            try:
                client.wait_for_workers(1, timeout=CONNECT_TIMEOUT)
            except (OSError, TimeoutError):
                raise ExecutorError(f"the Dask scheduler {client.scheduler.address} has no workers") from None
        _check_workers(client)
        yield client


def _dask_results(client, fn, tasks, ship, retries, window, key):
    distributed = _import_distributed()
    pending = iter(enumerate(tasks))
    futures = {}
    done = distributed.as_completed()

    def submit_next():
        item = next(pending, None)
        if item is None:
            return False
        i, task = item
        payload = ship(task) if ship else task
        future = client.submit(checked_call, fn, payload, __version__, retries=retries, pure=False,
                               key=f"certify-{key(task) if key else i}-{uuid.uuid4().hex[:12]}")
        futures[future] = i
        done.add(future)
        return True

    try:
        for _ in range(window):
            if not submit_next():
                break
        for future in done:
            i = futures.pop(future)
            try:
                outcome = future.result()
            except distributed.KilledWorker as exc:
                outcome = Lost(f"the Dask workers running it died ({str(exc).splitlines()[0][:160]})")
            future.release()
            submit_next()
            yield i, outcome
    finally:
        if futures:
            client.cancel(list(futures))


def map_unordered(fn, tasks, spec, client=None, ship=None, retries=2, window=None, key=None):
    """Yield (index, outcome) for each of tasks as it finishes (module docstring).

    local: ``fn(task)`` in a fork-based pool of spec.jobs processes (in this process when
    jobs == 1 or there is one task).  Dask: ``fn(ship(task))`` (``ship`` runs in the client) on
    the workers of ``client`` (:func:`open_executor`), at most ``window`` tasks in flight
    (default 4 per worker process); ``key(task)`` names the task in Dask's dashboard.
    """
    tasks = list(tasks)
    if spec.local:
        yield from _local_results(fn, tasks, spec.jobs)
        return
    if client is None:
        raise ExecutorError("map_unordered: the Dask executor needs its client (open_executor)")
    if window is None:
        workers = client.scheduler_info().get("workers", {})
        window = max(4, 4 * sum(w.get("nthreads", 1) for w in workers.values()))
    yield from _dask_results(client, fn, tasks, ship, retries, window, key)
