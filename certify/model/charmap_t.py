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

For a box, M(t, u) = B0 + t Dt + u Du (two directions, :func:`box_half_eigenvector`), P(t, u) has total
degree <= 2: the quadratic P along each axis, the coefficient of t u from one more exact eigenvector, and
then the identity checked monomial by monomial, B0 P_m + Dt P_(m - (1, 0)) + Du P_(m - (0, 1)) = P_m / 2
for every monomial m of degree <= 3 (:func:`_check_identity`, the same check for one direction).
"""

from fractions import Fraction

from .blocks import Block
from .linalg import exact_rref, half_eigenvector
from .poly import dot
from .nets import V37
from .topology import INDEX

__all__ = ["affine_half_eigenvector", "block_at", "box_half_eigenvector", "box_nets", "SAMPLES", "DEGREE", "tau_nets"]

DEGREE = 4        # the degree in t of omega^k P_idx(t) conj(P_37(t))

SAMPLES = (Fraction(0), Fraction(1, 16), Fraction(-1, 16), Fraction(1, 32))   # where w(t) is computed
CROSS_SAMPLE = (Fraction(1, 16), Fraction(1, 16))       # where w(t, u) gives the coefficient of t u


def block_at(b0, b1, t):
    """The block B0 + t (B1 - B0), exactly."""
    return _combination(b0, [b1], [t])


def _combination(b0, b1s, point):
    """The block B0 + sum_v point_v (B1_v - B0), exactly."""
    F = b0.field
    X = [F(Fraction(x)) for x in point]
    rows = [tuple(x + sum((T * (b1.rows[i][j] - x) for T, b1 in zip(X, b1s)), F.zero) for j, x in enumerate(r0))
            for i, r0 in enumerate(b0.rows)]
    return Block(b0.N, b0.nu, F, tuple(rows))


def _normalised(block):
    """w: the eigenvector of 1/2 of the block with w_s = 1 (43 entries, the centre 0), or None."""
    v, k = half_eigenvector(block).values, INDEX[(1, 0)] - 1      # (v has no centre entry)
    if v is None or v[k].is_zero():
        return None
    inv = block.field.one / v[k]
    return [block.field.zero] + [x * inv for x in v]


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
    ws = [_normalised(block_at(b0, b1, t)) for t in SAMPLES]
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
    _check_identity(b0, [b1], {(0,): P0, (1,): P1, (2,): P2})
    return P0, P1, P2


def box_half_eigenvector(b0, bt, bu):
    """{(i, j): P_ij}, each 43 exact entries, the coefficients of t^i u^j (i + j <= 2) of P(t, u) with
    (B0 + t Dt + u Du) P(t, u) = P(t, u) / 2 identically (Dt = bt - B0, Du = bu - B0) and P_s(t, u) =
    1 + delta_t t + delta_u u; ValueError with the reason if there is no such P (module docstring)."""
    F = b0.field
    (P0, P1, P2), (_, Q1, Q2) = affine_half_eigenvector(b0, bt), affine_half_eigenvector(b0, bu)   # P0 both times
    s, (a, b) = INDEX[(1, 0)], CROSS_SAMPLE
    w = _normalised(_combination(b0, [bt, bu], (a, b)))
    if w is None:
        raise ValueError(f"no simple eigenvalue 1/2 with w_s != 0 at (t, u) = ({a}, {b})")
    d = F.one + P1[s] * F(a) + Q1[s] * F(b)                       # P_s(a, b)
    A, B = F(a), F(b)
    X = [(x * d - (p0 + A * p1 + A * A * p2 + B * q1 + B * B * q2)) / (A * B)
         for x, p0, p1, p2, q1, q2 in zip(w, P0, P1, P2, Q1, Q2)]
    P = {(0, 0): P0, (1, 0): P1, (2, 0): P2, (0, 1): Q1, (0, 2): Q2, (1, 1): X}
    _check_identity(b0, [bt, bu], P)
    return P


def _apply(block, vec):
    F = block.field
    return [dot(F, ((e, x) for e, x in zip(row, vec) if not e.is_zero() and not x.is_zero())) for row in block.rows]


def _check_identity(b0, b1s, P):
    """(B0 + sum_v x_v D_v) P(x) = P(x) / 2 monomial by monomial (D_v = b1s[v] - B0; P = {exponents: vector}):
    B0 P_m + sum_v D_v P_(m - e_v) = P_m / 2 for every monomial m of P and of x_v P, exactly; ValueError if
    one fails."""
    F = b0.field
    half = F(Fraction(1, 2))
    Ds = [Block(b0.N, b0.nu, F, tuple(tuple(y - x for x, y in zip(r0, r1)) for r0, r1 in zip(b0.rows, b1.rows)))
          for b1 in b1s]
    unit = [tuple(int(v == w) for w in range(len(b1s))) for v in range(len(b1s))]
    zero = [F.zero] * 43
    shift = lambda m, e, sign: tuple(x + sign * y for x, y in zip(m, e))        # noqa: E731
    for m in sorted(set(P) | {shift(m, e, 1) for m in P for e in unit}):
        left = P.get(m, zero)
        lhs = _apply(b0, left)
        for D, e in zip(Ds, unit):
            lhs = [x + y for x, y in zip(lhs, _apply(D, P.get(shift(m, e, -1), zero)))]
        if lhs != [x * half for x in left]:
            raise ValueError(f"(B0 + t D) P(t) = P(t)/2 fails at the monomial of exponents {m}: the eigenvector is "
                             "not quadratic in t")


def _mul(p, q, F):
    """The product of two polynomials {exponents: element}."""
    out = {}
    for m, x in p.items():
        for n, y in q.items():
            k = tuple(a + b for a, b in zip(m, n))
            out[k] = out.get(k, F.zero) + x * y
    return out


def _substitute(p, origin, widths, F):
    """The polynomial {exponents: element} at x_v = origin_v + widths_v tau_v (rationals), as a polynomial in
    tau, exactly (binomial expansion of each power; zero coefficients skipped)."""
    from math import comb
    out = {}
    for m, c in p.items():
        if c.is_zero():
            continue
        terms = {(): c}
        for e, a, w in zip(m, origin, widths):
            terms = {k + (j,): x * F(comb(e, j) * a ** (e - j) * w ** j) for k, x in terms.items() for j in range(e + 1)}
        for k, x in terms.items():
            out[k] = out.get(k, F.zero) + x
    return out


def _mesh(P, N, origin, widths, scale_exp):
    """{(k, idx): {exponents: element}}: 2^-scale_exp omega^k P_idx(x) conj(P_37(x)) at x = origin + widths tau,
    for every net key of :func:`certify.model.nets.net_keys` (the centre 0: an empty polynomial).  The
    substitution is a ring homomorphism commuting with conjugation (origin, widths rational): each P_idx is
    substituted once and the products formed after."""
    from .nets import net_keys
    F = next(iter(P.values()))[0].field
    origin, widths = [Fraction(x) for x in origin], [Fraction(x) for x in widths]
    at = [_substitute({m: p[idx] for m, p in P.items()}, origin, widths, F) for idx in range(43)]
    conj37 = {m: c.conj() for m, c in at[V37].items()}
    scale = F(Fraction(2) ** -scale_exp)
    products, out = {}, {}
    for k, idx in net_keys():
        if idx == 0:
            out[(k, idx)] = {}
            continue
        if idx not in products:
            products[idx] = _mul(at[idx], conj37, F)
        rot = F.zeta(F.M // N * k) * scale
        out[(k, idx)] = {m: rot * c for m, c in products[idx].items()}
    return out


def tau_nets(P, N, a, w, scale_exp):
    """{(k, idx): [c_0, ..., c_DEGREE]}: for every net key of :func:`certify.model.nets.net_keys` (sector
    offset k, index idx; the centre 0), the exact coefficients in tau of
    2^-scale_exp omega^k P_idx(t) conj(P_37(t)) at t = a + w tau (a, w rationals, t real; omega = zeta_N).
    By the positive factor 2^-scale_exp |P_37(t)|^-2 these are the normalised characteristic mesh's points,
    whose x and y parts are the nets of Condition 5.a (invariant under a positive factor)."""
    F = P[0][0].field
    mesh = _mesh({(i,): p for i, p in enumerate(P)}, N, (a,), (w,), scale_exp)
    return {key: [poly.get((j,), F.zero) for j in range(DEGREE + 1)] for key, poly in mesh.items()}


def box_nets(P, N, box, scale_exp):
    """(monomials, {(k, idx): [c_m for m in monomials]}) for the box {"t": (t0, t1), "u": (u0, u1)} and P of
    :func:`box_half_eigenvector`: the exact coefficients of tau^i sigma^j in 2^-scale_exp omega^k P_idx(t, u)
    conj(P_37(t, u)) at t = t0 + (t1 - t0) tau, u = u0 + (u1 - u0) sigma; ``monomials`` are (0, 0) and the
    (i, j) with a nonzero coefficient at some key, in increasing order (a zero coefficient bounds nothing)."""
    F = P[(0, 0)][0].field
    (t0, t1), (u0, u1) = box["t"], box["u"]
    mesh = _mesh(P, N, (t0, u0), (t1 - t0, u1 - u0), scale_exp)
    monomials = [(0, 0)] + sorted({m for poly in mesh.values() for m, c in poly.items() if m != (0, 0) and not c.is_zero()})
    return monomials, {key: [poly.get(m, F.zero) for m in monomials] for key, poly in mesh.items()}
