"""Checker: replay of the spectrum part of a certificate (``content["spectrum"]`` and the claims
of :mod:`certify.spectrum`), without searching and without trusting any recorded number.

Trusted: the model (blocks recomputed by :func:`certify.blocks.fourier_block` through
``Replay.block``), the exact field :mod:`certify.field`, the exact polynomial helpers of
:mod:`certify.spectrum` (``poly_mul``, ``poly_divmod``, ``poly_eval``, ``poly_gcd``, ``poly_deriv``),
mpmath's interval ``iv`` (through :func:`certify.intervals.enclose_grid`) and Smith's theorem.  No
python-flint ball arithmetic (arb/acb) or modular polynomial (nmod) is used, not even indirectly
through the field's ``to_acb``/``sign``; no float decides anything.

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
   every c, r in the recorded balls).  The discs of a factor of degree d are pairwise disjoint
   ((rho_i + rho_j)^2 < |z_i - z_j|^2, exact) and d^2 |f(z_i)|^2 <= rho_i^2 prod_{j != i} |z_i - z_j|^2,
   with |f(z_i)| bounded above by fixed-point interval Horner on enclosures of the coefficients
   (mpmath ``iv`` cos/sin rounded outward, exact integers) and the product of distances exact:
   by Smith's theorem each disc holds exactly one root (a radius larger than needed is accepted: the
   disc is still valid).  ``modulus_upper`` >= |z| + rho and ``real_proven`` (real coefficients and a
   real centre) are re-derived;
6. **derived blocks**: a block recorded as the conjugate of block N - nu is allowed only if every
   weight is exactly real; it records only its eigenvalues (exact roots, factor degrees and
   multiplicities, discs) and Jordan data, which must be the conjugates of the source block's
   (replayed) ones; its pieces and factors are the source's, conjugated;
7. **Jordan data** of 1/4 and 1/2: the subspace E (pieces between the pieces having mu, module
   docstring 6 of :mod:`certify.spectrum`) is recomputed, and the nullities of (A_E - mu I)^k by
   exact Gaussian elimination;
8. the 42N+1 eigenvalues of S^[N] (one centre zero removed per nu != 0), and each block's recorded
   ``max_other_modulus``: an upper bound of the moduli it covers (exact, from the discs), attained
   within a relative 10^-9 when all those roots are resolved.

Every spectral claim is then recomputed from these facts, decision by decision as in
:func:`certify.spectrum.analyse_spectrum`, together with the claim's recorded ``values`` (free
text is not compared).  Modulus comparisons with a rational t are exact: D(z, rho) lies in
|x| < t iff rho < t and |z|^2 < (t - rho)^2, outside iff |z|^2 >= (t + rho)^2; an exact irrational
v by the sign of the exact real |v|^2 - t^2 (zero test, then intervals).  The subdominant
candidate lambda is the one the ``c1_spectrum`` values name (not searched): the replayed strict
dominance proves the choice.  A mismatch raises :class:`certify.replay.CheckFailure` naming the claim.
"""

from fractions import Fraction
from math import isqrt

from .encode import canonical_json
from .intervals import enclose_grid
from .numtheory import is_prime, prime_factors
from .replay import CheckFailure
from .spectrum import poly_deriv, poly_divmod, poly_eval, poly_gcd, poly_mul
from .topology import POINTS

__all__ = ["REPLAY_SPECTRUM", "check_spectrum_summary", "replay_spectrum_claim"]

HALF, QUARTER, ONE = Fraction(1, 2), Fraction(1, 4), Fraction(1)
SIZE = 43
TIGHT = Fraction(1, 10 ** 9)      # a recorded max modulus must be attained within this relative slack
MAX_PREC = 4096                   # precision cap (bits) of the Smith radius check
_NAMED = {(0,): "centre", (1, 3): "K1", (2, 4, 5, 6): "K3"}


def _fail(name, message):
    raise CheckFailure(f"claim {name}: {message}")


def _expect(ok, name, message):
    if not ok:
        _fail(name, message)


def _label(indices):
    return _NAMED.get(tuple(indices)) or "{" + ", ".join(
        "centre" if i == 0 else "({},{})".format(*POINTS[i - 1]) for i in indices) + "}"


def _exact_str(v):
    return str(v.to_fraction()) if v.is_rational() else str(v)


def _conj_poly(p):
    return [c.conj() for c in p]


