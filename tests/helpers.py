"""Small independent tools for the tests (not used by the package)."""

import re
from pathlib import Path

import pytest

from certify.model.scheme import SCHEMES_DIR

PAPER_SCHEMES = ("li-ma-bao", "deng-ma", "novara-romani")
VALENCES = [3] + list(range(5, 51))


def charpoly(A, F):
    """Characteristic polynomial det(lambda I - A) by Faddeev-LeVerrier, exactly over the field F.

    Returns coefficients [c_0, ..., c_n] (c_n = 1) of sum c_k lambda^k.
    """
    n = len(A)
    coeffs = [F.zero] * (n + 1)
    coeffs[n] = F.one
    Mk = [[F.zero] * n for _ in range(n)]
    for k in range(1, n + 1):
        # M_k = A M_{k-1} + c_{n-k+1} I ; c_{n-k} = -tr(A M_k) / k
        prev = [row[:] for row in Mk]
        for i in range(n):
            prev[i][i] = prev[i][i] + coeffs[n - k + 1]
        Mk = [[sum((A[i][t] * prev[t][j] for t in range(n) if not A[i][t].is_zero()
                    and not prev[t][j].is_zero()), F.zero) for j in range(n)] for i in range(n)]
        trace = sum((Mk[i][i] for i in range(n)), F.zero)
        coeffs[n - k] = -trace / k
    return coeffs


def polymul(p, q, F):
    out = [F.zero] * (len(p) + len(q) - 1)
    for i, a in enumerate(p):
        for j, b in enumerate(q):
            out[i + j] = out[i + j] + a * b
    return out


def write_variant(tmp_path, base, edits, name="variant"):
    """Copy schemes/<base>.toml to tmp_path with regex substitutions [(pattern, replacement)]."""
    text = (SCHEMES_DIR / f"{base}.toml").read_text()
    for pattern, repl in edits:
        new = re.sub(pattern, repl, text, count=1, flags=re.M)
        assert new != text, f"edit {pattern!r} did not apply"
        text = new
    text = re.sub(r'^name = ".*"$', f'name = "{name}"', text, count=1, flags=re.M)
    path = Path(tmp_path) / f"{name}.toml"
    path.write_text(text)
    return path


def family_refusal(content):
    """The one-line message with which the checker refuses a family certificate's ``content`` (the test fails
    if it is accepted)."""
    from certify.check.errors import CheckFailure
    from certify.check.replay_family import verify_family_content
    with pytest.raises(CheckFailure) as info:
        verify_family_content(content)
    return str(info.value)


def edited_copy(source, tmp_path, old, new):
    """tmp_path/f.toml: the file ``source`` with its first ``old`` replaced by ``new`` (which must occur)."""
    text = Path(source).read_text()
    assert old in text, old
    path = Path(tmp_path) / "f.toml"
    path.write_text(text.replace(old, new, 1))
    return path

