"""Validated decoding of recorded data: every number a certificate holds passes through here.

A recorded datum is never used before its type, domain and size are checked: a rational is a
string ``p`` or ``p/q`` of decimal digits with q > 0 and at most :data:`MAX_DIGITS` characters
(:func:`decimal` also reads ``d.ddd``); an integer is an int, never a bool or a float, within the
caller's bounds; a dyadic ``[m, e]`` has integers |m| < 2^:data:`MAX_MANTISSA_BITS` and
|e| <= :data:`MAX_EXPONENT`; a radius (the half-width of every ball, and a ball recorded as a
radius) is >= 0; an exact element names its field ``M`` (1 <= M <= :data:`MAX_FIELD`) and at most M
coefficients (at most the field's degree where the caller names the field); a mapping key that
stands for an index is written canonically ("0", "17") and is in range.  Each rejection raises
:class:`certify.check.errors.CheckFailure` naming ``what`` (the claim and the datum), never another
exception.

>>> rational("-3/4", "x")
Fraction(-3, 4)
>>> rational("1/0", "claim 1.a: value A_0")
Traceback (most recent call last):
...
certify.check.errors.CheckFailure: claim 1.a: value A_0: '1/0' has a zero denominator
>>> ball({"mid": [3, -1], "rad": [1, -4]}, "b")
(Fraction(23, 16), Fraction(25, 16))
>>> ball({"mid": [3, -1], "rad": [-7, -2]}, "disc 0 radius")
Traceback (most recent call last):
...
certify.check.errors.CheckFailure: disc 0 radius: negative radius -7 2^-2
>>> ball_parts({"mid": [-7, -2], "rad": [0, 0]}, "claim block_spectra: block 3: factor 0: disc 1 radius",
...            nonnegative=True)
Traceback (most recent call last):
...
certify.check.errors.CheckFailure: claim block_spectra: block 3: factor 0: disc 1 radius: negative radius -7 2^-2
>>> dyadic([1, 10**12], "e")
Traceback (most recent call last):
...
certify.check.errors.CheckFailure: e: 1000000000000 is outside -65536..65536
>>> dyadic([1 << 70000, 0], "m")       # (JSON cannot carry it: Python reads at most 4300 digits)
Traceback (most recent call last):
...
certify.check.errors.CheckFailure: m: a mantissa of 70001 bits exceeds the limit 65536
>>> integer(True, "multiplicity"), 0
Traceback (most recent call last):
...
certify.check.errors.CheckFailure: multiplicity: expected an integer, found bool
>>> decimal("0.0802498815266", "bound", nonnegative=True), decimal("3/4", "bound")
(Fraction(401249407633, 5000000000000), Fraction(3, 4))
>>> decimal("-0.5", "bound", nonnegative=True)
Traceback (most recent call last):
...
certify.check.errors.CheckFailure: bound: -0.5 is negative
>>> index_key("12", "by_piece key", 36), index_key("012", "by_piece key", 36)
Traceback (most recent call last):
...
certify.check.errors.CheckFailure: by_piece key: '012' is not an index written as 0, 1, 2, ...
>>> index_key("36", "by_piece key", 36)
Traceback (most recent call last):
...
certify.check.errors.CheckFailure: by_piece key: 36 is outside 0..35
>>> exact_coeffs({"M": 5, "coeffs": ["1", "0", "0", "0", "1"]}, "x", M=5, max_coeffs=4)
Traceback (most recent call last):
...
certify.check.errors.CheckFailure: x (coeffs): 5 entries exceed the limit 4
>>> exact_coeffs({"M": 7, "coeffs": ["1"]}, "x", M=5)
Traceback (most recent call last):
...
certify.check.errors.CheckFailure: x: an element of Q(zeta_7), not in the form reduced in Q(zeta_5)
>>> string("10x0", "tree", alphabet="01x"), string("1020", "tree", alphabet="01x")
Traceback (most recent call last):
...
certify.check.errors.CheckFailure: tree: the symbol '2' (position 2) is not one of '01x'
"""

import re
from fractions import Fraction

from ..model.expr import MAX_CONDUCTOR
from .errors import CheckFailure

__all__ = ["MAX_DIGITS", "MAX_MANTISSA_BITS", "MAX_EXPONENT", "MAX_FIELD", "MAX_LIST",
           "rational", "decimal", "integer", "integers", "index_key", "boolean", "string", "array", "mapping", "dyadic",
           "ball", "ball_parts", "cball", "exact_coeffs", "exact_ratios", "ratio"]