class _Decoder:
    """Encoded exact numbers as elements of F (cached: the same values recur across pieces)."""

    def __init__(self, F):
        self.F, self.cache = F, {}

    def __call__(self, obj):
        """A rational "p/q", or {"M": M, "coeffs": [...]} with M the field's (as the producer writes)."""
        k = obj if isinstance(obj, str) else (obj["M"], tuple(obj["coeffs"]))
        if k not in self.cache:
            if isinstance(obj, str):
                self.cache[k] = self.F(Fraction(obj))
            elif obj["M"] == self.F.M and len(k[1]) <= self.F.degree:
                self.cache[k] = self.F.element([Fraction(c) for c in k[1]])
            else:
                raise CheckFailure(f"claim block_spectra: an exact value is not in the form reduced "
                                           f"in Q(zeta_{self.F.M})")
        return self.cache[k]


def _dyadic(pair):
    m, e = int(pair[0]), int(pair[1])
    return Fraction(m << e) if e >= 0 else Fraction(m, 1 << -e)


def _disc(d):
    """A recorded disc as (x, y, rho) (step 5 of the module docstring); a ball is {"mid": [m, e],
    "rad": [r, f]}, the interval m 2^e -+ r 2^f (:func:`certify.encode.decode_ball`)."""
    re, im, rad = d["centre"]["re"], d["centre"]["im"], d["radius"]
    return (_dyadic(re["mid"]), _dyadic(im["mid"]),
            _dyadic(rad["mid"]) + abs(_dyadic(rad["rad"])) + abs(_dyadic(re["rad"])) + abs(_dyadic(im["rad"])))


def _sign(v, name):
    """The sign of an exact real cyclotomic number: exact zero test, then intervals of rising precision."""
    if v.is_zero():
        return 0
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
        out = []
        for c in f:
            total = 0
            for k, q in enumerate(c.coefficients()):
                if q:
                    if q.denominator % self.p == 0:
                        return None
                    total += q.numerator * pow(q.denominator, -1, self.p) * self.powers[k]
            out.append(total % self.p)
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
    2^-P, lowest first) and dyadic x, y: Horner in integers, rounded outward to 2^-P each step."""
    e = max(x.denominator, y.denominator).bit_length() - 1        # x = X 2^-e, y = Y 2^-e
    X, Y = int(x * (1 << e)), int(y * (1 << e))
    a0 = a1 = 1 << P
    b0 = b1 = 0
    for cl, ch, dl, dh in reversed(boxes[:-1]):
        ax, bx = sorted((a0 * X, a1 * X)), sorted((b0 * X, b1 * X))       # (a + ib)(X + iY)
        ay, by = sorted((a0 * Y, a1 * Y)), sorted((b0 * Y, b1 * Y))
        a0, a1 = ((ax[0] - by[1]) >> e) + cl, -((by[0] - ax[1]) >> e) + ch
        b0, b1 = ((ay[0] + bx[0]) >> e) + dl, -((-ay[1] - bx[1]) >> e) + dh
    return Fraction(max(-a0, a1) ** 2 + max(-b0, b1) ** 2, 1 << (2 * P))


def _smith_failure(coeffs, discs, prec):
    """None if the discs [(x, y, rho)] are pairwise disjoint Smith discs of the monic f, else why not."""
    d = len(coeffs) - 1
    if len(discs) != d:
        return f"{len(discs)} discs recorded for a factor of degree {d}"
    if not all(all(t.denominator & (t.denominator - 1) == 0 for t in disc[:2]) for disc in discs):
        return "a disc centre is not a dyadic number"
    dist2 = [[(xi - xj) ** 2 + (yi - yj) ** 2 for xj, yj, _ in discs] for xi, yi, _ in discs]
    for i in range(d):
        for j in range(i + 1, d):
            if not (discs[i][2] + discs[j][2]) ** 2 < dist2[i][j]:
                return f"discs {i} and {j} are not disjoint"
    todo, P = list(range(d)), max(int(prec or 64), 64) + 64
    while todo and P <= MAX_PREC:
        boxes = [enclose_grid(c, P) for c in coeffs]
        still = []
        for i in todo:
            den = Fraction(1)
            for j in range(d):
                if j != i:
                    den *= dist2[i][j]
            x, y, rho = discs[i]
            if not d * d * _abs2_upper(boxes, x, y, P) <= rho * rho * den:
                still.append(i)
        todo, P = still, 2 * P
    return f"disc {todo[0]}: Smith's radius exceeds the recorded radius" if todo else None


# ------------------------------------------------------------------------ replayed spectrum facts
class _Root:
    """An exact eigenvalue of a block: value, its rational value (or None), multiplicity, by piece."""

    def __init__(self, value, mult, by_piece):
        self.value, self.mult, self.by_piece = value, mult, by_piece
        self.q = value.to_fraction() if value.is_rational() else None
        self.abs = abs(self.q) if self.q is not None else None

    def conjugate(self):
        return _Root(self.value.conj(), self.mult, self.by_piece)

    def cmp_modulus(self, t, name):
        """The sign of |v| - t (t a rational >= 0), exactly."""
        if self.q is not None:
            return (self.abs > t) - (self.abs < t)
        return _sign(self.value * self.value.conj() - t * t, name)


class _Factor:
    def __init__(self, coeffs, mult, discs, real, cc=None):
        self.coeffs, self.mult, self.discs, self.real = coeffs, mult, discs, real
        self.cc = cc or [x * x + y * y for x, y, _ in discs]         # |centre|^2
        self.ok = bool(discs)

    @property
    def degree(self):
        return len(self.coeffs) - 1

    def conjugate(self):
        return _Factor(_conj_poly(self.coeffs), self.mult, [(x, -y, r) for x, y, r in self.discs], self.real, self.cc)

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
    0), det(x I - A) = sum_k (-1)^k e_k x^(n-k).  (Tested against :func:`certify.spectrum.charpoly`.)"""
    n = len(A)
    if n == 1:
        return [-A[0][0], F.one]
    if n == 2:
        return [A[0][0] * A[1][1] - A[0][1] * A[1][0], -(A[0][0] + A[1][1]), F.one]
    cols = [[(t, A[t][j]) for t in range(n) if not A[t][j].is_zero()] for j in range(n)]
    p, B = [sum((A[i][i] for i in range(n)), F.zero)], A
    for k in range(2, n):                                      # B = A^k
        B = [[sum((row[t] * a for t, a in cols[j]), F.zero) for j in range(n)] for row in B]
        p.append(sum((B[i][i] for i in range(n)), F.zero))
    p.append(sum((B[i][t] * a for i in range(n) for t, a in cols[i]), F.zero))     # tr(A^(n-1) A)
    e = [F.one]
    for k in range(1, n + 1):
        acc = F.zero
        for i in range(1, k + 1):
            acc = acc + e[k - i] * p[i - 1] if i % 2 else acc - e[k - i] * p[i - 1]
        e.append(acc * Fraction(1, k))
    return [e[n - j] if (n - j) % 2 == 0 else -e[n - j] for j in range(n + 1)]


