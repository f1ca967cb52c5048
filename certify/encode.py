"""JSON encodings of exact numbers and balls, shared by every certificate claim.

- a rational: ``"p/q"`` (or ``"p"``);
- an element of Q(zeta_M): ``{"M": M, "coeffs": ["p/q", ...], "approx": "..."}``, the
  coefficients c_0..c_{d-1} of sum c_k zeta_M^k in the form reduced mod Phi_M
  (``approx`` is a decimal for people, never read back);
- a real ball: ``{"mid": [m, e], "rad": [r, f], "decimal": "..."}`` meaning the set
  [m 2^e - r 2^f, m 2^e + r 2^f] (integers m, e, r, f; exact dyadic numbers);
- a complex ball: ``{"re": ball, "im": ball}``.

The decoders return Fractions, so a reader can replay a claim in exact arithmetic.

>>> from flint import arb
>>> b = ball(arb("0.5 +/- 0.001"))
>>> lo, hi = decode_ball(b); lo < Fraction(1, 2) < hi
True
"""

import hashlib
import json
from fractions import Fraction

__all__ = ["canonical_json", "content_hash", "text_hash", "rational", "exact", "ball", "cball", "decode_exact_coeffs",
           "decode_ball", "decode_cball"]


def canonical_json(obj):
    """Canonical JSON: sorted keys, no whitespace, ASCII (the form that is hashed)."""
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), ensure_ascii=True)


def text_hash(text):
    """SHA-256 (hex) of a text's ASCII/UTF-8 bytes."""
    return hashlib.sha256(text.encode()).hexdigest()


def content_hash(obj):
    """SHA-256 (hex) of the canonical JSON of obj."""
    return text_hash(canonical_json(obj))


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


def decode_exact_coeffs(obj):
    """(M, [Fraction]) of an encoded exact number; a rational has M = 1."""
    if isinstance(obj, str):
        return 1, [Fraction(obj)]
    return int(obj["M"]), [Fraction(c) for c in obj["coeffs"]]


def _undyadic(pair):
    m, e = int(pair[0]), int(pair[1])
    return Fraction(m) * (Fraction(2) ** e)


def decode_ball(obj):
    """(lower, upper) endpoints of an encoded real ball, as exact Fractions."""
    mid, rad = _undyadic(obj["mid"]), _undyadic(obj["rad"])
    return mid - rad, mid + rad


def decode_cball(obj):
    return decode_ball(obj["re"]), decode_ball(obj["im"])
