"""Interval arithmetic independent of python-flint, for the checker.

Endpoints are exact Fractions; + - * on them are exact, so the only enclosure
error comes from cos and sin of 2 pi k / M, which mpmath's interval context ``iv``
encloses rigorously and which are then converted to exact Fractions.

:class:`Box` is a rectangular complex interval [a, b] + i [c, d].

>>> from certify.model.field import field
>>> lo, hi = real_interval(field(12).sqrt_rational(3))
>>> lo * lo < 3 < hi * hi and 0 < hi - lo < Fraction(1, 10**15)
True
"""

from contextlib import contextmanager
from fractions import Fraction
from functools import lru_cache
from math import isqrt

from mpmath import iv
from mpmath.libmp import mpf_neg, mpi_cos_sin

__all__ = ["Box", "zeta_box", "zeta_grid", "enclose", "enclose_ints", "enclose_grid", "real_interval", "sign", "sqrt_upper",
           "PRECISIONS"]

PRECISIONS = (64, 128, 256, 512, 1024, 2048)


@contextmanager
def _iv_precision(prec):
    """mpmath's iv context has no workprec; set its precision for one block and restore it."""
    old = iv.prec
    iv.prec = prec
    try:
        yield
    finally:
        iv.prec = old


def _raw_check(raw):
    """The raw binary number (sign, mantissa, exponent, bitcount) of a finite mpmath endpoint."""
    sign, man, exp, bc = raw
    if man == 0 and (exp, bc) != (0, 0):
        raise ArithmeticError("interval endpoint is infinite or NaN")
    return -man if sign else man, exp


def _fraction(raw):
    """An mpmath raw binary number (sign, mantissa, exponent, bitcount) as an exact Fraction."""
    n, exp = _raw_check(raw)
    return Fraction(n << exp) if exp >= 0 else Fraction(n, 1 << -exp)


def _floor_grid(raw, prec):
    """floor(v 2^prec) of the raw binary number v, exactly (>> is floor division by a power of 2)."""
    n, exp = _raw_check(raw)
    return n << (exp + prec) if exp + prec >= 0 else n >> -(exp + prec)


def _iv_bounds(value):
    """Exact endpoints of an mpmath interval (read from its raw endpoints: no rounding)."""
    lo, hi = value._mpi_
    return _fraction(lo), _fraction(hi)


class Box:
    """Rectangular complex interval with exact Fraction endpoints."""

    __slots__ = ("re", "im")

    def __init__(self, re, im=(Fraction(0), Fraction(0))):
        self.re, self.im = re, im

    @staticmethod
    def point(re, im=Fraction(0)):
        return Box((Fraction(re), Fraction(re)), (Fraction(im), Fraction(im)))

    def __add__(self, o):
        return Box((self.re[0] + o.re[0], self.re[1] + o.re[1]), (self.im[0] + o.im[0], self.im[1] + o.im[1]))

    def __sub__(self, o):
        return Box((self.re[0] - o.re[1], self.re[1] - o.re[0]), (self.im[0] - o.im[1], self.im[1] - o.im[0]))

    def __mul__(self, o):
        def mul(x, y):
            p = [x[0] * y[0], x[0] * y[1], x[1] * y[0], x[1] * y[1]]
            return min(p), max(p)
        rr, ii, ri, ir = mul(self.re, o.re), mul(self.im, o.im), mul(self.re, o.im), mul(self.im, o.re)
        return Box((rr[0] - ii[1], rr[1] - ii[0]), (ri[0] + ir[0], ri[1] + ir[1]))

    def scale(self, q):
        q = Fraction(q)
        re = sorted((self.re[0] * q, self.re[1] * q))
        im = sorted((self.im[0] * q, self.im[1] * q))
        return Box(tuple(re), tuple(im))

    def abs_upper(self):
        """An upper bound of |z| over the box (exact rational, rounded up)."""
        x = max(abs(self.re[0]), abs(self.re[1]))
        y = max(abs(self.im[0]), abs(self.im[1]))
        return sqrt_upper(x * x + y * y)

    def abs_lower(self):
        """A lower bound of |z| over the box (0 if the box meets an axis crossing)."""
        def dist(lo, hi):
            return Fraction(0) if lo <= 0 <= hi else min(abs(lo), abs(hi))
        x, y = dist(*self.re), dist(*self.im)
        return sqrt_lower(x * x + y * y)