def _deflate(p, v):
    """(m, p / (x - v)^m) with m the exact multiplicity of the root v of p."""
    m = 0
    while len(p) > 1 and poly_eval(p, v).is_zero():
        p, m = poly_divmod(p, [-v, v.field.one])[0], m + 1
    return m, p


def _replay_source(r, e, dec, mod):
    """Replay one recomputed block (steps 1-5 of the module docstring); returns a _Block."""
    name, nu = "block_spectra", e["nu"]
    where = f"block {nu}"
    F, rows = r.F, r.block(nu).rows
    pieces = [list(p["indices"]) for p in e["pieces"]]
    piece_of = {}
    for k, piece in enumerate(pieces):
        for i in piece:
            _expect(isinstance(i, int) and 0 <= i < SIZE and i not in piece_of, name,
                    f"{where}: the pieces do not partition 0..42 (index {i!r})")
            piece_of[i] = k
    _expect(len(piece_of) == SIZE, name, f"{where}: the pieces do not cover 0..42")
    deps = [set() for _ in pieces]
    for i, row in enumerate(rows):
        for j in [j for j, x in enumerate(row) if not x.is_zero()]:
            a, b = piece_of[i], piece_of[j]
            if b > a:
                _fail(name, f"{where}: entry ({i}, {j}) is nonzero but piece {b} is listed after piece {a}: "
                            "the pieces are not in dependency order")
            if a != b:
                deps[a].add(b)
    _expect(e["centre_row_zero"] == all(x.is_zero() for x in rows[0]), name, f"{where}: centre_row_zero is wrong")
    polys = []
    for k, p in enumerate(e["pieces"]):
        _expect(p["label"] == _label(pieces[k]), name, f"{where}: piece {k}: recorded label differs from the block's")
        cp = _charpoly([[rows[i][j] for j in pieces[k]] for i in pieces[k]], F)
        _expect(len(p["charpoly"]) == len(cp) and all(dec(o).poly == c.poly for o, c in zip(p["charpoly"], cp)), name,
                f"{where}: piece {k} ({p['label']}): recorded characteristic polynomial differs from the exact one")
        polys.append(cp)

    # exact roots, with their multiplicity in every piece (exact deflation); rest[k] = R_k
    roots, rest, linear = [], list(polys), {}
    for k, p in enumerate(polys):
        if len(p) == 2:                          # a piece x - v: its root v, once
            linear.setdefault(-p[0], []).append(k)
    for x in e["exact_roots"]:
        v, m = dec(x["value"]), x["multiplicity"]
        vs = _exact_str(v)
        _expect(x["value_str"] == vs, name, f"{where}: exact root {x['value_str']}: value_str differs from the value")
        _expect(all(v != y.value for y in roots), name, f"{where}: exact root {vs} is listed twice")
        by_piece = {int(k): mk for k, mk in x["by_piece"].items()}
        _expect(all(0 <= k < len(pieces) for k in by_piece), name, f"{where}: exact root {vs}: unknown piece")
        hits = {k: 1 for k in linear.get(v, [])}
        for k, p in enumerate(rest):
            if len(polys[k]) == 2:
                rest[k] = [F.one] if k in hits else p
            else:
                hits[k], rest[k] = _deflate(p, v)
        for k in set(hits) | set(by_piece):
            if hits.get(k, 0) != by_piece.get(k, 0):
                _fail(name, f"{where}: exact root {vs}: recorded multiplicity {by_piece.get(k, 0)} in piece {k} "
                            f"({_label(pieces[k])}), replay gives {hits.get(k, 0)}")
        _expect(m == sum(by_piece.values()) >= 1, name,
                f"{where}: recorded multiplicity of {vs} is {m}, replay gives {sum(by_piece.values())}")
        roots.append(_Root(v, m, by_piece))

    # factors: monic, free of exact roots, squarefree, pairwise coprime, Smith discs
    factors = []
    for n, fd in enumerate(e["factors"]):
        what = f"{where}: factor {n}"
        f = [dec(c) for c in fd["coeffs"]]
        d, k = len(f) - 1, fd["multiplicity"]
        _expect(d >= 1 and f[-1] == F.one and fd["degree"] == d, name, f"{what}: not monic of the recorded degree")
        _expect(isinstance(k, int) and k >= 1, name, f"{what}: invalid multiplicity {k!r}")
        real = _conj_poly(f) == f
        _expect(fd["real_coefficients"] == real, name, f"{what}: real_coefficients is wrong")
        _expect(fd["sources"] and all(0 <= s < len(rest) and not poly_divmod(rest[s], f)[1] for s in fd["sources"]),
                name, f"{what}: does not divide the characteristic polynomials of its sources {fd['sources']}")
        for x in roots:
            _expect(not poly_eval(f, x.value).is_zero(), name, f"{what}: has the exact root {_exact_str(x.value)}")
        _expect(_coprime(mod, f, poly_deriv(f)), name, f"{what}: not squarefree")
        for m2, g in enumerate(factors):
            _expect(_coprime(mod, f, g.coeffs), name, f"{what}: not coprime with factor {m2}")
        discs = [_disc(dd) for dd in fd["discs"]]
        if fd["discs_disjoint"]:
            why = _smith_failure(f, discs, fd["prec"])
            _expect(why is None, name, f"{what}: {why}")
        else:
            _expect(not discs, name, f"{what}: discs recorded although marked not disjoint")
        factor = _Factor(f, k, discs, real)
        for i, dd in enumerate(fd["discs"]):
            x, y, rho = discs[i]
            mu = Fraction(dd["modulus_upper"])
            _expect(mu >= rho and (mu - rho) ** 2 >= x * x + y * y, name,
                    f"{what}: disc {i}: recorded modulus_upper {dd['modulus_upper']} < |centre| + radius")
            _expect(dd["real_proven"] == (factor.is_real_root(i) is True), name,
                    f"{what}: disc {i}: recorded real_proven {dd['real_proven']} does not replay")
        factors.append(factor)

    # prod_k R_k = prod_f f^mult: with the deflations above, the block's charpoly is the product
    lhs, rhs = [F.one], [F.one]
    for p in rest:
        lhs = poly_mul(lhs, p) if len(p) > 1 else lhs
    for g in factors:
        for _ in range(g.mult):
            rhs = poly_mul(rhs, g.coeffs)
    total = sum(x.mult for x in roots) + sum(g.mult * g.degree for g in factors)
    _expect(lhs == rhs, name, f"{where}: the recorded factorisation does not multiply back to the "
                              "characteristic polynomial")
    _expect(total == SIZE == e["multiplicity_total"], name,
            f"{where}: multiplicities sum to {total} (recorded {e['multiplicity_total']}), not 43")
    return _Block(nu, pieces, deps, roots, factors)


