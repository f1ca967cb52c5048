"""The README's statements that can drift: the trusted-code table (every module of certify/model and
certify/check, with its current line count) and the two set-up commands (.ci/run runs the second)."""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
README = (ROOT / "README.md").read_text()


def test_trusted_code_table_lists_every_trusted_module_with_its_line_count():
    rows = dict(re.findall(r"^\| `(certify/(?:model|check)/[a-z_]+\.py)` \| (\d+) \|", README, flags=re.M))
    modules = {str(p.relative_to(ROOT)) for sub in ("model", "check") for p in (ROOT / "certify" / sub).glob("*.py")
               if p.name != "__init__.py"}
    assert set(rows) == modules, (sorted(modules - set(rows)), sorted(set(rows) - modules))
    stale = {m: (int(n), len((ROOT / m).read_text().splitlines())) for m, n in rows.items()
             if int(n) != len((ROOT / m).read_text().splitlines())}
    assert not stale, f"README line counts (listed, actual): {stale}; regenerate the table"
    total = int(re.search(r"^\| total \| (\d+) \|", README, flags=re.M).group(1))
    assert total == sum(int(n) for n in rows.values())


def test_ci_runs_the_readme_test_command():
    commands = re.findall(r"^    (python3 -m venv .*)$", README, flags=re.M)
    assert len(commands) == 2 and "certify --scheme novara-romani --N 3..50" in commands[0]
    ci = (ROOT / ".ci" / "run").read_text()
    assert commands[1] in ci
