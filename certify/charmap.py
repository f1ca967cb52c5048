"""The normalised characteristic mesh (Section 5.3, steps 2-6; NOTES section 3), exactly.

Proven here (exact arithmetic in Q(zeta_M), no float decides anything):

* the subdominant eigenvector v of M-hat_1 (the 42x42 block of S-hat_1 without the
  centre; Section 5.3 steps 2-3) for the eigenvalue 1/2: 1/2 is an algebraically simple
  eigenvalue of M-hat_1, and v is THE eigenvector normalised by v_37 = 1 (grid point
  (6, 6), the far corner of the sector's diagonal; NOTES section 3);
* the characteristic mesh V (step 4) and the 6x6 control nets of the 12 patches of the
  first sector (steps 5-7), as exact elements or as Arb balls that contain them.

How the eigenvector is found and why it is the one
--------------------------------------------------
Let G be the dependency graph of M = M-hat_1 (edge i -> j when M_ij != 0, decided
exactly).  Ordering its strongly connected components C_1, ..., C_r so that every
component comes after the components it depends on makes M block lower triangular,
and M v = v/2 reads, component by component,

    (M_CC - 1/2 I) v_C = - sum_{D before C} M_CD v_D.                        (*)

For every component the diagonal block B_C = M_CC - 1/2 I is reduced exactly
(Gauss-Jordan over Q(zeta_M); a pivot is used only when its exact zero test says it
is nonzero).  The computation requires that exactly one block, B_S, is singular, with
rank |S| - 1 (a one-dimensional kernel), and that its left kernel vector w and right
kernel vector k satisfy w.k != 0.  Then:

- for every component before S in the order, (*) has zero right-hand side (induction)
  and a nonsingular matrix, so v_D = 0; hence v_S lies in ker B_S = span(k);
- for every component after S, B_C is nonsingular, so v_C is unique given v_S;
- so the eigenspace of 1/2 is one-dimensional, and since the characteristic polynomial
  of M is the product of det(lambda I - M_CC), 1/2 is a root of exactly one factor, where
  it is simple (w.k != 0 excludes a Jordan chain): 1/2 is an algebraically simple
  eigenvalue of M-hat_1.

With v_S = k the substitution gives one eigenvector; it is divided by its entry v_37
(which must be nonzero, exactly).  Finally M v = v/2 and v_37 = 1 are checked again,
entry by entry, in exact arithmetic.  The result is therefore the unique eigenvector of
M-hat_1 for 1/2 with v_37 = 1.

The points of rings 5 and 6 are used by no new point (their columns of M are zero), so
they are singleton components with B = -1/2, and (*) gives v_r = 2 M_{r,.} v there; the
computation needs no special case for them.  (For the schemes of the paper the 20 points
of rings 1-4 carry all nonzero columns; S is the paper's K1 = {(1,0), (2,0)} with
M_S = [[A_1, -1/16], [1, 0]] and A_1 = 5/8 (Condition 2.a), whose eigenvalues are 1/2
and 1/8.)  This replaces one big Gaussian elimination (whose pivots grow to hundreds of
digits per coefficient at field degree ~90) by eliminations of size <= 4.  Measured cost
(this machine, one core): median 5-7 ms per valence; worst Li-Ma-Bao N = 47 (degree 92)
~85 ms; 1.35 s for all 141 valences of the three schemes.

Grid and nets
-------------
V (7x6) has row i = grid y = i - 1 and column j = grid x = j (1-based, the matrix of
step 4); a grid point of sector k has the value omega^k times its sector-0 entry
(omega = exp(2 pi i / N)); the centre is 0; x = Re, y = Im.  The 12 patches of sector 0
are the faces [a, a+1] x [b, b+1], 0 <= a, b <= 3, max(a, b) >= 2, in the order
:data:`PATCHES`; the 6x6 control net of face (a, b) is net[m][n] = value at grid
(x, y) = (a - 2 + n, b - 2 + m), m = row = grid y (the "u direction" of Remark 5.3),
n = column = grid x, points outside sector 0 mapped by :func:`certify.topology.normalize`.
The 24 checks of a valence are :data:`CHECKS` = (patch, 'x') and (patch, 'y') for each patch.

>>> PATCHES[:3], len(CHECKS)
([(0, 2), (0, 3), (1, 2)], 24)
>>> net_layout(2, 2)[0][:2]      # grid (0, 0) is the centre, grid (1, 0) is v_1 of sector 0
[(0, 0), (0, 1)]
"""

from dataclasses import dataclass, field as dc_field
from fractions import Fraction
from functools import lru_cache

