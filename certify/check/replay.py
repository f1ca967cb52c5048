"""The state a claim replay works on (see :mod:`certify.check.verify`)."""

from ..model.blocks import fourier_blocks, fourier_sums
from .decode import exact_ratios
from .errors import CheckFailure

__all__ = ["Replay", "decode_element"]


def decode_element(obj, F, what="an exact value"):
    """An encoded exact number as an element of F (validated; its M must divide F's M):
    sum_k (p_k/q_k) zeta_m^k = sum_k (p_k/q_k) zeta_M^(k M/m), reduced once mod Phi_M."""
    M, pairs = exact_ratios(obj, what)
    if M == 1:
        return F.element_from_ratios(pairs[:1])
    if F.M % M:
        raise CheckFailure(f"{what}: lives in Q(zeta_{M}), not in Q(zeta_{F.M})")
    step = F.M // M
    stretched = [(0, 1)] * (step * (len(pairs) - 1) + 1) if pairs else []
    for k, pq in enumerate(pairs):
        stretched[step * k] = pq
    return F.element_from_ratios(stretched)


class Replay:
    """State shared by the claim replays of one certificate (computed once, lazily)."""

    def __init__(self, content, weights):
        self.content = content
        self.weights = weights
        self.F = weights.field
        self.N = weights.N
        self._blocks = fourier_blocks(weights)
        self._fourier = {}
        self.cache = {}      # values shared between replays (e.g. the exact eigenvector)
        self.results = {}    # replayed result of each claim so far, by name

    def block(self, nu):
        """The exact block S-hat_nu, recomputed from the weights (once)."""
        return self._blocks[nu]

    def fourier(self, family, nu):
        """A_nu, B_nu, C_nu of (3.2), sum_j w_j omega^((j-1) nu), exactly (the model's
        :func:`certify.model.blocks.fourier_sums`: shifted polynomials reduced once), kept per run."""
        key = (family, nu)
        if key not in self._fourier:
            self._fourier[key] = fourier_sums(self.weights, family, [nu])[0]
        return self._fourier[key]

    def value(self, claim, label):
        if label not in claim.get("values", {}):
            raise CheckFailure(f"claim {claim['name']}: value {label} is missing")
        return decode_element(claim["values"][label], self.F, f"claim {claim['name']}: value {label}")

