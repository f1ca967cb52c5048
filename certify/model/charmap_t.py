"""The eigenvector of 1/2 along an affine family of blocks, exactly, as a polynomial in t (issue 11:
directions with a nu = +-1 part; README "When block 1 moves", docs/families.md).

For blocks M(t) = B0 + t D (D = B1 - B0, Fourier blocks nu = 1 of S and S + Delta) whose moving entries are
those of row 2 (the coupling B_1 and K3's C_1), the eigenvector of 1/2 normalised at the source piece
(w_s = 1, s the point (1, 0)) is w(t) = P(t) / d(t) with d affine and P of degree <= 2 (module docstring
of certify.model.linalg: the components after the source solve (M_CC - 1/2 I) v_C = -(couplings) v, and
only K3's block and one coupling move, each affinely).  :func:`affine_half_eigenvector` finds P from exact
eigenvectors at four values of t and then checks, exactly and coefficient by coefficient,

    (B0 + t D) (P0 + t P1 + t^2 P2) = (P0 + t P1 + t^2 P2) / 2,

i.e. B0 P0 = P0/2, B0 P1 + D P0 = P1/2, B0 P2 + D P1 = P2/2, D P2 = 0.  So, whatever the derivation, P(t) is
an eigenvector of M(t) for 1/2 at every t where it is not 0, and where 1/2 is simple it is the
eigenvector; the characteristic mesh is P(t) / P_37(t).
"""

from fractions import Fraction

from .blocks import Block
from .linalg import exact_rref, half_eigenvector
from .poly import dot
from .nets import V37
from .topology import INDEX

__all__ = ["affine_half_eigenvector", "block_at", "SAMPLES", "DEGREE", "tau_nets"]

DEGREE = 4        # the degree in t of omega^k P_idx(t) conj(P_37(t))

SAMPLES = (Fraction(0), Fraction(1, 16), Fraction(-1, 16), Fraction(1, 32))   # where w(t) is computed


def block_at(b0, b1, t):
    """The block B0 + t (B1 - B0), exactly."""
    F = b0.field
    T = F(Fraction(t))
    return Block(b0.N, b0.nu, F, tuple(tuple(x + T * (y - x) for x, y in zip(r0, r1)) for r0, r1 in zip(b0.rows, b1.rows)))


def _normalised(b0, b1, t):
    """w(t): the eigenvector of 1/2 of B0 + t D with w_s = 1 (43 entries, the centre 0), or None."""
    v = half_eigenvector(block_at(b0, b1, t)).values
    F = b0.field
    if v is None or v[INDEX[(1, 0)] - 1].is_zero():
        return None
    inv = F.one / v[INDEX[(1, 0)] - 1]
    return [F.zero] + [x * inv for x in v]


def _delta(ws, F):
    """delta of d(t) = 1 + delta t from a component i with w_i(t) (1 + delta t) quadratic at the four
    SAMPLES (a 4 x 4 linear system in p0, p1, p2, delta; the first component that determines it)."""
    for i in range(1, 43):
        rows = [[F.one, F(t), F(t * t), -ws[k][i] * F(t), ws[k][i]] for k, t in enumerate(SAMPLES)]
        R, piv = exact_rref(rows, F)
        if piv == [0, 1, 2, 3]:
            return R[3][4]
    return F.zero                                    # w is constant: d = 1


def affine_half_eigenvector(b0, b1):
    """(P0, P1, P2), each 43 exact entries (index 0 the centre), with (B0 + t D) P(t) = P(t) / 2 identically
    and P_s(t) = 1 + delta t; ValueError with the reason if there is no such quadratic P."""
    F = b0.field
    ws = [_normalised(b0, b1, t) for t in SAMPLES]
    if any(w is None for w in ws):
        raise ValueError("no simple eigenvalue 1/2 with w_s != 0 at a sample t")
    delta = _delta(ws, F)
    vals = [[x * (F.one + delta * F(t)) for x in w] for w, t in zip(ws, SAMPLES)]      # P at the samples
    _, t1, t2, _ = SAMPLES                                           # SAMPLES[0] = 0
    # Lagrange interpolation through the first three samples (t0 = 0): P(t) = P0 + P1 t + P2 t^2
    P0 = vals[0]
    a, b = F(t1), F(t2)
    q1 = [(y - x) / a for x, y in zip(P0, vals[1])]                 # (P(t1) - P0) / t1 = P1 + P2 t1
    q2 = [(y - x) / b for x, y in zip(P0, vals[2])]                 # = P1 + P2 t2
    P2 = [(u - v) / (a - b) for u, v in zip(q1, q2)]
    P1 = [u - p * a for u, p in zip(q1, P2)]
    _check_identity(b0, b1, (P0, P1, P2))
    return P0, P1, P2


def _apply(block, vec):
    F = block.field
    return [dot(F, ((e, x) for e, x in zip(row, vec) if not e.is_zero() and not x.is_zero())) for row in block.rows]


def _check_identity(b0, b1, P):
    """The four coefficient identities of (B0 + t D) P(t) = P(t) / 2, exactly; ValueError if one fails."""
    F = b0.field
    half = F(Fraction(1, 2))
    D = Block(b0.N, b0.nu, F, tuple(tuple(y - x for x, y in zip(r0, r1)) for r0, r1 in zip(b0.rows, b1.rows)))
    P0, P1, P2 = P
    zero = [F.zero] * len(P0)
    for k, (left, right) in enumerate(((P0, zero), (P1, P0), (P2, P1), (zero, P2))):
        lhs = [x + y for x, y in zip(_apply(b0, left), _apply(D, right))]
        if lhs != [x * half for x in left]:
            raise ValueError(f"(B0 + t D) P(t) = P(t)/2 fails at t^{k}: the eigenvector is not quadratic in t")


def _mul(p, q, F):
    out = [F.zero] * (len(p) + len(q) - 1)
    for i, x in enumerate(p):
        for j, y in enumerate(q):
            out[i + j] = out[i + j] + x * y
    return out


def _taylor(c, a, w, F):
    """The coefficients in tau of sum_k c_k (a + w tau)^k (a, w rationals), exactly."""
    from math import comb
    return [sum((c[k] * F(comb(k, j) * a ** (k - j) * w ** j) for k in range(j, len(c))), F.zero)
            for j in range(len(c))]


def tau_nets(P, N, a, w, scale_exp):
    """{(k, idx): [c_0, ..., c_DEGREE]}: for every net key of :func:`certify.model.nets.net_keys` (sector
    offset k, index idx; the centre 0), the exact coefficients in tau of
    2^-scale_exp omega^k P_idx(t) conj(P_37(t)) at t = a + w tau (a, w rationals, t real; omega = zeta_N).
    By the positive factor 2^-scale_exp |P_37(t)|^-2 these are the normalised characteristic mesh's points,
    whose x and y parts are the nets of Condition 5.a (invariant under a positive factor)."""
    from .nets import net_keys
    F = P[0][0].field
    conj37 = [p[V37].conj() for p in P]
    scale = F(Fraction(2) ** -scale_exp)
    out = {}
    for k, idx in net_keys():
        if idx == 0:
            out[(k, idx)] = [F.zero] * (DEGREE + 1)
            continue
        rot = F.zeta(F.M // N * k) * scale
        out[(k, idx)] = _taylor(_mul([rot * p[idx] for p in P], conj37, F), Fraction(a), Fraction(w), F)
    return out