MAX_DIGITS = 20_000          # characters of one rational (the archive's largest is under 3,000)
MAX_MANTISSA_BITS = 1 << 16  # bits of a dyadic mantissa (balls are at most 8,192-bit here)
MAX_EXPONENT = 1 << 16       # |exponent| of a dyadic number
MAX_FIELD = MAX_CONDUCTOR      # the M of Q(zeta_M): no larger field is ever built (certify.model.expr)
MAX_LIST = 1 << 20           # entries of one recorded list
_RATIONAL = re.compile(r"-?[0-9]+(/[0-9]+)?")
_DECIMAL = re.compile(r"-?[0-9]+\.[0-9]+")
_SHORT = 4000                # digits that int(str) reads at once (Python's limit is 4300)


def _bad(what, message):
    raise CheckFailure(f"{what}: {message}")


def _show(n):
    """An integer for a message: its digits, or its size when it is long."""
    return str(n) if n.bit_length() <= 128 else f"an integer of {n.bit_length()} bits"


def _digits(text):
    """The integer of a string of decimal digits (optionally signed), of any length up to MAX_DIGITS:
    read in chunks, so Python's limit on int(str) (4300 digits) never applies."""
    sign, body = (-1, text[1:]) if text.startswith("-") else (1, text)
    value = 0
    for start in range(0, len(body), 4000):
        chunk = body[start:start + 4000]
        value = value * 10 ** len(chunk) + int(chunk)
    return sign * value


def rational(text, what):
    """The Fraction written as "p" or "p/q" (decimal digits, q > 0)."""
    n, d = ratio(text, what)
    return Fraction(n) if d == 1 else Fraction(n, d)


def ratio(text, what):
    """(p, q), integers with q > 0, of the rational written as "p" or "p/q" (as :func:`rational` reads
    it, not reduced; q = 1 for "p")."""
    if not isinstance(text, str):
        _bad(what, f"expected a rational 'p/q', found {type(text).__name__}")
    if len(text) > MAX_DIGITS:
        _bad(what, f"a rational of {len(text)} characters exceeds the limit {MAX_DIGITS}")
    if not _RATIONAL.fullmatch(text):
        _bad(what, f"{text[:40]!r} is not a rational 'p' or 'p/q'")
    num, _, den = text.partition("/")
    n = int(num) if len(num) <= _SHORT else _digits(num)
    if not den:
        return n, 1
    d = int(den) if len(den) <= _SHORT else _digits(den)
    if d == 0:
        _bad(what, f"{text[:40]!r} has a zero denominator")
    return n, d


def decimal(text, what, nonnegative=False):
    """The exact rational written as a decimal "d.ddd" (as the producer writes bounds) or as
    :func:`rational` reads it; >= 0 where ``nonnegative``."""
    if isinstance(text, str) and len(text) <= MAX_DIGITS and _DECIMAL.fullmatch(text):
        whole, _, frac = text.partition(".")
        value = Fraction(_digits(whole + frac), 10 ** len(frac))
    else:
        value = rational(text, what)
    if nonnegative and value < 0:
        _bad(what, f"{text[:40]} is negative")
    return value


def index_key(text, what, size):
    """The index k of a mapping key written "k" (JSON keys are strings), 0 <= k < size."""
    if not (isinstance(text, str) and text.isascii() and text.isdigit() and len(text) <= 9
            and (text[0] != "0" or text == "0")):
        _bad(what, f"{str(text)[:40]!r} is not an index written as 0, 1, 2, ...")
    k = int(text)
    if k >= size:
        _bad(what, f"{k} is outside 0..{size - 1}")
    return k


def integer(x, what, lo=None, hi=None):
    """An int (not a bool) with lo <= x <= hi where given."""
    if type(x) is not int:                       # JSON gives int, bool, float, str, list, dict, None
        _bad(what, f"expected an integer, found {type(x).__name__}")
    if (lo is not None and x < lo) or (hi is not None and x > hi):
        _bad(what, f"{_show(x)} is outside {lo if lo is not None else '-inf'}..{hi if hi is not None else 'inf'}")
    return x


def integers(x, what, lo=None, hi=None, length=None, max_len=MAX_LIST):
    """A list of ints within lo..hi (:func:`array`, :func:`integer`; ``what`` names an entry).

    >>> integers([0, 3], "indices", 0, 42), integers([0, 43], "piece 1 index", 0, 42)
    Traceback (most recent call last):
    ...
    certify.check.errors.CheckFailure: piece 1 index: 43 is outside 0..42
    """
    array(x, what, length=length, max_len=max_len)
    for v in x:
        if type(v) is not int or (lo is not None and v < lo) or (hi is not None and v > hi):
            integer(v, what, lo, hi)
    return x


