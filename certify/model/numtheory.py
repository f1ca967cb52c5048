"""Elementary number theory shared by the exact field and the independent checker (no python-flint).

>>> lcm(4, 6), sqrt_conductor(3), sqrt_conductor(2), sqrt_conductor(5), sqrt_conductor(-1)
(12, 12, 8, 5, 4)
"""

from fractions import Fraction
from math import gcd

__all__ = ["lcm", "is_prime", "prime_factors", "squarefree_split", "sqrt_conductor", "sqrt_up_to_sign"]


def lcm(*values):
    """Least common multiple of positive integers (1 for no argument)."""
    out = 1
    for v in values:
        out = out * v // gcd(out, v)
    return out


MILLER_RABIN_BASES = (2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37)
MILLER_RABIN_LIMIT = 3317044064679887385961981   # bases up to 37 decide primality below this


def is_prime(n):
    """Deterministic Miller-Rabin with the prime bases up to 37: a proof of primality for
    n < 3.3 * 10^24; larger n are reported as not (provably) prime.

    >>> [q for q in range(30) if is_prime(q)], is_prime(2**61 - 1), is_prime(2**61 + 1)
    ([2, 3, 5, 7, 11, 13, 17, 19, 23, 29], True, False)
    """
    if n < 2 or n >= MILLER_RABIN_LIMIT:
        return False
    for q in MILLER_RABIN_BASES:
        if n % q == 0:
            return n == q
    d, s = n - 1, 0
    while d % 2 == 0:
        d, s = d // 2, s + 1
    for a in MILLER_RABIN_BASES:
        x = pow(a, d, n)
        if x in (1, n - 1):
            continue
        for _ in range(s - 1):
            x = x * x % n
            if x == n - 1:
                break
        else:
            return False
    return True


def prime_factors(n):
    """Prime factorisation of a positive integer by trial division: {p: e}."""
    out, p = {}, 2
    while p * p <= n:
        while n % p == 0:
            out[p] = out.get(p, 0) + 1
            n //= p
        p += 1
    if n > 1:
        out[n] = out.get(n, 0) + 1
    return out


def squarefree_split(q):
    """Write a nonzero rational q as sign * s^2 * d, d a squarefree positive integer: (sign, s, d)."""
    q = Fraction(q)
    sign = 1 if q > 0 else -1
    n = abs(q.numerator) * q.denominator  # |q| = n / den^2
    s, d = 1, 1
    for p, e in prime_factors(n).items():
        s *= p ** (e // 2)
        if e % 2:
            d *= p
    return sign, Fraction(s, q.denominator), d


def sqrt_conductor(q):
    """An M such that :func:`sqrt_up_to_sign` of q lies in Q(zeta_M).

    sqrt(2) uses zeta_8, sqrt(p) uses zeta_p for p = 1 mod 4 and zeta_{4p} for p = 3 mod 4,
    and a negative radicand needs i = zeta_4.
    """
    sign, _, d = squarefree_split(q)
    parts = [4] if sign < 0 else []
    for p in prime_factors(d):
        parts.append(8 if p == 2 else (p if p % 4 == 1 else 4 * p))
    return lcm(*parts)


def sqrt_up_to_sign(F, q):
    """An element r of the field F with r^2 = q, built from Gauss sums (q a nonzero rational).

    F needs ``F(q)``, ``F.root_of_unity(turns)`` and ring operations.  The sign of r is
    not fixed here: the caller decides it with its own rigorous enclosure.
    sqrt(2) = zeta_8 + zeta_8^-1; for an odd prime p the Gauss sum g = sum_k (k/p) zeta_p^k
    has g^2 = (-1)^((p-1)/2) p, so sqrt(p) = g (p = 1 mod 4) or -i g (p = 3 mod 4).
    """
    sign, s, d = squarefree_split(q)
    root = F(s)
    for p in prime_factors(d):
        if p == 2:
            factor = F.root_of_unity(Fraction(1, 8)) + F.root_of_unity(Fraction(-1, 8))
        else:
            factor = F(0)
            for k in range(1, p):
                term = F.root_of_unity(Fraction(k, p))
                factor = factor + term if pow(k, (p - 1) // 2, p) == 1 else factor - term
            if p % 4 == 3:
                factor = factor * F.root_of_unity(Fraction(-1, 4))
        root = root * factor
    if sign < 0:
        root = root * F.root_of_unity(Fraction(1, 4))
    return root
