"""The family S_t of a scheme: one symmetric Fourier mode added to its face weights gamma (specification
shared by :mod:`certify.family`, the producer, and :mod:`certify.check.replay_family`, the checker).

S_t is S with every gamma_j of its general rule replaced by gamma_j + t cos(2 pi k (j - 1) / N): the
expressions of the definition are edited, so S_t's weights are exactly those of S plus the mode
(the grammar's cos and pi are exact in Q(zeta_M), :mod:`certify.model.expr`).
"""

import copy
from fractions import Fraction

__all__ = ["KIND", "ModeError", "mode_definition"]

KIND = "gamma-mode"


class ModeError(ValueError):
    """A definition the mode cannot be added to."""


def mode_definition(data, k, t):
    """The definition (a new dict) of S_t for the definition ``data`` of S, an int mode k >= 1 and a
    rational t: its general rule's gamma gets ``(old) + (t)*cos(2*pi*k*(j-1)/N)`` in the default and, with
    j replaced by the index, in every explicit entry.  Raises ModeError if there is no such rule."""
    if type(k) is not int or k < 1:
        raise ModeError(f"mode k = {k!r}: a positive integer is required")
    t = Fraction(t)
    data = copy.deepcopy(data)
    general = data.get("valence", {}).get("general") if isinstance(data.get("valence"), dict) else None
    gamma = general.get("gamma") if isinstance(general, dict) else None
    if not isinstance(gamma, dict) or not isinstance(gamma.get("default"), str):
        raise ModeError("the mode family needs a general rule whose gamma has a default expression")
    term = f"({t.numerator}/{t.denominator})*cos(2*pi*{k}*(J-1)/N)"
    general["gamma"] = {key: f"({value}) + " + term.replace("J", "j" if key == "default" else f"({key})")
                        for key, value in gamma.items()}
    data["name"] = f"{data.get('name')}-mode{k}"
    return data