def _conj_view(e, dec, conj):
    """The eigenvalue part of a block's record (exact roots, factor degrees and multiplicities, discs)
    with every non-rational exact value decoded (and conjugated if ``conj``): what a derived block
    records, and what it must share with the conjugate of its source block."""
    def val(obj):
        return obj if isinstance(obj, str) else (dec(obj).conj() if conj else dec(obj))

    def ball(b, flip=1):
        return (flip * int(b["mid"][0]), int(b["mid"][1])), tuple(b["rad"])
    return {"roots": [(val(x["value"]), x["multiplicity"], x["by_piece"]) for x in e["exact_roots"]],
            "factors": [(fd["degree"], fd["multiplicity"], fd["sources"], fd["prec"],
                         fd["real_coefficients"], fd["discs_disjoint"],
                         [(ball(d["centre"]["re"]), ball(d["centre"]["im"], -1 if conj else 1), ball(d["radius"]),
                           d["modulus_upper"], d["real_proven"]) for d in fd["discs"]]) for fd in e["factors"]],
            "multiplicity_total": e["multiplicity_total"]}


def _replay_derived(e, src_entry, src, dec):
    """A block recorded as the conjugate of its source block (step 6; real weights checked before)."""
    name, nu = "block_spectra", e["nu"]
    _expect(_conj_view(e, dec, False) == _conj_view(src_entry, dec, True), name,
            f"block {nu}: recorded data is not the conjugate of block {src.nu}'s")
    out = _Block(nu, src.pieces, src.deps, [x.conjugate() for x in src.roots],
                 [f.conjugate() for f in src.factors], src.nu)
    for x, y in zip(e["exact_roots"], out.roots):
        _expect(x["value_str"] == _exact_str(y.value), name, f"block {nu}: value_str differs from the value")
    out.jordan = {mu: dict(d, derived_from=src.nu) for mu, d in src.jordan.items()}
    _expect(canonical_json(e["jordan"]) == canonical_json(out.jordan), name,
            f"block {nu}: Jordan data is not a copy of block {src.nu}'s")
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
    r, cc = f.discs[i][2], f.cc[i]
    return True if r < t and cc < (t - r) ** 2 else (False if cc >= (t + r) ** 2 else None)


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
    return bound >= f.discs[i][2] and (bound - f.discs[i][2]) ** 2 >= f.cc[i]


