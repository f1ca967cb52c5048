"""The producer's JSON encodings of exact numbers and balls (the checker decodes them with its own
validating reader, :mod:`certify.check.decode`).

- a rational: ``"p/q"`` (or ``"p"``);
- an element of Q(zeta_M): ``{"M": M, "coeffs": ["p/q", ...], "approx": "..."}``, the
  coefficients c_0..c_{d-1} of sum c_k zeta_M^k in the form reduced mod Phi_M
  (``approx`` is a decimal for people, never read back);
- a real ball: ``{"mid": [m, e], "rad": [r, f], "decimal": "..."}`` meaning the set
  [m 2^e - r 2^f, m 2^e + r 2^f] (integers m, e, r, f; exact dyadic numbers);
- a complex ball: ``{"re": ball, "im": ball}``.

>>> from flint import arb
>>> from certify.check.decode import ball as decode_ball
>>> b = ball(arb("0.5 +/- 0.001"))
>>> lo, hi = decode_ball(b, "b"); lo < Fraction(1, 2) < hi
True
"""

from fractions import Fraction

__all__ = ["rational", "exact", "ball", "cball"]


def rational(q):
    q = Fraction(q)
    return str(q)


def exact(x):
    """Encode a CyclotomicNumber (or a rational) exactly."""
    if not hasattr(x, "field"):
        return rational(x)
    if x.is_rational():
        return rational(x.to_fraction())
    mid = x.to_acb(64).mid()
    approx = f"{mid.real.str(12, radius=False)} + {mid.imag.str(12, radius=False)}i"
    # str of an fmpq is the same text as str of the equal Fraction ("p/q" or "p"), only faster
    return {"M": x.field.M, "coeffs": [str(c) for c in x.poly.coeffs()], "approx": approx}


def _dyadic(value):
    m, e = value.man_exp()
    return [int(m), int(e)]


def ball(x, digits=12):
    """Encode an arb ball exactly as dyadic midpoint and radius."""
    return {"mid": _dyadic(x.mid()), "rad": _dyadic(x.rad()), "decimal": x.str(digits)}


def cball(z, digits=12):
    return {"re": ball(z.real, digits), "im": ball(z.imag, digits)}
