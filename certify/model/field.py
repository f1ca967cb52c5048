"""Exact arithmetic in cyclotomic fields Q(zeta_M), zeta_M = exp(2 pi i / M).

An element is stored as a polynomial in zeta_M with rational coefficients, reduced
modulo the cyclotomic polynomial Phi_M (python-flint ``fmpq_poly``).  This is a
canonical form: two elements are equal exactly when their reduced polynomials are
equal, so ``==``, :meth:`CyclotomicNumber.is_real` and
:meth:`CyclotomicNumber.is_rational` are exact decisions, not numerical tests.

:meth:`CyclotomicNumber.to_acb` returns a ball that is guaranteed to contain the
exact complex value (the powers of zeta are Arb enclosures of exp(2 pi i k / M)).

>>> F = CyclotomicField(12)
>>> s3 = F.sqrt_rational(3)
>>> s3 * s3 == F(3)
True
>>> (F.zeta(1) + F.zeta(-1)) == s3          # 2 cos(pi/6) = sqrt(3)
True
>>> F.zeta(3) * F.zeta(3) == F(-1)           # i^2 = -1
True
"""

from fractions import Fraction
from functools import lru_cache

from flint import acb, arb, ctx, fmpq, fmpq_poly, fmpz_poly

from .expr import MAX_CONDUCTOR, ExpressionError, evaluate
from .numtheory import prime_factors, sqrt_up_to_sign

__all__ = ["CyclotomicField", "CyclotomicNumber", "field", "BallArithmetic", "evaluate_ball"]


_WORD_BITS = 64
_LINEAR = 16          # per coefficient word of a sum, a negation or a rational multiple
_PRODUCT = 150        # per coefficient word of a product of polynomials, before its remainder
_REDUCE = 2500        # per coefficient word of a dense polynomial beyond the degree, in a remainder modulo Phi_M
_MONOMIAL = 500       # per coefficient of zeta^k beyond the degree (the remainder of a monomial)
_INVERSE = 16         # per phi(M) * (bits of the inverse), for an extended gcd with Phi_M
_ENCLOSE = 3000       # per power of zeta enclosed in a ball
_CALL = 50000         # per root of unity or trigonometric value: the interpreter's overhead


