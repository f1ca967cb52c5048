"""--executor: the local pool and Dask give the same certificates, the same resume and the same verification.

The Dask tests start clusters on 127.0.0.1 only (bounded: 1-2 worker processes, closed by the tests) and
are skipped when dask[distributed] is not installed; the tests of the error without Dask and of the
option's grammar run always.
"""

import json
import os
import sys

import pytest

from certify import __version__
from certify.cli import main
from certify.executor import (DASK_MISSING, ExecutorError, ExecutorSpec, Lost, checked_call, map_unordered,
                              open_executor, parse_executor)

VALENCES = "5..7"
try:
    import distributed  # noqa: F401
    HAVE_DASK = True
except ImportError:
    HAVE_DASK = False
needs_dask = pytest.mark.skipif(not HAVE_DASK, reason="dask[distributed] is not installed")


def hashes(folder, scheme="novara-romani"):
    """{file name: (content_sha256, the canonical 'certificate' text)} of a scheme folder."""
    out = {}
    for path in sorted((folder / scheme).glob("N*.json")):
        text = path.read_text()
        start = text.index('{"certificate":') + len('{"certificate":')
        end = text.index(',"content_sha256":')
        out[path.name] = (json.loads(text)["content_sha256"], text[start:end])
    return out


# ------------------------------------------------------------------------ without Dask


@pytest.mark.parametrize("text, expected", [
    ("local", ExecutorSpec("local", None, 3)), ("dask", ExecutorSpec("dask", None, 3)),
    ("dask://127.0.0.1:9000", ExecutorSpec("dask", "tcp://127.0.0.1:9000", 3)),
    ("dask://node-7.cluster", ExecutorSpec("dask", "tcp://node-7.cluster:8786", 3))])
def test_parse_executor(text, expected):
    assert parse_executor(text, 3) == expected


@pytest.mark.parametrize("text", ["dask:", "dask://", "dask://host:0", "dask://host:70000", "tcp://h:1",
                                  "dask://a b:1", "Dask", "dask://h:12x"])
def test_bad_executor_is_a_one_line_error(text, tmp_path, capsys):
    assert main(["--scheme", "novara-romani", "--N", "5", "--out", str(tmp_path), "--executor", text]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("certify: error: --executor") and not any(tmp_path.iterdir())


def test_without_dask_the_error_names_the_extra(tmp_path, capsys, monkeypatch):
    for name in [m for m in sys.modules if m == "distributed" or m.startswith("distributed.")]:
        monkeypatch.delitem(sys.modules, name)
    monkeypatch.setitem(sys.modules, "distributed", None)          # import distributed -> ImportError
    for argv in (["--scheme", "novara-romani", "--N", "5", "--out", str(tmp_path / "o"), "--executor", "dask"],
                 ["verify", str(tmp_path), "--executor", "dask://127.0.0.1:8786"]):
        assert main(argv) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert err == ["certify: error: " + DASK_MISSING]
    assert DASK_MISSING == "--executor dask needs dask[distributed]: pip install 'certify[dask]'"
    assert not list((tmp_path / "o").rglob("N*.json"))


def test_a_worker_of_another_version_is_refused():
    assert checked_call(len, "abc", __version__) == 3
    with pytest.raises(ExecutorError, match="another|runs certify"):
        checked_call(len, "abc", "0.0.1")


def test_local_map_unordered_yields_every_index_once():
    spec = parse_executor("local", 2)
    tasks = list(range(7))
    got = dict(map_unordered(abs, [-t for t in tasks], spec))
    assert got == {i: i for i in tasks}


# ------------------------------------------------------------------------ with Dask


@pytest.fixture(scope="module")
def cluster():
    if not HAVE_DASK:
        pytest.skip("dask[distributed] is not installed")
    import logging
    from distributed import LocalCluster
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address="127.0.0.1:0", silence_logs=logging.ERROR) as c:
        yield c


@pytest.fixture(scope="module")
def local_certificates(tmp_path_factory):
    out = tmp_path_factory.mktemp("local")
    assert main(["--scheme", "novara-romani", "--N", VALENCES, "--out", str(out), "--jobs", "2"]) == 0
    return out


