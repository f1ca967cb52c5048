"""Rewrite the line counts of the README's trusted-code table (run from the project root:
`python tools/readme_table.py`); tests/test_readme.py fails when they drift."""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def main():
    readme = ROOT / "README.md"
    text = readme.read_text()
    counts = []

    def row(match):
        n = len((ROOT / match.group(1)).read_text().splitlines())
        counts.append(n)
        return f"| `{match.group(1)}` | {n} |"

    text = re.sub(r"^\| `(certify/(?:model|check)/[a-z_]+\.py)` \| \d+ \|", row, text, flags=re.M)
    text = re.sub(r"^\| total \| \d+ \|", f"| total | {sum(counts)} |", text, flags=re.M)
    readme.write_text(text)
    print(f"{len(counts)} modules, {sum(counts)} lines")


if __name__ == "__main__":
    main()
