"""Rigorous spectra of the Fourier blocks S-hat_nu and the spectral conditions of Sections 5.1-5.2.

What is proven, and how (no floating-point number decides anything here):

1. **Block structure.**  The dependency graph of a block (edge i -> j iff the entry (i, j)
   is exactly nonzero, decided by :meth:`CyclotomicNumber.is_zero`) is split into strongly
   connected components ("pieces", Tarjan).  Listed dependencies first, they make the block
   block-lower-triangular (checked entry by entry), so the characteristic polynomial of the
   block is the product of the pieces' characteristic polynomials (Section 4 does this for
   the 7x7 block (3.1) with K1 and K3, eq. (4.3)).
2. **Exact characteristic polynomials** of the pieces (Faddeev-LeVerrier over Q(zeta_M)).
3. **Exact roots and multiplicities.**  Candidate roots (0, +-1, +-1/2, ..., +-1/64 and the
   diagonal entries of single-point pieces) are tested by exact evaluation and deflated with
   their exact multiplicity.  The remainders are split into squarefree factors and made
   pairwise coprime across pieces, so a root of a factor of multiplicity k has algebraic
   multiplicity exactly k in the block; a linear factor gives an exact root.  Squarefreeness
   and coprimality are proven either by an exact modular certificate (the ring homomorphism
   zeta_M -> w into F_p, p = 1 mod M a proven prime, w of order M: if gcd(phi f, phi f') = 1 in
   F_p[x] then res(f, f') != 0, see :func:`modular_coprime`) or, when that test fails, by
   Yun's algorithm and Euclid's gcd over Q(zeta_M) (field inversions there are costly for
   large M, hence the modular test first).
4. **Enclosures of the other roots (Smith's theorem).**  For a monic squarefree factor f of
   degree d and distinct centres z_1..z_d, every root of f lies in the union of the discs
   D(z_i, d |f(z_i)| / prod_{j != i} |z_i - z_j|), and a connected component made of k discs
   holds exactly k roots.  The centres are exact dyadic numbers, the radii are rigorous Arb
   upper bounds rounded up to dyadic numbers, and the discs are checked to be pairwise
   disjoint in exact rational arithmetic: each disc holds exactly one root.  Precision is
   raised from 64 bits (doubling) up to ``max_prec``; at the cap the answer is
   "inconclusive", never an exception.
5. **Conjugate blocks.**  When every weight is real (:func:`certify.conditions.reality_claim`,
   exact), S-hat_{N-nu} = conj(S-hat_nu) entrywise, so the spectrum of block N-nu is the
   conjugate of that of block nu, with the same multiplicities and Jordan structure; such
   blocks are recorded as ``derived`` (with the reason) instead of being recomputed, with their
   eigenvalues only (their pieces and factors are the source block's, conjugated).
6. **Jordan structure** of an exact eigenvalue mu (1/4, and 1/2 in blocks 1, N-1): exact
   nullities of (S-hat_nu - mu I)^k.  With the pieces in dependency order, let E be the set
   of pieces that lie on a dependency path between pieces having mu as an eigenvalue (both
   ends included).  The generalized eigenspace of mu is isomorphic to that of the principal
   submatrix on E (the pieces outside E form triangular blocks on which mu is not an
   eigenvalue), so the nullities are ranks of small dense matrices over Q(zeta_M).
7. **Spectral conditions** over S^[N] = union of the blocks less one zero (the centre
   entry, (3.3)) per block nu != 0, i.e. 42N+1 eigenvalues: see :func:`analyse_spectrum`.

Modulus comparisons with a rational t are exact: a disc D(c, r) lies inside |z| < t iff
r < t and |c|^2 < (t - r)^2, and outside |z| < t iff |c|^2 >= (t + r)^2 (dyadic c, r).

>>> from certify.model.scheme import load_scheme
>>> from certify.model.blocks import fourier_blocks
>>> w = load_scheme("novara-romani").weights(5)
>>> res = analyse_spectrum(w, fourier_blocks(w))
>>> res.summary["bounded_curvature_spectrum"], res.summary["eta_multiplicity"]
(True, 6)
"""

from collections.abc import Sequence
from dataclasses import dataclass, field as dc_field
from fractions import Fraction
from functools import lru_cache
from itertools import combinations, permutations

from flint import acb, acb_poly, arb, ctx, fmpq, fmpq_poly, fmpz, nmod_poly

from .model.blocks import dependency_pieces
from .check.decisions import (bounded_curvature_verdict, c1_spectrum_verdict, convergence_verdict,
                              required_eta_indices)
from .conditions import Claim, condition_name, reality_claim, table3
from .encode import ball, exact
from .model.numtheory import is_prime, prime_factors
from .model.poly import (dot, element, poly_conj, poly_deg, poly_deriv, poly_div_exact, poly_eval,
                         poly_gcd, poly_monic, poly_mul, poly_sub)
from .model.topology import POINTS

__all__ = ["analyse_spectrum", "block_spectrum", "SpectrumResult", "BlockSpectrum", "ExactRoot",
           "BallFactor", "CANDIDATES", "charpoly", "squarefree_decomposition", "smith_discs", "nullities",
           "decimal_up"]

START_PREC = 64
CANDIDATES = tuple(Fraction(s, 2 ** k) for k in range(7) for s in (1, -1)) + (Fraction(0),)
_POINT_OF = ["centre"] + [f"({x},{y})" for x, y in POINTS]
_NAMED = {frozenset([0]): "centre",
          frozenset([1, 3]): "K1",                     # (1,0), (2,0)
          frozenset([2, 4, 5, 6]): "K3"}               # (1,1), (2,1), (2,2), (1,2)
HALF, QUARTER, ONE = Fraction(1, 2), Fraction(1, 4), Fraction(1)


def _linear(F, root):
    return [-F(root) if not hasattr(root, "field") else -root, F.one]


def _sign(perm):
    """The sign of a permutation (a tuple of 0..k-1), by counting inversions."""
    return -1 if sum(a > b for i, a in enumerate(perm) for b in perm[i + 1:]) % 2 else 1


_PERMUTATIONS = {k: [(perm, _sign(perm)) for perm in permutations(range(k))] for k in range(1, 5)}
LEIBNIZ_MAX = 4             # charpoly by principal minors (Leibniz) up to this size, Faddeev-LeVerrier beyond


def _principal_minors(matrix, k, F):
    """E_k = the sum of the k x k principal minors of the matrix, exactly: Leibniz's formula
    det = sum_perm sign(perm) prod_r a[r][perm(r)] on every k-subset of the indices, each product
    formed on the entries' polynomials in zeta (zero factors skipped) and the sum reduced once."""
    raw = fmpq_poly()
    for rows in combinations(range(len(matrix)), k):
        for perm, sign in _PERMUTATIONS[k]:
            term = None
            for r, c in zip(rows, perm):
                e = matrix[r][rows[c]]
                if e.is_zero():
                    term = None
                    break
                term = e.poly if term is None else term * e.poly
            if term is not None:
                raw = raw + term if sign > 0 else raw - term
    return element(F, raw)


def charpoly(matrix, F):
    """det(x I - A) of a square matrix of field elements, lowest degree first, exactly.

    Up to LEIBNIZ_MAX = 4 rows: det(x I - A) = sum_k (-1)^k E_k x^(n-k) with E_k the sums of the
    principal minors (:func:`_principal_minors`).  Larger: Faddeev-LeVerrier, M_k = A M_{k-1} +
    c_{n-k+1} I and c_{n-k} = -tr(A M_k) / k, every entry and trace a sum of products reduced once
    (:func:`certify.model.poly.dot`)."""
    n = len(matrix)
    if n == 1:
        return [-matrix[0][0], F.one]
    if n <= LEIBNIZ_MAX:
        coeffs = [F.zero] * (n + 1)
        coeffs[n] = F.one
        for k in range(1, n + 1):
            e = _principal_minors(matrix, k, F)
            coeffs[n - k] = -e if k % 2 else e
        return coeffs
    coeffs = [F.zero] * (n + 1)
    coeffs[n] = F.one
    row_nz = [[(t, a) for t, a in enumerate(row) if not a.is_zero()] for row in matrix]
    Mk = [[F.zero] * n for _ in range(n)]  # M_0 = 0
    for k in range(1, n + 1):
        c = coeffs[n - k + 1]
        Mk = [[dot(F, ((a, Mk[t][j]) for t, a in row_nz[i] if not Mk[t][j].is_zero())) for j in range(n)]
              for i in range(n)]
        for i in range(n):
            Mk[i][i] = Mk[i][i] + c
        tr = dot(F, ((a, Mk[t][i]) for i in range(n) for t, a in row_nz[i]))
        coeffs[n - k] = -tr * Fraction(1, k)
    return coeffs


