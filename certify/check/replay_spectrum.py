"""Checker: replay of the spectrum part of a certificate (``content["spectrum"]`` and the claims
of :mod:`certify.spectrum`), without searching and without trusting any recorded number.

Trusted: the model (blocks recomputed by :func:`certify.model.blocks.fourier_block` through
``Replay.block``), the exact field :mod:`certify.model.field`, the exact polynomial helpers of
:mod:`certify.spectrum` (``poly_mul``, ``poly_divmod``, ``poly_eval``, ``poly_gcd``, ``poly_deriv``),
mpmath's interval ``iv`` (through :func:`certify.check.intervals.enclose_grid`) and Smith's theorem.  No
python-flint ball arithmetic (arb/acb) or modular polynomial (nmod) is used, not even indirectly
through the field's ``to_acb``/``sign``; no float decides anything.

0. **reading** (before any replay): every datum of ``content["spectrum"]`` that is used, and the
   ``lambda`` record of the ``c1_spectrum`` values, passes through :mod:`certify.check.decode`: the
   header integers are the checker's own (N, M, 43, 42N+1); the modular prime 2 <= p < the
   Miller-Rabin limit of :mod:`certify.model.numtheory` and 0 < w < p; per block, ``nu`` = its
   place, ``derived`` a boolean, ``derived_from`` null or 0 <= k < N; piece indices 0..42, labels
   strings (compared with the recomputed ones); exact values in the form reduced in the field
   (``M`` = the field's, at most degree-many coefficients, nonzero denominators); multiplicities
   1..43, ``by_piece`` keys canonical piece indices in range with values 0..43; factor degrees
   1..43, at most 44 coefficients, ``sources`` piece indices in range, ``prec`` 1..:data:`MAX_PREC`,
   booleans that are booleans, as many discs as the degree (none if not disjoint); every ball
   with dyadic mid and rad within the bounds of :mod:`certify.check.decode` and rad >= 0, a
   radius ball with mid >= 0 too; ``modulus_upper`` and ``max_other_modulus`` rationals >= 0
   (decimal or p/q).  Each rejection names the claim and the datum ("claim block_spectra:
   block 3: factor 0: disc 1 radius: negative radius -7 2^-2").  Only the decoded values are
   used below; so every radius rho is >= 0 and each comparison of squares below is the
   comparison of the (non-negative) quantities themselves.  Informational entries
   (``certificates``, ``derivation``, ``candidates``, ``smith_theorem``, ``decimal``, ``approx``)
   are never read.

Re-checked for every block nu of ``content["spectrum"]["blocks"]`` (listed as nu = 0..N-1):

1. **pieces**: the recorded index sets partition 0..42; every exactly nonzero entry (i, j) of the
   recomputed block has piece(j) at or before piece(i) (so the block is block-lower-triangular and
   its characteristic polynomial is the product of the pieces'); recorded labels and
   ``centre_row_zero`` are the recomputed ones (dependencies are recomputed, not recorded);
2. **charpolys** of the pieces: recomputed exactly (closed forms up to 2x2, else power sums and
   Newton's identities, see :func:`_charpoly`) and compared;
3. **factorisation**: each exact root v has, in every piece's charpoly p_k, the exact multiplicity
   recorded in ``by_piece`` (exact deflation), and these sum to its recorded multiplicity; exact
   roots are distinct; every factor f is monic and has no exact root as a root; and, exactly,
   prod_k R_k = prod_f f^mult(f), where R_k is p_k deflated by its exact roots.  Together:
   block charpoly = prod (x - v)^m(v) * prod f^mult(f), so the multiplicities sum to 43;
4. **squarefree, pairwise coprime factors** (so each root of f has multiplicity exactly mult(f)):
   with the recorded modular image (p prime by deterministic Miller-Rabin, p = 1 mod M, w of order
   exactly M, so zeta_M -> w is a ring map into F_p on p-integral elements): gcd(phi f, phi f') = 1
   and gcd(phi f, phi g) = 1 in F_p[x], in pure Python; where that test does not apply, Euclid's
   gcd over Q(zeta_M).  This certifies the final factors directly: the producer's ``certificates``
   list (its intermediate steps) is informational and not replayed.  A factor also divides R_k of
   each of its recorded ``sources``;
5. **Smith discs**: a recorded disc is read as D(z, rho), z = the midpoints of the centre balls,
   rho = the upper end of the radius ball plus the centre balls' radii (so it contains D(c, r) for
   every c, r in the recorded balls; rho >= 0 by step 0).  The discs of a factor of degree d are
   pairwise disjoint ((rho_i + rho_j)^2 < |z_i - z_j|^2, exact) and
   d^2 |f(z_i)|^2 <= rho_i^2 prod_{j != i} |z_i - z_j|^2,
   with |f(z_i)| bounded above by fixed-point interval Horner on enclosures of the coefficients
   (mpmath ``iv`` cos/sin rounded outward, exact integers) and the product of distances exact:
   by Smith's theorem each disc holds exactly one root (a radius larger than needed is accepted: the
   disc is still valid).  ``modulus_upper`` >= |z| + rho and ``real_proven`` (real coefficients and a
   real centre) are re-derived;
6. **derived blocks**: a block recorded as the conjugate of block N - nu is allowed only if every
   weight is exactly real; it records only its eigenvalues (exact roots, factor degrees and
   multiplicities, discs) and Jordan data, which must be the conjugates of the source block's
   (replayed) ones, compared as decoded values; its pieces and factors are the source's, conjugated;
7. **Jordan data** of 1/4 and 1/2: the subspace E (pieces between the pieces having mu, module
   docstring 6 of :mod:`certify.spectrum`) is recomputed, and the nullities of (A_E - mu I)^k by
   exact Gaussian elimination;
8. the 42N+1 eigenvalues of S^[N] (one centre zero removed per nu != 0), and each block's recorded
   ``max_other_modulus``: an upper bound of the moduli it covers (exact, from the discs), attained
   within a relative 10^-9 when all those roots are resolved.

Every spectral claim is then recomputed from these facts, decision by decision as in
:func:`certify.spectrum.analyse_spectrum`, together with the claim's recorded ``values`` (free
text is not compared).  Modulus comparisons with a rational t >= 0 are exact: D(z, rho) lies in
|x| < t iff rho < t and |z|^2 < (t - rho)^2, outside iff |z|^2 >= (t + rho)^2; an exact irrational
v by the sign of the exact real |v|^2 - t^2 (zero test, then intervals).  The subdominant
candidate lambda is the one the ``c1_spectrum`` values name (not searched): the replayed strict
dominance proves the choice.  A mismatch raises :class:`certify.check.replay.CheckFailure` naming the claim.
"""

from fractions import Fraction
from functools import lru_cache
from math import isqrt
from types import SimpleNamespace

from ..model.canonical import canonical_json
from ..model.numtheory import MILLER_RABIN_LIMIT, is_prime, prime_factors
from ..model.blocks import fourier_sums
from ..model.poly import dot, element, poly_deriv, poly_divmod, poly_eval, poly_gcd, poly_mul
from ..model.topology import POINTS
from .decode import (array, ball_parts, boolean, decimal, exact_ratios, index_key, integer, integers, mapping,
                     rational, string)
from .errors import CheckFailure
from .intervals import enclose_grid

__all__ = ["REPLAY_SPECTRUM", "check_spectrum_summary", "replay_spectrum_claim"]

HALF, QUARTER, ONE = Fraction(1, 2), Fraction(1, 4), Fraction(1)
SIZE = 43
TIGHT = Fraction(1, 10 ** 9)      # a recorded max modulus must be attained within this relative slack
MAX_PREC = 4096                   # precision cap (bits) of the Smith radius check; bound of a recorded prec
MAX_LABEL = 1000                  # characters of a piece label (a genuine one is at most 43 * 6)
RAW_POWERS = 4                    # powers of a piece formed without reduction modulo Phi_M (_charpoly)
_NAMED = {(0,): "centre", (1, 3): "K1", (2, 4, 5, 6): "K3"}
_SPECTRUM = "claim block_spectra: spectrum"


def _fail(name, message):
    raise CheckFailure(f"claim {name}: {message}")


def _expect(ok, name, message):
    if not ok:
        _fail(name, message)


def _label(indices):
    return _label_of(tuple(indices))


@lru_cache(maxsize=1 << 12)
def _label_of(indices):
    """The label of a piece (a tuple of indices 0..42; the same few recur in every block)."""
    return _NAMED.get(indices) or "{" + ", ".join(
        "centre" if i == 0 else "({},{})".format(*POINTS[i - 1]) for i in indices) + "}"


