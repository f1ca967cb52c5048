"""Table 3 of the paper, decided exactly: Conditions 1-4 and the reflection symmetry.

Every equality here is decided in exact arithmetic in Q(zeta_M).  The only
inequality, sigma_nu >= 29/2^10 of Condition 4, is decided by :meth:`sign` of an
exact real number (exact zero test, then rigorous balls), so it is proven too.

For N >= 4 the conditions are the paper's 1.a-4.a (Section 5.2), for N = 3 the
variants 1.b-4.b (Section 5.4).  Quantities (eq. (3.2)):

    A_nu = sum_j alpha_{2j-1} omega^((j-1) nu),  B_nu likewise with beta,  C_nu with gamma_{2j}.

>>> from certify.model.scheme import load_scheme
>>> w = load_scheme("novara-romani").weights(6)
>>> fourier_sum(w, "alpha", 1).to_fraction(), fourier_sum(w, "gamma", 0).to_fraction()
(Fraction(5, 8), Fraction(63, 256))
"""

from dataclasses import dataclass, field as dc_field
from fractions import Fraction

from .model.blocks import fourier_sums
from .model.scheme import subscript

__all__ = ["Claim", "fourier_sum", "table3", "sigma", "symmetry_claim", "reality_claim",
           "SIGMA_MIN", "condition_name"]

SIGMA_MIN = Fraction(29, 2 ** 10)
EXACT = "exact arithmetic in Q(zeta_M)"


@dataclass
class Claim:
    """One proven (or refuted) statement; ``values`` holds the exact quantities it rests on."""

    name: str
    checks: str          # the paper's condition or equation
    method: str
    result: object       # True, False, or a string such as "undefined"
    values: dict = dc_field(default_factory=dict)
    reason: str = ""


def condition_name(number, N):
    """'2.a' for N >= 4 (Section 5.2), '2.b' for N = 3 (Section 5.4)."""
    return f"{number}.{'b' if N == 3 else 'a'}"


def fourier_sum(weights, family, nu):
    """A_nu, B_nu or C_nu of (3.2): sum_j w_j omega^((j-1) nu), exactly, as a sum of field products
    (the definition; :func:`certify.model.blocks.fourier_sums` computes the same elements faster, and
    tests/test_blocks.py compares the two)."""
    N, F = weights.N, weights.field
    step = F.M // N
    total = F.zero
    for j, w in enumerate(weights.values[family], start=1):
        total = total + w * F.zeta(step * (j - 1) * nu)
    return total


def sigma(weights, nu, C=None):
    """The sigma of Condition 4 at nu: (25/64 - C_nu) / (1 + cos(2 pi nu / N)), exactly.

    Returns None where it is undefined (1 + cos = 0, i.e. nu = N/2).
    """
    F, N = weights.field, weights.N
    C = fourier_sum(weights, "gamma", nu) if C is None else C
    one_plus_cos = 1 + F.cos_turns(Fraction(nu, N))
    if one_plus_cos.is_zero():
        return None
    return (F(Fraction(25, 64)) - C) / one_plus_cos


def _equal_claim(name, checks, pairs):
    """Claim that each (label, value, target) has value == target exactly."""
    values, bad = {}, []
    for label, value, target in pairs:
        values[label] = value
        if value != target:
            bad.append(f"{label} != {target}")
    return Claim(name, checks, EXACT, not bad, values, "; ".join(bad))


def table3(weights):
    """Conditions 1-4 of Table 3 at valence weights.N, as a list of Claims."""
    N = weights.N
    A = fourier_sums(weights, "alpha")           # the same elements as fourier_sum, one reduction per nu
    B0 = fourier_sums(weights, "beta", [0])[0]
    C = fourier_sums(weights, "gamma")
    half, five8 = Fraction(1, 2), Fraction(5, 8)
    claims = [
        _equal_claim(condition_name(1, N), f"Condition {condition_name(1, N)} (convergence; sums (2.7))",
                     [("A_0", A[0], half), ("B_0+C_0", B0 + C[0], Fraction(13, 16))]),
        _equal_claim(condition_name(2, N), f"Condition {condition_name(2, N)} (subdominant 1/2, (4.4))",
                     [("A_1", A[1], five8), (f"A_{N - 1}", A[N - 1], five8)]),
    ]
    third = [0] if N == 3 else [0] + list(range(2, N - 1))
    claims.append(_equal_claim(condition_name(3, N), f"Condition {condition_name(3, N)} (eta = 1/4, (4.4))",
                               [(f"A_{nu}", A[nu], half) for nu in third]))
    claims[0].values["B_0"], claims[0].values["C_0"] = B0, C[0]
    claims.append(_condition4(weights, C))
    return claims


def _condition4(weights, C):
    N = weights.N
    name = condition_name(4, N)
    values, per_nu, bad = {}, {}, []
    for nu in range(N):
        values[f"C_{nu}"] = C[nu]
        if not C[nu].is_real():
            per_nu[nu] = "fails"
            bad.append(f"C_{nu} is not real")
            continue
        s = sigma(weights, nu, C[nu])
        if s is None:
            if C[nu] == Fraction(25, 64):
                per_nu[nu] = "holds"   # every sigma fits: C_{N/2} = 25/64
            else:
                per_nu[nu] = "undefined"
                bad.append(f"sigma_{nu} undefined (1 + cos = 0 and C_{nu} != 25/64)")
            continue
        values[f"sigma_{nu}"] = s
        if (s - SIGMA_MIN).sign() >= 0:
            per_nu[nu] = "holds"
        else:
            per_nu[nu] = "fails"
            bad.append(f"sigma_{nu} < 29/2^10")
    claim = Claim(name, f"Condition {name} (C_nu = 25/64 - sigma (1 + cos(2 pi nu/N)), sigma >= 29/2^10)",
                  EXACT + "; sign of sigma - 29/2^10 by exact zero test and Arb balls",
                  not bad, values, "; ".join(bad))
    claim.values["per_nu"] = per_nu
    return claim


def _mirror(j, N, shift):
    """The index j' = shift - j, taken in 1..N."""
    return (shift - j - 1) % N + 1


def symmetry_claim(weights):
    """Reflection symmetry of E_N about its ray and of F_N about its diagonal (docs/reading-notes.md section 1).

    alpha_{2j-1} = alpha_{2j'-1} (j' = 2 - j), beta_{2j-1} = beta_{2j'-1} (j' = 3 - j),
    gamma_{2j} = gamma_{2j'} (j' = 2 - j), indices mod N.  Condition 5.a proves regularity
    only for such symmetric rules (Section 5.3, Remark 5.3).
    """
    N = weights.N
    bad = []
    for family, shift in (("alpha", 2), ("beta", 3), ("gamma", 2)):
        vals = weights.values[family]
        for j in range(1, N + 1):
            jm = _mirror(j, N, shift)
            if j < jm and vals[j - 1] != vals[jm - 1]:
                bad.append(f"{family}_{subscript(family, j)} != {family}_{subscript(family, jm)}")
    return Claim("symmetry", "reflection symmetry of the rules (Section 2, docs/reading-notes.md section 1)",
                 EXACT, not bad, {}, "; ".join(bad))


def reality_claim(weights):
    """All weights are real numbers (exact); needed for S-hat_{N-nu} = conj(S-hat_nu)."""
    bad = [f"{family}[{j}]" for family in ("alpha", "beta", "gamma")
           for j, w in enumerate(weights.values[family], start=1) if not w.is_real()]
    return Claim("real_weights", "weights are real (Section 2)", EXACT, not bad, {},
                 ("not real: " + ", ".join(bad)) if bad else "")