def squarefree_decomposition(f):
    """Yun's algorithm over Q(zeta_M): [(g, k)] with f = lc(f) prod g^k, g monic squarefree, pairwise coprime."""
    f = poly_monic(f)
    if poly_deg(f) < 1:
        return []
    out = []
    df = poly_deriv(f)
    a = poly_gcd(f, df)
    b = poly_div_exact(f, a)
    c = poly_div_exact(df, a)
    d = poly_sub(c, poly_deriv(b))
    k = 1
    while poly_deg(b) > 0:
        a = poly_gcd(b, d) if d else b
        b_next = poly_div_exact(b, a)
        c = poly_div_exact(d, a) if d else []
        if poly_deg(a) > 0:
            out.append((a, k))
        b = b_next
        d = poly_sub(c, poly_deriv(b))
        k += 1
    check = [f[0].field.one]
    for g, m in out:
        for _ in range(m):
            check = poly_mul(check, g)
    if check != f:
        raise ArithmeticError("internal error: squarefree decomposition does not multiply back")
    return out


# ------------------------------------------------------------------------------------------
# Modular certificates of squarefreeness and coprimality
# ------------------------------------------------------------------------------------------
@lru_cache(maxsize=None)
def modular_image(M):
    """(p, w): a prime p = 1 mod M (p > 2^62, proven prime by flint and by a deterministic Miller-Rabin) and a
    primitive M-th root of unity w mod p (w^M = 1, w^(M/q) != 1 for every prime q | M).

    zeta_M -> w extends to a ring homomorphism phi from the elements of Q(zeta_M) whose
    coefficients have denominators prime to p onto F_p (Phi_M(w) = 0 mod p)."""
    k = (2 ** 62) // M + 1
    while not (fmpz(k * M + 1).is_prime() and is_prime(k * M + 1)):
        k += 1
    p = k * M + 1
    primes = prime_factors(M)
    a = 2
    while True:
        w = pow(a, (p - 1) // M, p)
        if all(pow(w, M // q, p) != 1 for q in primes):
            return p, w
        a += 1


def _reduce_poly(poly):
    """phi(poly) as an nmod_poly, or None if a denominator is divisible by p.

    A coefficient c = n(zeta_M) / d (n an integer polynomial, d its common denominator) maps to
    n(w) / d mod p; d is prime to p exactly when every coefficient's denominator is."""
    F = poly[0].field
    p, w = modular_image(F.M)
    out = []
    for c in poly:
        den = int(c.poly.denom())
        if den % p == 0:
            return None
        out.append(int(nmod_poly(c.poly.numer(), p)(w)) * pow(den, -1, p) % p)
    return nmod_poly(out, p)


def modular_coprime(f, g):
    """Exact sufficient test that monic f, g have no common root: gcd(phi f, phi g) = 1 in F_p[x].

    Proof: res(f, g) is an integer polynomial in the coefficients, so phi(res(f, g)) =
    res(phi f, phi g) (monic, degrees kept) is nonzero, hence res(f, g) != 0."""
    a, b = _reduce_poly(f), _reduce_poly(g)
    if a is None or b is None or a.degree() != poly_deg(f) or b.degree() != poly_deg(g):
        return False
    return a.gcd(b) == 1


def modular_squarefree(f):
    """Exact sufficient test that monic f is squarefree: gcd(phi f, phi f') = 1 in F_p[x] (p > deg f)."""
    a = _reduce_poly(f)
    if a is None or a.degree() != poly_deg(f):
        return False
    return a.gcd(a.derivative()) == 1


# ------------------------------------------------------------------------------------------
# Exact helpers
# ------------------------------------------------------------------------------------------
def _arb_to_fraction(x):
    """The midpoint of an arb, exactly, as a Fraction (m 2^e)."""
    m, e = x.mid().man_exp()
    m, e = int(m), int(e)
    return Fraction(m << e) if e >= 0 else Fraction(m, 1 << -e)


def _round_up_dyadic(q, bits=40):
    """A dyadic number >= q (q >= 0 a Fraction) with at most `bits` significant bits:
    ceil(q / 2^e) 2^e with e = bitlength(numerator) - bitlength(denominator) - bits, in integers."""
    if q <= 0:
        return Fraction(0)
    num, den = q.numerator, q.denominator
    e = num.bit_length() - den.bit_length() - bits
    if e >= 0:
        return Fraction(-(-num // (den << e)) << e)
    return Fraction(-(-(num << -e) // den), 1 << -e)


def decimal_up(q, digits=12):
    """A decimal string with `digits` significant digits whose value is >= q (q a Fraction >= 0)."""
    q = Fraction(q)
    if q <= 0:
        return "0"
    e = len(str(q.numerator // q.denominator)) - 1 if q >= 1 else -len(str(q.denominator // q.numerator))
    k = digits - 1 - e
    num, den = q.numerator, q.denominator
    while True:
        n = -(-(num * 10 ** k) // den) if k >= 0 else -(-num // (den * 10 ** -k))   # ceil(q 10^k)
        if len(str(n)) <= digits + 1:
            break
        k -= 1
    if k <= 0:
        return str(n * 10 ** (-k))
    s = str(n).rjust(k + 1, "0")
    out = s[:-k] + "." + s[-k:]
    return out.rstrip("0").rstrip(".") if "." in out else out


def _exact_str(v):
    if v.is_rational():
        return str(v.to_fraction())
    return str(v)


def _abs_sq(v):
    return v * v.conj()


def _mod_lt_exact(v, t):
    """|v| < t for an exact field element v and a rational t > 0: exact (proven sign)."""
    if v.is_rational():
        return abs(v.to_fraction()) < t
    return (_abs_sq(v) - Fraction(t) ** 2).sign() < 0


def _disc_mod_lt(c, r, t):
    """Decide |z| < t for the (unknown) point z of the closed disc D(c, r): True, False or None."""
    cc = c[0] * c[0] + c[1] * c[1]
    if r < t and cc < (t - r) ** 2:
        return True
    if cc >= (t + r) ** 2:
        return False
    return None


# ------------------------------------------------------------------------------------------
# Root discs (Smith's theorem)
# ------------------------------------------------------------------------------------------
def _fmpq(q):
    return fmpq(q.numerator, q.denominator)


def _acb_exact(c):
    """acb of an exact dyadic point (re, im) given as Fractions."""
    return acb(arb(fmpq(c[0].numerator, c[0].denominator)), arb(fmpq(c[1].numerator, c[1].denominator)))


def _durand_kerner(mids, prec, iterations=200):
    d = len(mids) - 1
    with ctx.workprec(prec):
        p = acb_poly(mids)
        z = [acb(0.4, 0.9) ** k for k in range(d)]
        for _ in range(iterations):
            new = []
            for i in range(d):
                den = acb(1)
                for j in range(d):
                    if j != i:
                        den *= z[i] - z[j]
                new.append(acb((z[i] - p(z[i]) / den).mid()))
            z = new
        return z


def smith_discs(coeffs, prec, real_coefficients=False):
    """Root discs of a monic polynomial with exact coefficients, at `prec` bits.

    Smith's theorem counts roots with multiplicity, so pairwise disjoint discs also prove
    that the polynomial is squarefree.

    Returns (centres, radii, disjoint): centres as (re, im) pairs of dyadic Fractions, radii
    dyadic Fractions that are rigorous upper bounds of Smith's radii
    d |f(z_i)| / prod_{j != i} |z_i - z_j| (Arb, with balls containing the exact coefficients),
    and whether the discs are pairwise disjoint (exact test).  Only the choice of centres is
    heuristic (acb_poly.roots, else Durand-Kerner); the bounds hold for any centres.
    If ``real_coefficients``, centres with tiny imaginary part are put on the real axis, so
    that a disjoint disc with a real centre is proven to hold a real root.
    """
    d = len(coeffs) - 1
    with ctx.workprec(prec):
        balls = [c.to_acb(prec) for c in coeffs]
        mids = [acb(b.mid()) for b in balls]
        try:
            approx = acb_poly(mids).roots(tol=arb(2) ** (8 - prec))
        except ValueError:
            approx = _durand_kerner(mids, prec)
        centres = []
        for z in approx:
            re, im = _arb_to_fraction(z.real), _arb_to_fraction(z.imag)
            if real_coefficients and abs(im) < Fraction(1, 2 ** (prec // 2)):
                im = Fraction(0)
            centres.append((re, im))
        if len(set(centres)) < d:
            return centres, [None] * d, False
        radii = []
        points = [_acb_exact(c) for c in centres]
        for i, z in enumerate(points):
            val = balls[-1]
            for b in reversed(balls[:-1]):
                val = val * z + b
            den = acb(1)
            for j, w in enumerate(points):
                if j != i:
                    den *= z - w
            low = den.abs_lower()
            if not low > 0:
                return centres, [None] * d, False
            bound = (val.abs_upper() * d / low).upper()
            radii.append(_round_up_dyadic(_arb_to_fraction(bound)))
    return centres, radii, _pairwise_disjoint(centres, radii)


def _pairwise_disjoint(centres, radii):
    """(r_i + r_j)^2 < |c_i - c_j|^2 for every pair: the closed discs are pairwise disjoint (exact, in
    flint's rationals)."""
    cs = [(_fmpq(a), _fmpq(b)) for a, b in centres]
    rs = [_fmpq(r) for r in radii]
    for i in range(len(cs)):
        for j in range(i + 1, len(cs)):
            dx, dy = cs[i][0] - cs[j][0], cs[i][1] - cs[j][1]
            if not (rs[i] + rs[j]) ** 2 < dx * dx + dy * dy:
                return False
    return True


@dataclass
class ExactRoot:
    """An exact eigenvalue of a block with its exact algebraic multiplicity (by piece)."""

    value: object            # CyclotomicNumber
    multiplicity: int
    by_piece: dict           # piece index -> multiplicity

    def conjugate(self):
        return ExactRoot(self.value.conj(), self.multiplicity, dict(self.by_piece))


class BallFactor:
    """A monic squarefree factor of a block's characteristic polynomial (exact coefficients),
    whose roots have algebraic multiplicity ``multiplicity`` and none of which is exact
    (no rational candidate, degree >= 2), with Smith discs at precision ``prec``."""

    def __init__(self, coeffs, multiplicity, sources, max_prec):
        self.coeffs = coeffs
        self.multiplicity = multiplicity
        self.sources = sorted(sources)
        self.max_prec = max_prec
        self.real_coefficients = poly_conj(coeffs) == coeffs
        self.prec = None
        self.centres, self.radii, self.ok = [], [], False
        self.reason = ""
        self._real_cache, self._modulus_cache = {}, {}
        self.tried = max_prec
        self._isolate(START_PREC)

    @property
    def degree(self):
        return len(self.coeffs) - 1

    def _isolate(self, prec):
        while prec <= self.max_prec:
            centres, radii, ok = smith_discs(self.coeffs, prec, self.real_coefficients)
            self.tried = prec
            if ok:
                self.centres, self.radii, self.ok, self.reason = centres, radii, True, ""
                self.prec = prec
                self._real_cache, self._modulus_cache = {}, {}
                return True
            prec *= 2
        if not self.ok:
            self.prec = self.max_prec
            self.reason = f"root discs of a degree-{self.degree} factor not disjoint at {self.max_prec} bits"
        return False

    def refine(self):
        """Double the precision (shrinking the discs); False if the cap is reached.  The
        discs kept are always the last pairwise disjoint ones (``prec`` is their precision)."""
        if self.tried * 2 > self.max_prec:
            return False
        return self._isolate(self.tried * 2)

    def discs(self):
        return list(zip(self.centres, self.radii))

    def is_real_root(self, i):
        """Realness of root i: True (proven real), False (proven non-real: the disc misses the
        real axis) or None (not decided)."""
        if i in self._real_cache:
            return self._real_cache[i]
        out = None
        c, r = self.centres[i], self.radii[i]
        if abs(c[1]) > r:
            out = False           # the disc does not meet the real axis
        elif c[1] == 0:
            if self.real_coefficients:
                out = True        # conj(root) is a root of f in conj(D) = D, which holds one root
            else:
                out = self._real_via_gcd(i)
        self._real_cache[i] = out
        return out

    def _real_via_gcd(self, i):
        # real roots of f are roots of g = gcd(f, conj f) (real coefficients); a g-disc with a real
        # centre, isolated among g's discs and meeting no f-disc except D_i, holds a real root of f
        # lying in D_i, which is then the root of D_i.
        g = poly_gcd(self.coeffs, poly_conj(self.coeffs))
        if poly_deg(g) < 1:
            return None
        if poly_deg(g) == 1:
            # g = x - v with v real (conj g is also the monic gcd): v is in D_i if a real ball
            # [lo, hi] containing v lies in D_i (a disc is convex)
            root = -g[0]
            x = root.to_acb(self.prec).real
            lo, hi = _arb_to_fraction(x.lower()), _arb_to_fraction(x.upper())
            c, r = self.centres[i], self.radii[i]
            inside = all((v - c[0]) ** 2 + c[1] ** 2 < r * r for v in (lo, hi))
            return True if inside else None
        centres, radii, ok = smith_discs(g, self.prec, True)
        if not ok:
            return None
        for cg, rg in zip(centres, radii):
            if cg[1] != 0:
                continue
            clash = False
            for j, (c, r) in enumerate(self.discs()):
                if j == i:
                    continue
                dx, dy = cg[0] - c[0], cg[1] - c[1]
                if not (r + rg) ** 2 < dx * dx + dy * dy:
                    clash = True
            if not clash:
                dx, dy = cg[0] - self.centres[i][0], cg[1] - self.centres[i][1]
                if dx * dx + dy * dy <= (self.radii[i] + rg) ** 2:
                    return True
        return None

    def cauchy_bound(self):
        """Rigorous bound 1 + sum |a_k| on the modulus of every root of the monic f (used
        when no disjoint discs are available)."""
        with ctx.workprec(128):
            total = arb(1)
            for c in self.coeffs[:-1]:
                total += c.to_acb(128).abs_upper()
            return _arb_to_fraction(total.upper())

    def disc_squares(self, i):
        """(|c_i|^2, r_i) of disc i as flint rationals (exact; kept for the current discs; a conjugate
        factor shares them)."""
        key = ("sq", i)
        if key not in self._modulus_cache:
            (a, b), r = self.centres[i], self.radii[i]
            a, b = fmpq(a.numerator, a.denominator), fmpq(b.numerator, b.denominator)
            self._modulus_cache[key] = (a * a + b * b, fmpq(r.numerator, r.denominator))
        return self._modulus_cache[key]

    def modulus_upper(self, i):
        """A rational upper bound of the modulus of root i (of every root without disjoint discs); kept
        for the current discs (a conjugate factor shares it: the same radius, a conjugate centre)."""
        if not self.ok:
            return self.cauchy_bound()
        if i not in self._modulus_cache:
            c, r = self.centres[i], self.radii[i]
            with ctx.workprec(self.prec + 20):
                self._modulus_cache[i] = _arb_to_fraction((abs(_acb_exact(c)) + arb(fmpq(r.numerator, r.denominator))).upper())
        return self._modulus_cache[i]


class ConjFactor:
    """The conjugate of a :class:`BallFactor` (block N-nu derived from block nu); shares refinement."""

    def __init__(self, base):
        self.base = base

    def __getattr__(self, name):
        return getattr(self.base, name)

    @property
    def coeffs(self):
        return poly_conj(self.base.coeffs)

    @property
    def centres(self):
        return [(a, -b) for a, b in self.base.centres]

    def discs(self):
        return list(zip(self.centres, self.base.radii))

    def refine(self):
        return self.base.refine()

    def is_real_root(self, i):
        return self.base.is_real_root(i)

    def modulus_upper(self, i):
        return self.base.modulus_upper(i)


# ------------------------------------------------------------------------------------------
# Block spectrum
# ------------------------------------------------------------------------------------------
def _label(piece):
    return _label_of(tuple(piece))


@lru_cache(maxsize=4096)
def _label_of(piece):
    name = _NAMED.get(frozenset(piece))
    return name or "{" + ", ".join(_POINT_OF[i] for i in piece) + "}"


@dataclass
class BlockSpectrum:
    """All 43 eigenvalues of one block S-hat_nu with exact algebraic multiplicities."""

    N: int
    nu: int
    field: object
    pieces: list                 # index lists, dependencies first
    piece_deps: list             # piece -> set of pieces it depends on directly
    piece_charpolys: list        # exact, lowest degree first
    exact_roots: list            # ExactRoot
    factors: list                # BallFactor / ConjFactor
    centre_row_zero: bool
    block: object = None
    derived_from: object = None
    derivation: str = ""
    jordan: dict = dc_field(default_factory=dict)   # exact rational mu -> Jordan data
    certificates: dict = dc_field(default_factory=dict)

    def total_multiplicity(self):
        return (sum(r.multiplicity for r in self.exact_roots)
                + sum(f.multiplicity * f.degree for f in self.factors))

    def ok(self):
        return all(f.ok for f in self.factors)

    def reason(self):
        return "; ".join(f"nu={self.nu}: {f.reason}" for f in self.factors if not f.ok)

    def exact_multiplicity(self, q):
        return sum(r.multiplicity for r in self.exact_roots if r.value == q)

    def piece_label(self, k):
        return _label(self.pieces[k])

    def roots(self):
        """Iterate (key, kind, object, multiplicity): kind 'exact' (object ExactRoot) or
        'disc' (object (factor, i))."""
        for k, r in enumerate(self.exact_roots):
            yield ("e", k), "exact", r, r.multiplicity
        for k, f in enumerate(self.factors):
            for i in range(f.degree):
                yield ("f", k, i), "disc", (f, i), f.multiplicity

    def conjugate(self, nu, reason):
        out = BlockSpectrum(self.N, nu, self.field, self.pieces, self.piece_deps,
                            _ConjugatePolys(self.piece_charpolys),
                            [r.conjugate() for r in self.exact_roots],
                            [ConjFactor(f) for f in self.factors], self.centre_row_zero,
                            None, self.nu, reason)
        out.jordan = {mu: dict(data, derived_from=self.nu) for mu, data in self.jordan.items()}
        out.certificates = self.certificates
        return out


class _ConjugatePolys(Sequence):
    """The conjugates of a list of exact polynomials, each formed when first read (a derived block's
    piece polynomials are not needed by the analysis nor recorded, only kept for callers)."""

    def __init__(self, polys):
        self._polys, self._done = polys, {}

    def __len__(self):
        return len(self._polys)

    def __getitem__(self, k):
        if isinstance(k, slice):
            return [self[i] for i in range(len(self))[k]]
        k = range(len(self))[k]
        if k not in self._done:
            self._done[k] = poly_conj(self._polys[k])
        return self._done[k]


def _value_key(v):
    """A hashable key of an exact element: equal keys exactly for equal elements (canonical form)."""
    p = v.poly
    if p.degree() <= 0:
        q = p[0]
        return int(q.p), int(q.q)                  # (an fmpq hashes through a Fraction: slower)
    return tuple(p.numer().coeffs()), int(p.denom())


def _pieces_and_deps(block):
    """The pieces in dependency order and, per piece, the pieces it depends on directly; checks
    that every nonzero entry (i, j) has piece(j) at or before piece(i) (block-lower-triangular)."""
    pieces = dependency_pieces(block)
    where = {}
    for k, piece in enumerate(pieces):
        for i in piece:
            where[i] = k
    deps = [set() for _ in pieces]
    for i, cols in enumerate(block.support):
        for j in cols:
            if where[j] > where[i]:
                raise ArithmeticError("internal error: pieces are not in dependency order")
            if where[j] != where[i]:
                deps[where[i]].add(where[j])
    return pieces, deps


@lru_cache(maxsize=64)
def _candidate_values(F):
    """The fixed rational candidates as elements of F (immutable, shared)."""
    return [F(q) for q in CANDIDATES]


def _element_image(c):
    """phi(c) = n(w) / d mod p for c = n(zeta_M) / d (:func:`modular_image`), or None if p divides d."""
    p, w = modular_image(c.field.M)
    den = int(c.poly.denom())
    if den % p == 0:
        return None
    return int(nmod_poly(c.poly.numer(), p)(w)) * pow(den, -1, p) % p


@lru_cache(maxsize=64)
def _candidate_table(F):
    """{key: (element, image mod p)} of the fixed rational candidates of F, in the order of CANDIDATES
    (:func:`_value_key`, :func:`_element_image`; immutable, shared)."""
    table = {}
    for v in _candidate_values(F):
        table.setdefault(_value_key(v), (v, _element_image(v)))
    return table


def _add_root(exact_roots, v, k, m, key=None):
    key = _value_key(v) if key is None else key
    entry = exact_roots.get(key)
    if entry is None:
        entry = exact_roots[key] = ExactRoot(v, 0, {})
    entry.multiplicity += m
    entry.by_piece[k] = entry.by_piece.get(k, 0) + m


def _deflate_candidates(F, charpolys):
    """Exact roots from the candidates, deflated from the pieces' polynomials with their exact
    multiplicities (each division exact, checked); returns ({key: ExactRoot}, [(piece, remainder)]).

    Candidates: the fixed rationals and every diagonal entry of a single-point piece, so that no
    remainder has a root equal to an exact root (each distinct eigenvalue is listed once).  A
    candidate q with phi(p)(phi(q)) != 0 in F_p (:func:`modular_image`) is not a root of p, as phi is
    a ring homomorphism on the p-integral elements; the others are tested exactly."""
    diagonal = {}                      # single-point piece -> (its diagonal entry, key)
    for k, p in enumerate(charpolys):
        if poly_deg(p) == 1:
            v = -p[0]
            diagonal[k] = (v, _value_key(v))
    fixed = _candidate_table(F)
    candidates = {key: v for key, (v, _) in fixed.items()}
    for v, key in diagonal.values():
        candidates.setdefault(key, v)
    exact_roots, remainders = {}, []
    images = None
    for k, p in enumerate(charpolys):
        if k in diagonal:              # a single point: its diagonal entry is an exact root
            v, key = diagonal[k]
            _add_root(exact_roots, v, k, 1, key)
            continue
        if images is None:
            images = [fixed[key][1] if key in fixed else _element_image(q) for key, q in candidates.items()]
        image = _reduce_poly(p)
        for q, q_image in zip(candidates.values(), images):
            if image is not None and q_image is not None and image(q_image) != 0:
                continue               # phi(p)(phi(q)) != 0, so p(q) != 0 (phi is a ring homomorphism)
            m = 0
            while poly_deg(p) >= 1 and poly_eval(p, q).is_zero():
                p = poly_div_exact(p, _linear(F, q))
                m += 1
            if m:
                _add_root(exact_roots, q, k, m)
        if poly_deg(p) >= 1:
            remainders.append((k, p))
    return exact_roots, remainders


def _coprime_basis(remainders):
    """A coprime basis of the squarefree parts of the remainders: [[poly, multiplicity, sources]]
    (monic, squarefree, pairwise coprime, by the modular certificates or exact gcds) with the
    certificates used."""
    basis = []   # [poly, multiplicity, set(sources)]
    certificates = {"squarefree": [], "coprime": []}
    for k, p in remainders:
        if modular_squarefree(p):
            parts = [(p, 1)]
            certificates["squarefree"].append([k, "mod p"])
        else:
            parts = squarefree_decomposition(p)
            certificates["squarefree"].append([k, "Yun"])
        for h, mult in parts:
            new = []
            for g, m, src in basis:
                if poly_deg(h) < 1:
                    new.append([g, m, src])
                    continue
                if modular_coprime(g, h):
                    certificates["coprime"].append([sorted(src), k, "mod p"])
                    new.append([g, m, src])
                    continue
                certificates["coprime"].append([sorted(src), k, "exact gcd"])
                d = poly_gcd(g, h)
                if poly_deg(d) < 1:
                    new.append([g, m, src])
                    continue
                rest = poly_div_exact(g, d)
                if poly_deg(rest) >= 1:
                    new.append([rest, m, set(src)])
                new.append([d, m + mult, set(src) | {k}])
                h = poly_div_exact(h, d)
            if poly_deg(h) >= 1:
                new.append([h, mult, {k}])
            basis = new
    return basis, certificates


def _check_factorisation(F, remainders, basis):
    """Exact identity prod_k R_k = prod_g g^m over the coprime basis.  With the exact deflations of
    :func:`_deflate_candidates` (p_k = prod (x - q)^m(q, k) R_k) it gives: the product of the
    pieces' polynomials = prod (x - v)^m over the exact roots times prod f^k over the factors."""
    lhs, rhs = [F.one], [F.one]
    for _, p in remainders:
        lhs = poly_mul(lhs, p)
    for g, m, _ in basis:
        for _ in range(m):
            rhs = poly_mul(rhs, g)
    if lhs != rhs:
        raise ArithmeticError("internal error: factorisation does not multiply back to the charpoly")


def block_spectrum(block, max_prec=2048):
    """The spectrum of one exact block S-hat_nu (Section 4): pieces, exact characteristic
    polynomials, exact roots with exact multiplicities and Smith discs for the other roots.

    Proven: the block is block-triangular over its pieces (checked), its characteristic
    polynomial is the product of the pieces' (exact), which equals prod (x - v)^m over the
    exact roots times prod f^k over the ball factors (exact identity, checked); the factors
    are squarefree and pairwise coprime with no exact root, and each disc (if the factor's
    ``ok``) holds exactly one root.  Multiplicities sum to 43.
    """
    F, n = block.field, block.size()
    pieces, deps = _pieces_and_deps(block)
    charpolys = [charpoly(block.submatrix(piece), F) for piece in pieces]
    exact_roots, remainders = _deflate_candidates(F, charpolys)
    basis, certificates = _coprime_basis(remainders)
    _check_factorisation(F, remainders, basis)
    factors = []
    for g, m, src in basis:
        if poly_deg(g) == 1:
            v = -g[0]
            entry = exact_roots.setdefault(_value_key(v), ExactRoot(v, 0, {}))
            entry.multiplicity += m
            for k in src:
                # multiplicity of v in piece k, by exact deflation of the piece's polynomial
                p, mk = charpolys[k], 0
                while poly_deg(p) >= 1 and poly_eval(p, v).is_zero():
                    p = poly_div_exact(p, _linear(F, v))
                    mk += 1
                entry.by_piece[k] = entry.by_piece.get(k, 0) + mk
        else:
            factors.append(BallFactor(g, m, src, max_prec))

    # display order only (largest modulus first): the float decides nothing
    roots = sorted(exact_roots.values(), key=lambda r: -abs(complex(r.value.to_acb(53).mid())))
    out = BlockSpectrum(block.N, block.nu, F, pieces, deps, charpolys, roots, factors, not block.support[0], block)
    out.certificates = certificates
    if out.total_multiplicity() != n:
        raise ArithmeticError("internal error: multiplicities do not sum to the block size")
    return out


# ------------------------------------------------------------------------------------------
# Jordan structure of an exact eigenvalue
# ------------------------------------------------------------------------------------------
def _rank(matrix, F):
    m = [list(r) for r in matrix]
    rank, rows = 0, len(m)
    cols = len(m[0]) if m else 0
    for c in range(cols):
        piv = next((r for r in range(rank, rows) if not m[r][c].is_zero()), None)
        if piv is None:
            continue
        m[rank], m[piv] = m[piv], m[rank]
        inv = m[rank][c].inverse()
        for r in range(rank + 1, rows):
            if not m[r][c].is_zero():
                f = m[r][c] * inv
                m[r] = [a - f * b for a, b in zip(m[r], m[rank])]
        rank += 1
    return rank


def _matmul(a, b, F):
    """a b exactly, each entry a sum of products reduced once (:func:`certify.model.poly.dot`: the same
    element as the sum of reduced products)."""
    n, k, m = len(a), len(b), len(b[0])
    nonzero = [[t for t in range(k) if not a[i][t].is_zero()] for i in range(n)]
    return [[dot(F, ((a[i][t], b[t][j]) for t in nonzero[i])) for j in range(m)] for i in range(n)]


def nullities(spec, mu, multiplicity=None):
    """Exact nullities of (S-hat_nu - mu I)^k, k = 1, 2, ... until they reach the algebraic
    multiplicity m of the exact eigenvalue mu; returns a dict with the subspace E used, the
    nullities and the Jordan block sizes.  Proof of the reduction: see the module docstring (6)."""
    F = spec.field
    mu_F = mu if hasattr(mu, "field") else F(mu)
    m = spec.exact_multiplicity(mu_F) if multiplicity is None else multiplicity
    if m == 0:
        return {"subspace": [], "nullities": [], "jordan_blocks": [], "multiplicity": 0}
    hit = {k for r in spec.exact_roots if r.value == mu_F for k, mk in r.by_piece.items() if mk}
    n = len(spec.pieces)
    # down[k]: pieces k depends on (transitively, including k); pieces are in dependency order
    down = [None] * n
    for k in range(n):
        s = {k}
        for q in spec.piece_deps[k]:
            s |= down[q]
        down[k] = s
    E = [k for k in range(n) if (down[k] & hit) and any(k in down[h] for h in hit)]
    idx = sorted(i for k in E for i in spec.pieces[k])
    A = [[spec.block.rows[i][j] - (mu_F if i == j else F.zero) for j in idx] for i in idx]
    size = len(idx)
    out, power, k = [], A, 1
    while True:
        nk = size - _rank(power, F)
        out.append(nk)
        if nk >= m or (len(out) > 1 and out[-1] == out[-2]) or k > size:
            break
        power = _matmul(power, A, F)
        k += 1
    if out[-1] != m:
        raise ArithmeticError("internal error: nullities do not reach the algebraic multiplicity")
    diffs = [out[0]] + [out[i] - out[i - 1] for i in range(1, len(out))]  # blocks of size >= k
    sizes = []
    for s in range(len(diffs)):
        count = diffs[s] - (diffs[s + 1] if s + 1 < len(diffs) else 0)
        sizes += [s + 1] * count
    return {"subspace": idx, "nullities": out, "jordan_blocks": sorted(sizes, reverse=True),
            "multiplicity": m, "pieces": [spec.piece_label(k) for k in E]}


# ------------------------------------------------------------------------------------------
# The spectral conditions
# ------------------------------------------------------------------------------------------
@dataclass
class SpectrumResult:
    claims: list
    summary: dict
    data: dict
    spectra: list = dc_field(default_factory=list, repr=False)


def _lt(root, t):
    """|root| < t (t a positive Fraction): True, False (|root| >= t), or None (undecided)."""
    kind, obj = root
    if kind == "exact":
        return _mod_lt_exact(obj.value, t)
    f, i = obj
    if not f.ok:
        return None
    c, r = f.discs()[i]
    return _disc_mod_lt(c, r, t)


def _lt_disc(obj, t):
    """_lt(("disc", obj), t) in flint's exact rationals (:meth:`BallFactor.disc_squares`): the same
    decision as :func:`_disc_mod_lt`, |c|^2 against (t -+ r)^2."""
    f, i = obj
    if not f.ok:
        return None
    cc, r = f.disc_squares(i)
    tq = fmpq(t.numerator, t.denominator)
    if r < tq and cc < (tq - r) ** 2:
        return True
    if cc >= (tq + r) ** 2:
        return False
    return None


def _lt_lambda(root, lam):
    """|root| < lambda with lambda exact rational (Fraction) or a real disc (lo, hi)."""
    if isinstance(lam, Fraction):
        return _lt(root, lam)
    lo, hi = lam
    if lo > 0 and _lt(root, lo) is True:
        return True
    if _lt(root, hi) is False:
        return False
    return None


def _approx_modulus(kind, obj):
    """A float modulus, only to pick a candidate (then proven) and to print messages."""
    if kind == "exact":
        return abs(complex(obj.value.to_acb(53).mid()))
    f, i = obj
    if not f.ok:
        return 0.0
    c = f.centres[i]
    return abs(complex(float(c[0]), float(c[1])))


def _upper_modulus(kind, obj):
    if kind == "exact":
        v = obj.value
        if v.is_rational():
            return abs(v.to_fraction())
        with ctx.workprec(256):
            return _arb_to_fraction(abs(v.to_acb(256)).upper())
    f, i = obj
    return f.modulus_upper(i)


class _Analysis:
    """One evaluation of every decision on the current discs; ``pending`` holds factors to refine."""

    def __init__(self, weights, spectra):
        self.w, self.N, self.spectra = weights, weights.N, spectra
        self.pending = set()
        self.inconclusive = []
        self.items = []   # (nu, key, kind, obj, multiplicity) over S^[N] (centre zero removed)
        for spec in spectra:
            removed = spec.nu == 0
            for key, kind, obj, m in spec.roots():
                if not removed and kind == "exact" and obj.value.is_zero():
                    m -= 1
                    removed = True
                if m:
                    self.items.append((spec.nu, key, kind, obj, m))
        self.structure_ok = all(s.ok() for s in spectra)
        self._memo = {}
        one, quarter = weights.field.one, weights.field(QUARTER)
        # the exact roots equal to 1 and to 1/4 (by id: the items keep every root object alive)
        self._one = {id(obj) for _, _, kind, obj, _ in self.items if kind == "exact" and obj.value == one}
        self._quarter = {id(obj) for _, _, kind, obj, _ in self.items if kind == "exact" and obj.value == quarter}
        self._keys = {}
        self.run()

    @staticmethod
    def _root_key(kind, obj):
        """A key shared by roots of equal modulus on the current discs: a rational value, the disc of a
        factor and of its conjugate (the same radius, a conjugate centre), else the root itself."""
        if kind == "exact":
            v = obj.value
            return ("q", _value_key(v)) if v.is_rational() else ("e", id(obj))
        f, i = obj
        return "f", id(f.base if hasattr(f, "base") else f), i

    def _key(self, kind, obj):
        """_root_key, formed once per root (obj is kept alive by the items, so its id is not reused)."""
        k = self._keys.get(id(obj))
        if k is None:
            k = self._keys[id(obj)] = self._root_key(kind, obj)
        return k

    def is_one(self, kind, obj):
        return kind == "exact" and id(obj) in self._one

    def is_quarter(self, kind, obj):
        return kind == "exact" and id(obj) in self._quarter

    def lt(self, kind, obj, t):
        """_lt((kind, obj), t), memoised over roots of equal modulus (the discs do not change during a run).
        The memo is keyed by the id of t and holds t itself, so that id is never reused during the run."""
        key = (self._key(kind, obj), id(t))
        hit = self._memo.get(key)
        if hit is None or hit[0] is not t:
            hit = self._memo[key] = (t, _lt_disc(obj, t) if kind == "disc" else _lt((kind, obj), t))
        return hit[1]

    def lt_lambda(self, kind, obj, lam):
        """_lt_lambda((kind, obj), lam) through :meth:`lt`."""
        if isinstance(lam, Fraction):
            return self.lt(kind, obj, lam)
        lo, hi = lam
        if lo > 0 and self.lt(kind, obj, lo) is True:
            return True
        if self.lt(kind, obj, hi) is False:
            return False
        return None

    def upper_modulus(self, kind, obj):
        """_upper_modulus(kind, obj), memoised like :meth:`lt`."""
        key = (self._key(kind, obj), "up")
        if key not in self._memo:
            self._memo[key] = _upper_modulus(kind, obj)
        return self._memo[key]

    def decide(self, kind, obj, result, what):
        if result is None and kind == "disc":
            self.pending.add(obj[0].base if hasattr(obj[0], "base") else obj[0])
            self.inconclusive.append(what)
        return result

    def run(self):
        N, spectra = self.N, self.spectra
        one = [(nu, m) for nu, key, kind, obj, m in self.items if self.is_one(kind, obj)]
        self.one_ok = one == [(0, 1)]
        self.one_where = one
        # 1. convergence: every eigenvalue other than the simple 1 of block 0 has modulus < 1
        bad1, und1 = [], []
        for nu, key, kind, obj, m in self.items:
            if self.is_one(kind, obj):
                continue
            res = self.decide(kind, obj, self.lt(kind, obj, ONE), f"|.|<1 at nu={nu}")
            if res is False:
                bad1.append(self.describe(nu, kind, obj))
            elif res is None:
                und1.append(nu)
        self.bad_lt1, self.und_lt1 = bad1, und1
        # 2. subdominant candidate: the largest non-1 eigenvalue of block 1 (a float only guides the choice)
        self.lam = None
        self.lam_info = {}
        cands = [(nu, key, kind, obj, m) for nu, key, kind, obj, m in self.items
                 if nu == 1 % N and not self.is_one(kind, obj)]
        self.c1_problems, self.c1_undecided = [], []
        if cands:
            nu, key, kind, obj, m = max(cands, key=lambda t: _approx_modulus(t[2], t[3]))
            self.lam_key = key
            partner_nu = (N - 1) % N
            self.lam_partner = (partner_nu, key)
            if kind == "exact" and spectra[partner_nu].derived_from is None and partner_nu != nu:
                conj_v = obj.value.conj()
                keys = [k for k, r in enumerate(spectra[partner_nu].exact_roots) if r.value == conj_v]
                self.lam_partner = (partner_nu, ("e", keys[0]) if keys else None)
            info = self.lam_info
            info["multiplicity_block_1"] = m
            if m != 1:
                self.c1_problems.append(f"subdominant candidate has multiplicity {m} in block 1")
            if kind == "exact":
                v = obj.value
                info["value"] = _exact_str(v)
                if not v.is_real():
                    self.c1_problems.append("subdominant candidate is not real")
                elif v.sign() <= 0:
                    self.c1_problems.append("subdominant candidate is not positive")
                else:
                    self.lam = v.to_fraction() if v.is_rational() else None
                    if self.lam is None:
                        with ctx.workprec(512):
                            x = v.to_acb(512).real
                        self.lam = (_arb_to_fraction(x.lower()), _arb_to_fraction(x.upper()))
                pm = spectra[partner_nu].exact_multiplicity(v.conj()) if v.is_real() else 0
                info["multiplicity_block_N-1"] = pm
                if pm != 1:
                    self.c1_problems.append(f"block {partner_nu} has the subdominant candidate with multiplicity {pm}")
                info["exact"] = True
            else:
                f, i = obj
                info["exact"] = False
                real = f.is_real_root(i) if f.ok else None
                c, r = f.discs()[i] if f.ok else ((Fraction(0), Fraction(0)), None)
                if real is False:
                    self.c1_problems.append("subdominant candidate is not real: " + self.describe(nu, kind, obj))
                elif real is None:
                    self.decide(kind, obj, None, "realness of the subdominant eigenvalue")
                    self.c1_undecided.append("realness of the subdominant eigenvalue not proven")
                elif c[0] - r <= 0:
                    self.decide(kind, obj, None, "positivity of the subdominant eigenvalue")
                    self.c1_undecided.append("positivity of the subdominant eigenvalue not proven")
                else:
                    self.lam = (c[0] - r, c[0] + r)
                    with ctx.workprec(max(f.prec, 64) + 8):
                        info["value"] = arb(_fmpq(c[0]), _fmpq(r)).str(25)
                    info["disc"] = {"centre": [str(c[0]), str(c[1])], "radius": str(r)}
                if spectra[partner_nu].derived_from != 1 % N and partner_nu != 1 % N:
                    self.c1_undecided.append("equality of the subdominant eigenvalues of blocks 1 and "
                                             f"{partner_nu} not provable without real weights")
                info["multiplicity_block_N-1"] = m
        else:
            self.c1_problems.append("block 1 has no eigenvalue other than 1")
        # 3. strict dominance of lambda over all other eigenvalues except 1
        self.dominance_bad, self.dominance_und = [], []
        if self.lam is not None:
            if isinstance(self.lam, tuple) and not self.lam[1] < 1:
                self.c1_undecided.append("subdominant eigenvalue not proven < 1")
            for nu, key, kind, obj, m in self.items:
                if self.is_one(kind, obj):
                    continue
                mm = m - (1 if self.is_lambda(nu, key) else 0)
                if mm == 0:
                    continue
                res = self.lt_lambda(kind, obj, self.lam)
                if res is None:
                    self.decide(kind, obj, None, f"|.| < lambda at nu={nu}")
                    if self.lam_info.get("exact") is False and kind == "disc":
                        lf = self.lam_obj()
                        if lf is not None:
                            self.pending.add(lf.base if hasattr(lf, "base") else lf)
                    self.dominance_und.append(nu)
                elif res is False:
                    self.dominance_bad.append(self.describe(nu, kind, obj))
        # 4. eta = 1/4 and the remaining eigenvalues
        self.eta_nus = sorted(nu for nu, key, kind, obj, m in self.items if self.is_quarter(kind, obj))
        self.eta_mult = sum(m for nu, key, kind, obj, m in self.items if self.is_quarter(kind, obj))
        self.rest_bad, self.rest_und, self.per_nu_max = [], [], {}
        self.per_nu_bound = {}
        for nu, key, kind, obj, m in self.items:
            if self.is_one(kind, obj) or self.is_quarter(kind, obj):
                continue
            if self.is_lambda(nu, key) and m == 1:
                continue
            up = self.upper_modulus(kind, obj)
            self.per_nu_max[nu] = max(self.per_nu_max.get(nu, Fraction(0)), up)
            res = self.decide(kind, obj, self.lt(kind, obj, QUARTER), f"|.| < 1/4 at nu={nu}")
            previous = self.per_nu_bound.get(nu, True)
            if res is False:
                self.rest_bad.append(self.describe(nu, kind, obj))
                self.per_nu_bound[nu] = False
            elif res is None:
                self.rest_und.append(nu)
                self.per_nu_bound[nu] = previous if previous is False else "inconclusive"
            else:
                self.per_nu_bound[nu] = previous

    def lam_obj(self):
        for nu, key, kind, obj, m in self.items:
            if nu == 1 % self.N and key == self.lam_key and kind == "disc":
                return obj[0]
        return None

    def is_lambda(self, nu, key):
        if not hasattr(self, "lam_key"):
            return False
        return (nu == 1 % self.N and key == self.lam_key) or (nu, key) == self.lam_partner

    def describe(self, nu, kind, obj):
        if kind == "exact":
            return f"{_exact_str(obj.value)} at nu={nu}"
        f, i = obj
        if not f.ok:
            return f"a root of an unresolved degree-{f.degree} factor at nu={nu}"
        c = f.centres[i]
        return f"~{float(c[0]):.6g}{float(c[1]):+.6g}i (|.| ~ {_approx_modulus(kind, obj):.6g}) at nu={nu}"


def _sums_to_one(row):
    """sum(row) == 1 exactly: the entries' polynomials in zeta added in flint (a sum of reduced
    elements is reduced, so this is the element's polynomial) and compared with the polynomial 1."""
    total = fmpq_poly()
    for e in row:
        total += e.poly
    return total == _ONE_POLY


_ONE_POLY = fmpq_poly([1])


def analyse_spectrum(weights, blocks, max_prec=2048, condition4=None):
    """The spectral conditions of Sections 5.1-5.2 (5.4 for N = 3) for S^[N], proven.

    ``blocks`` are the exact blocks S-hat_0..S-hat_{N-1} (:func:`certify.model.blocks.fourier_blocks`).
    Returns a :class:`SpectrumResult` whose claims are

    - ``block_spectra``: every block's 43 eigenvalues are enclosed (exact roots or disjoint Smith
      discs) with exact multiplicities summing to 43;
    - ``eigenvector_1``: S-hat_0 1 = 1 exactly (rows of S-hat_0 sum to 1; Section 5.2 after Condition 1.a);
    - ``convergence`` (Section 5.1, Zorin 1997): 1 is an eigenvalue of block 0 only, algebraically
      simple, with the constant eigenvector; every other eigenvalue of S^[N] has modulus < 1;
    - ``c1_spectrum`` (Section 5.1, eq. (5.1)): 1 = lambda_0 > lambda = lambda_1 = lambda_2 > |lambda_3|,
      lambda real positive, algebraically (hence geometrically) simple in each of the blocks 1 and N-1
      and nowhere else, so F(lambda) = {1, N-1} (Condition 2.a/2.b);
    - ``geometric_multiplicity_half``: exact nullity of S-hat_nu - 1/2 I for nu = 1, N-1;
    - ``bounded_curvature_spectrum`` (Section 5.1 bullets, Section 5.2, Remark 5.4): c1_spectrum with
      lambda = 1/2 exactly, eta = 1/4 exactly an eigenvalue whose Fourier indices contain {0, 2, N-2}
      and whose multiplicity is >= 3 (N >= 4); for N = 3 only 0 in F(eta) (Condition 3.b); every
      eigenvalue other than 1, 1/2 and 1/4 has modulus < 1/4 strictly;
    - ``eta_multiplicity``: the exact multiplicity of 1/4 against Remark 5.1 (2N-4 odd N, 2N-3 even N);
    - ``jordan_eta``: Jordan block sizes of 1/4 in every block, from exact nullities;
    - ``condition4_vs_spectrum``: Condition 4.a/4.b (:func:`certify.conditions.table3`) beside the
      per-nu eigenvalue bound it is meant to imply.

    ``condition4`` is the Condition 4 claim of :func:`certify.conditions.table3` if the caller
    has it already (it is computed here otherwise).
    A result is True (proven), False (refuted, proven) or "inconclusive" (precision cap reached).
    """
    N, F = weights.N, weights.field
    real = reality_claim(weights)
    use_conj = real.result is True
    spectra = [None] * N
    reason = "S-hat_{N-nu} = conj(S-hat_nu): all weights are real (exact), entries are sums of weights times omega^(k nu)"
    for nu in range(N):
        partner = (N - nu) % N
        if use_conj and partner < nu:
            spectra[nu] = spectra[partner].conjugate(nu, reason)
        else:
            spectra[nu] = block_spectrum(blocks[nu], max_prec)

    # every decision is re-evaluated on the current discs; undecided ones refine their factors
    while True:
        an = _Analysis(weights, spectra)
        if not an.pending or not any([f.refine() for f in an.pending]):
            break

    # Jordan data (exact), computed on source blocks, copied to derived ones
    for spec in spectra:
        if spec.derived_from is None:
            for mu in (QUARTER, HALF):
                if spec.exact_multiplicity(F(mu)):
                    spec.jordan[str(mu)] = nullities(spec, mu)
    for spec in spectra:
        if spec.derived_from is not None:
            src = spectra[spec.derived_from]
            spec.jordan = {mu: dict(d, derived_from=src.nu) for mu, d in src.jordan.items()}

    claims = []
    # block spectra
    structure = all(s.ok() for s in spectra)
    claims.append(Claim("block_spectra", "Section 4: spectrum of every block S-hat_nu (pieces as in (4.3))",
                        "exact SCC pieces, Faddeev-LeVerrier, candidate roots, Yun + coprime basis over Q(zeta_M); "
                        "Smith discs with Arb radii, disjointness in exact rationals",
                        True if structure else "inconclusive",
                        {"multiplicities_sum_to_43": all(s.total_multiplicity() == 43 for s in spectra),
                         "derived_by_conjugation": [s.nu for s in spectra if s.derived_from is not None]},
                        "; ".join(s.reason() for s in spectra if not s.ok())))
    # eigenvector of 1
    rows0 = blocks[0].rows
    bad_rows = [i for i, row in enumerate(rows0) if not _sums_to_one(row)]
    claims.append(Claim("eigenvector_1", "Section 5.2 (z_0 = 1, Condition " + condition_name(1, N) + ")",
                        "exact row sums of S-hat_0", not bad_rows, {"rows_not_summing_to_1": bad_rows},
                        f"rows {bad_rows} of S-hat_0 do not sum to 1" if bad_rows else ""))
    # convergence
    conv_res = convergence_verdict(an.one_ok, [False] * len(an.bad_lt1) + [None] * len(an.und_lt1),
                                   not bad_rows, structure)
    r = []
    if not an.one_ok:
        r.append(f"eigenvalue 1 occurs as (nu, multiplicity) {an.one_where}, expected [(0, 1)]")
    if an.bad_lt1:
        r.append("modulus >= 1: " + ", ".join(an.bad_lt1[:4]))
    if bad_rows:
        r.append("constant vector is not an eigenvector of 1")
    if conv_res == "inconclusive":
        r.append(f"undecided |.| < 1 at nu in {sorted(set(an.und_lt1))} at {max_prec} bits")
    claims.append(Claim("convergence", "Section 5.1 (Zorin 1997): lambda_0 = 1 simple, F(1) = 0, z_0 = 1, |lambda_i| < 1",
                        "exact root 1 and multiplicity; Smith discs vs |z| < 1 in exact rationals",
                        conv_res, {"one": [list(x) for x in an.one_where]}, "; ".join(r)))
    # geometric multiplicity of 1/2
    geo = {}   # geometric multiplicity of 1/2 (exact nullity) in blocks 1 and N-1
    for nu in sorted({1 % N, (N - 1) % N}):
        j = spectra[nu].jordan.get(str(HALF))
        geo[nu] = j["nullities"][0] if j else 0
    # c1
    c1_res = c1_spectrum_verdict(an.c1_problems, an.c1_undecided,
                                 [False] * len(an.dominance_bad) + [None] * len(an.dominance_und), structure, conv_res)
    r = list(an.c1_problems) + list(an.c1_undecided)
    if an.dominance_bad:
        r.append("not strictly dominated by lambda: " + ", ".join(an.dominance_bad[:4]))
    if an.dominance_und:
        r.append(f"dominance undecided at nu in {sorted(set(an.dominance_und))}")
    if conv_res is not True:
        r.append("convergence not proven")
    lam_exact = bool(an.lam_info.get("exact")) and an.lam == HALF
    if isinstance(an.lam, Fraction):
        sub_mult = sum(m for nu, key, kind, obj, m in an.items if kind == "exact" and obj.value == F(an.lam))
    else:   # a simple root in block 1 and its conjugate in block N-1 (or an irrational exact root)
        sub_mult = 2 if an.lam is not None and c1_res is True else 0
    # lambda simple in blocks 1 and N-1 (algebraically) => geometrically simple there
    lam_geo = ({str(k): v for k, v in geo.items()} if lam_exact
               else {str(k): 1 for k in geo} if c1_res is True else {})
    claims.append(Claim("c1_spectrum", "Section 5.1, eq. (5.1); Condition " + condition_name(2, N),
                        "exact roots / Smith discs; strict dominance in exact rationals; realness by conjugate symmetry of a disc",
                        c1_res, {"lambda": an.lam_info, "algebraic_multiplicity": sub_mult,
                                 "geometric_multiplicity": lam_geo,
                                 "fourier_indices": sorted({1 % N, (N - 1) % N})}, "; ".join(r)))
    geo_ok = all(v == 1 for v in geo.values()) and lam_exact
    claims.append(Claim("geometric_multiplicity_half", "Section 5.1: lambda = 1/2 with two independent eigenvectors (blocks 1, N-1)",
                        "exact nullity of S-hat_nu - I/2 on the pieces between 1/2-pieces (module docstring, 6)",
                        geo_ok, {"nullity": {str(k): v for k, v in geo.items()}},
                        "" if geo_ok else f"nullities of S-hat_nu - I/2 for nu = 1, N-1: {geo}"))
    # bounded curvature
    need = required_eta_indices(N)
    hard, soft = [], []
    if c1_res is False:
        hard.append("C1 spectrum fails")
    elif c1_res != True:
        soft.append("C1 spectrum not proven")
    if not lam_exact and an.lam is not None:
        hard.append("subdominant eigenvalue is not exactly 1/2"
                    + (f" (~{an.lam_info.get('value')})" if an.lam_info.get("value") else ""))
    elif not lam_exact:
        soft.append("subdominant eigenvalue not identified")
    if not need <= set(an.eta_nus):
        hard.append(f"exact 1/4 missing at nu in {sorted(need - set(an.eta_nus))}")
    if N >= 4 and an.eta_mult < 3:
        hard.append(f"multiplicity of 1/4 is {an.eta_mult} < 3")
    if an.rest_bad:
        hard.append("modulus >= 1/4: " + ", ".join(an.rest_bad[:4]))
    if an.rest_und:
        soft.append(f"|.| < 1/4 undecided at nu in {sorted(set(an.rest_und))} at {max_prec} bits")
    bc_res = bounded_curvature_verdict(N, c1_res, lam_exact, an.lam is not None, an.eta_nus, an.eta_mult,
                                       [False] * len(an.rest_bad) + [None] * len(an.rest_und))
    assert (bc_res is False) == bool(hard) and (bc_res == "inconclusive") == (not hard and bool(soft)), \
        "internal error: the reasons disagree with the decision rule"
    jordan = {str(s.nu): s.jordan.get(str(QUARTER)) for s in spectra if s.jordan.get(str(QUARTER))}
    claims.append(Claim("bounded_curvature_spectrum",
                        "Section 5.1 (lambda = 1/2, eta = lambda^2, F(eta) >= {0, 2, N-2}), Section 5.2 Conditions 3-4, "
                        "Remark 5.4 (N = 3: F(eta) = {0})",
                        "exact roots 1/2, 1/4 and multiplicities; Smith discs vs |z| < 1/4 in exact rationals",
                        bc_res, {"eta": "1/4", "eta_multiplicity": an.eta_mult, "eta_fourier_indices": sorted(set(an.eta_nus)),
                                 "required_fourier_indices": sorted(need),
                                 "jordan_blocks_eta": {k: v["jordan_blocks"] for k, v in jordan.items()}},
                        "; ".join(hard + soft)))
    # Remark 5.1
    expected = 2 * N - 4 if N % 2 else 2 * N - 3
    claims.append(Claim("eta_multiplicity", "Remark 5.1: m(eta) = 2N-4 (N odd), 2N-3 (N even)",
                        "sum of exact multiplicities of 1/4", an.eta_mult == expected,
                        {"multiplicity": an.eta_mult, "remark_5_1": expected,
                         "per_nu": {str(s.nu): s.exact_multiplicity(F(QUARTER)) for s in spectra}},
                        "" if an.eta_mult == expected else
                        f"multiplicity of 1/4 is {an.eta_mult}, Remark 5.1 gives {expected}"
                        + (f" (no exact 1/4 at nu = N/2 = {N // 2})" if N % 2 == 0 and N // 2 not in an.eta_nus else "")))
    semisimple = all(all(b == 1 for b in v["jordan_blocks"]) for v in jordan.values())
    claims.append(Claim("jordan_eta", "Jordan structure of eta = 1/4 (reported; Section 5.1 asks for its multiplicity only)",
                        "exact ranks of (S-hat_nu - I/4)^k on the pieces between 1/4-pieces (module docstring, 6)",
                        True, {"per_nu": {k: {"nullities": v["nullities"], "jordan_blocks": v["jordan_blocks"],
                                              "pieces": v["pieces"]} for k, v in jordan.items()},
                               "semisimple": semisimple}))
    # Condition 4 beside the per-nu bound
    c4 = condition4 if condition4 is not None else table3(weights)[3]
    per_nu, quarter = {}, F(QUARTER)
    for s in spectra:
        k3 = next((k for k, p in enumerate(s.pieces) if 2 in p), None)
        k3_eta = sum(r.by_piece.get(k3, 0) for r in s.exact_roots if r.value == quarter)
        per_nu[str(s.nu)] = {"condition": c4.values["per_nu"][s.nu], "spectral_bound": an.per_nu_bound.get(s.nu, True),
                             "K3_eta_multiplicity": k3_eta}
    notes = [f"nu={k}: Condition {c4.name} {v['condition']}, but every eigenvalue other than 1, 1/2, 1/4 has modulus < 1/4"
             for k, v in per_nu.items() if v["condition"] != "holds" and v["spectral_bound"] is True]
    broken = [k for k, v in per_nu.items() if v["condition"] == "holds" and v["spectral_bound"] is False]
    open_ = [k for k, v in per_nu.items() if v["condition"] == "holds" and v["spectral_bound"] not in (True, False)]
    c4_reason = (f"Condition {c4.name} holds but the bound fails at nu in {broken}" if broken else
                 f"bound undecided at nu in {open_}" if open_ else "")
    claims.append(Claim("condition4_vs_spectrum", f"Condition {c4.name} (Section 5.2 / 5.4) against the eigenvalues it bounds",
                        "table3 (exact) beside the per-nu bound |lambda| < 1/4 (except exact 1, 1/2, 1/4)",
                        False if broken else ("inconclusive" if open_ else True),
                        {"condition": c4.name, "condition_result": c4.result, "per_nu": per_nu, "notes": notes},
                        c4_reason))

    per_nu_max = {nu: decimal_up(v) for nu, v in sorted(an.per_nu_max.items())}
    overall = max(an.per_nu_max.values()) if an.per_nu_max else Fraction(0)
    sub = an.lam_info.get("value", "")
    reasons = [f"{c.name}: {c.reason}" for c in claims
               if c.name in ("block_spectra", "convergence", "c1_spectrum", "bounded_curvature_spectrum") and c.result is not True]
    summary = {"convergence": conv_res is True, "c1_spectrum": c1_res is True,
               "bounded_curvature_spectrum": bc_res is True, "subdominant": sub,
               "subdominant_multiplicity": sub_mult, "eta_multiplicity": an.eta_mult,
               "max_other_modulus": decimal_up(overall), "reason": "; ".join(reasons)}
    data = _data(weights, spectra, an, per_nu_max, real)
    return SpectrumResult(claims, summary, data, spectra)


class _Encoder:
    """encode.exact, with the rational case spelled out (str of an fmpq is that of the equal Fraction:
    "p/q" or "p") and each other value encoded once (the same values recur: factors of pieces,
    exact roots of several blocks); every call returns a new dict."""

    def __init__(self):
        self.memo = {}

    def __call__(self, x):
        p = x.poly
        if p.is_zero():                # (most single points have a zero diagonal entry)
            return "0"
        if p.degree() == 0:
            return str(p[0])
        key = _value_key(x)
        if key not in self.memo:
            self.memo[key] = exact(x)
        return dict(self.memo[key])

    def poly(self, p):
        return [self(c) for c in p]

    def ball(self, q, prec):
        """encode.ball of the Arb ball of the dyadic Fraction q formed at working precision prec (a
        disc's centre coordinate or radius; those of a conjugate disc recur), a new dict per call."""
        key = ("ball", q.numerator, q.denominator, prec)
        out = self.memo.get(key)
        if out is None:
            with ctx.workprec(prec):
                x = arb(fmpq(q.numerator, q.denominator))
            out = self.memo[key] = ball(x)
        return dict(out)

    def decimal(self, q):
        """decimal_up(q), kept per value."""
        key = ("decimal", q.numerator, q.denominator)
        out = self.memo.get(key)
        if out is None:
            out = self.memo[key] = decimal_up(q)
        return out


def _factor_entry(f, enc, derived):
    """The record of one ball factor: its exact coefficients (a source block only: a derived block's are
    its source's, conjugated), and its discs as exact dyadic balls."""
    fd = {"degree": f.degree, "multiplicity": f.multiplicity, "sources": f.sources, "prec": f.prec,
          "real_coefficients": f.real_coefficients, "discs_disjoint": f.ok, "discs": []}
    if not derived:
        fd["coeffs"] = enc.poly(f.coeffs)
    if not f.ok:
        fd["reason"] = f.reason
        return fd
    prec = max(f.prec, 64) + 8
    for i, (c, r) in enumerate(f.discs()):
        fd["discs"].append({"centre": {"re": enc.ball(c[0], prec), "im": enc.ball(c[1], prec)},
                            "radius": enc.ball(r, prec),
                            "modulus_upper": enc.decimal(f.modulus_upper(i)),
                            "real_proven": bool(f.is_real_root(i)) if c[1] == 0 else False})
    return fd


def _piece_charpoly(cp, one, enc):
    """The encoded characteristic polynomial of a piece; x - 0 (a single point with a zero diagonal
    entry, most pieces: :func:`charpoly` gives [-a, F.one]) spelled out."""
    if len(cp) == 2 and cp[1] is one and cp[0].poly.is_zero():
        return ["0", "1"]
    return enc.poly(cp)


def _block_entry(s, enc, per_nu_max):
    """The record of one block.  A derived block keeps its eigenvalues; its pieces, certificates and
    factor coefficients are its source's (conjugated), so they are neither encoded nor recorded."""
    derived = s.derived_from is not None
    entry = {
        "nu": s.nu,
        "derived": derived,
        "derived_from": s.derived_from,
        "derivation": s.derivation,
        "exact_roots": [{"value": enc(r.value), "value_str": _exact_str(r.value), "multiplicity": r.multiplicity,
                         "by_piece": {str(k): m for k, m in sorted(r.by_piece.items())}} for r in s.exact_roots],
        "factors": [_factor_entry(f, enc, derived) for f in s.factors],
        "multiplicity_total": s.total_multiplicity(),
        "max_other_modulus": per_nu_max.get(s.nu, "0"),
        "jordan": s.jordan,
    }
    if not derived:
        one = s.field.one
        entry["pieces"] = [{"indices": p, "label": _label(p), "charpoly": _piece_charpoly(s.piece_charpolys[k], one, enc)}
                           for k, p in enumerate(s.pieces)]
        entry["centre_row_zero"] = s.centre_row_zero
        entry["certificates"] = s.certificates
    return entry


def _data(weights, spectra, an, per_nu_max, real):
    N = weights.N
    enc = _Encoder()
    blocks = [_block_entry(s, enc, per_nu_max) for s in spectra]
    return {
        "N": N, "field_M": weights.field.M, "block_size": 43,
        "eigenvalue_count": 42 * N + 1,
        "real_weights": real.result is True,
        "smith_theorem": "monic squarefree f of degree d, distinct centres z_i: roots lie in the union of "
                         "D(z_i, d |f(z_i)| / prod_{j != i} |z_i - z_j|); a component of k discs holds k roots",
        "candidates": [str(q) for q in CANDIDATES],
        "modular_image": {"p": modular_image(weights.field.M)[0], "zeta_image": modular_image(weights.field.M)[1],
                          "meaning": "zeta_M -> zeta_image mod p; 'mod p' certificates: gcd(phi f, phi f') = 1 "
                                     "(squarefree) or gcd(phi f, phi g) = 1 (coprime) in F_p[x]"},
        "blocks": blocks,
        "eta_fourier_indices": sorted(set(an.eta_nus)),
        "eta_multiplicity": an.eta_mult,
    }