def boolean(x, what):
    if not isinstance(x, bool):
        _bad(what, f"expected true or false, found {type(x).__name__}")
    return x


def string(x, what, allowed=None, max_len=MAX_LIST, alphabet=None):
    """A str, of at most max_len characters and, where given, one of ``allowed`` or made of the
    characters of ``alphabet``."""
    if not isinstance(x, str):
        _bad(what, f"expected a string, found {type(x).__name__}")
    if len(x) > max_len:
        _bad(what, f"a string of {len(x)} characters exceeds the limit {max_len}")
    if allowed is not None and x not in allowed:
        _bad(what, f"{x[:40]!r} is not one of {sorted(allowed)}")
    if alphabet is not None and x.strip(alphabet):
        k = next(k for k, ch in enumerate(x) if ch not in alphabet)
        _bad(what, f"the symbol {x[k]!r} (position {k}) is not one of {alphabet!r}")
    return x


def array(x, what, length=None, max_len=MAX_LIST):
    """A list, of exactly ``length`` entries where given, else at most max_len."""
    if not isinstance(x, list):
        _bad(what, f"expected a list, found {type(x).__name__}")
    if length is not None and len(x) != length:
        _bad(what, f"{len(x)} entries, {length} required")
    if len(x) > max_len:
        _bad(what, f"{len(x)} entries exceed the limit {max_len}")
    return x


def mapping(x, what, required=()):
    """A dict holding every key of ``required``."""
    if not isinstance(x, dict):
        _bad(what, f"expected an object, found {type(x).__name__}")
    for k in required:
        if k not in x:
            _bad(what, f"missing {k!r}")
    return x


def dyadic(pair, what, nonnegative=False):
    """The exact number m 2^e of a recorded [m, e] (bounded mantissa and exponent)."""
    array(pair, what, length=2)
    m = integer(pair[0], what)
    e = integer(pair[1], what, -MAX_EXPONENT, MAX_EXPONENT)
    if m.bit_length() > MAX_MANTISSA_BITS:
        _bad(what, f"a mantissa of {m.bit_length()} bits exceeds the limit {MAX_MANTISSA_BITS}")
    if nonnegative and m < 0:
        _bad(what, f"negative radius {_show(m)} 2^{e}")
    return Fraction(m << e) if e >= 0 else Fraction(m, 1 << -e)


def ball_parts(obj, what, nonnegative=False):
    """(mid, rad) of a recorded real ball {"mid": [m, e], "rad": [r, f]}: rad >= 0, and mid >= 0 too
    where ``nonnegative`` (a ball that records a radius)."""
    mapping(obj, what, ("mid", "rad"))
    return dyadic(obj["mid"], what, nonnegative=nonnegative), dyadic(obj["rad"], what, nonnegative=True)


def ball(obj, what):
    """(lower, upper) of a recorded real ball {"mid": [m, e], "rad": [r, f]} (r >= 0)."""
    mid, rad = ball_parts(obj, what)
    return mid - rad, mid + rad


def cball(obj, what):
    """((re_lo, re_hi), (im_lo, im_hi)) of a recorded complex ball {"re": ball, "im": ball}."""
    mapping(obj, what, ("re", "im"))
    return ball(obj["re"], f"{what} (re)"), ball(obj["im"], f"{what} (im)")


def exact_coeffs(obj, what, M=None, max_coeffs=None):
    """(M, [Fraction]) of a recorded exact number: "p/q" (M = 1) or {"M": M, "coeffs": [...]}.

    Where ``M`` is given the object form must name that field, with at most ``max_coeffs``
    coefficients (the field's degree: the form reduced mod Phi_M)."""
    m, pairs = exact_ratios(obj, what, M, max_coeffs)
    return m, [Fraction(n) if d == 1 else Fraction(n, d) for n, d in pairs]


def exact_ratios(obj, what, M=None, max_coeffs=None):
    """(M, [(p, q)]) of a recorded exact number, validated as :func:`exact_coeffs` (the coefficients
    as integer pairs, q > 0, from :func:`ratio`)."""
    if isinstance(obj, str):
        return 1, [ratio(obj, what)]
    mapping(obj, what, ("M", "coeffs"))
    m = integer(obj["M"], f"{what} (M)", 1, MAX_FIELD)
    if M is not None and m != M:
        _bad(what, f"an element of Q(zeta_{m}), not in the form reduced in Q(zeta_{M})")
    limit = m if max_coeffs is None else min(m, max_coeffs)
    coeffs = array(obj["coeffs"], f"{what} (coeffs)", max_len=limit)
    return m, [ratio(c, f"{what} (coefficient {k})") for k, c in enumerate(coeffs)]
