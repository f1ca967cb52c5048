"""The Python API, for notebooks and scripts (re-exported by ``import certify``).

>>> import certify
>>> s = certify.scheme_from_text(open(certify.SCHEMES_DIR / "novara-romani.toml").read())
>>> [(r.N, r.certified, r.subdominant) for r in certify.certify_valences(s, [5, 6])]
[(5, True, '1/2'), (6, True, '1/2')]

Results are what the producer proved (:func:`certify_valences` without ``out`` writes nothing);
:func:`verify` replays certificate files with the independent checker.
"""

from dataclasses import dataclass, field
from pathlib import Path

from .certificate import build_certificate
from .regularity import DEFAULT_MAX_NETS
from .check.verify import collect, try_verify
from .model.scheme import SCHEMES_DIR, Scheme, SchemeError, available_schemes, load_scheme, scheme_from_data
from .model.scheme import scheme_from_text as _from_text

__all__ = ["Result", "Verified", "load_scheme", "scheme_from_text", "scheme_from_dict", "certify_valence",
           "certify_valences", "verify", "compare", "available_schemes", "SCHEMES_DIR", "Scheme", "SchemeError"]


@dataclass
class Result:
    """One valence: what was proven (``summary`` as in the certificate) and where it was written."""

    scheme: str
    N: int
    certified: bool
    c1: bool
    bounded_curvature: bool
    reason: str
    subdominant: str
    summary: dict
    content: dict = field(default=None, repr=False)   # the certificate's content (None if replayed from a file)
    path: Path = None                                 # the certificate file (None if not written)
    how: str = "computed"                             # "computed" or "replayed"


@dataclass
class Verified:
    """One certificate file replayed by the checker: ``ok`` (it replays), and what it proves."""

    path: Path
    ok: bool
    message: str
    scheme: str = None
    N: int = None
    certified: bool = False


def _result(name, N, summary, content=None, path=None, how="computed"):
    return Result(name, N, summary["certified"], summary["c1"], summary["bounded_curvature"], summary["reason"],
                  summary["subdominant"], summary, content, path, how)


def scheme_from_text(text, origin="<string>"):
    """A scheme from the text of a TOML scheme file (same grammar and checks as a file)."""
    return _from_text(text, origin)


def scheme_from_dict(data, origin="<dict>"):
    """A scheme from a definition given as a dict (the parsed form of a scheme file)."""
    return scheme_from_data(data, origin)


def certify_valence(scheme, N, max_depth=10, max_nets=DEFAULT_MAX_NETS):
    """Prove what can be proven at valence N (nothing is written); returns a :class:`Result`.
    ``max_depth`` and ``max_nets`` are the caps of Condition 5.a (the command line's --max-depth and
    --max-nets)."""
    if isinstance(scheme, (str, Path)):
        scheme = load_scheme(scheme)
    content, _ = build_certificate(scheme, N, max_depth, max_nets)
    return _result(scheme.name, N, content["summary"], content)


def certify_valences(scheme, valences, out=None, jobs=1, max_depth=10, force=False, max_nets=DEFAULT_MAX_NETS):
    """Every valence of ``valences`` (an iterable of ints, or a string such as "3..12"); with ``out``,
    certificates are written there exactly as by the command line (existing ones are replayed)."""
    from .cli import parse_valences, run_valences
    if isinstance(scheme, (str, Path)):
        scheme = load_scheme(scheme)
    Ns = parse_valences(valences) if isinstance(valences, str) else sorted(set(valences))
    if out is None:
        return [certify_valence(scheme, N, max_depth, max_nets) for N in Ns
                if scheme.defines(N) and (N != 4 or 4 in scheme.explicit_valences())]
    rows, _, errors, _, _ = run_valences([scheme], Ns, out, jobs, max_depth, force, max_nets=max_nets)
    if errors:
        raise SchemeError(errors[0])
    return [_result(name, N, s, None, Path(out) / name / f"N{N:03d}.json", how) for name, N, s, _, how in rows]


def verify(paths):
    """Replay certificate files or folders with the checker; one :class:`Verified` per file."""
    out = []
    for path in collect([paths] if isinstance(paths, (str, Path)) else paths):
        r, why = try_verify(path)
        out.append(Verified(path, True, "replayed", r.scheme, r.N, r.summary["certified"] is True) if r
                   else Verified(path, False, why))
    return out


def compare(old, new):
    """The changes between two certificate files or folders (:class:`certify.diff.DiffResult`; named
    ``compare`` because ``certify.diff`` is the module)."""
    from .diff import diff_paths
    return diff_paths(old, new)