def _exact_str(v):
    return str(v.to_fraction()) if v.is_rational() else str(v)


def _short(x):
    """A recorded value for a message (at most 80 characters)."""
    text = str(x)
    return text if len(text) <= 80 else text[:77] + "..."


def _conj_poly(p):
    return [c.conj() for c in p]


class _Decoder:
    """Encoded exact numbers as elements of F, validated by :func:`certify.check.decode.exact_ratios`
    (a rational "p/q", or {"M": M, "coeffs": [...]} with M the field's and at most degree-many
    coefficients, as the producer writes); cached by their text (the same values recur)."""

    def __init__(self, F):
        self.F, self.cache, self.pieces = F, {}, {}

    def __call__(self, obj, what="claim block_spectra: an exact value", k=None):
        """The element; ``what`` (followed by ``k`` if given) names the datum in a rejection."""
        key = obj if isinstance(obj, str) else self._key(obj)
        try:
            return self.cache[key]        # only validated texts are cached (an int M, str coefficients)
        except (KeyError, TypeError):     # TypeError: unhashable coefficients, refused below
            pass
        what = what if k is None else f"{what} {k}"
        _, pairs = exact_ratios(obj, what, M=self.F.M, max_coeffs=self.F.degree)
        value = self.F.element_from_ratios(pairs)
        if key is not None:
            self.cache[key] = value
        return value

    @staticmethod
    def _key(obj):
        """The cache key (M, coefficients) of an object form with an int M (so that a float M equal
        to a valid one cannot hit the cache), else None."""
        if isinstance(obj, dict) and type(obj.get("M")) is int and type(obj.get("coeffs")) is list:
            return obj["M"], tuple(obj["coeffs"])
        return None


# ------------------------------------------------------------------------ step 0: validated reading
_BLOCK_KEYS = ("nu", "derived", "derived_from", "exact_roots", "factors", "jordan", "max_other_modulus",
               "multiplicity_total")
_FACTOR_KEYS = ("degree", "multiplicity", "sources", "prec", "real_coefficients", "discs_disjoint", "discs")


def _bad(what, message):
    raise CheckFailure(f"{what}: {message}")


def _read_disc(dd, what):
    """A recorded disc: ``disc`` = (x, y, rho) of step 5 (rho >= 0), ``mu`` its modulus_upper,
    ``real_proven``, and ``view``: the decoded record a derived block must share (conjugated)."""
    mapping(dd, what, ("centre", "radius", "modulus_upper", "real_proven"))
    centre = mapping(dd["centre"], f"{what} centre", ("re", "im"))
    x, x_rad = ball_parts(centre["re"], f"{what} centre (re)")
    y, y_rad = ball_parts(centre["im"], f"{what} centre (im)")
    r, r_rad = ball_parts(dd["radius"], f"{what} radius", nonnegative=True)
    mu = decimal(dd["modulus_upper"], f"{what} modulus_upper", nonnegative=True)
    real_proven = boolean(dd["real_proven"], f"{what} real_proven")
    return SimpleNamespace(disc=(x, y, r + r_rad + x_rad + y_rad), mu=mu, real_proven=real_proven,
                           view=(x, x_rad, y, y_rad, r, r_rad, mu, real_proven))


def _read_factor(fd, what, dec, n_pieces, derived):
    """A recorded factor (a derived block records no coefficients); its discs as :func:`_read_disc`."""
    mapping(fd, what, _FACTOR_KEYS if derived else _FACTOR_KEYS + ("coeffs",))
    d = integer(fd["degree"], f"{what} degree", 1, SIZE)
    coeffs = None if derived else [dec(c, f"{what} coefficient", j)
                                   for j, c in enumerate(array(fd["coeffs"], f"{what} coeffs", max_len=SIZE + 1))]
    sources = list(integers(fd["sources"], f"{what} source", 0, n_pieces - 1, max_len=SIZE))
    disjoint = boolean(fd["discs_disjoint"], f"{what} discs_disjoint")
    discs = array(fd["discs"], f"{what} discs", max_len=SIZE)
    if disjoint and len(discs) != d:
        _bad(what, f"{len(discs)} discs recorded for a factor of degree {d}")
    if not disjoint and discs:
        _bad(what, "discs recorded although marked not disjoint")
    return SimpleNamespace(coeffs=coeffs, degree=d, mult=integer(fd["multiplicity"], f"{what} multiplicity", 1, SIZE),
                           sources=sources, prec=integer(fd["prec"], f"{what} prec", 1, MAX_PREC),
                           real=boolean(fd["real_coefficients"], f"{what} real_coefficients"), disjoint=disjoint,
                           discs=[_read_disc(dd, f"{what}: disc {i}") for i, dd in enumerate(discs)])


def _read_root(x, what, dec, n_pieces):
    """A recorded exact root: value, value_str, multiplicity 1..43, by_piece {piece index: 0..43}."""
    mapping(x, what, ("value", "value_str", "multiplicity", "by_piece"))
    by_piece = {}
    for k, m in mapping(x["by_piece"], f"{what} by_piece").items():
        if type(m) is not int or not 0 <= m <= SIZE:
            integer(m, f"{what} by_piece[{k}]", 0, SIZE)
        by_piece[index_key(k, f"{what} by_piece key", n_pieces)] = m
    return SimpleNamespace(value=dec(x["value"], f"{what} value"),
                           value_str=string(x["value_str"], f"{what} value_str"),
                           mult=integer(x["multiplicity"], f"{what} multiplicity", 1, SIZE), by_piece=by_piece)


def _read_piece(p, what, dec):
    """A recorded piece (indices, label, charpoly), validated; a record read before with the same
    fields (:func:`_piece_key`) gives the same values (``dec.pieces``: pieces of one index recur in
    every block)."""
    key = _piece_key(p)
    kept = dec.pieces.get(key) if key is not None else None
    if kept is not None:
        return SimpleNamespace(indices=list(kept[0]), label=kept[1], charpoly=list(kept[2]))
    mapping(p, what, ("indices", "label", "charpoly"))
    out = SimpleNamespace(
        indices=list(integers(p["indices"], f"{what} index", 0, SIZE - 1, max_len=SIZE)),
        label=string(p["label"], f"{what} label", max_len=MAX_LABEL),
        charpoly=[dec(c, f"{what} charpoly coefficient", j)
                  for j, c in enumerate(array(p["charpoly"], f"{what} charpoly", max_len=SIZE + 1))])
    if key is not None:
        dec.pieces[key] = (tuple(out.indices), out.label, tuple(out.charpoly))
    return out


def _piece_key(p):
    """(indices, label, charpoly) of a recorded piece whose fields are a list of ints, a string and a
    list of strings (exact types: a bool or a float never shares the key of an int), else None."""
    if type(p) is not dict:
        return None
    indices, label, charpoly = p.get("indices"), p.get("label"), p.get("charpoly")
    if type(indices) is not list or type(label) is not str or type(charpoly) is not list:
        return None
    if any(type(i) is not int for i in indices) or any(type(c) is not str for c in charpoly):
        return None
    return tuple(indices), label, tuple(charpoly)


def _read_block(e, nu, N, dec):
    """The record of block nu, every datum validated (step 0).  A derived block records no pieces;
    its piece indices are bounded by 43 here and must be its source's (step 6)."""
    what = f"claim block_spectra: block {nu}"
    mapping(e, what, _BLOCK_KEYS)
    _expect(integer(e["nu"], f"{what} nu") == nu, "block_spectra", "blocks must be listed as nu = 0..N-1")
    rec = SimpleNamespace(nu=nu, derived=boolean(e["derived"], f"{what} derived"), derived_from=None,
                          pieces=None, centre_row_zero=None, piece_of=None)
    if e["derived_from"] is not None:
        rec.derived_from = integer(e["derived_from"], f"{what} derived_from", 0, N - 1)
    if not rec.derived:
        mapping(e, what, ("pieces", "centre_row_zero"))
        rec.pieces = [_read_piece(p, f"{what}: piece {k}", dec)
                      for k, p in enumerate(array(e["pieces"], f"{what} pieces", max_len=SIZE))]
        rec.centre_row_zero = boolean(e["centre_row_zero"], f"{what} centre_row_zero")
        rec.piece_of = _partition([p.indices for p in rec.pieces], f"block {nu}")
    n_pieces = SIZE if rec.derived else len(rec.pieces)
    rec.roots = [_read_root(x, f"{what}: exact root {j}", dec, n_pieces)
                 for j, x in enumerate(array(e["exact_roots"], f"{what} exact_roots", max_len=SIZE))]
    rec.factors = [_read_factor(fd, f"{what}: factor {n}", dec, n_pieces, rec.derived)
                   for n, fd in enumerate(array(e["factors"], f"{what} factors", max_len=SIZE))]
    rec.jordan = mapping(e["jordan"], f"{what} jordan")
    rec.bound = decimal(e["max_other_modulus"], f"{what} max_other_modulus", nonnegative=True)
    rec.total = integer(e["multiplicity_total"], f"{what} multiplicity_total")
    return rec


