"""The architecture the README promises: a closed checker package, imports one way, and no numpy,
no python-flint ball arithmetic and no producer module behind ``certify verify``."""

import ast
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PACKAGE = ROOT / "certify"


def _imports(path):
    """The certify modules a source file imports (relative imports resolved), and its other top modules."""
    tree = ast.parse(path.read_text())
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    package = parts[:-1] if parts[-1] != "__init__" else parts[:-1]
    inside, outside = set(), set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[: len(package) - node.level + 1]
                mod = ".".join(base + ([node.module] if node.module else []))
                names = [mod] if node.module else [".".join(base + [a.name]) for a in node.names]
                inside.update(names)
            elif node.module.split(".")[0] == "certify":
                inside.add(node.module)
            else:
                outside.add(node.module.split(".")[0])
        elif isinstance(node, ast.Import):
            for a in node.names:
                top = a.name.split(".")[0]
                if top == "certify":
                    inside.add(a.name)
                else:
                    outside.add(top)
    return inside, outside


def _files(sub):
    return sorted((PACKAGE / sub).glob("*.py"))


def test_import_certify_check_loads_only_check_model_stdlib_flint_mpmath():
    """In a fresh interpreter, importing the checker loads no producer module and not numpy."""
    code = ("import sys, certify.check; "
            "print(' '.join(sorted(m for m in sys.modules if m.split('.')[0] in ('certify', 'numpy'))))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd="/", check=True).stdout
    loaded = out.split()
    assert "certify.check.verify" in loaded and "certify.model.field" in loaded
    bad = [m for m in loaded if m != "certify" and not m.startswith(("certify.check", "certify.model"))]
    assert bad == [], f"import certify.check also loads {bad}"


@pytest.mark.parametrize("path", _files("model"), ids=lambda p: p.name)
def test_model_imports_only_model(path):
    inside, outside = _imports(path)
    assert all(m.startswith("certify.model") for m in inside), inside
    assert "numpy" not in outside


@pytest.mark.parametrize("path", _files("check"), ids=lambda p: p.name)
def test_check_imports_only_check_and_model(path):
    inside, outside = _imports(path)
    assert all(m.startswith(("certify.check", "certify.model")) for m in inside), inside
    assert not outside & {"numpy", "flint"}, outside      # the checker's own arithmetic is flint-free