def _words(length, bits):
    """Machine words of `length` coefficients of `bits` bits."""
    return max(length, 1) * (1 + bits // _WORD_BITS)


_CACHE_COEFFS = 1 << 21   # coefficients a field keeps in its caches of roots of unity and cosines


def _as_fmpq(q):
    t = type(q)
    if t is fmpq:
        return q
    if t is int:
        return fmpq(q)
    if t is not Fraction:
        q = Fraction(q)
    return fmpq(q.numerator, q.denominator)


class CyclotomicField:
    """The field Q(zeta_M) with zeta_M = exp(2 pi i / M); use :func:`field` to share instances."""

    def __init__(self, M):
        if not 1 <= M <= MAX_CONDUCTOR:
            raise ValueError(f"M must be an integer in 1..{MAX_CONDUCTOR} (MAX_CONDUCTOR), not {M}")
        self.M = M
        self.modulus = fmpq_poly(fmpz_poly.cyclotomic(M))
        self.degree = self.modulus.degree()
        # log2 of the Euclidean norm of Phi_M, rounded up (for the bound in inverse_bits)
        self._log2_modulus_norm = (sum(int(c) ** 2 for c in self.modulus.numer().coeffs()).bit_length() + 1) // 2
        self.zero = CyclotomicNumber(self, fmpq_poly([]))
        self.one = CyclotomicNumber(self, fmpq_poly([1]))
        self._cache, self._cached = {}, 0      # zeta^k and cos values formed before (values never change)

    def __repr__(self):
        return f"CyclotomicField({self.M})"

    def __call__(self, q):
        """The rational number q (int, Fraction, fmpq or decimal string) as a field element."""
        return CyclotomicNumber(self, fmpq_poly([_as_fmpq(q)]))

    def rational(self, q):
        return self(q)

    @staticmethod
    def is_zero(x):
        return x.is_zero()

    def element(self, coefficients):
        """The element sum_k c_k zeta_M^k from rational coefficients c_0, c_1, ..."""
        return CyclotomicNumber(self, fmpq_poly([_as_fmpq(c) for c in coefficients]) % self.modulus)

    def element_from_ratios(self, pairs):
        """The element sum_k (p_k / q_k) zeta_M^k from integer pairs (p_k, q_k), q_k != 0: the same element
        as :meth:`element` of the Fractions p_k / q_k (flint reduces each fraction)."""
        return CyclotomicNumber(self, fmpq_poly([fmpq(p, q) for p, q in pairs]) % self.modulus)

    def zeta(self, k):
        """zeta_M^k for any integer k (exact; anything else, a float included, is a TypeError); kept once
        formed (:meth:`_keep`)."""
        if type(k) is not int:
            raise TypeError(f"zeta: the exponent must be an int, not {type(k).__name__}")
        k %= self.M
        x = self._cache.get(k)
        if x is None:
            x = self._keep(k, CyclotomicNumber(self, fmpq_poly([1]).left_shift(k) % self.modulus))
        return x

    def _keep(self, key, x):
        """x, stored under key while the caches hold fewer than _CACHE_COEFFS coefficients."""
        if self._cached < _CACHE_COEFFS:
            self._cache[key] = x
            self._cached += max(x.poly.length(), 1)
        return x

    def root_of_unity(self, turns):
        """exp(2 pi i * turns) for a rational number of turns whose denominator divides M."""
        t = Fraction(turns) * self.M
        if t.denominator != 1:
            raise ValueError(f"exp(2 pi i {turns}) is not in Q(zeta_{self.M})")
        return self.zeta(t.numerator)

    def cos_turns(self, turns):
        """cos(2 pi * turns) exactly, as (z + 1/z) / 2 with z = exp(2 pi i turns)."""
        t = Fraction(turns)
        x = self._cache.get(("cos", t))
        if x is None:
            x = self._keep(("cos", t), (self.root_of_unity(t) + self.root_of_unity(-t)) * self(Fraction(1, 2)))
        return x

    def sin_turns(self, turns):
        """sin(2 pi * turns) exactly, as (z - 1/z) / (2i) = (i/z - i z) / 2 with z = exp(2 pi i turns),
        i = exp(2 pi i / 4); needs 4 | M."""
        t = Fraction(turns)
        quarter = Fraction(1, 4)
        return (self.root_of_unity(quarter - t) - self.root_of_unity(quarter + t)) * self(Fraction(1, 2))

    @lru_cache(maxsize=256)
    def sqrt_rational(self, q):
        """The principal square root of a rational q, exactly (needs sqrt_conductor(q) | M).

        Built from Gauss sums (:func:`certify.model.numtheory.sqrt_up_to_sign`); the sign is fixed by a
        rigorous ball evaluation and the square is checked exactly, so the result is proven
        to be the principal root (real part > 0, or imaginary part > 0 for q < 0).
        """
        root = sqrt_up_to_sign(self, q)
        ball = root.to_acb(64)
        if (ball.real < 0) if q > 0 else (ball.imag < 0):
            root = -root
        if root * root != self(q):
            raise ArithmeticError(f"internal error: sqrt({q}) construction failed")
        return root

    # -- sizes and work estimates, for the bounded evaluation of certify.model.expr ------------------
    # A work estimate is a deterministic function of the operands' sizes (so a limit on it gives the
    # same verdict on every machine), in units of about a nanosecond of the development machine;
    # the constants _LINEAR ... _ENCLOSE were measured for every operation at M <= 20000.
    @staticmethod
    def size(x):
        """(length, bits) of an element: its number of stored coefficients, and the largest bit length
        of a numerator coefficient or of the common denominator (x = sum_k n_k zeta^k / d)."""
        p = x.poly
        return p.length(), max(p.numer().height_bits(), p.denom().bit_length())

    def inverse_bits(self, x):
        """An upper bound on the bits (as in :meth:`size`) of 1/x, for a nonzero x, known before computing it.

        With x = X/d: 1/x = d*S/R where S X + T Phi_M = R is the resultant relation; the coefficients
        of S and R are minors of the Sylvester matrix of X and Phi_M, bounded by Hadamard's
        inequality: |minor| <= ||X||^phi(M) * ||Phi_M||^deg(X) (Euclidean norms, ||X|| <= sqrt(len) 2^h).
        """
        length, bits = self.size(x)
        if length <= 1:
            return bits
        log2_norm = bits + (length.bit_length() + 1) // 2
        return self.degree * log2_norm + (length - 1) * self._log2_modulus_norm + bits + 1

    def work_sum(self, a, b):
        """Estimated work of a + b or a - b."""
        (la, ha), (lb, hb) = self.size(a), self.size(b)
        return _LINEAR * (_words(la, ha) + _words(lb, hb) + _words(max(la, lb), ha + hb + 1))

    def work_product(self, a, b):
        """Estimated work of a * b: a rational factor scales; otherwise a product of la + lb - 1
        coefficients of about ha + hb bits, and its remainder modulo Phi_M."""
        (la, ha), (lb, hb) = self.size(a), self.size(b)
        if la <= 1 or lb <= 1:
            return _LINEAR * (_words(la, ha) + _words(lb, hb) + _words(max(la, lb), ha + hb))
        length, words = la + lb - 1, 1 + (ha + hb + min(la, lb).bit_length()) // _WORD_BITS
        return _PRODUCT * length * words + _REDUCE * max(length - self.degree, 0) * words

    def work_inverse(self, x):
        """Estimated work of 1/x: a division for a rational x; otherwise an extended gcd with Phi_M,
        whose cost grows like phi(M) times the size of its result (at most :meth:`inverse_bits`)."""
        length, bits = self.size(x)
        if length <= 1:
            return _LINEAR * 4 * _words(1, bits)
        return _INVERSE * self.degree * self.inverse_bits(x)

    def work_conj(self, x):
        """Estimated work of x.conj() (a remainder of M + 1 coefficients modulo Phi_M)."""
        length, bits = self.size(x)
        words = 1 + bits // _WORD_BITS
        return _LINEAR * 2 * length * words + _REDUCE * max(self.M + 1 - self.degree, 0) * words

    def _work_zeta(self, k):
        """Estimated work of zeta(k): a monomial reduced modulo Phi_M."""
        return _LINEAR * self.degree + _MONOMIAL * max(k % self.M + 1 - self.degree, 0) + _CALL // 4

    def work_trig(self, turns, sine=False):
        """Estimated work of cos_turns(turns) (or sin_turns): two roots of unity and a sum."""
        t = Fraction(turns)
        shifts = (Fraction(1, 4) - t, Fraction(1, 4) + t) if sine else (t, -t)
        return sum(self._work_zeta((u * self.M).numerator) for u in shifts) + _LINEAR * 4 * self.degree + _CALL

    def work_sqrt(self, d):
        """Estimated work of sqrt_rational(d) for a squarefree integer d (|d| <= M): a Gauss sum of
        p - 1 roots of unity for each prime p | d, their product, a ball enclosure of the result
        (its sign) and the exact check of its square."""
        work, length = 0, self.degree
        for p in prime_factors(abs(d)):
            work += sum(self._work_zeta(k * self.M // p) + _LINEAR * 2 * length for k in range(1, p))
            work += _PRODUCT * 2 * length + _REDUCE * length
        words = 2 + abs(d).bit_length() // _WORD_BITS
        return work + _ENCLOSE * length + (_PRODUCT + _REDUCE) * 2 * length * words

    @lru_cache(maxsize=64)
    def _zeta_powers(self, prec):
        with ctx.workprec(prec):
            return [acb(*reversed(arb.sin_cos_pi_fmpq(fmpq(2 * k, self.M))))
                    for k in range(max(self.degree, 1))]


@lru_cache(maxsize=None)
def field(M):
    """The shared instance of Q(zeta_M)."""
    return CyclotomicField(M)


class CyclotomicNumber:
    """An exact element of Q(zeta_M); immutable."""

    __slots__ = ("field", "poly", "_ints", "_conj", "_hash")

    def __init__(self, F, poly):
        self.field = F
        self.poly = poly

    def _coerce(self, other):
        if isinstance(other, CyclotomicNumber):
            if other.field is not self.field:
                raise ValueError(f"mixing Q(zeta_{self.field.M}) and Q(zeta_{other.field.M})")
            return other
        if isinstance(other, (int, Fraction, fmpq)):
            return self.field(other)
        return NotImplemented

    def __add__(self, other):
        if type(other) is not CyclotomicNumber or other.field is not self.field:   # (the common case first)
            other = self._coerce(other)
            if other is NotImplemented:
                return other
        return CyclotomicNumber(self.field, self.poly + other.poly)

    __radd__ = __add__

    def __sub__(self, other):
        if type(other) is not CyclotomicNumber or other.field is not self.field:
            other = self._coerce(other)
            if other is NotImplemented:
                return other
        return CyclotomicNumber(self.field, self.poly - other.poly)

    def __rsub__(self, other):
        other = self._coerce(other)
        if other is NotImplemented:
            return other
        return other - self

    def __neg__(self):
        return CyclotomicNumber(self.field, -self.poly)

    def __mul__(self, other):
        if type(other) is not CyclotomicNumber or other.field is not self.field:
            other = self._coerce(other)
            if other is NotImplemented:
                return other
        if other.poly.degree() <= 0 or self.poly.degree() <= 0:   # a rational factor: no reduction
            return CyclotomicNumber(self.field, self.poly * other.poly)
        return CyclotomicNumber(self.field, (self.poly * other.poly) % self.field.modulus)

    __rmul__ = __mul__

    def inverse(self):
        """1 / self; raises ZeroDivisionError for zero (exact test)."""
        if self.is_zero():
            raise ZeroDivisionError("division by zero in Q(zeta_M)")
        if self.poly.degree() == 0:
            return CyclotomicNumber(self.field, fmpq_poly([1 / self.poly[0]]))
        g, s, _ = self.poly.xgcd(self.field.modulus)
        return CyclotomicNumber(self.field, (s / g[0]) % self.field.modulus)

    def __truediv__(self, other):
        other = self._coerce(other)
        if other is NotImplemented:
            return other
        return self * other.inverse()

    def __rtruediv__(self, other):
        other = self._coerce(other)
        if other is NotImplemented:
            return other
        return other * self.inverse()

    def __pow__(self, n):
        if not isinstance(n, int):
            return NotImplemented
        base, out = (self.inverse(), -n) if n < 0 else (self, n)
        result = self.field.one
        while out:
            if out & 1:
                result = result * base
            base = base * base
            out >>= 1
        return result

    def __eq__(self, other):
        if type(other) is not CyclotomicNumber or other.field is not self.field:
            other = self._coerce(other)
            if other is NotImplemented:
                return False
        return self.poly == other.poly

    def __hash__(self):
        try:
            return self._hash
        except AttributeError:
            self._hash = hash((self.field.M, str(self.poly)))      # kept: the element never changes
            return self._hash

    def __repr__(self):
        return f"<{self.poly} in Q(zeta_{self.field.M})>"

    def is_zero(self):
        return self.poly.is_zero()

    def conj(self):
        """Complex conjugate: zeta -> zeta^-1 (exact).

        For x = sum_{k<=d} c_k zeta^k: conj(x) = zeta^-d * sum_k c_k zeta^(d-k) = zeta^(M-d) * rev(x)(zeta).
        """
        try:
            return self._conj
        except AttributeError:
            pass
        p = self.poly
        d = p.degree()
        if d <= 0:
            return self
        reverse = fmpq_poly(p.numer().coeffs()[::-1], p.denom())
        out = CyclotomicNumber(self.field, reverse.left_shift(self.field.M - d) % self.field.modulus)
        self._conj = out                           # kept: the element never changes (no cycle back)
        return out

    def is_real(self):
        return self.conj() == self

    def is_imaginary(self):
        """True if the element is purely imaginary (conj(x) = -x; zero counts), exactly."""
        return self.conj() == -self

    def is_rational(self):
        return self.poly.degree() <= 0

    def to_fraction(self):
        """The value as a Fraction; raises ValueError if the element is not rational."""
        if not self.is_rational():
            raise ValueError("element is not rational")
        q = self.poly[0] if not self.is_zero() else fmpq(0)
        return Fraction(int(q.p), int(q.q))

    def sign(self, max_prec=4096):
        """The sign (-1, 0 or 1) of a real element, proven.

        Zero is decided exactly; otherwise the value is enclosed in balls of increasing
        precision until a ball excludes zero (this terminates for a nonzero value; the cap
        only guards against misuse).  Raises ValueError if the element is not real.
        """
        if not self.is_real():
            raise ValueError("sign of a non-real number")
        if self.is_zero():
            return 0
        prec = 64
        while prec <= max_prec:
            x = self.to_acb(prec).real
            if x > 0:
                return 1
            if x < 0:
                return -1
            prec *= 2
        raise ArithmeticError("sign undecided at the precision cap")

    def coefficients(self):
        """Rational coefficients c_0..c_{d-1} of the reduced form sum c_k zeta_M^k (as Fractions)."""
        return [Fraction(int(c.p), int(c.q)) for c in self.poly.coeffs()]

    def integer_coefficients(self):
        """(numerators, denominator): self = sum_k numerators[k] zeta_M^k / denominator, as Python ints
        (numerators a tuple; kept once formed, as the element never changes)."""
        try:
            return self._ints
        except AttributeError:
            self._ints = tuple(map(int, self.poly.numer().coeffs())), int(self.poly.denom())
            return self._ints

    def to_acb(self, prec=128):
        """A ball containing the exact value, computed at working precision prec (bits)."""
        powers = self.field._zeta_powers(prec)
        with ctx.workprec(prec):
            total = acb(0)
            for k, c in enumerate(self.poly.coeffs()):
                if c != 0:
                    total += powers[k] * c
            return total

    def __str__(self):
        if self.is_rational():
            return str(self.to_fraction())
        return str(self.poly).replace("x", f"z{self.field.M}")


def evaluate_ball(node, env, prec):
    """A complex ball containing the exact value of node, computed at prec bits."""
    with ctx.workprec(prec):
        return evaluate(node, env, BallArithmetic)


class BallArithmetic:
    """The field interface of :func:`evaluate` on Arb complex balls (see :func:`evaluate_ball`).

    Every operation returns a ball containing the exact result, at the working
    precision of the caller.  ``is_zero`` is answered only when the ball decides it
    (exactly zero, or excluding zero); otherwise it raises, because a ball cannot
    prove that a value is zero.
    """

    @staticmethod
    def rational(q):
        return acb(fmpq(q.numerator, q.denominator))

    @staticmethod
    def cos_turns(turns):
        return acb(arb.cos_pi_fmpq(fmpq(2 * turns.numerator, turns.denominator)))

    @staticmethod
    def sin_turns(turns):
        return acb(arb.sin_pi_fmpq(fmpq(2 * turns.numerator, turns.denominator)))

    @staticmethod
    def sqrt_rational(q):
        return acb(fmpq(q.numerator, q.denominator)).sqrt()

    @staticmethod
    def size(x):
        """(1, 0): a ball has fixed precision, no coefficient growth."""
        return 1, 0

    @staticmethod
    def work_sum(a, b):
        return 1

    work_product = work_sum

    @staticmethod
    def work_inverse(x):
        return 1

    @staticmethod
    def work_trig(turns, sine=False):
        return 1

    @staticmethod
    def work_sqrt(d):
        return 1

    @staticmethod
    def is_zero(x):
        if x == 0:
            return True
        if not x.contains(0):
            return False
        raise ExpressionError("cannot decide division by zero with balls")
