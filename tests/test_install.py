"""A real (non-editable) install finds the shipped schemes (issue 9, item 7): `pip install --no-deps
--target DIR .` builds this tree as a wheel (build isolation: setuptools from the package registry) and
installs it into a private folder, and the main job is run from another directory with only that
folder (and this environment's dependencies) on the path."""

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def _run(*args, **kw):
    return subprocess.run(args, capture_output=True, text=True, timeout=600, **kw)


def test_wheel_install_finds_the_shipped_schemes(tmp_path):
    target, work = tmp_path / "site", tmp_path / "elsewhere"
    work.mkdir()
    source = tmp_path / "src"          # a copy, so that the build leaves nothing in this tree
    shutil.copytree(ROOT, source, ignore=shutil.ignore_patterns(".git", ".venv", "build", "*.egg-info", "certificates",
                                                                 "__pycache__", ".hypothesis", ".pytest_cache", "docs"))
    r = _run(sys.executable, "-m", "pip", "install", "--no-deps", "--no-cache-dir", "--target", str(target), str(source))
    if r.returncode != 0 and "No matching distribution" in r.stderr:
        pytest.skip("no package registry for the build backend (setuptools) here")
    assert r.returncode == 0, r.stderr
    assert not (target / "certify" / "__editable__").exists() and (target / "certify" / "check" / "verify.py").is_file()
    assert sorted(p.name for p in (target / "certify" / "schemes").glob("*.toml")) == \
        sorted(p.name for p in (ROOT / "schemes").glob("*.toml"))
    env = dict(os.environ, PYTHONPATH=str(target))
    r = _run(sys.executable, "-m", "certify.cli", "--scheme", "novara-romani", "--N", "5", "--out", "c", "--json",
             cwd=work, env=env)
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["valences"][0]["certified"] is True
    r = _run(sys.executable, "-c", "import certify, sys; print(certify.__file__)", cwd=work, env=env)
    assert r.stdout.strip().startswith(str(target))                       # the installed copy, not this tree
    r = _run(sys.executable, "-m", "certify.cli", "verify", "c", "--strict", cwd=work, env=env)
    assert r.returncode == 0 and "OK" in r.stdout, r.stdout + r.stderr    # the installed scheme file matches
