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

from .expr import ExpressionError, evaluate
from .numtheory import sqrt_up_to_sign

__all__ = ["CyclotomicField", "CyclotomicNumber", "field", "BallArithmetic", "evaluate_ball"]


def _as_fmpq(q):
    if isinstance(q, fmpq):
        return q
    q = Fraction(q)
    return fmpq(q.numerator, q.denominator)


class CyclotomicField:
    """The field Q(zeta_M) with zeta_M = exp(2 pi i / M); use :func:`field` to share instances."""

    def __init__(self, M):
        if M < 1:
            raise ValueError("M must be a positive integer")
        self.M = M
        self.modulus = fmpq_poly(fmpz_poly.cyclotomic(M))
        self.degree = self.modulus.degree()
        self.zero = CyclotomicNumber(self, fmpq_poly([]))
        self.one = CyclotomicNumber(self, fmpq_poly([1]))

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

    def zeta(self, k):
        """zeta_M^k for any integer k (exact)."""
        k %= self.M
        return CyclotomicNumber(self, fmpq_poly([0] * k + [1]) % self.modulus)

    def root_of_unity(self, turns):
        """exp(2 pi i * turns) for a rational number of turns whose denominator divides M."""
        t = Fraction(turns) * self.M
        if t.denominator != 1:
            raise ValueError(f"exp(2 pi i {turns}) is not in Q(zeta_{self.M})")
        return self.zeta(t.numerator)

    def cos_turns(self, turns):
        """cos(2 pi * turns) exactly, as (z + 1/z) / 2."""
        z = self.root_of_unity(turns)
        return (z + z.conj()) * self(Fraction(1, 2))

    def sin_turns(self, turns):
        """sin(2 pi * turns) exactly, as (z - 1/z) / (2i); needs 4 | M."""
        z = self.root_of_unity(turns)
        i = self.root_of_unity(Fraction(1, 4))
        return (z - z.conj()) * (i * self(2)).inverse()

    def sqrt_rational(self, q):
        """The principal square root of a rational q, exactly (needs sqrt_conductor(q) | M).

        Built from Gauss sums (:func:`certify.numtheory.sqrt_up_to_sign`); the sign is fixed by a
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

    __slots__ = ("field", "poly")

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
        other = self._coerce(other)
        if other is NotImplemented:
            return other
        return CyclotomicNumber(self.field, self.poly + other.poly)

    __radd__ = __add__

    def __sub__(self, other):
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
        other = self._coerce(other)
        if other is NotImplemented:
            return False
        return self.poly == other.poly

    def __hash__(self):
        return hash((self.field.M, str(self.poly)))

    def __repr__(self):
        return f"<{self.poly} in Q(zeta_{self.field.M})>"

    def is_zero(self):
        return self.poly.is_zero()

    def conj(self):
        """Complex conjugate: zeta -> zeta^-1 (exact)."""
        M = self.field.M
        coeffs = self.poly.coeffs()
        out = [fmpq(0)] * M
        for k, c in enumerate(coeffs):
            out[(-k) % M] += c
        return CyclotomicNumber(self.field, fmpq_poly(out) % self.field.modulus)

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
        """(numerators, denominator): self = sum_k numerators[k] zeta_M^k / denominator, as Python ints."""
        return [int(c) for c in self.poly.numer().coeffs()], int(self.poly.denom())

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
    def is_zero(x):
        if x == 0:
            return True
        if not x.contains(0):
            return False
        raise ExpressionError("cannot decide division by zero with balls")