@needs_dask
@pytest.mark.parametrize("how", ["local cluster", "scheduler"])
def test_dask_certificates_equal_the_local_ones(how, cluster, local_certificates, tmp_path, capsys):
    executor = "dask" if how == "local cluster" else "dask://" + cluster.scheduler_address.split("://")[1]
    assert executor == "dask" or executor.startswith("dask://127.0.0.1:")
    out = tmp_path / "dask"
    capsys.readouterr()
    assert main(["--scheme", "novara-romani", "--N", VALENCES, "--out", str(out), "--jobs", "2",
                 "--executor", executor]) == 0
    text = capsys.readouterr().out
    local, dask = hashes(local_certificates), hashes(out)
    assert sorted(dask) == ["N005.json", "N006.json", "N007.json"]
    assert dask == local                                      # same content hash, same canonical bytes
    assert "3 of 3 valences certified; 3 computed" in text
    assert (out / "INDEX.md").is_file() and (out / "novara-romani" / "INDEX.md").is_file()
    assert not list(out.rglob("*.tmp"))
    if how == "local cluster":
        return
    # resume: an intact certificate is replayed (shipped to a worker), not rewritten
    before = {p.name: (p.stat().st_mtime_ns, p.read_bytes()) for p in (out / "novara-romani").glob("N*.json")}
    (out / "novara-romani" / "N006.json").unlink()
    assert main(["--scheme", "novara-romani", "--N", VALENCES, "--out", str(out), "--executor", executor]) == 0
    text = capsys.readouterr().out
    assert "1 computed" in text and "2 replayed" in text
    after = {p.name: (p.stat().st_mtime_ns, p.read_bytes()) for p in (out / "novara-romani").glob("N*.json")}
    assert after["N005.json"] == before["N005.json"] and after["N007.json"] == before["N007.json"]
    assert hashes(out) == local


@needs_dask
def test_dask_verify_prints_what_the_local_checker_prints(cluster, local_certificates, tmp_path, capsys):
    folder = tmp_path / "archive" / "novara-romani"
    folder.mkdir(parents=True)
    for path in (local_certificates / "novara-romani").glob("N*.json"):
        (folder / path.name).write_bytes(path.read_bytes())
    doc = json.loads((folder / "N006.json").read_text())
    doc["certificate"]["summary"]["eta_multiplicity"] = 7                   # a forged summary...
    from certify.model.canonical import content_hash
    doc["content_sha256"] = content_hash(doc["certificate"])               # ... with a matching hash
    (folder / "N006.json").write_text(json.dumps(doc))
    (folder / "N009.json").write_text("{")                                 # a truncated file
    address = "dask://" + cluster.scheduler_address.split("://")[1]
    capsys.readouterr()
    outputs = []
    for extra in ([], ["--executor", address]):
        code = main(["verify", str(tmp_path / "archive"), "-v", "--jobs", "2", *extra])
        outputs.append((code, capsys.readouterr().out))
    assert outputs[0] == outputs[1]
    code, text = outputs[1]
    assert code == 1 and text.strip().splitlines()[-1] == "2 of 4 certificates verified"
    assert f"FAIL novara-romani N=6 {folder / 'N006.json'}" in text and "eta_multiplicity" in text
    assert f"FAIL novara-romani N=9 {folder / 'N009.json'}" in text
    assert "certify-verify-" not in text                                  # no worker-side path leaks


@needs_dask
def test_a_task_whose_worker_dies_is_reported_lost():
    import dask
    import logging
    from distributed import Client, LocalCluster
    with dask.config.set({"distributed.scheduler.allowed-failures": 0}):
        with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, host="127.0.0.1",
                          dashboard_address="127.0.0.1:0", silence_logs=logging.CRITICAL) as c, Client(c) as client:
            spec = ExecutorSpec("dask", c.scheduler_address, 1)
            got = dict(map_unordered(os._exit, [3], spec, client, retries=0))   # the worker process exits
    assert list(got) == [0] and isinstance(got[0], Lost) and "died" in got[0].reason


@needs_dask
def test_open_executor_refuses_an_unreachable_scheduler(monkeypatch):
    monkeypatch.setattr("certify.executor.CONNECT_TIMEOUT", "1s")
    spec = parse_executor("dask://127.0.0.1:9", 1)
    with pytest.raises(ExecutorError, match="cannot reach the Dask scheduler"):
        with open_executor(spec):
            pass