def sqrt_upper(q, bits=64):
    """A rational upper bound of sqrt(q) for a rational q >= 0, within about 2^-bits relative."""
    q = Fraction(q)
    if q == 0:
        return q
    scale = 4 ** bits
    n = q.numerator * scale
    d = q.denominator
    r = isqrt(n // d) + 1  # r^2 > n/d
    return Fraction(r, 2 ** bits)


def sqrt_lower(q, bits=64):
    """A rational lower bound of sqrt(q) for a rational q >= 0."""
    q = Fraction(q)
    if q == 0:
        return q
    r = isqrt(q.numerator * 4 ** bits // q.denominator)  # r^2 <= q 4^bits
    return Fraction(r, 2 ** bits)


@lru_cache(maxsize=1 << 14)
def _zeta_raw(k, M, prec):
    """The raw endpoints (cos_lo, cos_hi, sin_lo, sin_hi) of mpmath's interval cos and sin of
    2 pi k / M at prec bits: ``mpi_cos_sin`` is what ``iv.cos`` and ``iv.sin`` evaluate (each keeps
    one of its two results), called once for both."""
    with _iv_precision(prec):
        angle = 2 * iv.pi * k / M
        (cl, ch), (sl, sh) = mpi_cos_sin(angle._mpi_, iv.prec)
    return cl, ch, sl, sh


@lru_cache(maxsize=1 << 14)
def zeta_box(k, M, prec):
    """A Box containing exp(2 pi i k / M), from mpmath interval cos and sin at prec bits."""
    cl, ch, sl, sh = _zeta_raw(k, M, prec)
    return Box((_fraction(cl), _fraction(ch)), (_fraction(sl), _fraction(sh)))


@lru_cache(maxsize=1 << 14)
def _zeta_grid(k, M, prec):
    """Integers (re_lo, re_hi, im_lo, im_hi) in units 2^-prec around exp(2 pi i k / M) (outward): the
    floors and ceilings of :func:`zeta_box` times 2^prec, read from the raw endpoints."""
    cl, ch, sl, sh = _zeta_raw(k, M, prec)
    return (_floor_grid(cl, prec), -_floor_grid(mpf_neg(ch), prec),
            _floor_grid(sl, prec), -_floor_grid(mpf_neg(sh), prec))


zeta_grid = _zeta_grid


def enclose_ints(x, prec):
    """Integers (re_lo, re_hi, im_lo, im_hi, D) with x in [re_lo, re_hi] 2^-prec / D + i [im_lo, im_hi] 2^-prec / D:
    x = sum_k n_k zeta_M^k / D with integers n_k, D > 0, each zeta_M^k enclosed on the grid 2^-prec
    (outward, :func:`zeta_grid`), the sum formed exactly in integers."""
    nums, D = x.integer_coefficients()
    M = x.field.M
    re_lo = re_hi = im_lo = im_hi = 0
    for k, n in enumerate(nums):
        if n == 0:
            continue
        a, b, c, d = _zeta_grid(k, M, prec)
        if n > 0:
            re_lo, re_hi, im_lo, im_hi = re_lo + n * a, re_hi + n * b, im_lo + n * c, im_hi + n * d
        else:
            re_lo, re_hi, im_lo, im_hi = re_lo + n * b, re_hi + n * a, im_lo + n * d, im_hi + n * c
    return re_lo, re_hi, im_lo, im_hi, D


def enclose(x, prec=128):
    """A Box containing the exact complex value of a cyclotomic number x (:func:`enclose_ints`)."""
    re_lo, re_hi, im_lo, im_hi, D = enclose_ints(x, prec)
    scale = D << prec
    return Box((Fraction(re_lo, scale), Fraction(re_hi, scale)), (Fraction(im_lo, scale), Fraction(im_hi, scale)))


def enclose_grid(x, P):
    """Integers (re_lo, re_hi, im_lo, im_hi) with x in [re_lo, re_hi] 2^-P + i [im_lo, im_hi] 2^-P:
    :func:`enclose` at P + 8 bits, rounded outward to the grid 2^-P (floor and ceiling of n / (D 2^8),
    in integers)."""
    re_lo, re_hi, im_lo, im_hi, D = enclose_ints(x, P + 8)
    s = D << 8
    return re_lo // s, -(-re_hi // s), im_lo // s, -(-im_hi // s)


def real_interval(x):
    """(lo, hi) enclosing the real number x; precision raised until the interval excludes 0.

    Returns the last interval if the cap is reached (the caller decides what that means).
    """
    for prec in PRECISIONS:
        box = enclose(x, prec)
        lo, hi = box.re
        if lo > 0 or hi < 0:
            break
    return lo, hi


def sign(x):
    """The sign of a real cyclotomic number x: 0 if x is exactly zero, else 1 or -1 as the enclosure of
    :func:`real_interval` decides it (an end exactly 0 of the enclosure of a nonzero x also decides it:
    x lies on the other side), or None if the precision cap leaves 0 strictly inside."""
    if x.is_zero():
        return 0
    lo, hi = real_interval(x)
    return 1 if lo >= 0 else -1 if hi <= 0 else None