def _partition(pieces, where):
    """{index: piece} of recorded pieces that partition 0..42 (step 1)."""
    piece_of = {}
    for k, piece in enumerate(pieces):
        for i in piece:
            _expect(i not in piece_of, "block_spectra", f"{where}: the pieces do not partition 0..42 (index {i!r})")
            piece_of[i] = k
    _expect(len(piece_of) == SIZE, "block_spectra", f"{where}: the pieces do not cover 0..42")
    return piece_of


def _read_header(data, F, N):
    """The spectrum header and the modular image (validated); returns (block entries, p, w)."""
    mapping(data, _SPECTRUM, ("N", "field_M", "block_size", "eigenvalue_count", "blocks", "real_weights",
                              "modular_image", "eta_multiplicity", "eta_fourier_indices"))
    header = [integer(data[k], f"{_SPECTRUM} {k}") for k in ("N", "field_M", "block_size", "eigenvalue_count")]
    _expect(header == [N, F.M, SIZE, 42 * N + 1], "block_spectra", "the spectrum header (N, field, sizes) is wrong")
    entries = array(data["blocks"], f"{_SPECTRUM} blocks", max_len=N)
    _expect(len(entries) == N, "block_spectra", "blocks must be listed as nu = 0..N-1")
    mi = mapping(data["modular_image"], f"{_SPECTRUM} modular_image", ("p", "zeta_image"))
    p = integer(mi["p"], f"{_SPECTRUM} modular_image p", 2, MILLER_RABIN_LIMIT - 1)
    w = integer(mi["zeta_image"], f"{_SPECTRUM} modular_image zeta_image", 1, p - 1)
    boolean(data["real_weights"], f"{_SPECTRUM} real_weights")
    return entries, p, w


def _read_lambda(claims):
    """The ``lambda`` record of the c1_spectrum values (which candidate the certificate names):
    ``exact`` (a boolean or absent), ``value`` (a string or absent), the exact ``centre`` of a
    named disc (rationals) and ``display``, the recorded disc and value copied into the replayed values."""
    c1 = next((c for c in claims if isinstance(c, dict) and c.get("name") == "c1_spectrum"), {})
    what = "claim c1_spectrum: values.lambda"
    rec = mapping(mapping(c1.get("values", {}), "claim c1_spectrum: values").get("lambda", {}), what)
    out = {"exact": None if "exact" not in rec else boolean(rec["exact"], f"{what}.exact"),
           "value": None if "value" not in rec else string(rec["value"], f"{what}.value", max_len=1000),
           "centre": None, "display": {k: rec[k] for k in ("disc", "value") if k in rec}}
    if "disc" in rec:
        disc = mapping(rec["disc"], f"{what}.disc", ("centre", "radius"))
        centre = array(disc["centre"], f"{what}.disc.centre", length=2)
        out["centre"] = tuple(rational(c, f"{what}.disc.centre") for c in centre)
        if rational(disc["radius"], f"{what}.disc.radius") < 0:
            _bad(f"{what}.disc.radius", "negative radius")
    return out


def _sign(v, name):
    """The sign of an exact real cyclotomic number: exact for a rational, else exact zero test, then
    intervals of rising precision."""
    if v.is_rational():
        q = v.to_fraction()
        return (q > 0) - (q < 0)
    P = 128
    while P <= MAX_PREC:
        lo, hi, _, _ = enclose_grid(v, P)
        if lo > 0 or hi < 0:
            return 1 if lo > 0 else -1
        P *= 2
    _fail(name, "the sign of an exact real number is undecided at the precision cap")