from flint import acb, acb_poly, arb, ctx, fmpq, fmpq_poly, fmpz_mat, fmpz_poly

from .blocks import dependency_pieces
from .conditions import Claim
from .topology import CENTRE, INDEX, POINTS, normalize

__all__ = ["Eigenvector", "subdominant_eigenvector", "characteristic_mesh",
           "net_layout", "net_keys", "net_values_exact", "point_balls", "PATCHES", "CHECKS", "V37",
           "exact_rref"]

V37 = INDEX[(6, 6)]          # 37: the normalising entry
N_POINTS = len(POINTS)      # 42
PATCHES = [(a, b) for a in range(4) for b in range(4) if max(a, b) >= 2]
CHECKS = [(patch, coord) for patch in PATCHES for coord in ("x", "y")]
EXACT = "exact arithmetic in Q(zeta_M)"


# ------------------------------------------------------------------ exact linear algebra

FAST_INVERSE_DEGREE = 16


def fast_inverse(x):
    """1 / x in Q(zeta_M), exactly; faster than the xgcd of :meth:`CyclotomicNumber.inverse` for
    large elements of fields of high degree.

    With x = Z / den (Z an integer polynomial), 1/x = den * s(zeta) where s solves the integer
    linear system (multiplication by Z modulo Phi_M) s = e_0 (flint's exact fmpz_mat.solve).
    The result is then checked exactly: x * (1/x) == 1, so its correctness does not rest on
    the method.  Small fields or rational x use the plain inverse.
    """
    F = x.field
    if F.degree < FAST_INVERSE_DEGREE or x.is_rational():
        return x.inverse()
    if x.is_zero():
        raise ZeroDivisionError("division by zero in Q(zeta_M)")
    d = F.degree
    phi = F.modulus.numer()          # Phi_M is monic with integer coefficients
    shift = fmpz_poly([0, 1])
    cur = x.poly.numer()
    cols = []
    for _ in range(d):
        c = cur.coeffs()
        cols.append(c + [0] * (d - len(c)))
        cur = (cur * shift) % phi
    A = fmpz_mat(d, d, [cols[k][i] for i in range(d) for k in range(d)])
    sol = A.solve(fmpz_mat(d, 1, [1] + [0] * (d - 1)))
    inv = type(x)(F, fmpq_poly([sol[i, 0] for i in range(d)]) * x.poly.denom())
    if x * inv != F.one:
        raise ArithmeticError("internal error: fast inverse failed its exact check")
    return inv


def exact_rref(matrix, F):
    """Reduced row echelon form of a small dense matrix over the field F, exactly.

    ``matrix`` is a list of rows of field elements (not modified).  Returns (R, pivots):
    R in reduced row echelon form and the list of pivot columns (one per nonzero row of R,
    in order).  A pivot is chosen only when its exact zero test says it is nonzero;
    rational pivots are preferred (cheap inverses).  The rank is len(pivots), exactly.
    """
    R = [list(row) for row in matrix]
    rows = len(R)
    cols = len(R[0]) if R else 0
    pivots, r = [], 0
    for c in range(cols):
        candidates = [i for i in range(r, rows) if not R[i][c].is_zero()]
        if not candidates:
            continue
        p = min(candidates, key=lambda i: (not R[i][c].is_rational(), R[i][c].poly.degree()))
        R[r], R[p] = R[p], R[r]
        inv = fast_inverse(R[r][c])
        R[r] = [e * inv if not e.is_zero() else e for e in R[r]]
        for i in range(rows):
            if i != r and not R[i][c].is_zero():
                f = R[i][c]
                R[i] = [e - f * q if not q.is_zero() else e for e, q in zip(R[i], R[r])]
        pivots.append(c)
        r += 1
        if r == rows:
            break
    return R, pivots


