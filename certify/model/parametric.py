"""A scheme file with one or two parameters (issue 11 item 2): ``[parameters] t = ["a", "b"]`` (and
optionally ``u = ["c", "d"]``) and weight expressions of the general rule that use them, affine; it is the
affine family S + t Delta of :mod:`certify.family` (or, with u, S + t Delta_t + u Delta_u of
:mod:`certify.family_box`) (specification shared by the producer, :mod:`certify.family_cli`, and the
checker, :mod:`certify.check.replay_family`, which re-translates a certificate's recorded source file).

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
factor and quotients by a t-free divisor; never inside cos, sin, sqrt or a power). For such an expression e,
e(t) = e(0) + t (e(1) - e(0)) identically, so with S the file at t = 0 (every t replaced by ``(0)``) and Delta
= ``(e with t = (1)) - (e with t = (0))`` the scheme at t is exactly S + t Delta
(:func:`certify.model.family.delta_definition`), whose analysis and certificate are those of the affine class.
With two parameters (``[parameters] t = [...]``, ``u = [...]``, optionally ``depth``, the quadtree's levels)
the degree is the total degree in t and u (so no product t*u), e(t, u) = e(0, 0) + t (e(1, 0) - e(0, 0)) + u
(e(0, 1) - e(0, 0)) identically, and S is the file at t = u = 0, Delta_t and Delta_u those differences
(:func:`parametric_box`). Explicit valences ([valence.N]) and alpha must not use a parameter. Nothing here
decides a result: it translates the file; the family certificate records the file (``source``), S (in its base
certificate) and Delta, and the checker translates the file again and compares.
"""

import copy
import re
from fractions import Fraction

from .expr import ExpressionError, parse
from .family import PARAMETERS

__all__ = ["ParameterError", "degree", "substitute", "parametric_family", "parametric_box", "base_name"]

_TOKENS = {p: re.compile(rf"\b{p}\b") for p in PARAMETERS}   # a parameter as a token (sqrt ends in t but is one word)
_INFINITE = 2                        # any degree above 1
_FORMS = '[parameters] declares t = ["a", "b"] (and optionally resolution), or t and u (and optionally depth)'


class ParameterError(ValueError):
    """A [parameters] file outside the affine class (one line)."""


def base_name(name):
    """The name of S, the file at t = 0 (and u = 0): ``<name>-at-t0``."""
    return f"{name}-at-t0"


def degree(node, names=("t",)):
    """The total degree in the parameters ``names`` of a parsed expression (:func:`certify.model.expr.parse`):
    0, 1, or 2 meaning "more than 1 or not a polynomial in them" (a parameter inside cos, sin, sqrt, a power,
    or a divisor)."""
    tag = node[0]
    if tag in ("num", "pi"):
        return 0
    if tag == "var":
        return 1 if node[1] in names else 0
    if tag == "neg":
        return degree(node[1], names)
    if tag in ("add", "sub"):
        return max(degree(node[1], names), degree(node[2], names))
    if tag == "mul":
        return min(degree(node[1], names) + degree(node[2], names), _INFINITE)
    if tag == "div":
        return degree(node[1], names) if degree(node[2], names) == 0 else _INFINITE
    if tag == "call":
        return 0 if degree(node[2], names) == 0 else _INFINITE
    if tag == "pow":
        return 0 if degree(node[1], names) == 0 and degree(node[2], names) == 0 else _INFINITE
    raise ParameterError(f"unknown syntax node {tag!r}")


def substitute(text, value, name="t"):
    """The expression text with every ``name`` (t or u) replaced by the rational literal ``(p/q)``."""
    value = Fraction(value)
    return _TOKENS[name].sub(f"({value.numerator}/{value.denominator})", text)


def _at(text, point):
    """The expression text at ``point`` = {parameter: rational}."""
    for name, value in point.items():
        text = substitute(text, value, name)
    return text


def _uses(text, names):
    """The first of ``names`` that the expression text uses, or None."""
    return next((p for p in names if _TOKENS[p].search(text)), None)