# ------------------------------------------------------------------------ modular certificates (pure Python)
class _Modular:
    """phi: Q(zeta_M) -> F_p, zeta_M -> w (on elements whose denominators are prime to p)."""

    def __init__(self, p, w, M):
        primes = prime_factors(M)
        self.valid = (isinstance(p, int) and isinstance(w, int) and is_prime(p) and p % M == 1
                      and pow(w, M, p) == 1 and all(pow(w, M // q, p) != 1 for q in primes))
        self.p, self.powers = p, [pow(w, k, p) for k in range(M)] if self.valid else []

    def image(self, f):
        """phi(f), lowest degree first, or None if a denominator is 0 mod p."""
        out, p, powers = [], self.p, self.powers
        for c in f:
            nums, den = c.integer_coefficients()         # c = sum_k nums[k] zeta^k / den, den > 0
            if den % p == 0:                               # (den: the lcm of the coefficients' denominators)
                return None
            out.append(sum(n * w for n, w in zip(nums, powers) if n) * pow(den, -1, p) % p)
        return out

    def coprime(self, f, g):
        """f, g have no common complex root: phi keeps both degrees and gcd(phi f, phi g) = 1,
        so res(phi f, phi g) = phi(res(f, g)) != 0."""
        a, b = self.image(f), self.image(g)
        if a is None or b is None or not a[-1] or not b[-1]:
            return False
        p = self.p
        while b:                                  # Euclid; leading coefficients are nonzero
            inv = pow(b[-1], -1, p)
            while len(a) >= len(b):               # a <- a mod b
                c, shift = a[-1] * inv % p, len(a) - len(b)
                for i, y in enumerate(b):
                    a[shift + i] = (a[shift + i] - c * y) % p
                while a and not a[-1]:
                    a.pop()
            a, b = b, a
        return len(a) == 1


def _coprime(mod, f, g):
    """f, g have no common root: the modular certificate, else Euclid's gcd over Q(zeta_M)."""
    return mod.coprime(f, g) or len(poly_gcd(f, g)) == 1



# ------------------------------------------------------------------------ Smith discs (intervals, no flint)
def _abs2_upper(boxes, x, y, P):
    """An upper bound of |f(x + iy)|^2 for the monic f with coefficient enclosures ``boxes`` (scale
    2^-P, lowest first) and dyadic x, y: Horner in integers, rounded outward to 2^-P each step
    (:func:`_abs2_upper_int` / 2^(2P))."""
    return Fraction(_abs2_upper_int(boxes, x, y, P), 1 << (2 * P))


def _abs2_upper_int(boxes, x, y, P):
    """The integer A with |f(x + iy)|^2 <= A 2^(-2P) (:func:`_abs2_upper`)."""
    e = max(x.denominator, y.denominator).bit_length() - 1        # x = X 2^-e, y = Y 2^-e
    X, Y = int(x * (1 << e)), int(y * (1 << e))
    a0 = a1 = 1 << P
    b0 = b1 = 0
    for cl, ch, dl, dh in reversed(boxes[:-1]):
        ax, bx = sorted((a0 * X, a1 * X)), sorted((b0 * X, b1 * X))       # (a + ib)(X + iY)
        ay, by = sorted((a0 * Y, a1 * Y)), sorted((b0 * Y, b1 * Y))
        a0, a1 = ((ax[0] - by[1]) >> e) + cl, -((by[0] - ax[1]) >> e) + ch
        b0, b1 = ((ay[0] + bx[0]) >> e) + dl, -((-ay[1] - bx[1]) >> e) + dh
    return max(-a0, a1) ** 2 + max(-b0, b1) ** 2


def _smith_failure(coeffs, discs, prec):
    """None if the discs [(x, y, rho)] are pairwise disjoint Smith discs of the monic f, else why not.
    A negative rho is refused (the squares below compare the non-negative quantities only).  The
    comparisons are exact, in integers: the dyadic centres scaled by a common 2^E, each radius
    rho = r / s by its numerator and denominator."""
    d = len(coeffs) - 1
    if len(discs) != d:
        return f"{len(discs)} discs recorded for a factor of degree {d}"
    if not all(all(t.denominator & (t.denominator - 1) == 0 for t in disc[:2]) for disc in discs):
        return "a disc centre is not a dyadic number"
    negative = [i for i, disc in enumerate(discs) if disc[2] < 0]
    if negative:
        return f"disc {negative[0]}: negative radius {discs[negative[0]][2]}"
    E = max((t.denominator for disc in discs for t in disc[:2]), default=1).bit_length() - 1
    pts = [(int(x * (1 << E)), int(y * (1 << E))) for x, y, _ in discs]          # centre = (X, Y) 2^-E
    rho = [Fraction(disc[2]) for disc in discs]
    dist2 = [[(xi - xj) ** 2 + (yi - yj) ** 2 for xj, yj in pts] for xi, yi in pts]   # |z_i - z_j|^2 4^E
    for i in range(d):
        for j in range(i + 1, d):
            r = rho[i] + rho[j]                # (rho_i + rho_j)^2 < |z_i - z_j|^2
            if not (r.numerator ** 2) << (2 * E) < dist2[i][j] * r.denominator ** 2:
                return f"discs {i} and {j} are not disjoint"
    dens = []
    for i in range(d):
        den = 1
        for j in range(d):
            if j != i:
                den *= dist2[i][j]
        dens.append(den)                       # prod_{j != i} |z_i - z_j|^2 4^(E (d-1))
    todo, P = list(range(d)), min(max(int(prec or 64), 64) + 64, MAX_PREC)
    while todo and P <= MAX_PREC:
        boxes = [enclose_grid(c, P) for c in coeffs]
        still = []
        for i in todo:                         # d^2 |f(z_i)|^2 <= rho_i^2 prod_{j != i} |z_i - z_j|^2
            x, y, _ = discs[i]
            lhs = (d * d * _abs2_upper_int(boxes, x, y, P) * rho[i].denominator ** 2) << (2 * E * (d - 1))
            if not lhs <= (rho[i].numerator ** 2 * dens[i]) << (2 * P):
                still.append(i)
        todo, P = still, 2 * P
    return f"disc {todo[0]}: Smith's radius exceeds the recorded radius" if todo else None


# ------------------------------------------------------------------------ replayed spectrum facts
class _Root:
    """An exact eigenvalue of a block: value, its rational value (or None), multiplicity, by piece."""

    def __init__(self, value, mult, by_piece, memo=None):
        self.value, self.mult, self.by_piece = value, mult, by_piece
        self.q = value.to_fraction() if value.is_rational() else None
        self.abs = abs(self.q) if self.q is not None else None
        self.memo = {} if memo is None else memo      # t -> cmp_modulus (shared with the conjugate: same |v|^2)

    def conjugate(self):
        return _Root(self.value.conj(), self.mult, self.by_piece, self.memo)

    def cmp_modulus(self, t, name):
        """The sign of |v| - t (t rational), exactly (|v|^2 - t^2 only for t >= 0; the sign of that exact
        element, the same for v and its conjugate, is kept)."""
        if t < 0:
            return 1
        if self.q is not None:
            return (self.abs > t) - (self.abs < t)
        if t not in self.memo:
            self.memo[t] = _sign(self.value * self.value.conj() - t * t, name)
        return self.memo[t]


class _Factor:
    def __init__(self, coeffs, mult, discs, real, cc=None, memo=None):
        self.coeffs, self.mult, self.discs, self.real = coeffs, mult, discs, real
        self.cc = cc or [x * x + y * y for x, y, _ in discs]         # |centre|^2
        self.ok = bool(discs)
        self.memo = {} if memo is None else memo      # modulus comparisons of the discs (:func:`_disc_cmp`)

    @property
    def degree(self):
        return len(self.coeffs) - 1

    def conjugate(self):
        return _Factor(_conj_poly(self.coeffs), self.mult, [(x, -y, r) for x, y, r in self.discs], self.real, self.cc,
                       self.memo)

    def is_real_root(self, i):
        """True (real coefficients and a real centre: the disc holds one root and its conjugate),
        False (the disc misses the real axis) or None."""
        x, y, r = self.discs[i]
        return False if abs(y) > r else (True if y == 0 and self.real else None)

    def cauchy_bound(self):
        """1 + sum |a_k|, a bound of every root's modulus (for a factor without discs)."""
        total = Fraction(1)
        for c in self.coeffs[:-1]:
            if c.is_rational():
                total += abs(c.to_fraction())
            else:
                rl, rh, il, ih = enclose_grid(c, 256)
                total += Fraction(isqrt(max(-rl, rh) ** 2 + max(-il, ih) ** 2) + 1, 1 << 256)
        return total


class _Block:
    def __init__(self, nu, pieces, deps, roots, factors, derived_from=None):
        self.nu, self.pieces, self.deps, self.roots, self.factors = nu, pieces, deps, roots, factors
        self.derived_from = derived_from
        self.jordan = {}                      # str(mu) -> replayed Jordan data (the recorded JSON form)
        self.bound = None                     # the recorded max_other_modulus (validated, >= 0)

    def multiplicity(self, q):
        return sum(x.mult for x in self.roots if x.q == q)

    def items(self):
        """(key, kind, object, multiplicity), as :meth:`certify.spectrum.BlockSpectrum.roots`."""
        for k, x in enumerate(self.roots):
            yield ("e", k), "exact", x, x.mult
        for k, f in enumerate(self.factors):
            for i in range(f.degree):
                yield ("f", k, i), "disc", (f, i), f.mult


def _charpoly(A, F):
    """det(x I - A), lowest degree first, exactly: closed forms for n <= 2; else the power sums
    p_k = tr(A^k) and Newton's identities k e_k = sum_{i=1..k} (-1)^(i-1) e_{k-i} p_i (characteristic
    0), det(x I - A) = sum_k (-1)^k e_k x^(n-k).  Only the powers A^a, a <= h = ceil(n/2), are formed;
    p_k = tr(A^k) for k <= h, and p_k = tr(A^h A^(k-h)) = sum_{i,j} (A^h)_ij (A^(k-h))_ji for k > h.
    The powers are formed on the entries' polynomials in zeta without reduction for a <= RAW_POWERS
    (reduced modulo Phi_M after each product beyond), each power sum reduced once
    (:func:`certify.model.poly.element`): the same elements as field products.
    (Tested against :func:`certify.spectrum.charpoly`.)"""
    n = len(A)
    if n == 1:
        return [-A[0][0], F.one]
    if n == 2:
        return [dot(F, ((A[0][0], A[1][1]), (-A[0][1], A[1][0]))), -(A[0][0] + A[1][1]), F.one]
    zero = F.zero.poly                                         # the polynomials in zeta of the entries
    rows = [[(t, x.poly) for t, x in enumerate(row) if not x.is_zero()] for row in A]     # nonzero entries
    h = (n + 1) // 2
    powers = [None, [[x.poly for x in row] for row in A]]      # powers[a] = A^a
    for a in range(2, h + 1):
        B = []
        for row in powers[-1]:                                 # (A^(a-1) A)_i = sum_t (A^(a-1))_it A_t
            acc = [zero] * n
            for t, x in enumerate(row):
                if not x.is_zero():
                    for j, y in rows[t]:
                        acc[j] = acc[j] + x * y
            B.append(acc)
        if a > RAW_POWERS:                                     # keep the degrees bounded: reduce
            B = [[element(F, e).poly for e in row] for row in B]
        powers.append(B)
    p = [sum((A[i][i] for i in range(n)), F.zero)]
    for k in range(2, n + 1):
        if k <= h:
            raw = sum((powers[k][i][i] for i in range(n)), zero)
        else:                                                  # tr(A^h A^(k-h)) = sum_ij (A^h)_ij (A^(k-h))_ji
            P, Q = powers[h], powers[k - h]
            raw = sum((x * Q[j][i] for i in range(n) for j, x in enumerate(P[i])
                       if not x.is_zero() and not Q[j][i].is_zero()), zero)
        p.append(element(F, raw))
    e = [F.one]
    for k in range(1, n + 1):
        acc = dot(F, ((e[k - i], p[i - 1] if i % 2 else -p[i - 1]) for i in range(1, k + 1)))
        e.append(acc * Fraction(1, k))
    return [e[n - j] if (n - j) % 2 == 0 else -e[n - j] for j in range(n + 1)]


charpoly_exact = _charpoly     # det(x I - A) exactly, for the other replays (certify.check.replay_family)


def _deflate(p, v):
    """(m, p / (x - v)^m) with m the exact multiplicity of the root v of p."""
    m = 0
    while len(p) > 1 and poly_eval(p, v).is_zero():
        p, m = poly_divmod(p, [-v, v.field.one])[0], m + 1
    return m, p



def _check_pieces(rec, where, support):
    """Step 1: the pieces (a partition of 0..42, :func:`_partition`) are in dependency order
    (``support[i]``: the columns of the exactly nonzero entries of row i); returns (pieces, deps)."""
    name = "block_spectra"
    pieces, piece_of = [p.indices for p in rec.pieces], rec.piece_of
    deps = [set() for _ in pieces]
    for i, cols in enumerate(support):
        for j in cols:
            a, b = piece_of[i], piece_of[j]
            if b > a:
                _fail(name, f"{where}: entry ({i}, {j}) is nonzero but piece {b} is listed after piece {a}: "
                            "the pieces are not in dependency order")
            if a != b:
                deps[a].add(b)
    _expect(rec.centre_row_zero == (not support[0]), name, f"{where}: centre_row_zero is wrong")
    return pieces, deps


def _check_charpolys(rec, rows, pieces, F, where):
    """Step 2: the recorded labels and characteristic polynomials of the pieces are the exact ones."""
    polys = []
    for k, p in enumerate(rec.pieces):
        _expect(p.label == _label(pieces[k]), "block_spectra", f"{where}: piece {k}: recorded label differs "
                                                               "from the block's")
        if len(pieces[k]) == 1:       # det(x - a) = [-a, 1]: compared as polynomials, the recorded elements kept
            a, cp = rows[pieces[k][0]][pieces[k][0]], p.charpoly
            same = len(cp) == 2 and cp[1].poly == F.one.poly and cp[0].poly == -a.poly
        else:
            cp = _charpoly([[rows[i][j] for j in pieces[k]] for i in pieces[k]], F)
            same = len(p.charpoly) == len(cp) and all(o.poly == c.poly for o, c in zip(p.charpoly, cp))
        _expect(same, "block_spectra", f"{where}: piece {k} ({p.label}): recorded characteristic polynomial differs "
                                       "from the exact one")
        polys.append(cp)
    return polys


def _replay_exact_roots(rec, polys, pieces, F, where):
    """Step 3: each exact root's multiplicity in every piece (exact deflation); returns (roots, R_k)."""
    name = "block_spectra"
    roots, rest, by_coefficient = [], list(polys), {}
    for k, p in enumerate(polys):
        if len(p) == 2:                          # a piece x - v: its root v, once (grouped by -v, then negated)
            by_coefficient.setdefault(p[0], []).append(k)
    linear = {-c: ks for c, ks in by_coefficient.items()}
    others = [k for k, p in enumerate(polys) if len(p) != 2]
    for x in rec.roots:
        v, m, by_piece = x.value, x.mult, x.by_piece
        vs = _exact_str(v)
        _expect(x.value_str == vs, name, f"{where}: exact root {_short(x.value_str)}: value_str differs from the value")
        _expect(all(v != y.value for y in roots), name, f"{where}: exact root {vs} is listed twice")
        hits = {k: 1 for k in linear.get(v, [])}
        for k in hits:                           # the linear pieces x - v
            rest[k] = [F.one]
        for k in others:                         # the others, by exact deflation
            hits[k], rest[k] = _deflate(rest[k], v)
        for k in set(hits) | set(by_piece):
            if hits.get(k, 0) != by_piece.get(k, 0):
                _fail(name, f"{where}: exact root {vs}: recorded multiplicity {by_piece.get(k, 0)} in piece {k} "
                            f"({_label(pieces[k])}), replay gives {hits.get(k, 0)}")
        _expect(m == sum(by_piece.values()) >= 1, name,
                f"{where}: recorded multiplicity of {vs} is {m}, replay gives {sum(by_piece.values())}")
        roots.append(_Root(v, m, by_piece))
    return roots, rest


def _replay_factor(fd, n, roots, rest, factors, mod, F, where):
    """Steps 3-5 for one factor: monic of the recorded degree, dividing R_k of its sources, free of
    the exact roots, squarefree, coprime with the factors before it, with Smith discs."""
    name, what = "block_spectra", f"{where}: factor {n}"
    f, d, k = fd.coeffs, len(fd.coeffs) - 1, fd.mult
    _expect(d >= 1 and f[-1] == F.one and fd.degree == d, name, f"{what}: not monic of the recorded degree")
    real = _conj_poly(f) == f
    _expect(fd.real == real, name, f"{what}: real_coefficients is wrong")
    _expect(fd.sources and all(not poly_divmod(rest[s], f)[1] for s in fd.sources),
            name, f"{what}: does not divide the characteristic polynomials of its sources {fd.sources}")
    for x in roots:
        _expect(not poly_eval(f, x.value).is_zero(), name, f"{what}: has the exact root {_exact_str(x.value)}")
    _expect(_coprime(mod, f, poly_deriv(f)), name, f"{what}: not squarefree")
    for m2, g in enumerate(factors):
        _expect(_coprime(mod, f, g.coeffs), name, f"{what}: not coprime with factor {m2}")
    discs = [dd.disc for dd in fd.discs]
    if fd.disjoint:
        why = _smith_failure(f, discs, fd.prec)
        _expect(why is None, name, f"{what}: {why}")
    factor = _Factor(f, k, discs, real)
    for i, dd in enumerate(fd.discs):
        x, y, rho = discs[i]
        _expect(dd.mu >= rho and (dd.mu - rho) ** 2 >= x * x + y * y, name,
                f"{what}: disc {i}: recorded modulus_upper {_short(dd.mu)} < |centre| + radius")
        _expect(dd.real_proven == (factor.is_real_root(i) is True), name,
                f"{what}: disc {i}: recorded real_proven {dd.real_proven} does not replay")
    return factor


def _check_product(rec, roots, rest, factors, F, where):
    """End of step 3: prod_k R_k = prod_f f^mult, and the multiplicities sum to 43."""
    lhs, rhs = [F.one], [F.one]
    for p in rest:
        lhs = poly_mul(lhs, p) if len(p) > 1 else lhs
    for g in factors:
        for _ in range(g.mult):
            rhs = poly_mul(rhs, g.coeffs)
    total = sum(x.mult for x in roots) + sum(g.mult * g.degree for g in factors)
    _expect(lhs == rhs, "block_spectra", f"{where}: the recorded factorisation does not multiply back to the "
                                         "characteristic polynomial")
    _expect(total == SIZE == rec.total, "block_spectra",
            f"{where}: multiplicities sum to {total} (recorded {rec.total}), not 43")


def _replay_source(r, rec, mod):
    """Replay one recomputed block from its validated record (steps 1-5); returns a _Block."""
    nu, F = rec.nu, r.F
    where, block = f"block {nu}", r.block(nu)
    rows = block.rows
    pieces, deps = _check_pieces(rec, where, block.support)
    polys = _check_charpolys(rec, rows, pieces, F, where)
    roots, rest = _replay_exact_roots(rec, polys, pieces, F, where)
    factors = []
    for n, fd in enumerate(rec.factors):
        factors.append(_replay_factor(fd, n, roots, rest, factors, mod, F, where))
    _check_product(rec, roots, rest, factors, F, where)
    out = _Block(nu, pieces, deps, roots, factors)
    out.bound = rec.bound
    return out


def _conj_view(rec, conj):
    """The eigenvalue part of a block record (exact roots, factor degrees and multiplicities, discs),
    decoded (and conjugated if ``conj``): what a derived block records, and what it must share with
    the conjugate of its source block."""
    def disc(d):
        x, x_rad, y, y_rad, *rest = d.view
        return (x, x_rad, -y if conj else y, y_rad, *rest)
    return {"roots": [(x.value.conj() if conj and not x.value.is_rational() else x.value, x.mult, x.by_piece)
                      for x in rec.roots],
            "factors": [(f.degree, f.mult, f.sources, f.prec, f.real, f.disjoint, [disc(d) for d in f.discs])
                        for f in rec.factors],
            "multiplicity_total": rec.total}


def _replay_derived(rec, src_rec, src):
    """A block recorded as the conjugate of its source block (step 6; real weights checked before)."""
    name, nu = "block_spectra", rec.nu
    _expect(_conj_view(rec, False) == _conj_view(src_rec, True), name,
            f"block {nu}: recorded data is not the conjugate of block {src.nu}'s")
    out = _Block(nu, src.pieces, src.deps, [x.conjugate() for x in src.roots],
                 [f.conjugate() for f in src.factors], src.nu)
    for x, y in zip(rec.roots, out.roots):
        _expect(x.value_str == _exact_str(y.value), name, f"block {nu}: value_str differs from the value")
    out.jordan = {mu: dict(d, derived_from=src.nu) for mu, d in src.jordan.items()}
    _expect(canonical_json(rec.jordan) == canonical_json(out.jordan), name,
            f"block {nu}: Jordan data is not a copy of block {src.nu}'s")
    out.bound = rec.bound
    return out


# ------------------------------------------------------------------------ Jordan data (exact)
def _rank(rows):
    """Rank of a matrix over Q(zeta_M), by Gaussian elimination."""
    m, rank = [list(row) for row in rows], 0
    for c in range(len(m[0]) if m else 0):
        piv = next((i for i in range(rank, len(m)) if not m[i][c].is_zero()), None)
        if piv is None:
            continue
        m[rank], m[piv] = m[piv], m[rank]
        inv = m[rank][c].inverse()
        for i in range(rank + 1, len(m)):
            if not m[i][c].is_zero():
                t = m[i][c] * inv
                m[i] = [a - t * b for a, b in zip(m[i], m[rank])]
        rank += 1
    return rank


def _jordan(rows, blk, mu, F):
    """Exact nullities of (A_E - mu I)^k, k = 1, 2, ... until they reach the algebraic multiplicity
    (E: the pieces on dependency paths between pieces having mu; spectrum module docstring 6)."""
    m = blk.multiplicity(mu)
    hit = {k for x in blk.roots if x.q == mu for k, mk in x.by_piece.items() if mk}
    down = []
    for k in range(len(blk.pieces)):               # pieces are in dependency order
        down.append({k}.union(*(down[q] for q in blk.deps[k])))
    E = [k for k in range(len(blk.pieces)) if down[k] & hit and any(k in down[h] for h in hit)]
    idx = sorted(i for k in E for i in blk.pieces[k])
    n, muF = len(idx), F(mu)
    A = [[rows[i][j] - (muF if i == j else F.zero) for j in idx] for i in idx]
    out, power = [], A
    while True:
        out.append(n - _rank(power))
        if out[-1] >= m or (len(out) > 1 and out[-1] == out[-2]) or len(out) > n:
            break
        power = [[sum((power[i][t] * A[t][j] for t in range(n) if not power[i][t].is_zero()), F.zero)
                  for j in range(n)] for i in range(n)]
    _expect(out[-1] == m, "jordan_eta" if mu == QUARTER else "geometric_multiplicity_half",
            f"block {blk.nu}: the nullities of S-hat - {mu} I stop at {out[-1]}, not at the multiplicity {m}")
    diffs = [out[0]] + [out[i] - out[i - 1] for i in range(1, len(out))]     # number of blocks of size >= k
    sizes = [s + 1 for s in range(len(diffs)) for _ in range(diffs[s] - (diffs[s + 1] if s + 1 < len(diffs) else 0))]
    return {"subspace": idx, "nullities": out, "jordan_blocks": sorted(sizes, reverse=True),
            "multiplicity": m, "pieces": [_label(blk.pieces[k]) for k in E]}



# ------------------------------------------------------------------------ modulus decisions (exact)
def _lt(kind, obj, t, name):
    """|root| < t (t > 0 rational): True, False (|root| >= t) or None (a disc straddles |x| = t)."""
    if kind == "exact":
        return obj.cmp_modulus(t, name) < 0
    f, i = obj
    if not f.ok:
        return None
    return _disc_cmp(f, i, "lt", t)


def _disc_cmp(f, i, op, t):
    """For disc i of f (radius r, |centre|^2 cc) and a rational t, exactly: "lt": |x| < t on the whole disc
    (True), |x| >= t on it (False), else None; "le": |x| <= t on it; "ge": |x| >= t on it.  Kept per
    (i, op, t): the conjugate factor has the same r and cc, and shares the memo."""
    key = (i, op, t)
    if key in f.memo:
        return f.memo[key]
    r, cc = f.discs[i][2], f.cc[i]
    # in integers: r = rn/rd, cc = cn/cd, t = tn/td (positive denominators); t - r = u/w, t + r = v/w
    rn, rd, cn, cd, tn, td = r.numerator, r.denominator, cc.numerator, cc.denominator, t.numerator, t.denominator
    u, v, w = tn * rd - rn * td, tn * rd + rn * td, td * rd
    c_w2 = cn * w * w                                  # cc < (t -+ r)^2  iff  cn w^2 < (u or v)^2 cd
    if op == "lt":                                     # r < t and cc < (t - r)^2; else cc >= (t + r)^2
        out = True if u > 0 and c_w2 < u * u * cd else (False if c_w2 >= v * v * cd else None)
    elif op == "le":                                   # t >= r and (t - r)^2 >= cc
        out = u >= 0 and u * u * cd >= c_w2
    else:                                              # cc >= (t + r)^2
        out = c_w2 >= v * v * cd
    f.memo[key] = out
    return out


def _lt_lambda(kind, obj, lam, name):
    """|root| < lambda, lambda rational or a real interval (lo, hi) holding it."""
    if isinstance(lam, Fraction):
        return _lt(kind, obj, lam, name)
    if lam[0] > 0 and _lt(kind, obj, lam[0], name) is True:
        return True
    return False if _lt(kind, obj, lam[1], name) is False else None


def _covered(kind, obj, bound, name):
    """|root| <= bound, proven (a factor without discs by its Cauchy bound)."""
    if kind == "exact":
        return obj.cmp_modulus(bound, name) <= 0
    f, i = obj
    if not f.ok:
        return f.cauchy_bound() <= bound
    return _disc_cmp(f, i, "le", bound)


def _attains(kind, obj, low, name):
    """|root| >= low, proven."""
    if kind == "exact":
        return obj.cmp_modulus(low, name) >= 0
    f, i = obj
    return _disc_cmp(f, i, "ge", low)


def _in_disc(disc, x, y):
    return (x - disc[0]) ** 2 + (y - disc[1]) ** 2 <= disc[2] ** 2


def _size_guide(kind, obj):
    """An exact guide to the subdominant candidate when the certificate names none (c1 then fails)."""
    if kind == "exact":
        return Fraction(enclose_grid(obj.value * obj.value.conj(), 128)[1], 1 << 128)
    f, i = obj
    return f.cc[i] if f.ok else Fraction(0)


# ------------------------------------------------------------------------ the claims
def _condition4(r):
    """Per-nu outcome of Condition 4 as :func:`certify.conditions.table3` states it: exact, and the sign
    of sigma - 29/2^10 = ((25/64 - C) - 29/2^10 (1 + cos)) / (1 + cos) with 1 + cos > 0 by intervals."""
    F, N = r.F, r.N
    out = {}
    for nu, C in enumerate(fourier_sums(r.weights, "gamma")):                  # C_nu of (3.2)
        opc = 1 + F.cos_turns(Fraction(nu, N))
        if C != C.conj():
            out[nu] = "fails"
        elif opc.is_zero():
            out[nu] = "holds" if C == Fraction(25, 64) else "undefined"
        else:
            s = _sign(Fraction(25, 64) - C - opc * Fraction(29, 2 ** 10), "condition4_vs_spectrum")
            out[nu] = "holds" if s >= 0 else "fails"
    return out




def _exact_is(kind, obj, q):
    return kind == "exact" and obj.q == q


def _eigenvalues(blocks, N):
    """Step 8: the eigenvalues of S^[N] as (nu, key, kind, object, multiplicity), one exact centre
    zero removed per block nu != 0; they must be 42N+1."""
    items = []
    for b in blocks:
        removed = b.nu == 0
        for key, kind, obj, m in b.items():
            if not removed and kind == "exact" and obj.q == 0:
                m, removed = m - 1, True
            if m:
                items.append((b.nu, key, kind, obj, m))
        _expect(removed, "block_spectra", f"block {b.nu}: no exact zero eigenvalue for the centre")
    _expect(sum(t[4] for t in items) == 42 * N + 1, "block_spectra", "S^[N] does not have 42N+1 eigenvalues")
    return items


def _convergence(r, items, structure):
    """(result, eigenvalues 1 as [nu, m], rows of S-hat_0 not summing to 1)."""
    one = [[nu, m] for nu, key, kind, obj, m in items if _exact_is(kind, obj, ONE)]
    lt1 = [_lt(kind, obj, ONE, "convergence") for nu, key, kind, obj, m in items if not _exact_is(kind, obj, ONE)]
    bad_rows = r.block(0).rows_not_summing_to_one()
    conv = (False if one != [[0, 1]] or False in lt1 or bad_rows else
            "inconclusive" if None in lt1 or not structure else True)
    return conv, one, bad_rows


class _Lambda:
    """The subdominant candidate of block 1 that the c1_spectrum values name, and what is proven of
    it: ``value`` (a Fraction, a real interval (lo, hi), or None), the replayed ``info``, the
    ``problems`` (disproofs) and ``undecided`` steps, its ``key`` in block 1 and its ``partner``."""

    def __init__(self, N):
        self.nu1, self.nu2 = 1 % N, (N - 1) % N
        self.value, self.info, self.problems, self.undecided, self.key, self.partner = None, {}, [], [], None, None

    def is_lambda(self, nu, key):
        return self.key is not None and ((nu == self.nu1 and key == self.key) or (nu, key) == self.partner)


def _pick_lambda(blocks, items, lam_record, N):
    """The candidate named by the record (an exact value, or the disc holding the recorded centre;
    if none is named, the largest by :func:`_size_guide`): exactly one eigenvalue of block 1."""
    lam = _Lambda(N)
    cands = [t for t in items if t[0] == lam.nu1 and not _exact_is(t[2], t[3], ONE)]
    if not cands:
        lam.problems.append("no candidate")
        return lam
    if lam_record["exact"] is True:
        pick = [t for t in cands if t[2] == "exact" and _exact_str(t[3].value) == lam_record["value"]]
    elif lam_record["centre"] is not None:              # the exact centre recorded lies in the disc meant
        cx, cy = lam_record["centre"]
        pick = [t for t in cands if t[2] == "disc" and t[3][0].ok and _in_disc(t[3][0].discs[t[3][1]], cx, cy)]
    else:
        pick = [max(cands, key=lambda t: _size_guide(t[2], t[3]))]
    _expect(len(pick) == 1, "c1_spectrum", f"the recorded subdominant eigenvalue {lam_record['value']!r} is not "
                                           "one eigenvalue of block 1")
    nu, lam.key, kind, obj, m = pick[0]
    lam.partner = (lam.nu2, lam.key)
    lam.info["multiplicity_block_1"] = m
    lam.problems += ["multiplicity"] if m != 1 else []
    if kind == "exact":
        _lambda_exact(lam, blocks, obj, nu)
    else:
        _lambda_disc(lam, blocks, obj, m, lam_record)
    return lam


def _lambda_exact(lam, blocks, obj, nu):
    """An exact candidate: real and positive (exact sign), its conjugate simple in block N-1."""
    v, nu2 = obj.value, lam.nu2
    if blocks[nu2].derived_from is None and nu2 != nu:
        keys = [k for k, x in enumerate(blocks[nu2].roots) if x.value == v.conj()]
        lam.partner = (nu2, ("e", keys[0]) if keys else None)
    lam.info["value"], lam.info["exact"] = _exact_str(v), True
    if not v.is_real() or _sign(v, "c1_spectrum") <= 0:
        lam.problems.append("not real positive")
    else:
        lam.value = obj.q if obj.q is not None else tuple(Fraction(t, 1 << 512) for t in enclose_grid(v, 512)[:2])
    pm = sum(x.mult for x in blocks[nu2].roots if x.value == v.conj()) if v.is_real() else 0
    lam.info["multiplicity_block_N-1"] = pm
    lam.problems += ["partner multiplicity"] if pm != 1 else []


def _lambda_disc(lam, blocks, obj, m, lam_record):
    """A disc candidate: proven real (real_proven) and positive (the disc lies in x > 0); its
    partner in block N-1 is its conjugate only through a derived block."""
    f, i = obj
    lam.info["exact"] = False
    real = f.is_real_root(i) if f.ok else None
    if real is False:
        lam.problems.append("not real")
    elif real is None or f.discs[i][0] - f.discs[i][2] <= 0:
        lam.undecided.append("real positive")
    else:
        lam.value = (f.discs[i][0] - f.discs[i][2], f.discs[i][0] + f.discs[i][2])
        lam.info.update(lam_record["display"])                                 # its display
    if blocks[lam.nu2].derived_from != lam.nu1 and lam.nu2 != lam.nu1:
        lam.undecided.append("partner not derived")
    lam.info["multiplicity_block_N-1"] = m


def _dominance(items, lam):
    """|root| < lambda for every eigenvalue other than 1 and lambda (and its partner)."""
    if lam.value is None:
        return []
    if isinstance(lam.value, tuple) and not lam.value[1] < 1:
        lam.undecided.append("lambda < 1")
    return [_lt_lambda(kind, obj, lam.value, "c1_spectrum") for nu, key, kind, obj, m in items
            if not _exact_is(kind, obj, ONE) and m - lam.is_lambda(nu, key) > 0]


def _below_quarter(items, lam):
    """eta = 1/4 (multiplicity, Fourier indices) and |root| < 1/4 for every other eigenvalue except
    1 and lambda: (eta multiplicity, eta's nus, per-nu verdict, the other roots by nu, verdicts)."""
    eta = [(nu, m) for nu, key, kind, obj, m in items if _exact_is(kind, obj, QUARTER)]
    eta_mult, eta_nus = sum(m for _, m in eta), sorted({nu for nu, _ in eta})
    per_nu_bound, others, lt4 = {}, {}, []
    for nu, key, kind, obj, m in items:
        if _exact_is(kind, obj, ONE) or _exact_is(kind, obj, QUARTER) or (lam.is_lambda(nu, key) and m == 1):
            continue
        others.setdefault(nu, []).append((kind, obj))
        res = _lt(kind, obj, QUARTER, "bounded_curvature_spectrum")
        lt4.append(res)
        prev = per_nu_bound.get(nu, True)
        per_nu_bound[nu] = False if res is False or prev is False else ("inconclusive" if res is None else prev)
    return eta_mult, eta_nus, per_nu_bound, others, lt4


def _check_bounds(blocks, others):
    """Every block's recorded max_other_modulus (>= 0): a proven bound, attained up to TIGHT."""
    bn = "bounded_curvature_spectrum"
    for b in blocks:
        bound, mine = b.bound, others.get(b.nu, [])
        _expect(all(_covered(k, o, bound, bn) for k, o in mine), bn,
                f"block {b.nu}: recorded max_other_modulus {_short(bound)} is not an upper bound of the moduli")
        low = bound / (1 + TIGHT)                       # (once per block: each disc keeps its comparisons with it)
        if all(k == "exact" or o[0].ok for k, o in mine):
            _expect(any(_attains(k, o, low, bn) for k, o in mine) if mine else bound == 0, bn,
                    f"block {b.nu}: recorded max_other_modulus {_short(bound)} exceeds the largest modulus")


def _c1_claims(blocks, items, lam, dominance, conv, structure):
    """c1_spectrum and geometric_multiplicity_half; returns (their entries, c1, lambda = 1/2 exactly)."""
    nu1, nu2 = lam.nu1, lam.nu2
    geo = {nu: blocks[nu].jordan[str(HALF)]["nullities"][0] if str(HALF) in blocks[nu].jordan else 0
           for nu in sorted({nu1, nu2})}
    c1 = (False if lam.problems or False in dominance or conv is False else
          "inconclusive" if lam.undecided or None in dominance or not structure or conv is not True else True)
    lam_exact = lam.info.get("exact") is True and lam.value == HALF
    sub_mult = (sum(m for nu, key, kind, obj, m in items if _exact_is(kind, obj, lam.value))
                if isinstance(lam.value, Fraction) else 2 if lam.value is not None and c1 is True else 0)
    lam_geo = {str(k): v for k, v in geo.items()} if lam_exact else {str(k): 1 for k in geo} if c1 is True else {}
    out = {"c1_spectrum": (c1, {"lambda": lam.info, "algebraic_multiplicity": sub_mult,
                                "geometric_multiplicity": lam_geo, "fourier_indices": sorted({nu1, nu2})}),
           "geometric_multiplicity_half": (all(v == 1 for v in geo.values()) and lam_exact,
                                           {"nullity": {str(k): v for k, v in geo.items()}})}
    return out, c1, lam_exact


def _curvature_claims(blocks, N, c1, lam, lam_exact, eta_mult, eta_nus, lt4):
    """bounded_curvature_spectrum, eta_multiplicity and jordan_eta."""
    need = {0} if N == 3 else {0, 2 % N, (N - 2) % N}
    hard = (c1 is False or (not lam_exact and lam.value is not None) or not need <= set(eta_nus)
            or (N >= 4 and eta_mult < 3) or False in lt4)
    soft = c1 not in (True, False) or (not lam_exact and lam.value is None) or None in lt4
    jordan = {str(b.nu): b.jordan[str(QUARTER)] for b in blocks if str(QUARTER) in b.jordan}
    expected = 2 * N - 4 if N % 2 else 2 * N - 3
    return {
        "bounded_curvature_spectrum": (False if hard else "inconclusive" if soft else True, {
            "eta": "1/4", "eta_multiplicity": eta_mult, "eta_fourier_indices": eta_nus,
            "required_fourier_indices": sorted(need),
            "jordan_blocks_eta": {k: v["jordan_blocks"] for k, v in jordan.items()}}),
        "eta_multiplicity": (eta_mult == expected, {"multiplicity": eta_mult, "remark_5_1": expected,
                                                    "per_nu": {str(b.nu): b.multiplicity(QUARTER) for b in blocks}}),
        "jordan_eta": (True, {
            "per_nu": {k: {key: v[key] for key in ("nullities", "jordan_blocks", "pieces")} for k, v in jordan.items()},
            "semisimple": all(s == 1 for v in jordan.values() for s in v["jordan_blocks"])})}


def _condition4_claim(r, blocks, per_nu_bound):
    """condition4_vs_spectrum: where Condition 4 holds, the eigenvalue bound it stands for holds."""
    c4, per_nu = _condition4(r), {}
    for b in blocks:
        k3 = next((k for k, p in enumerate(b.pieces) if 2 in p), None)
        per_nu[str(b.nu)] = {"condition": c4[b.nu], "spectral_bound": per_nu_bound.get(b.nu, True),
                             "K3_eta_multiplicity": sum(x.by_piece.get(k3, 0) for x in b.roots if x.q == QUARTER)}
    held = [v["spectral_bound"] for v in per_nu.values() if v["condition"] == "holds"]
    c4_result = False if False in held else "inconclusive" if any(h not in (True, False) for h in held) else True
    return (c4_result, {"condition": "4.b" if r.N == 3 else "4.a",
                        "condition_result": all(v == "holds" for v in c4.values()), "per_nu": per_nu})


def _analyse(r, blocks, lam_record):
    """Every spectral claim from the replayed blocks: {name: (result, values)}."""
    N = r.N
    structure = all(f.ok for b in blocks for f in b.factors)
    items = _eigenvalues(blocks, N)
    conv, one, bad_rows = _convergence(r, items, structure)
    lam = _pick_lambda(blocks, items, lam_record, N)
    dominance = _dominance(items, lam)
    eta_mult, eta_nus, per_nu_bound, others, lt4 = _below_quarter(items, lam)
    _check_bounds(blocks, others)
    out = {"block_spectra": (True if structure else "inconclusive",
                             {"multiplicities_sum_to_43": True,
                              "derived_by_conjugation": [b.nu for b in blocks if b.derived_from is not None]}),
           "eigenvector_1": (not bad_rows, {"rows_not_summing_to_1": bad_rows}),
           "convergence": (conv, {"one": one})}
    c1_out, c1, lam_exact = _c1_claims(blocks, items, lam, dominance, conv, structure)
    out.update(c1_out)
    out.update(_curvature_claims(blocks, N, c1, lam, lam_exact, eta_mult, eta_nus, lt4))
    out["condition4_vs_spectrum"] = _condition4_claim(r, blocks, per_nu_bound)
    return out


def _check_derivations(recs, real, N):
    """A block recorded as derived must be the conjugate of block N - nu, recomputed, with real weights."""
    for rec in recs:
        if rec.derived or rec.derived_from is not None:
            _expect(real, "block_spectra", f"block {rec.nu}: recorded as derived by conjugation, but the weights "
                                           "are not all real")
            _expect(rec.derived is True and rec.derived_from == (N - rec.nu) % N != rec.nu
                    and not recs[rec.derived_from].derived, "block_spectra",
                    f"block {rec.nu}: must be derived from the recomputed block N - nu")


def _replay_jordan(r, recorded, b):
    """Step 7 for a recomputed block: its Jordan data of 1/4 and 1/2 must be the recorded ones."""
    for mu in (QUARTER, HALF):
        if b.multiplicity(mu):
            b.jordan[str(mu)] = _jordan(r.block(b.nu).rows, b, mu, r.F)
    for mu, claim in (("1/4", "jordan_eta"), ("1/2", "geometric_multiplicity_half")):
        _expect(canonical_json(recorded.get(mu)) == canonical_json(b.jordan.get(mu)), claim,
                f"block {b.nu}: recorded Jordan data of {mu} {_short(recorded.get(mu))} does not replay: "
                f"{b.jordan.get(mu)}")
    _expect(set(recorded) == set(b.jordan), "jordan_eta", f"block {b.nu}: unexpected Jordan data")


def _state(r):
    """Replay the spectrum data once per Replay object; {claim name: (result, values)}."""
    if "spectrum" in r.cache:
        return r.cache["spectrum"]
    F, N = r.F, r.N
    data = r.content.get("spectrum")
    entries, p, w = _read_header(data, F, N)
    dec = _Decoder(F)
    recs = [_read_block(e, nu, N, dec) for nu, e in enumerate(entries)]
    lam_record = _read_lambda(array(r.content.get("claims"), "claims"))
    real = all(x == x.conj() for family in ("alpha", "beta", "gamma") for x in r.weights.values[family])
    _check_derivations(recs, real, N)
    _expect(data["real_weights"] == real, "block_spectra", "recorded real_weights is wrong")
    mod = _Modular(p, w, F.M)
    _expect(mod.valid, "block_spectra", f"modular image: p = {p} is not a prime = 1 mod {F.M}, or its zeta image "
                                        "has not order M")
    blocks = [None] * N
    for rec in recs:
        if not rec.derived:
            blocks[rec.nu] = _replay_source(r, rec, mod)
            _replay_jordan(r, rec.jordan, blocks[rec.nu])
    for rec in recs:
        if rec.derived:
            blocks[rec.nu] = _replay_derived(rec, recs[rec.derived_from], blocks[rec.derived_from])
    out = _analyse(r, blocks, lam_record)
    _expect(canonical_json(data["eta_multiplicity"]) == canonical_json(out["eta_multiplicity"][1]["multiplicity"])
            and canonical_json(data["eta_fourier_indices"])
            == canonical_json(out["bounded_curvature_spectrum"][1]["eta_fourier_indices"]),
            "eta_multiplicity", "the spectrum data's eta multiplicity or Fourier indices do not replay")
    r.cache["spectrum"] = out
    return out


_FREE_TEXT = {"condition4_vs_spectrum": ("notes",)}


def _difference(a, b, path="values"):
    """The first place where the recorded a and the replayed b differ, for the message."""
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b), key=str):
            if k not in a or k not in b or canonical_json(a[k]) != canonical_json(b[k]):
                return _difference(a.get(k), b.get(k), f"{path}.{k}")
    return f"{path}: recorded {_short(repr(a))}, replay gives {_short(repr(b))}"


def replay_spectrum_claim(r, claim):
    """Replay one spectral claim: its recorded values must be the replayed ones; returns the result."""
    name = claim["name"]
    result, values = _state(r)[name]
    recorded = mapping(claim.get("values", {}), f"claim {name}: values")
    recorded = {k: v for k, v in recorded.items() if k not in _FREE_TEXT.get(name, ())}
    if canonical_json(recorded) != canonical_json(values):
        _fail(name, _difference(recorded, values))
    return result


REPLAY_SPECTRUM = {name: replay_spectrum_claim for name in (
    "block_spectra", "eigenvector_1", "convergence", "c1_spectrum", "geometric_multiplicity_half",
    "bounded_curvature_spectrum", "eta_multiplicity", "jordan_eta", "condition4_vs_spectrum")}


def check_spectrum_summary(content, results):
    """The spectral keys of the summary against the replayed claims.  Call after the claims were
    replayed (as ``verify_file`` does): their values are then the replayed ones, and every block's
    ``max_other_modulus`` a proven bound, so the summary's must be their maximum."""
    keys = ("convergence", "c1_spectrum", "bounded_curvature_spectrum", "subdominant", "subdominant_multiplicity",
            "eta_multiplicity", "max_other_modulus")
    s = mapping(content.get("summary"), "summary", keys)
    for key in ("convergence", "c1_spectrum", "bounded_curvature_spectrum", "eta_multiplicity"):
        _expect(key in results, key, "is missing")
    values = {c["name"]: c["values"] for c in content["claims"]}
    top = max((decimal(b["max_other_modulus"], f"summary: block {nu} max_other_modulus", nonnegative=True)
               for nu, b in enumerate(content["spectrum"]["blocks"])), default=Fraction(0))
    expected = {"convergence": results["convergence"] is True, "c1_spectrum": results["c1_spectrum"] is True,
                "bounded_curvature_spectrum": results["bounded_curvature_spectrum"] is True,
                "subdominant": values["c1_spectrum"]["lambda"].get("value", ""),
                "subdominant_multiplicity": values["c1_spectrum"]["algebraic_multiplicity"],
                "eta_multiplicity": values["eta_multiplicity"]["multiplicity"]}
    for key, v in expected.items():
        if canonical_json(s[key]) != canonical_json(v):
            raise CheckFailure(f"summary: {key} is {str(s[key])[:80]!r}, the replayed claims give {v!r}")
    if decimal(s["max_other_modulus"], "summary: max_other_modulus", nonnegative=True) != top:
        raise CheckFailure(f"summary: max_other_modulus {_short(s['max_other_modulus'])} is not the largest "
                           f"of the blocks' replayed bounds ({top})")
