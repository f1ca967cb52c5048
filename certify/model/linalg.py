"""Exact linear algebra over Q(zeta_M): row reduction, inverses, and the eigenvector of M-hat_1
for the eigenvalue 1/2 (Section 5.3, steps 2-4).

Whoever uses a result re-checks it exactly (x * x^-1 = 1; M v = v/2, v_37 = 1), so the
correctness of a result does not rest on the method.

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

"""

from dataclasses import dataclass
from fractions import Fraction

from flint import fmpq_poly, fmpz_mat, fmpz_poly

from .blocks import dependency_pieces
from .nets import N_POINTS, V37
from .poly import dot, element
from .topology import POINTS

__all__ = ["fast_inverse", "exact_rref", "kernel_vector", "HalfEigenvector", "half_eigenvector"]

FAST_INVERSE_DEGREE = 16
SMALL_HEIGHT_BITS = 32       # the field's xgcd inverse is faster for elements of small coefficients


def fast_inverse(x):
    """1 / x in Q(zeta_M), exactly; faster than the xgcd of :meth:`CyclotomicNumber.inverse` for
    large elements of fields of high degree.

    With x = Z / den (Z an integer polynomial), 1/x = den * s(zeta) where s solves the integer
    linear system (multiplication by Z modulo Phi_M) s = e_0 (flint's exact fmpz_mat.solve).
    The result is then checked exactly: x * (1/x) == 1, so its correctness does not rest on
    the method.  Small fields, rational x and x of small coefficients (at most SMALL_HEIGHT_BITS
    bits) use the field's inverse (the extended gcd with Phi_M), faster there.
    """
    F = x.field
    if F.degree < FAST_INVERSE_DEGREE or x.is_rational() or x.poly.numer().height_bits() <= SMALL_HEIGHT_BITS:
        return x.inverse()
    if x.is_zero():
        raise ZeroDivisionError("division by zero in Q(zeta_M)")
    d = F.degree
    phi = F.modulus.numer()          # Phi_M is monic with integer coefficients
    shift = fmpz_poly([0, 1])
    cur = x.poly.numer()
    flat = []                        # row k: the coefficients of Z x^k mod Phi_M (column k of A)
    for _ in range(d):
        c = cur.coeffs()
        flat += c
        flat += [0] * (d - len(c))
        cur = (cur * shift) % phi
    A = fmpz_mat(d, d, flat).transpose()
    sol = A.solve(fmpz_mat(d, 1, [1] + [0] * (d - 1)))
    inv = type(x)(F, fmpq_poly([sol[i, 0] for i in range(d)]) * x.poly.denom())
    if element(F, x.poly * inv.poly) != F.one:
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
        inv = fast_inverse(R[r][c]).poly
        R[r] = [element(F, e.poly * inv) if not e.is_zero() else e for e in R[r]]
        for i in range(rows):
            if i != r and not R[i][c].is_zero():
                f = R[i][c].poly
                R[i] = [element(F, e.poly - f * q.poly) if not q.is_zero() else e for e, q in zip(R[i], R[r])]
        pivots.append(c)
        r += 1
        if r == rows:
            break
    return R, pivots


def kernel_vector(R, pivots, n, F):
    """The kernel vector of a rank n-1 matrix in RREF: free variable = 1."""
    free = [c for c in range(n) if c not in pivots]
    assert len(free) == 1
    f = free[0]
    k = [F.zero] * n
    k[f] = F.one
    for row, c in zip(R, pivots):
        k[c] = -row[f]
    return k


@dataclass
class HalfEigenvector:
    """The exact eigenvector of M-hat_1 for 1/2 (``values[i - 1]`` = v_i, i = 1..42, the order of
    POINTS), or None with the ``reason``; ``components``: the strongly connected pieces in
    dependency order; ``source``: the labels of the piece whose diagonal block is singular."""

    values: tuple
    reason: str
    components: list
    source: list


def _failed(reason, components=(), source=()):
    return HalfEigenvector(None, reason, list(components), list(source or ()))


def half_eigenvector(block1):
    """The eigenvector of M-hat_1 for 1/2 with v_37 = 1, proven unique (see the module docstring).

    block1 is :func:`certify.model.blocks.fourier_block` (weights, 1).  Returns a
    :class:`HalfEigenvector`: ``values`` when every step succeeded and the final exact checks
    M v = v/2 and v_37 = 1 hold, else ``values`` None and ``reason`` says why.
    """
    if block1.nu != 1:
        raise ValueError("the subdominant eigenvector lives in the block nu = 1")
    F, rows = block1.field, block1.rows
    half = F(Fraction(1, 2))
    comps = dependency_pieces(block1, range(1, N_POINTS + 1))  # the centre is 0 at nu = 1, (3.3)
    nz = {i: [j for j in block1.support[i] if j >= 1] for i in range(1, N_POINTS + 1)}
    v = [None] * (N_POINTS + 1)
    v[0] = F.zero
    source = None
    for comp in comps:
        n = len(comp)
        B = [[rows[i][j] - half if i == j else rows[i][j] for j in comp] for i in comp]
        rhs = []
        for i in comp:
            outside = [j for j in nz[i] if j not in comp]
            assert all(v[j] is not None for j in outside), "components out of dependency order"
            rhs.append(-dot(F, ((rows[i][j], v[j]) for j in outside if not v[j].is_zero())))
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
            return _failed(f"1/2 is an eigenvalue of two diagonal blocks ({source} and {labels}); "
                                 "its eigenspace is not handled", comps, source)
        if len(piv) != n - 1:
            return _failed(f"1/2 has geometric multiplicity {n - len(piv)} in the block of {labels}",
                         comps, labels)
        if any(not b.is_zero() for b in rhs):
            return _failed(f"internal error: nonzero right-hand side at the singular block {labels}",
                         comps, labels)
        k = kernel_vector(R, piv, n, F)
        Bt = [[B[i][j] for i in range(n)] for j in range(n)]
        Rt, pt = exact_rref(Bt, F)
        w = kernel_vector(Rt, pt, n, F)
        wk = dot(F, zip(w, k))
        if wk.is_zero():
            return _failed(f"1/2 is a defective eigenvalue of the block of {labels} (w.k = 0)",
                         comps, labels)
        for t, i in enumerate(comp):
            v[i] = k[t]
        source = labels
    if source is None:
        return _failed("1/2 is not an eigenvalue of M-hat_1", comps)
    if v[V37].is_zero():
        return _failed("the eigenvector vanishes at v_37; it cannot be normalised", comps, source)
    scale = fast_inverse(v[V37]).poly
    values = tuple(element(F, x.poly * scale) for x in v[1:])
    # final exact checks: M v = v/2 entry by entry, and v_37 = 1
    bad = []
    for i in range(1, N_POINTS + 1):
        s = dot(F, ((rows[i][j], values[j - 1]) for j in nz[i] if not values[j - 1].is_zero()))
        if s != values[i - 1] * half:
            bad.append(f"row {i}")
    if values[V37 - 1] != F.one:
        bad.append("v_37 != 1")
    if bad:
        return _failed("internal error: exact check M v = v/2 failed at " + ", ".join(bad), comps, source)
    return HalfEigenvector(values, "", comps, source)