def _kernel_vector(R, pivots, n, F):
    """The kernel vector of a rank n-1 matrix in RREF: free variable = 1."""
    free = [c for c in range(n) if c not in pivots]
    assert len(free) == 1
    f = free[0]
    k = [F.zero] * n
    k[f] = F.one
    for row, c in zip(R, pivots):
        k[c] = -row[f]
    return k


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
    """The eigenvector of M-hat_1 for 1/2 with v_37 = 1, proven unique (see the module docstring).

    block1 is :func:`certify.blocks.fourier_block` (weights, 1).  Returns an
    :class:`Eigenvector`; its claim is True when every step succeeded and the final exact
    checks M v = v/2 and v_37 = 1 hold, False (with the reason) otherwise.
    """
    if block1.nu != 1:
        raise ValueError("the subdominant eigenvector lives in the block nu = 1")
    F, rows = block1.field, block1.rows
    half = F(Fraction(1, 2))
    comps = dependency_pieces(block1, range(1, N_POINTS + 1))  # the centre is 0 at nu = 1, (3.3)
    nz = {i: [j for j in range(1, N_POINTS + 1) if not rows[i][j].is_zero()] for i in range(1, N_POINTS + 1)}
    v = [None] * (N_POINTS + 1)
    v[0] = F.zero
    source = None
    for comp in comps:
        n = len(comp)
        B = [[rows[i][j] - half if i == j else rows[i][j] for j in comp] for i in comp]
        rhs = []
        for i in comp:
            s = F.zero
            for j in nz[i]:
                if j not in comp:
                    assert v[j] is not None, "components out of dependency order"
                    if not v[j].is_zero():
                        s = s - rows[i][j] * v[j]
            rhs.append(s)
        # one reduction of [B | rhs]: its first n columns are the reduced form of B
        Ra, pa = exact_rref([row + [b] for row, b in zip(B, rhs)], F)
        piv = [c for c in pa if c < n]
        if len(piv) == n:                      # B nonsingular: the unique solution
            for t, i in enumerate(comp):
                v[i] = Ra[t][n]
            continue
        R = [row[:n] for row in Ra]
        labels = [POINTS[i - 1] for i in comp]
        if source is not None:
            return _fail(block1, f"1/2 is an eigenvalue of two diagonal blocks ({source} and {labels}); "
                                 "its eigenspace is not handled", comps, source)
        if len(piv) != n - 1:
            return _fail(block1, f"1/2 has geometric multiplicity {n - len(piv)} in the block of {labels}",
                         comps, labels)
        if any(not b.is_zero() for b in rhs):
            return _fail(block1, f"internal error: nonzero right-hand side at the singular block {labels}",
                         comps, labels)
        k = _kernel_vector(R, piv, n, F)
        Bt = [[B[i][j] for i in range(n)] for j in range(n)]
        Rt, pt = exact_rref(Bt, F)
        w = _kernel_vector(Rt, pt, n, F)
        wk = sum((a * b for a, b in zip(w, k)), F.zero)
        if wk.is_zero():
            return _fail(block1, f"1/2 is a defective eigenvalue of the block of {labels} (w.k = 0)",
                         comps, labels)
        for t, i in enumerate(comp):
            v[i] = k[t]
        source = labels
    if source is None:
        return _fail(block1, "1/2 is not an eigenvalue of M-hat_1", comps)
    if v[V37].is_zero():
        return _fail(block1, "the eigenvector vanishes at v_37; it cannot be normalised", comps, source)
    scale = fast_inverse(v[V37])
    values = tuple(x * scale for x in v[1:])
    # final exact checks: M v = v/2 entry by entry, and v_37 = 1
    bad = []
    for i in range(1, N_POINTS + 1):
        s = F.zero
        for j in nz[i]:
            if not values[j - 1].is_zero():
                s = s + rows[i][j] * values[j - 1]
        if s != values[i - 1] * half:
            bad.append(f"row {i}")
    if values[V37 - 1] != F.one:
        bad.append("v_37 != 1")
    if bad:
        return _fail(block1, "internal error: exact check M v = v/2 failed at " + ", ".join(bad), comps, source)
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


@lru_cache(maxsize=None)
def _layout(a, b):
    out = []
    for m in range(6):
        row = []
        for n in range(6):
            k, p = normalize(a - 2 + n, b - 2 + m)
            row.append((0, 0) if p == CENTRE else (k, INDEX[p]))
        out.append(tuple(row))
    return tuple(out)


def net_layout(a, b):
    """net[m][n] = (k, idx): the net point (m, n) of face (a, b) is entry idx of sector k.

    Grid (x, y) = (a - 2 + n, b - 2 + m) mapped by :func:`certify.topology.normalize`;
    k is a sector offset (not reduced mod N); idx is the 43-vector index (0 = centre, then k = 0).
    """
    return [list(row) for row in _layout(a, b)]


@lru_cache(maxsize=None)
def net_keys():
    """All (k, idx) pairs used by the 12 nets, sorted (sector offsets -1..2)."""
    return tuple(sorted({key for (a, b) in PATCHES for row in _layout(a, b) for key in row}))


def net_values_exact(eig, a, b):
    """The exact complex values of the net of face (a, b): omega^k v_idx in Q(zeta_M)."""
    F, N = eig.field, eig.N
    return [[F.zeta(F.M // N * k) * eig.value(idx) for (k, idx) in row] for row in _layout(a, b)]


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