def _attains(kind, obj, low, name):
    """|root| >= low, proven."""
    if kind == "exact":
        return obj.cmp_modulus(low, name) >= 0
    f, i = obj
    return f.cc[i] >= (low + f.discs[i][2]) ** 2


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
    gamma = [(j, w) for j, w in enumerate(r.weights.values["gamma"]) if not w.is_zero()]
    for nu in range(N):
        C = sum((w * F.zeta(F.M // N * j * nu) for j, w in gamma), F.zero)       # C_nu of (3.2)
        opc = 1 + F.cos_turns(Fraction(nu, N))
        if C != C.conj():
            out[nu] = "fails"
        elif opc.is_zero():
            out[nu] = "holds" if C == Fraction(25, 64) else "undefined"
        else:
            s = _sign(Fraction(25, 64) - C - opc * Fraction(29, 2 ** 10), "condition4_vs_spectrum")
            out[nu] = "holds" if s >= 0 else "fails"
    return out


def _analyse(r, blocks, lam_record):
    """Every spectral claim from the replayed blocks: {name: (result, values)}."""
    N, F = r.N, r.F
    structure = all(f.ok for b in blocks for f in b.factors)
    items = []                                  # S^[N]: one centre zero removed per nu != 0
    for b in blocks:
        removed = b.nu == 0
        for key, kind, obj, m in b.items():
            if not removed and kind == "exact" and obj.q == 0:
                m, removed = m - 1, True
            if m:
                items.append((b.nu, key, kind, obj, m))
        _expect(removed, "block_spectra", f"block {b.nu}: no exact zero eigenvalue for the centre")
    _expect(sum(t[4] for t in items) == 42 * N + 1, "block_spectra", "S^[N] does not have 42N+1 eigenvalues")

    def exact_is(kind, obj, q):
        return kind == "exact" and obj.q == q

    # convergence
    one = [[nu, m] for nu, key, kind, obj, m in items if exact_is(kind, obj, ONE)]
    lt1 = [_lt(kind, obj, ONE, "convergence") for nu, key, kind, obj, m in items if not exact_is(kind, obj, ONE)]
    bad_rows = [i for i, row in enumerate(r.block(0).rows) if sum((x for x in row if not x.is_zero()), F.zero) != 1]
    conv = (False if one != [[0, 1]] or False in lt1 or bad_rows else
            "inconclusive" if None in lt1 or not structure else True)

    # the subdominant candidate lambda: as the certificate names it
    c1n, nu1, nu2 = "c1_spectrum", 1 % N, (N - 1) % N
    cands = [t for t in items if t[0] == nu1 and not exact_is(t[2], t[3], ONE)]
    lam, info, problems, undecided, lam_key, partner = None, {}, [], [], None, None
    if cands:
        if lam_record.get("exact") is True:
            pick = [t for t in cands if t[2] == "exact" and _exact_str(t[3].value) == lam_record.get("value")]
        elif "disc" in lam_record:              # the exact centre recorded lies in the disc meant
            cx, cy = Fraction(lam_record["disc"]["centre"][0]), Fraction(lam_record["disc"]["centre"][1])
            pick = [t for t in cands if t[2] == "disc" and t[3][0].ok and _in_disc(t[3][0].discs[t[3][1]], cx, cy)]
        else:
            pick = [max(cands, key=lambda t: _size_guide(t[2], t[3]))]
        _expect(len(pick) == 1, c1n, f"the recorded subdominant eigenvalue {lam_record.get('value')!r} is not "
                                     "one eigenvalue of block 1")
        nu, lam_key, kind, obj, m = pick[0]
        partner = (nu2, lam_key)
        info["multiplicity_block_1"] = m
        problems += ["multiplicity"] if m != 1 else []
        if kind == "exact":
            v = obj.value
            if blocks[nu2].derived_from is None and nu2 != nu:
                keys = [k for k, x in enumerate(blocks[nu2].roots) if x.value == v.conj()]
                partner = (nu2, ("e", keys[0]) if keys else None)
            info["value"], info["exact"] = _exact_str(v), True
            if not v.is_real() or _sign(v, c1n) <= 0:
                problems.append("not real positive")
            else:
                lam = obj.q if obj.q is not None else tuple(Fraction(t, 1 << 512) for t in enclose_grid(v, 512)[:2])
            pm = sum(x.mult for x in blocks[nu2].roots if x.value == v.conj()) if v.is_real() else 0
            info["multiplicity_block_N-1"] = pm
            problems += ["partner multiplicity"] if pm != 1 else []
        else:
            f, i = obj
            info["exact"] = False
            real = f.is_real_root(i) if f.ok else None
            if real is False:
                problems.append("not real")
            elif real is None or f.discs[i][0] - f.discs[i][2] <= 0:
                undecided.append("real positive")
            else:
                lam = (f.discs[i][0] - f.discs[i][2], f.discs[i][0] + f.discs[i][2])
                info.update({k: lam_record[k] for k in ("disc", "value") if k in lam_record})   # its display
            if blocks[nu2].derived_from != nu1 and nu2 != nu1:
                undecided.append("partner not derived")
            info["multiplicity_block_N-1"] = m
    else:
        problems.append("no candidate")

    def is_lambda(nu, key):
        return lam_key is not None and ((nu == nu1 and key == lam_key) or (nu, key) == partner)

    dominance = []
    if lam is not None:
        if isinstance(lam, tuple) and not lam[1] < 1:
            undecided.append("lambda < 1")
        dominance = [_lt_lambda(kind, obj, lam, c1n) for nu, key, kind, obj, m in items
                     if not exact_is(kind, obj, ONE) and m - is_lambda(nu, key) > 0]

    # eta = 1/4, and every other eigenvalue below 1/4
    eta = [(nu, m) for nu, key, kind, obj, m in items if exact_is(kind, obj, QUARTER)]
    eta_mult, eta_nus = sum(m for _, m in eta), sorted({nu for nu, _ in eta})
    per_nu_bound, others, lt4 = {}, {}, []
    for nu, key, kind, obj, m in items:
        if exact_is(kind, obj, ONE) or exact_is(kind, obj, QUARTER) or (is_lambda(nu, key) and m == 1):
            continue
        others.setdefault(nu, []).append((kind, obj))
        res = _lt(kind, obj, QUARTER, "bounded_curvature_spectrum")
        lt4.append(res)
        prev = per_nu_bound.get(nu, True)
        per_nu_bound[nu] = False if res is False or prev is False else ("inconclusive" if res is None else prev)

    # every block's recorded max_other_modulus: a proven bound, attained up to TIGHT
    bn = "bounded_curvature_spectrum"
    for b in blocks:
        bound = Fraction(r.content["spectrum"]["blocks"][b.nu]["max_other_modulus"])
        mine = others.get(b.nu, [])
        _expect(all(_covered(k, o, bound, bn) for k, o in mine), bn,
                f"block {b.nu}: recorded max_other_modulus {bound} is not an upper bound of the moduli")
        if all(k == "exact" or o[0].ok for k, o in mine):
            _expect(any(_attains(k, o, bound / (1 + TIGHT), bn) for k, o in mine) if mine else bound == 0, bn,
                    f"block {b.nu}: recorded max_other_modulus {bound} exceeds the largest modulus")

    out = {"block_spectra": (True if structure else "inconclusive",
                             {"multiplicities_sum_to_43": True,
                              "derived_by_conjugation": [b.nu for b in blocks if b.derived_from is not None]}),
           "eigenvector_1": (not bad_rows, {"rows_not_summing_to_1": bad_rows}),
           "convergence": (conv, {"one": one})}
    geo = {nu: blocks[nu].jordan[str(HALF)]["nullities"][0] if str(HALF) in blocks[nu].jordan else 0
           for nu in sorted({nu1, nu2})}
    c1 = (False if problems or False in dominance or conv is False else
          "inconclusive" if undecided or None in dominance or not structure or conv is not True else True)
    lam_exact = info.get("exact") is True and lam == HALF
    sub_mult = (sum(m for nu, key, kind, obj, m in items if exact_is(kind, obj, lam)) if isinstance(lam, Fraction)
                else 2 if lam is not None and c1 is True else 0)
    lam_geo = {str(k): v for k, v in geo.items()} if lam_exact else {str(k): 1 for k in geo} if c1 is True else {}
    out["c1_spectrum"] = (c1, {"lambda": info, "algebraic_multiplicity": sub_mult, "geometric_multiplicity": lam_geo,
                               "fourier_indices": sorted({nu1, nu2})})
    out["geometric_multiplicity_half"] = (all(v == 1 for v in geo.values()) and lam_exact,
                                          {"nullity": {str(k): v for k, v in geo.items()}})
    need = {0} if N == 3 else {0, 2 % N, (N - 2) % N}
    hard = (c1 is False or (not lam_exact and lam is not None) or not need <= set(eta_nus)
            or (N >= 4 and eta_mult < 3) or False in lt4)
    soft = c1 not in (True, False) or (not lam_exact and lam is None) or None in lt4
    jordan = {str(b.nu): b.jordan[str(QUARTER)] for b in blocks if str(QUARTER) in b.jordan}
    out["bounded_curvature_spectrum"] = (False if hard else "inconclusive" if soft else True, {
        "eta": "1/4", "eta_multiplicity": eta_mult, "eta_fourier_indices": eta_nus,
        "required_fourier_indices": sorted(need),
        "jordan_blocks_eta": {k: v["jordan_blocks"] for k, v in jordan.items()}})
    expected = 2 * N - 4 if N % 2 else 2 * N - 3
    out["eta_multiplicity"] = (eta_mult == expected, {"multiplicity": eta_mult, "remark_5_1": expected,
                                                      "per_nu": {str(b.nu): b.multiplicity(QUARTER) for b in blocks}})
    out["jordan_eta"] = (True, {
        "per_nu": {k: {key: v[key] for key in ("nullities", "jordan_blocks", "pieces")} for k, v in jordan.items()},
        "semisimple": all(s == 1 for v in jordan.values() for s in v["jordan_blocks"])})
    c4, per_nu = _condition4(r), {}
    for b in blocks:
        k3 = next((k for k, p in enumerate(b.pieces) if 2 in p), None)
        per_nu[str(b.nu)] = {"condition": c4[b.nu], "spectral_bound": per_nu_bound.get(b.nu, True),
                             "K3_eta_multiplicity": sum(x.by_piece.get(k3, 0) for x in b.roots if x.q == QUARTER)}
    held = [v["spectral_bound"] for v in per_nu.values() if v["condition"] == "holds"]
    c4_result = False if False in held else "inconclusive" if any(h not in (True, False) for h in held) else True
    out["condition4_vs_spectrum"] = (c4_result, {"condition": "4.b" if N == 3 else "4.a",
                                                 "condition_result": all(v == "holds" for v in c4.values()),
                                                 "per_nu": per_nu})
    return out


def _state(r):
    """Replay the spectrum data once per Replay object; {claim name: (result, values)}."""
    if "spectrum" in r.cache:
        return r.cache["spectrum"]
    data, F, N, name = r.content["spectrum"], r.F, r.N, "block_spectra"
    _expect(data["N"] == N and data["field_M"] == F.M and data["block_size"] == SIZE
            and data["eigenvalue_count"] == 42 * N + 1, name, "the spectrum header (N, field, sizes) is wrong")
    entries = data["blocks"]
    _expect([e["nu"] for e in entries] == list(range(N)), name, "blocks must be listed as nu = 0..N-1")
    real = all(w == w.conj() for family in ("alpha", "beta", "gamma") for w in r.weights.values[family])
    for e in entries:                           # derivations are legal (checked before any replay)
        if e["derived"] or e["derived_from"] is not None:
            _expect(real, name, f"block {e['nu']}: recorded as derived by conjugation, but the weights are "
                                "not all real")
            _expect(e["derived"] is True and e["derived_from"] == (N - e["nu"]) % N != e["nu"]
                    and not entries[e["derived_from"]]["derived"], name,
                    f"block {e['nu']}: must be derived from the recomputed block N - nu")
    _expect(data["real_weights"] == real, name, "recorded real_weights is wrong")
    mi = data["modular_image"]
    mod = _Modular(mi["p"], mi["zeta_image"], F.M)
    _expect(mod.valid, name, f"modular image: p = {mi['p']} is not a prime = 1 mod {F.M}, or its zeta image has "
                             "not order M")
    dec, blocks = _Decoder(F), [None] * N
    for e in entries:
        if not e["derived"]:
            b = blocks[e["nu"]] = _replay_source(r, e, dec, mod)
            for mu in (QUARTER, HALF):
                if b.multiplicity(mu):
                    b.jordan[str(mu)] = _jordan(r.block(b.nu).rows, b, mu, F)
            for mu, claim in (("1/4", "jordan_eta"), ("1/2", "geometric_multiplicity_half")):
                _expect(canonical_json(e["jordan"].get(mu)) == canonical_json(b.jordan.get(mu)), claim,
                        f"block {b.nu}: recorded Jordan data of {mu} {e['jordan'].get(mu)} does not replay: "
                        f"{b.jordan.get(mu)}")
            _expect(set(e["jordan"]) == set(b.jordan), "jordan_eta", f"block {b.nu}: unexpected Jordan data")
    for e in entries:
        if e["derived"]:
            blocks[e["nu"]] = _replay_derived(e, entries[e["derived_from"]], blocks[e["derived_from"]], dec)
    c1 = next((c for c in r.content["claims"] if c["name"] == "c1_spectrum"), {})
    out = _analyse(r, blocks, c1.get("values", {}).get("lambda", {}))
    _expect(data["eta_multiplicity"] == out["eta_multiplicity"][1]["multiplicity"] and
            data["eta_fourier_indices"] == out["bounded_curvature_spectrum"][1]["eta_fourier_indices"],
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
    return f"{path}: recorded {a!r}, replay gives {b!r}"


def replay_spectrum_claim(r, claim):
    """Replay one spectral claim: its recorded values must be the replayed ones; returns the result."""
    name = claim["name"]
    result, values = _state(r)[name]
    recorded = {k: v for k, v in claim.get("values", {}).items() if k not in _FREE_TEXT.get(name, ())}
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
    s = content["summary"]
    for key in ("convergence", "c1_spectrum", "bounded_curvature_spectrum", "eta_multiplicity"):
        _expect(key in results, key, "is missing")
    values = {c["name"]: c["values"] for c in content["claims"]}
    top = max((Fraction(b["max_other_modulus"]) for b in content["spectrum"]["blocks"]), default=Fraction(0))
    expected = {"convergence": results["convergence"] is True, "c1_spectrum": results["c1_spectrum"] is True,
                "bounded_curvature_spectrum": results["bounded_curvature_spectrum"] is True,
                "subdominant": values["c1_spectrum"]["lambda"].get("value", ""),
                "subdominant_multiplicity": values["c1_spectrum"]["algebraic_multiplicity"],
                "eta_multiplicity": values["eta_multiplicity"]["multiplicity"]}
    for key, v in expected.items():
        if canonical_json(s[key]) != canonical_json(v):
            raise CheckFailure(f"summary: {key} is {s[key]!r}, the replayed claims give {v!r}")
    if Fraction(s["max_other_modulus"]) != top:
        raise CheckFailure(f"summary: max_other_modulus {s['max_other_modulus']} is not the largest "
                           f"of the blocks' replayed bounds ({top})")
