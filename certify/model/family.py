"""The family S_t of a scheme: one symmetric Fourier mode added to its face weights (specification shared
by :mod:`certify.family`, the producer, and :mod:`certify.check.replay_family`, the checker).

Two kinds, each symmetric about its family's axis of reflection (docs/reading-notes.md section 1:
gamma_{2j} = gamma_{2j'} for j' = 2 - j, beta_{2j-1} = beta_{2j'-1} for j' = 3 - j) and exact in Q(zeta_N):

- ``gamma-mode``: gamma_j + t cos(2 pi k (j - 1) / N);
- ``beta-mode``: beta_j + t (cos(2 pi k (j - 1) / N) + cos(2 pi k (j - 2) / N)) (= 2 cos(pi k / N)
  cos(2 pi k (j - 3/2) / N): the reflection j -> 3 - j swaps the two terms).

The expressions of the definition's general rule are edited, so S_t's weights are exactly those of S plus
the mode (the grammar's cos and pi are exact in Q(zeta_M), :mod:`certify.model.expr`).

A third kind, ``affine``, takes the perturbation itself from a family file: S_t = S + t Delta, Delta a table
of t-free weight expressions per family of weights (:func:`delta_definition`); the two modes are the special
cases Delta = the mode.
"""

import copy
from fractions import Fraction

__all__ = ["KINDS", "AFFINE", "AFFINE_BOX", "PARAMETERS", "ModeError", "mode_definition", "delta_definition",
           "deltas_definition", "kind_of"]

KINDS = {"gamma": "gamma-mode", "beta": "beta-mode"}
AFFINE = "affine"                 # the kind of a family S + t Delta with Delta declared (delta_definition)
AFFINE_BOX = "affine-box"         # S + t Delta_t + u Delta_u on a box of (t, u) (deltas_definition)
PARAMETERS = ("t", "u")           # the parameters of an affine-box family, in this order
MAX_DELTA_ENTRIES = 64            # entries of Delta per family of weights (a default and index overrides)
MAX_DELTA_TEXT = 400              # characters of one expression of Delta
_TERMS = {"gamma": "cos(2*pi*{k}*(J-1)/N)", "beta": "(cos(2*pi*{k}*(J-1)/N) + cos(2*pi*{k}*(J-2)/N))"}


class ModeError(ValueError):
    """A definition the mode cannot be added to."""


def kind_of(family):
    """The recorded kind of a family of weights ("gamma" -> "gamma-mode")."""
    return KINDS[family]


def mode_definition(data, k, t, family="gamma"):
    """The definition (a new dict) of S_t for the definition ``data`` of S, an int mode k >= 1, a rational t
    and the weights moved (``family``, "gamma" or "beta"): the general rule's expressions of that family get
    ``(old) + (t)*mode`` in the default and, with j replaced by the index, in every explicit entry.  Raises
    ModeError if there is no such rule."""
    if type(k) is not int or k < 1:
        raise ModeError(f"mode k = {k!r}: a positive integer is required")
    if family not in KINDS:
        raise ModeError(f"family {str(family)[:20]!r}: the mode moves gamma or beta")
    t = Fraction(t)
    data = copy.deepcopy(data)
    general = data.get("valence", {}).get("general") if isinstance(data.get("valence"), dict) else None
    weights = general.get(family) if isinstance(general, dict) else None
    if not isinstance(weights, dict) or not isinstance(weights.get("default"), str):
        raise ModeError(f"the mode family needs a general rule whose {family} has a default expression")
    term = f"({t.numerator}/{t.denominator})*" + _TERMS[family].format(k=k)
    general[family] = {key: f"({value}) + " + term.replace("J", "j" if key == "default" else f"({key})")
                       for key, value in weights.items()}
    data["name"] = f"{data.get('name')}-{family}-mode{k}" if family != "gamma" else f"{data.get('name')}-mode{k}"
    return data


def delta_definition(data, delta, t):
    """The definition (a new dict) of S_t = S + t Delta for the definition ``data`` of S, a rational t and
    ``delta`` = {family: {"default": expr, index: expr, ...}} for some of "alpha", "beta", "gamma" (each
    with a default; expressions of the scheme grammar in N and j, t-free): the general rule's table of each
    such family gets, for every index of S's table or of Delta's and for the default,
    ``(S's expression) + (t)*(Delta's expression)``, where an index that one of them does not list takes
    that one's default (a default is evaluated at the index, like any expression of the table).  Each
    expression of Delta is parsed on its own first, so the text is exactly S + t Delta (no parenthesis of
    Delta can close S's).  Raises ModeError for anything else."""
    from .expr import ExpressionError, parse
    t = Fraction(t)
    if not isinstance(delta, dict) or not delta or set(delta) - {"alpha", "beta", "gamma"}:
        raise ModeError("delta must be a table of one or more of alpha, beta, gamma")
    data = copy.deepcopy(data)
    general = data.get("valence", {}).get("general") if isinstance(data.get("valence"), dict) else None
    for family, table in sorted(delta.items()):
        old = general.get(family) if isinstance(general, dict) else None
        if not isinstance(old, dict) or not isinstance(old.get("default"), str):
            raise ModeError(f"delta {family}: the scheme needs a general rule whose {family} has a default expression")
        if not isinstance(table, dict) or not isinstance(table.get("default"), str) \
                or not 1 <= len(table) <= MAX_DELTA_ENTRIES:
            raise ModeError(f"delta {family}: a table with a default and at most {MAX_DELTA_ENTRIES - 1} index overrides")
        for key, text in table.items():
            if not isinstance(key, str) or not isinstance(text, str) or len(text) > MAX_DELTA_TEXT or len(key) > 40:
                raise ModeError(f"delta {family}: entries are strings (an expression of at most {MAX_DELTA_TEXT} characters)")
            try:
                parse(text)
            except ExpressionError as exc:
                raise ModeError(f"delta {family}[{key[:20]}]: {exc}") from None
        term = f"({t.numerator}/{t.denominator})"
        general[family] = {key: f"({old.get(key, old['default'])}) + {term}*({table.get(key, table['default'])})"
                           for key in sorted(set(old) | set(table))}
    return data


def deltas_definition(data, deltas, point):
    """The definition of S + t Delta_t + u Delta_u at ``point`` = {"t": t, "u": u}, for ``deltas`` =
    {"t": Delta_t, "u": Delta_u} (each as :func:`delta_definition` reads it): Delta_t added first, then
    Delta_u, each expression of the result parsed as a whole by the scheme reader."""
    if not isinstance(deltas, dict) or sorted(deltas) != sorted(PARAMETERS) or not isinstance(point, dict) \
            or sorted(point) != sorted(PARAMETERS):
        raise ModeError(f"deltas and the point give exactly the parameters {list(PARAMETERS)}")
    for name in PARAMETERS:
        data = delta_definition(data, deltas[name], point[name])
    return data
