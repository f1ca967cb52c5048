"""The normalised characteristic mesh (Section 5.3, steps 2-6; docs/reading-notes.md section 3), exactly.

Proven here (exact arithmetic in Q(zeta_M), no float decides anything):

* the subdominant eigenvector v of M-hat_1 (the 42x42 block of S-hat_1 without the
  centre; Section 5.3 steps 2-3) for the eigenvalue 1/2: 1/2 is an algebraically simple
  eigenvalue of M-hat_1, and v is THE eigenvector normalised by v_37 = 1 (grid point
  (6, 6), the far corner of the sector's diagonal; docs/reading-notes.md section 3);
* the characteristic mesh V (step 4) and the 6x6 control nets of the 12 patches of the
  first sector (steps 5-7), as exact elements or as Arb balls that contain them.

The exact solve and the proof that v is the unique such eigenvector are in
:mod:`certify.model.linalg`; the nets' topology is :mod:`certify.model.nets`.
"""

from dataclasses import dataclass, field as dc_field
from fractions import Fraction

from flint import acb, acb_poly, arb, ctx, fmpq

from .conditions import Claim
from .model.linalg import half_eigenvector
from .model.nets import CHECKS, PATCHES, V37, layout, net_keys
from .model.topology import INDEX, POINTS

__all__ = ["Eigenvector", "subdominant_eigenvector", "characteristic_mesh", "net_values_exact", "point_balls",
           "PATCHES", "CHECKS", "V37"]

EXACT = "exact arithmetic in Q(zeta_M)"


# ------------------------------------------------------------------ the eigenvector

@dataclass
class Eigenvector:
    """The normalised subdominant eigenvector of M-hat_1 (or the reason it was not found).

    ``values[i - 1]`` is the exact entry v_i (i = 1..42, the order of POINTS); ``value(i)``
    with i = 0 gives the centre, 0.  ``claim`` is the 'eigenvector' Claim.
    """

    N: int
    field: object
    values: tuple
    claim: Claim
    components: list = dc_field(default_factory=list)
    source: list = dc_field(default_factory=list)

    @property
    def ok(self):
        return self.claim.result is True

    def value(self, idx):
        return self.field.zero if idx == 0 else self.values[idx - 1]


def _fail(block, reason, components=(), source=()):
    claim = Claim("eigenvector", "Section 5.3 steps 2-4", EXACT, False, {}, reason)
    return Eigenvector(block.N, block.field, (), claim, list(components), list(source))


def subdominant_eigenvector(block1):
    """The eigenvector of M-hat_1 for 1/2 with v_37 = 1, proven unique
    (:func:`certify.model.linalg.half_eigenvector`), as an :class:`Eigenvector` whose claim is
    True when every step succeeded and the final exact checks M v = v/2 and v_37 = 1 hold,
    False (with the reason) otherwise."""
    F = block1.field
    h = half_eigenvector(block1)
    comps, source, values = h.components, h.source, h.values
    if values is None:
        return _fail(block1, h.reason, comps, source)
    claim = Claim(
        "eigenvector", "Section 5.3 steps 2-4",
        EXACT + "; block-triangular substitution over the strongly connected components of M-hat_1",
        True,
        {"eigenvalue": Fraction(1, 2), "normalisation": "v_37 = 1 (grid point (6, 6))",
         "source_block": [list(p) for p in source],
         "components": [[list(POINTS[i - 1]) for i in c] for c in comps if len(c) > 1]},
        "1/2 is an algebraically simple eigenvalue of M-hat_1 (one singular diagonal block, kernel of "
        "dimension 1, w.k != 0); v is its unique eigenvector with v_37 = 1; M v = v/2 checked exactly")
    return Eigenvector(block1.N, F, values, claim, comps, source)



# ------------------------------------------------------------------ mesh and nets

def characteristic_mesh(eig):
    """The 7x6 matrix V of step 4 (0-based: V[r][c] = v at grid (x, y) = (c + 1, r)), exact."""
    return [[eig.value(INDEX[(c + 1, r)]) for c in range(6)] for r in range(7)]


def net_values_exact(eig, a, b):
    """The exact complex values of the net of face (a, b): omega^k v_idx in Q(zeta_M)."""
    F, N = eig.field, eig.N
    return [[F.zeta(F.M // N * k) * eig.value(idx) for (k, idx) in row] for row in layout(a, b)]


def point_balls(eig, prec):
    """{(k, idx): acb ball containing omega^k v_idx} for every key of :func:`net_keys`.

    v_idx = p(zeta_M) for its reduced polynomial p: enclosed by Arb's evaluation of p (its
    coefficients rounded to balls) at a ball containing zeta_M = exp(2 pi i / M); omega^k by
    Arb's sin_cos_pi of the exact rational 2k/N.  Every Arb operation returns a ball that
    contains the exact result, so each ball contains the exact value.
    """
    N, M = eig.N, eig.field.M
    with ctx.workprec(prec):
        s, c = arb.sin_cos_pi_fmpq(fmpq(2, M))
        zeta = acb(c, s)
        omega = {}
        for k in {k for k, _ in net_keys()}:
            s, c = arb.sin_cos_pi_fmpq(fmpq(2 * k, N))
            omega[k] = acb(c, s)
        base, out = {}, {}
        for k, idx in net_keys():
            if idx == 0:
                out[(k, idx)] = acb(0)
                continue
            if idx not in base:
                base[idx] = acb_poly(eig.values[idx - 1].poly)(zeta)
            out[(k, idx)] = omega[k] * base[idx] if k else base[idx]
    return out
