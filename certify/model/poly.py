"""Exact polynomials over Q(zeta_M): lists of CyclotomicNumber, lowest degree first, [] is zero.

Every operation is exact (field arithmetic of :mod:`certify.model.field`); nothing is rounded.

Speed: sums of products (:func:`dot`, and through it :func:`poly_mul`, :func:`poly_eval`) are
formed on the elements' rational polynomials in zeta without reducing each product, and reduced
modulo Phi_M once (:func:`reduce_mod_phi`, an exact remainder computed through two identities of
cyclotomic polynomials); the result is the same canonical element as the field's own arithmetic.

>>> from certify.model.field import field
>>> F = field(3)
>>> x = [F.zero, F.one]                         # the polynomial x
>>> p = poly_mul([F(-1), F.one], [F(1), F.one])  # x^2 - 1
>>> [c.to_fraction() for c in p], poly_eval(p, F(3)).to_fraction()
([Fraction(-1, 1), Fraction(0, 1), Fraction(1, 1)], Fraction(8, 1))
>>> [c.to_fraction() for c in poly_gcd(p, [F(-1), F.one])]
[Fraction(-1, 1), Fraction(1, 1)]
"""

from functools import lru_cache

from flint import fmpq, fmpq_poly

__all__ = ["poly_deg", "poly_add", "poly_sub", "poly_mul", "poly_monic", "poly_divmod", "poly_div_exact",
           "poly_gcd", "poly_deriv", "poly_eval", "poly_conj", "trim", "reduce_mod_phi", "element", "dot"]


# ------------------------------------------------------------------ reduction modulo Phi_M

@lru_cache(maxsize=None)
def _folding(M):
    """(t, S) for the smallest prime q of M, t = M / q and S = sum_{j=0}^{q-2} x^(j t)."""
    q = next(q for q in range(2, M + 1) if M % q == 0)
    t = M // q
    return t, fmpq_poly([1 if k % t == 0 else 0 for k in range((q - 2) * t + 1)])


def reduce_mod_phi(F, raw):
    """The remainder of the rational polynomial ``raw`` modulo Phi_M (an fmpq_poly), exactly.

    Two congruences modulo Phi_M shorten ``raw`` before flint's exact remainder: x^M = 1
    (Phi_M divides x^M - 1), so the coefficients of x^(M + k) move to x^k; and, for the smallest
    prime q of M and t = M / q, Phi_M divides 1 + x^t + ... + x^((q-1) t) = (x^M - 1) / (x^t - 1)
    (the cyclotomic factors Phi_e, e | M, of x^M - 1 whose e does not divide t, among them
    e = M), so x^((q-1) t + r) = -(sum_{j<q-1} x^(j t)) x^r.  Each step keeps the class of
    ``raw`` modulo Phi_M, and the remainder is unique: the result is the element's canonical
    (reduced) form.  The steps are cheap (shifts and sums), so the final division works on a
    polynomial of degree < M - t instead of a product of twice the field's degree.
    """
    if raw.degree() < F.degree:
        return raw
    M = F.M
    if M > 2:
        while raw.degree() >= M:
            raw = raw.truncate(M) + raw.right_shift(M)
        t, S = _folding(M)
        if raw.degree() >= M - t:
            raw = raw.truncate(M - t) - raw.right_shift(M - t) * S
        if raw.degree() < F.degree:
            return raw
    return raw % F.modulus


def element(F, raw):
    """The element of F whose polynomial in zeta_M is ``raw`` (an fmpq_poly), reduced."""
    return type(F.zero)(F, reduce_mod_phi(F, raw))


def dot(F, pairs):
    """sum a * b over the pairs (a, b) of elements of F, exactly, with one reduction at the end."""
    raw = fmpq_poly()
    for a, b in pairs:
        raw += a.poly * b.poly
    return element(F, raw)


# ------------------------------------------------------------------ polynomials over Q(zeta_M)

def trim(p):
    p = list(p)
    while p and p[-1].is_zero():
        p.pop()
    return p


def poly_deg(p):
    return len(p) - 1


def poly_add(a, b):
    if len(a) < len(b):
        a, b = b, a
    return trim([x + y for x, y in zip(a, b)] + list(a[len(b):]))


def poly_sub(a, b):
    return poly_add(a, [-y for y in b])


def poly_mul(a, b):
    """The product, each coefficient a sum of products reduced once (:func:`dot`)."""
    if not a or not b:
        return []
    F = a[0].field
    a_nz = [(i, x) for i, x in enumerate(a) if not x.is_zero()]
    b_nz = [(j, y) for j, y in enumerate(b) if not y.is_zero()]
    raw = [fmpq_poly() for _ in range(len(a) + len(b) - 1)]
    for i, x in a_nz:
        px = x.poly
        for j, y in b_nz:
            raw[i + j] += px * y.poly
    return trim([element(F, r) for r in raw])


def poly_monic(p):
    p = trim(p)
    if not p:
        return p
    inv = p[-1].inverse()
    return [x * inv for x in p[:-1]] + [p[0].field.one]


def poly_divmod(a, b):
    """Exact division with remainder: a = q b + r, deg r < deg b (b nonzero)."""
    a, b = trim(a), trim(b)
    if not b:
        raise ZeroDivisionError("polynomial division by zero")
    F = b[0].field
    monic = b[-1] == F.one
    inv = None if monic else b[-1].inverse()
    r = list(a)
    q = [F.zero] * max(len(a) - len(b) + 1, 0)
    b_nz = [(i, y) for i, y in enumerate(b) if not y.is_zero()]
    while len(r) >= len(b) and r:
        shift = len(r) - len(b)
        c = r[-1] if monic else r[-1] * inv
        q[shift] = c
        for i, y in b_nz:
            r[shift + i] = r[shift + i] - c * y
        r = trim(r[:-1]) if r[-1].is_zero() else trim(r)
    return trim(q), r


def poly_div_exact(a, b):
    q, r = poly_divmod(a, b)
    if r:
        raise ArithmeticError("internal error: inexact polynomial division")
    return q


def poly_gcd(a, b):
    """Monic gcd (Euclid; every remainder is made monic); gcd(0, 0) = 0."""
    a, b = poly_monic(a), poly_monic(b)
    while b:
        a, b = b, poly_monic(poly_divmod(a, b)[1])
    return a


def poly_deriv(p):
    return trim([c * k for k, c in enumerate(p)][1:])


def poly_eval(p, x):
    """p(x) by Horner, exactly (x a field element or a rational); a rational x multiplies the
    coefficients' polynomials in zeta by a rational number, which needs no reduction."""
    if not p:
        return 0
    F = p[0].field
    q = _rational(x)
    if q is None:
        acc = p[-1]
        for c in reversed(p[:-1]):
            acc = acc * x + c
        return acc
    acc = p[-1].poly
    for c in reversed(p[:-1]):
        acc = acc * q + c.poly
    return type(F.zero)(F, acc)


def _rational(x):
    """x as an fmpq if it is rational (an int, a Fraction, an fmpq or a rational element), else None."""
    if hasattr(x, "poly"):
        if x.poly.degree() > 0:
            return None
        return x.poly[0] if x.poly.degree() == 0 else fmpq(0)
    return fmpq(x.numerator, x.denominator) if hasattr(x, "denominator") else None


def poly_conj(p):
    return [c.conj() for c in p]
