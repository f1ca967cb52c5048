"""A scheme file with one parameter (issue 11 item 2): ``[parameters] t = ["a", "b"]`` and weight expressions
of the general rule that use t, affine in t; it is the affine family S + t Delta of :mod:`certify.family`
(specification shared by the producer, :mod:`certify.family_cli`, and the checker,
:mod:`certify.check.replay_family`, which re-translates a certificate's recorded source file).

    format = 1
    name = "nr-two-modes"
    [parameters]
    t = ["-1/16", "1/32"]
    resolution = "1/1048576"             # optional: the widest undecided segment
    [valence.general]
    min_N = 5
    alpha = { ... }                      # t-free (alpha moves Conditions 2-3)
    beta = { ... }
    gamma = { default = "t*(cos(2*pi*2*(j-1)/N) - cos(2*pi*3*(j-1)/N))", "1" = "81/256 + t*(1 - 1)", ... }

Affinity is proven on the syntax tree (:func:`degree`): every expression is a polynomial of degree <= 1 in t
whose coefficients are t-free expressions (t only in sums, differences, negations, products with a t-free
factor and quotients by a t-free divisor; never inside cos, sin, sqrt or a power).  For such an expression
e, e(t) = e(0) + t (e(1) - e(0)) identically, so with S the file at t = 0 (every t replaced by ``(0)``) and
Delta = ``(e with t = (1)) - (e with t = (0))`` the scheme at t is exactly S + t Delta
(:func:`certify.model.family.delta_definition`), whose analysis and certificate are those of the affine
class.  Explicit valences ([valence.N]) and alpha must not use t.  Nothing here decides a result: it
translates the file; the family certificate records the file (``source``), S (in its base certificate) and
Delta, and the checker translates the file again and compares.
"""

import copy
import re
from fractions import Fraction

from .expr import ExpressionError, parse

__all__ = ["ParameterError", "degree", "substitute", "parametric_family", "base_name"]

_T = re.compile(r"\bt\b")            # the variable t as a token (sqrt ends in t but is one word)
_INFINITE = 2                        # any degree above 1


class ParameterError(ValueError):
    """A [parameters] file outside the affine class (one line)."""


def base_name(name):
    """The name of S, the file at t = 0: ``<name>-at-t0``."""
    return f"{name}-at-t0"


def degree(node):
    """The degree in t of a parsed expression (:func:`certify.model.expr.parse`): 0, 1, or 2 meaning "more
    than 1 or not a polynomial in t" (t inside cos, sin, sqrt, a power, or a divisor)."""
    tag = node[0]
    if tag in ("num", "pi"):
        return 0
    if tag == "var":
        return 1 if node[1] == "t" else 0
    if tag == "neg":
        return degree(node[1])
    if tag in ("add", "sub"):
        return max(degree(node[1]), degree(node[2]))
    if tag == "mul":
        return min(degree(node[1]) + degree(node[2]), _INFINITE)
    if tag == "div":
        return degree(node[1]) if degree(node[2]) == 0 else _INFINITE
    if tag == "call":
        return 0 if degree(node[2]) == 0 else _INFINITE
    if tag == "pow":
        return 0 if degree(node[1]) == 0 and degree(node[2]) == 0 else _INFINITE
    raise ParameterError(f"unknown syntax node {tag!r}")


def substitute(text, value):
    """The expression text with every t replaced by the rational literal ``(p/q)``."""
    value = Fraction(value)
    return _T.sub(f"({value.numerator}/{value.denominator})", text)


def _expressions(table):
    """(key, text) of a general rule's family table (its default and index overrides)."""
    return list(table.items()) if isinstance(table, dict) else []


def parametric_family(data):
    """(definition of S, Delta, (a, b), resolution or None) of a parsed [parameters] file ``data``; raises
    ParameterError with a one-line message for anything outside the affine class."""
    params = data.get("parameters")
    if not isinstance(params, dict) or set(params) - {"t", "resolution"} or "t" not in params:
        raise ParameterError("[parameters] declares exactly one parameter, t = [\"a\", \"b\"] (and optionally "
                             "resolution)")
    box = params["t"]
    if not (isinstance(box, list) and len(box) == 2 and all(isinstance(x, str) for x in box)):
        raise ParameterError("[parameters] t must be two rationals as strings, [\"a\", \"b\"]")
    valence = data.get("valence")
    if not isinstance(valence, dict) or not isinstance(valence.get("general"), dict):
        raise ParameterError("a [parameters] file needs a [valence.general] rule that uses t")
    base = copy.deepcopy({k: v for k, v in data.items() if k != "parameters"})
    for key, table in valence.items():
        weights = [table.get(f) for f in ("alpha", "beta", "gamma")] if isinstance(table, dict) else []
        if key != "general" and any(_T.search(x) for w in weights if isinstance(w, list) for x in w if isinstance(x, str)):
            raise ParameterError(f"[valence.{key}] uses t: only the general rule may")
    delta = {}
    for family, table in valence["general"].items():
        entries = _expressions(table)
        moving = {}
        for key, text in entries:
            if not isinstance(text, str) or not _T.search(text):
                continue
            try:
                d = degree(parse(text))
            except ExpressionError as exc:
                raise ParameterError(f"{family}[{str(key)[:20]}]: {exc}") from None
            if d > 1:
                raise ParameterError(f"{family}[{str(key)[:20]}]: {text[:60]!r} is not affine in t")
            moving[key] = f"({substitute(text, 1)}) - ({substitute(text, 0)})"
            base["valence"]["general"][family][key] = substitute(text, 0)
        if moving and family == "alpha":
            raise ParameterError("alpha uses t: moving alpha changes A_nu, which Conditions 2-3 fix")
        if moving:          # every index of the table, "0" where it does not use t (not Delta's default)
            delta[family] = {key: moving.get(key, "0") for key, _ in entries}
            if "default" not in delta[family]:
                raise ParameterError(f"{family}: a general rule that uses t needs a default expression")
    if not delta:
        raise ParameterError("no weight of the general rule uses t")
    return base, delta, box, params.get("resolution")
