"""The state a claim replay works on (see :mod:`certify.check.verify`)."""

from ..model.blocks import fourier_blocks
from .decode import exact_coeffs
from .errors import CheckFailure

__all__ = ["Replay", "decode_element"]


def decode_element(obj, F, what="an exact value"):
    """An encoded exact number as an element of F (validated; its M must divide F's M)."""
    M, coeffs = exact_coeffs(obj, what)
    if M == 1:
        return F(coeffs[0])
    if F.M % M:
        raise CheckFailure(f"{what}: lives in Q(zeta_{M}), not in Q(zeta_{F.M})")
    step = F.M // M
    total = F.zero
    for k, c in enumerate(coeffs):
        if c:
            total = total + F(c) * F.zeta(step * k)
    return total


class Replay:
    """State shared by the claim replays of one certificate (computed once, lazily)."""

    def __init__(self, content, weights):
        self.content = content
        self.weights = weights
        self.F = weights.field
        self.N = weights.N
        self._blocks = fourier_blocks(weights)
        self.cache = {}      # values shared between replays (e.g. the exact eigenvector)
        self.results = {}    # replayed result of each claim so far, by name

    def block(self, nu):
        """The exact block S-hat_nu, recomputed from the weights (once)."""
        return self._blocks[nu]

    def fourier(self, family, nu):
        """A_nu, B_nu, C_nu straight from (3.2)."""
        F, N = self.F, self.N
        return sum((w * F.zeta(F.M // N * (j - 1) * nu)
                    for j, w in enumerate(self.weights.values[family], start=1)), F.zero)

    def value(self, claim, label):
        if label not in claim.get("values", {}):
            raise CheckFailure(f"claim {claim['name']}: value {label} is missing")
        return decode_element(claim["values"][label], self.F, f"claim {claim['name']}: value {label}")