def _expressions(table):
    """(key, text) of a general rule's family table (its default and index overrides)."""
    return list(table.items()) if isinstance(table, dict) else []


def _parameters(data, names, optional):
    """The [parameters] table declaring exactly ``names`` (each two rationals as strings) and optionally the
    key ``optional``."""
    params = data.get("parameters")
    if not isinstance(params, dict) or set(params) - set(names) - {optional} or not set(names) <= set(params):
        raise ParameterError(_FORMS)
    for p in names:
        box = params[p]
        if not (isinstance(box, list) and len(box) == 2 and all(isinstance(x, str) for x in box)):
            raise ParameterError(f"[parameters] {p} must be two rationals as strings, [\"a\", \"b\"]")
    return params


def _translate(data, names):
    """(definition of S, {p: Delta_p}) of a [parameters] file in the parameters ``names`` (module docstring)."""
    valence = data.get("valence")
    uses = " and ".join(names)
    if not isinstance(valence, dict) or not isinstance(valence.get("general"), dict):
        raise ParameterError(f"a [parameters] file needs a [valence.general] rule that uses {uses}")
    base = copy.deepcopy({k: v for k, v in data.items() if k != "parameters"})
    for key, table in valence.items():
        weights = [table.get(f) for f in ("alpha", "beta", "gamma")] if isinstance(table, dict) else []
        used = next(filter(None, (_uses(x, names) for w in weights if isinstance(w, list) for x in w
                                  if isinstance(x, str))), None)
        if key != "general" and used:
            raise ParameterError(f"[valence.{key}] uses {used}: only the general rule may")
    zero = {p: 0 for p in names}
    deltas = {p: {} for p in names}
    for family, table in valence["general"].items():
        entries = _expressions(table)
        moving = {p: {} for p in names}
        for key, text in entries:
            if not isinstance(text, str) or not _uses(text, names):
                continue
            try:
                d = degree(parse(text), names)
            except ExpressionError as exc:
                raise ParameterError(f"{family}[{str(key)[:20]}]: {exc}") from None
            if d > 1:
                raise ParameterError(f"{family}[{str(key)[:20]}]: {text[:60]!r} is not affine in {uses}")
            at0 = _at(text, zero)
            for p in names:
                if _uses(text, (p,)):
                    moving[p][key] = f"({_at(text, {**zero, p: 1})}) - ({at0})"
            base["valence"]["general"][family][key] = at0
        used = next((p for p in names if moving[p]), None)
        if used and family == "alpha":
            raise ParameterError(f"alpha uses {used}: moving alpha changes A_nu, which Conditions 2-3 fix")
        for p in names:
            if moving[p]:   # every index of the table, "0" where it does not use p (not Delta's default)
                deltas[p][family] = {key: moving[p].get(key, "0") for key, _ in entries}
                if "default" not in deltas[p][family]:
                    raise ParameterError(f"{family}: a general rule that uses {p} needs a default expression")
    for p in names:
        if not deltas[p]:
            raise ParameterError(f"no weight of the general rule uses {p}")
    return base, deltas


def parametric_family(data):
    """(definition of S, Delta, (a, b), resolution or None) of a parsed one-parameter [parameters] file
    ``data``; raises ParameterError with a one-line message for anything outside the affine class."""
    params = _parameters(data, ("t",), "resolution")
    base, deltas = _translate(data, ("t",))
    return base, deltas["t"], params["t"], params.get("resolution")


def parametric_box(data):
    """(definition of S, {"t": Delta_t, "u": Delta_u}, {"t": (a, b), "u": (c, d)}, depth or None) of a parsed
    two-parameter [parameters] file ``data`` (t and u jointly affine); ParameterError otherwise."""
    params = _parameters(data, PARAMETERS, "depth")
    base, deltas = _translate(data, PARAMETERS)
    return base, deltas, {p: params[p] for p in PARAMETERS}, params.get("depth")
