"""Direct tests of the checker's spectrum primitives (certify.check.replay_spectrum) against exact
arithmetic: the interval Horner bound |f(z)|^2 (_abs2_upper), Smith's disc test (_smith_failure), the
modular image and coprimality certificate (_Modular, _coprime), the characteristic polynomial
(_charpoly, against tests/helpers.charpoly), exact deflation (_deflate), rank (_rank), sign (_sign)
and the exact modulus decisions (_Root.cmp_modulus, _lt, _covered, _attains, _in_disc,
_Factor.is_real_root, _Factor.cauchy_bound).
"""

import os
import random
from fractions import Fraction
from math import isqrt

import pytest
from hypothesis import HealthCheck, assume, given, settings, strategies as st

from certify.check import replay_spectrum as rs
from certify.check.errors import CheckFailure
from certify.check.intervals import enclose_grid
from certify.model.field import field
from certify.model.poly import poly_eval, poly_gcd, poly_mul
from helpers import charpoly

SCALE = int(os.environ.get("CHECK_PRIMITIVES_SCALE", "1"))       # more examples for a stress run


def examples(n):
    return settings(max_examples=n * SCALE, deadline=None, database=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])


F8, F5, F12 = field(8), field(5), field(12)
SQRT2 = F8.zeta(1) + F8.zeta(-1)

# ------------------------------------------------------------------------------------ exact oracles


def cmul(a, b):
    return a[0] * b[0] - a[1] * b[1], a[0] * b[1] + a[1] * b[0]


def ceval(coeffs, z):
    """f(z) exactly, f with rational (re, im) coefficients, lowest first."""
    acc = (Fraction(0), Fraction(0))
    for c in reversed(coeffs):
        acc = cmul(acc, z)
        acc = (acc[0] + c[0], acc[1] + c[1])
    return acc


def abs2(z):
    return z[0] * z[0] + z[1] * z[1]


def poly_from_roots(roots):
    """Monic prod (x - r) over complex rationals r = (re, im), lowest coefficient first."""
    p = [(Fraction(1), Fraction(0))]
    for r in roots:
        out = [(Fraction(0), Fraction(0))] * (len(p) + 1)
        for k, c in enumerate(p):
            out[k + 1] = (out[k + 1][0] + c[0], out[k + 1][1] + c[1])
            t = cmul(c, r)
            out[k] = (out[k][0] - t[0], out[k][1] - t[1])
        p = out
    return p


def as_field(coeffs, F=F8):
    """Complex-rational coefficients as elements of F (needs i = zeta_F^(M/4) in F)."""
    i = F.zeta(F.M // 4)
    return [F(re) + F(im) * i for re, im in coeffs]


def dyadic_near(q, bits):
    return Fraction(round(q * 2 ** bits), 2 ** bits)


def smith_radius2(coeffs, centres, i):
    """The exact square of Smith's radius d |f(z_i)| / prod_{j != i} |z_i - z_j|."""
    d = len(coeffs) - 1
    den = Fraction(1)
    for j, z in enumerate(centres):
        if j != i:
            den *= abs2((centres[i][0] - z[0], centres[i][1] - z[1]))
    return d * d * abs2(ceval(coeffs, centres[i])) / den


# ------------------------------------------------------------------------------------ _abs2_upper

dyadics = st.builds(lambda m, e: Fraction(m, 2 ** e), st.integers(-2 ** 40, 2 ** 40), st.integers(0, 40))
small_q = st.fractions(min_value=-50, max_value=50, max_denominator=64)


def _bound_close(bound, exact_re, exact_im, x, y, d, P):
    """bound <= (|Re f| + T)^2 + (|Im f| + T)^2, T a generous accumulated width (per step: rounding
    and the coefficient's width, a few units of 2^-P, and the width so far times 2(|x| + |y|))."""
    s, T = abs(x) + abs(y), Fraction(0)
    for _ in range(d):
        T = 2 * s * T + 8
    T /= 2 ** P
    return bound <= (abs(exact_re) + T) ** 2 + (abs(exact_im) + T) ** 2


@examples(150)
@given(st.lists(small_q, min_size=1, max_size=6), dyadics, dyadics, st.sampled_from([64, 128, 300]))
def test_abs2_upper_rational_coefficients(lower, x, y, P):
    coeffs = [(q, Fraction(0)) for q in lower] + [(Fraction(1), Fraction(0))]
    boxes = [enclose_grid(F8(c[0]), P) for c in coeffs]
    bound = rs._abs2_upper(boxes, x, y, P)
    fre, fim = ceval(coeffs, (x, y))
    assert bound >= fre * fre + fim * fim
    assert _bound_close(bound, fre, fim, x, y, len(coeffs) - 1, P)


@examples(100)
@given(st.lists(st.tuples(small_q, small_q), min_size=1, max_size=5), dyadics, dyadics, st.sampled_from([64, 200]))
def test_abs2_upper_complex_rational_coefficients(lower, x, y, P):
    coeffs = list(lower) + [(Fraction(1), Fraction(0))]
    boxes = [enclose_grid(c, P) for c in as_field(coeffs)]
    bound = rs._abs2_upper(boxes, x, y, P)
    fre, fim = ceval(coeffs, (x, y))
    assert bound >= fre * fre + fim * fim
    assert _bound_close(bound, fre, fim, x, y, len(coeffs) - 1, P)


dyadic_q = st.builds(lambda m, e: Fraction(m, 2 ** e), st.integers(-2 ** 20, 2 ** 20), st.integers(0, 12))


@examples(150)
@given(st.lists(dyadic_q, min_size=1, max_size=5),
       st.builds(lambda m, e: Fraction(m, 2 ** e), st.integers(-2 ** 30, 2 ** 30), st.integers(20, 70)),
       st.builds(lambda m, e: Fraction(m, 2 ** e), st.integers(-2 ** 30, 2 ** 30), st.integers(20, 70)),
       st.sampled_from([24, 40, 64]))
def test_abs2_upper_dyadic_coefficients_rounding_only(lower, x, y, P):
    """Dyadic coefficients on the grid (exact enclosures) and centres finer than the grid: the only
    slack is the outward rounding of each Horner step, which must never undershoot."""
    coeffs = [(q, Fraction(0)) for q in lower] + [(Fraction(1), Fraction(0))]
    boxes = [enclose_grid(F8(c[0]), P) for c in coeffs]
    assert all(b[0] == b[1] for b in boxes)
    bound = rs._abs2_upper(boxes, x, y, P)
    fre, fim = ceval(coeffs, (x, y))
    assert bound >= fre * fre + fim * fim
    assert _bound_close(bound, fre, fim, x, y, len(coeffs) - 1, P)


def _ge_sqrt2_multiple(u, B):
    """u >= B sqrt 2 for rationals u, B, exactly."""
    if B <= 0:
        return u >= 0 or u * u <= 2 * B * B
    return u >= 0 and u * u >= 2 * B * B


@examples(80)
@given(dyadics, dyadics, st.sampled_from([64, 128]))
def test_abs2_upper_irrational_coefficients(x, y, P):
    """f = x^2 - sqrt2 x + 1 (roots zeta_8^{+-1}): |f(z)|^2 = A + B sqrt 2 with a = x^2 - y^2 + 1,
    b = 2xy, A = a^2 + b^2 + 2(x^2 + y^2), B = -2(ax + by)."""
    f = [F8.one, -SQRT2, F8.one]
    bound = rs._abs2_upper([enclose_grid(c, P) for c in f], x, y, P)
    a, b = x * x - y * y + 1, 2 * x * y
    A, B = a * a + b * b + 2 * (x * x + y * y), -2 * (a * x + b * y)
    assert _ge_sqrt2_multiple(bound - A, B)


def test_abs2_upper_known_values():
    P = 64
    one = enclose_grid(F8.one, P)
    boxes = [enclose_grid(F8(-2), P), enclose_grid(F8.zero, P), one]                 # x^2 - 2
    assert rs._abs2_upper(boxes, Fraction(3, 2), Fraction(0), P) == Fraction(1, 16)   # (9/4 - 2)^2, exact
    assert rs._abs2_upper(boxes, Fraction(0), Fraction(1), P) == 9                    # |-1 - 2|^2
    assert rs._abs2_upper(boxes, Fraction(-1), Fraction(-1), P) == 8                  # (-1-i)^2 - 2 = 2i - 2
    assert rs._abs2_upper([enclose_grid(F8(Fraction(-1, 3)), P), one], Fraction(0), Fraction(0), P) \
        >= Fraction(1, 9)
    assert rs._abs2_upper([one], Fraction(5), Fraction(7), P) == 1                     # f = 1


# ------------------------------------------------------------------------------------ _smith_failure

def _discs(centres, rhos):
    return [(x, y, r) for (x, y), r in zip(centres, rhos)]


def _sqrt2_setup(bits=30):
    s = dyadic_near(Fraction(isqrt(2 * 4 ** bits), 2 ** bits), bits)
    coeffs = [(Fraction(-2), Fraction(0)), (Fraction(0), Fraction(0)), (Fraction(1), Fraction(0))]
    return [F8(-2), F8.zero, F8.one], coeffs, [(s, Fraction(0)), (-s, Fraction(0))]


def test_smith_sqrt2_exact_radius_accepted_smaller_rejected():
    f, coeffs, centres = _sqrt2_setup()
    s = centres[0][0]
    r = abs(s * s - 2) / s                                    # Smith: 2 |s^2 - 2| / |2 s|
    assert smith_radius2(coeffs, centres, 0) == r * r
    assert rs._smith_failure(f, _discs(centres, [r, r]), 64) is None            # exact arithmetic: equality holds
    assert rs._smith_failure(f, _discs(centres, [r * 2, r]), 64) is None
    small = r * (1 - Fraction(1, 2 ** 40))
    assert rs._smith_failure(f, _discs(centres, [small, r]), 64) == "disc 0: Smith's radius exceeds the recorded radius"
    assert rs._smith_failure(f, _discs(centres, [r, small]), 64) == "disc 1: Smith's radius exceeds the recorded radius"
    assert rs._smith_failure(f, _discs(centres, [r, r]), None) is None


def test_smith_rejections():
    f, coeffs, centres = _sqrt2_setup()
    s = centres[0][0]
    assert rs._smith_failure(f, _discs(centres, [s, s]), 64) == "discs 0 and 1 are not disjoint"        # touching
    assert rs._smith_failure(f, _discs(centres, [s, s - Fraction(1, 2 ** 80)]), 64) is None
    assert rs._smith_failure(f, _discs(centres, [3 * s, 0]), 64) == "discs 0 and 1 are not disjoint"
    assert rs._smith_failure(f, _discs(centres[:1], [1]), 64) == "1 discs recorded for a factor of degree 2"
    assert rs._smith_failure(f, _discs(centres * 2, [1] * 4), 64) == "4 discs recorded for a factor of degree 2"
    bad = [(Fraction(1, 3), Fraction(0), Fraction(1, 10)), (-s, Fraction(0), Fraction(1, 10))]
    assert rs._smith_failure(f, bad, 64) == "a disc centre is not a dyadic number"
    bad = [(s, Fraction(1, 5), Fraction(1, 10)), (-s, Fraction(0), Fraction(1, 10))]
    assert rs._smith_failure(f, bad, 64) == "a disc centre is not a dyadic number"
    neg = _discs(centres, [Fraction(1, 10), -Fraction(1, 10)])
    assert rs._smith_failure(f, neg, 64).startswith("disc 1: negative radius")


def test_smith_both_roots_in_one_disc_is_rejected():
    """Two centres near +sqrt 2: Smith's radius at each is large (the other root is far), so small
    disjoint discs there cannot be certified."""
    f, _, _ = _sqrt2_setup()
    a, b = Fraction(181, 128), Fraction(182, 128)
    assert rs._smith_failure(f, [(a, Fraction(0), Fraction(1, 1000)), (b, Fraction(0), Fraction(1, 1000))], 64) \
        is not None


def test_smith_linear_factor():
    f = [F5(Fraction(-1, 3)), F5.one]                                  # x - 1/3
    z = dyadic_near(Fraction(1, 3), 20)
    r = abs(z - Fraction(1, 3))
    assert rs._smith_failure(f, [(z, Fraction(0), r * (1 + Fraction(1, 2 ** 70)))], 64) is None
    assert rs._smith_failure(f, [(z, Fraction(0), r * (1 - Fraction(1, 2 ** 70)))], 64) is not None


@st.composite
def factor_and_centres(draw):
    """A monic polynomial with distinct complex-rational roots (degree 1..4) and dyadic centres near them."""
    d = draw(st.integers(1, 4))
    roots = draw(st.lists(st.tuples(st.fractions(-5, 5, max_denominator=30), st.fractions(-5, 5, max_denominator=30)),
                          min_size=d, max_size=d, unique=True))
    bits = draw(st.integers(6, 60))
    centres = [(dyadic_near(re, bits), dyadic_near(im, bits)) for re, im in roots]
    assume(len(set(centres)) == d)
    return poly_from_roots(roots), centres


@examples(120)
@given(factor_and_centres(), st.fractions(min_value=Fraction(1, 2 ** 60), max_value=1, max_denominator=2 ** 62))
def test_smith_accepts_above_and_rejects_below_the_exact_radius(fc, t):
    coeffs, centres = fc
    f = as_field(coeffs)
    d = len(coeffs) - 1
    r2 = [smith_radius2(coeffs, centres, i) for i in range(d)]
    # radii just above the exact Smith radius (rho^2 = r^2 (1 + t)^2 rounded up to a rational >= it)
    above = [Fraction(isqrt(int(q * (1 + t) ** 2 * 2 ** 256)) + 1, 2 ** 128) for q in r2]
    disjoint = all((above[i] + above[j]) ** 2 < abs2((centres[i][0] - centres[j][0], centres[i][1] - centres[j][1]))
                   for i in range(d) for j in range(i + 1, d))
    why = rs._smith_failure(f, _discs(centres, above), 64)
    if disjoint:
        assert why is None
    else:
        assert "not disjoint" in why
    # one radius just below: rejected, naming that disc (or the discs overlap anyway)
    k = 0 if d == 1 else d - 1
    below = list(above)
    below[k] = Fraction(isqrt(int(r2[k] * (1 - t / 2) ** 2 * 2 ** 256)), 2 ** 128)
    assume(below[k] * below[k] < r2[k])
    why = rs._smith_failure(f, _discs(centres, below), 64)
    assert why is not None
    if disjoint:
        assert why == f"disc {k}: Smith's radius exceeds the recorded radius"


def test_smith_needs_precision_escalation():
    """A radius above Smith's by a relative 2^-300 needs Horner at 512+ bits (the loop doubles P)."""
    f = [F8.one, -SQRT2, F8.one]                                        # roots zeta_8^{+-1}
    h = dyadic_near(Fraction(isqrt(2 ** 801), 2 ** 400) / 2, 400)       # ~ sqrt(2)/2 at 400 bits
    centres = [(h, h), (h, -h)]
    # exact |f(z)|^2 = A + B sqrt 2 at z = h + ih: enclose it tightly by intervals at 2048 bits
    a, b = h * h - h * h + 1, 2 * h * h
    A, B = a * a + b * b + 2 * (h * h + h * h), -2 * (a * h + b * h)
    lo, hi = Fraction(enclose_grid(A + B * SQRT2, 2048)[0], 2 ** 2048), \
        Fraction(enclose_grid(A + B * SQRT2, 2048)[1], 2 ** 2048)
    den = (2 * h) ** 2                                                   # |z_0 - z_1|^2
    rho2_hi = 4 * hi / den * (1 + Fraction(1, 2 ** 300))
    rho = Fraction(isqrt(int(rho2_hi * 2 ** 1600)) + 1, 2 ** 800)
    assert rs._smith_failure(f, _discs(centres, [rho, rho]), 64) is None
    rho_low = Fraction(isqrt(int(4 * lo / den * (1 - Fraction(1, 2 ** 300)) * 2 ** 1600)), 2 ** 800)
    assert rs._smith_failure(f, _discs(centres, [rho_low, rho]), 64) == \
        "disc 0: Smith's radius exceeds the recorded radius"


# ------------------------------------------------------------------------------------ _Modular

def _is_prime_trial(n):
    return n >= 2 and all(n % k for k in range(2, isqrt(n) + 1))


def _order(w, p):
    if w % p == 0:
        return None
    k, x = 1, w % p
    while x != 1:
        x, k = x * w % p, k + 1
    return k


@examples(400)
@given(st.integers(-5, 3000), st.integers(-5, 3000), st.integers(2, 60))
def test_modular_validity_is_prime_p_1_mod_M_and_order_M(p, w, M):
    """Valid iff p is prime, M | p - 1 and w (mod p) has multiplicative order exactly M (brute force)."""
    expected = _is_prime_trial(p) and (p - 1) % M == 0 and _order(w % p, p) == M
    mod = rs._Modular(p, w, M)
    assert mod.valid == expected
    assert (mod.powers == [pow(w, k, p) for k in range(M)]) if mod.valid else mod.powers == []


def _valid_pairs(M, limit=4000):
    out = []
    for p in range(M + 1, limit, M):
        if _is_prime_trial(p):
            ws = [w for w in range(1, p) if _order(w, p) == M]
            out.append((p, ws[0]))
    return out


@pytest.mark.parametrize("M", [2, 3, 5, 8, 12, 20])
def test_modular_valid_pairs_found_exactly(M):
    pairs = _valid_pairs(M, 400)
    assert pairs
    for p, _ in pairs:
        assert [w for w in range(p) if rs._Modular(p, w, M).valid] == [w for w in range(1, p) if _order(w, p) == M]
        assert not rs._Modular(p + 2 * M, 2, M).valid or _is_prime_trial(p + 2 * M)


def test_modular_rejects_non_integers_and_composites():
    assert not rs._Modular(61.0, 34, 5).valid and not rs._Modular(61, 34.0, 5).valid
    assert not rs._Modular("61", 34, 5).valid
    assert rs._Modular(61, pow(2, 12, 61), 5).valid                 # 2 is a primitive root mod 61
    assert not rs._Modular(61, pow(2, 6, 61), 5).valid              # order 10
    assert not rs._Modular(341, 2, 5).valid                         # 341 = 11 * 31 (a Fermat pseudoprime)
    assert rs._Modular(61, pow(2, 5, 61), 12).valid and not rs._Modular(61, pow(2, 10, 61), 12).valid  # order 6


def _random_element(rng, F, size=3):
    return F.element([Fraction(rng.randint(-size, size), rng.choice([1, 1, 2, 3])) for _ in range(F.degree)])


@pytest.mark.parametrize("M", [5, 12])
def test_modular_image_is_a_ring_map(M):
    F = field(M)
    p = 61
    w = next(w for w in range(2, p) if _order(w, p) == M)
    mod = rs._Modular(p, w, M)
    assert mod.valid
    for k in range(-M, 3 * M):
        assert mod.image([F.zeta(k)]) == [pow(w, k % M, p)]           # zeta^k, reduced mod Phi_M
    rng = random.Random(M)
    for _ in range(40):
        u, v = _random_element(rng, F), _random_element(rng, F)
        (a,), (b,) = mod.image([u]), mod.image([v])
        assert mod.image([u * v]) == [a * b % p] and mod.image([u + v]) == [(a + b) % p]
        assert mod.image([u, v, F.one]) == [a, b, 1]
    assert mod.image([F(Fraction(1, p))]) is None
    assert mod.image([F.one, F(Fraction(2, 3 * p)) * F.zeta(1)]) is None
    assert mod.image([F(Fraction(5, 7))]) == [5 * pow(7, -1, p) % p]
    assert mod.image([F(p)]) == [0] and mod.image([]) == []


def _random_poly(rng, F, d, size=2):
    return [_random_element(rng, F, size) for _ in range(d)] + [F.one]


@pytest.mark.parametrize("M,p", [(5, 61), (12, 61), (5, 1000151), (12, 1000213)])
def test_coprime_against_the_exact_gcd(M, p):
    F = field(M)
    assert _is_prime_trial(p) and (p - 1) % M == 0
    w = next(pow(g, (p - 1) // M, p) for g in range(2, p) if _order(pow(g, (p - 1) // M, p), p) == M)
    mod = rs._Modular(p, w, M)
    assert mod.valid
    rng = random.Random(p)
    agree = 0
    for trial in range(50):
        f = _random_poly(rng, F, rng.randint(1, 3))
        g = _random_poly(rng, F, rng.randint(1, 3))
        if trial % 3 == 0:                                            # a common factor
            h = _random_poly(rng, F, rng.randint(1, 2))
            f, g = poly_mul(f, h), poly_mul(g, h)
        exact = len(poly_gcd(f, g)) == 1
        if mod.coprime(f, g):
            assert exact                                              # soundness of the certificate
            agree += 1
        assert rs._coprime(mod, f, g) == exact                        # with the exact fallback: equal
        if trial % 3 == 0:
            assert not exact and not mod.coprime(f, g)
    assert agree >= 10


def test_coprime_known_cases():
    F = F5
    mod = rs._Modular(61, pow(2, 12, 61), 5)
    x2m2 = [F(-2), F.zero, F.one]
    assert mod.coprime(x2m2, [F.zero, F(2)])                          # x^2 - 2, its derivative 2x
    assert not mod.coprime(x2m2, x2m2)
    common = poly_mul([F(-1), F.one], [F(-2), F.one]), poly_mul([F(-1), F.one], [F(5), F.one])   # root 1
    assert not mod.coprime(*common) and not rs._coprime(mod, *common)
    # a leading coefficient divisible by p: the image drops a degree, the certificate refuses
    assert not mod.coprime([F.one, F(61)], [F(-2), F.one])
    assert rs._coprime(mod, [F.one, F(61)], [F(-2), F.one])          # exact fallback: coprime
    # x - 1 and x - 62: distinct over Q, equal mod 61 -> modular test fails, exact fallback decides
    f, g = [F(-1), F.one], [F(-62), F.one]
    assert not mod.coprime(f, g) and rs._coprime(mod, f, g)
    assert mod.coprime([F.one], [F(-2), F.one])                       # a nonzero constant


# ------------------------------------------------------------------------------------ _charpoly

def _random_matrix(rng, F, n, density):
    def entry():
        if rng.random() > density:
            return F.zero
        return F.element([Fraction(rng.randint(-4, 4), rng.choice([1, 2, 3, 16])) for _ in range(F.degree)])
    return [[entry() for _ in range(n)] for _ in range(n)]


@pytest.mark.parametrize("M", [5, 12])
def test_charpoly_against_faddeev_leverrier(M):
    F = field(M)
    rng = random.Random(M)
    for n in (1, 2, 3, 4, 5, 6):
        for density in (0.3, 1.0):
            A = _random_matrix(rng, F, n, density)
            assert rs._charpoly(A, F) == charpoly(A, F), (n, density)


def test_charpoly_known_values():
    F = F12
    z = F.zeta(1)
    tri = [[z, F(1), F(7)], [F.zero, F(2), F(3)], [F.zero, F.zero, z * z]]
    expected = poly_mul(poly_mul([-z, F.one], [F(-2), F.one]), [-z * z, F.one])
    assert rs._charpoly(tri, F) == expected
    assert rs._charpoly([[F(5)]], F) == [F(-5), F.one]
    assert rs._charpoly([[F(1), F(2)], [F(3), F(4)]], F) == [F(-2), F(-5), F.one]
    nil = [[F.zero, F.one, F.zero], [F.zero, F.zero, F.one], [F.zero, F.zero, F.zero]]
    assert rs._charpoly(nil, F) == [F.zero, F.zero, F.zero, F.one]
    companion = [[F.zero, F.zero, F(6)], [F.one, F.zero, F(-11)], [F.zero, F.one, F(6)]]   # (x-1)(x-2)(x-3)
    assert rs._charpoly(companion, F) == [F(-6), F(11), F(-6), F.one]
    n = 5
    I5 = [[F.one if i == j else F.zero for j in range(n)] for i in range(n)]
    assert rs._charpoly(I5, F) == [F(c) for c in (-1, 5, -10, 10, -5, 1)]


# ------------------------------------------------------------------------------------ _deflate

def test_deflate_exact_multiplicities():
    rng = random.Random(8)
    F = F12
    for _ in range(30):
        v = _random_element(rng, F)
        q = _random_poly(rng, F, rng.randint(0, 3))
        if poly_eval(q, v).is_zero():
            continue
        m = rng.randint(0, 4)
        p = q
        for _ in range(m):
            p = poly_mul(p, [-v, F.one])
        assert rs._deflate(p, v) == (m, q)
    assert rs._deflate([F(3)], F.one) == (0, [F(3)])
    x2m2 = [F(-2), F.zero, F.one]
    assert rs._deflate(x2m2, F(1)) == (0, x2m2)
    sq = poly_mul([F(-1), F.one], [F(-1), F.one])                     # (x - 1)^2
    assert rs._deflate(sq, F.one) == (2, [F.one])
    assert rs._deflate(sq, F(-1)) == (0, sq)


# ------------------------------------------------------------------------------------ _rank

def _matmul(A, B, F):
    return [[sum((A[i][t] * B[t][j] for t in range(len(B))), F.zero) for j in range(len(B[0]))]
            for i in range(len(A))]


@pytest.mark.parametrize("M", [5, 12])
def test_rank_of_matrices_of_known_rank(M):
    """B C with B = [I_r; X] (n x r) and C = [I_r | Y] (r x n) has rank exactly r (its leading r x r
    block is I_r); rows and columns permuted, rows scaled."""
    F = field(M)
    rng = random.Random(M + 1)
    for n in (1, 2, 3, 4, 5, 6):
        for r in range(0, n + 1):
            B = [[F.one if i == j else F.zero for j in range(r)] for i in range(r)] + \
                [[_random_element(rng, F, 2) for _ in range(r)] for _ in range(n - r)]
            C = [[F.one if i == j else F.zero for j in range(r)] + [_random_element(rng, F, 2) for _ in range(n - r)]
                 for i in range(r)]
            A = _matmul(B, C, F) if r else [[F.zero] * n for _ in range(n)]
            rows, cols = list(range(n)), list(range(n))
            rng.shuffle(rows)
            rng.shuffle(cols)
            A = [[A[i][j] * (F.zeta(i) * 2) for j in cols] for i in rows]
            assert rs._rank(A) == r, (n, r)
    assert rs._rank([]) == 0
    assert rs._rank([[F.zero, F.one], [F.zero, F(2)]]) == 1
    assert rs._rank([[F.one, F(2), F(3)]]) == 1 and rs._rank([[F.one], [F(2)], [F(3)]]) == 1
    assert rs._rank([[F.zero, F.zero, F.one], [F.zero, F.one, F.zero], [F.one, F.zero, F.zero]]) == 3


# ------------------------------------------------------------------------------------ _sign

def _close_convergent(bits):
    p, q = 1, 1
    while 2 * q * q <= 2 ** bits:
        p, q = p + 2 * q, p + q
    return p, q


@examples(150)
@given(st.fractions(min_value=-100, max_value=100, max_denominator=10 ** 6),
       st.fractions(min_value=-100, max_value=100, max_denominator=10 ** 6))
def test_sign_of_a_plus_b_sqrt2(a, b):
    v = F8(a) + F8(b) * SQRT2
    if a == b == 0:
        expected = 0
    elif a >= 0 and b >= 0 or a <= 0 and b <= 0:
        expected = 1 if a + b > 0 else -1
    else:                                                   # opposite signs: compare a^2 with 2 b^2
        expected = (1 if a > 0 else -1) if a * a > 2 * b * b else (1 if b > 0 else -1)
    assert rs._sign(v, "claim x") == expected


def test_sign_raises_the_precision_and_fails_at_the_cap():
    for bits in (200, 1000, 4000):
        p, q = _close_convergent(bits)
        v = SQRT2 - F8(Fraction(p, q))
        assert rs._sign(v, "claim x") == (-1 if p * p > 2 * q * q else 1)
    p, q = _close_convergent(rs.MAX_PREC + 200)
    with pytest.raises(CheckFailure, match=r"^claim convergence: the sign of an exact real number is undecided"):
        rs._sign(SQRT2 - F8(Fraction(p, q)), "convergence")
    assert rs._sign(F8.zero, "x") == 0 and rs._sign(F8(Fraction(-1, 10 ** 30)), "x") == -1
    assert rs._sign(F8(Fraction(1, 2 ** 4000)), "x") == 1
    assert rs._sign(F12.sqrt_rational(3) - F12(Fraction(17, 10)), "x") == 1


def test_sign_of_a_tiny_rational():
    assert rs._sign(F8(Fraction(1, 2 ** 5000)), "x") == 1


# ------------------------------------------------------------------------------------ exact modulus decisions

def test_root_cmp_modulus():
    F = F12
    r = rs._Root(F(Fraction(-1, 2)), 1, {})
    assert r.q == Fraction(-1, 2) and r.abs == Fraction(1, 2)
    assert [r.cmp_modulus(t, "x") for t in (Fraction(1, 4), Fraction(1, 2), Fraction(1))] == [1, 0, -1]
    assert r.cmp_modulus(Fraction(-1), "x") == 1
    z = rs._Root(F.zeta(1) * Fraction(1, 2), 2, {0: 2})                # |z| = 1/2, not rational
    assert z.q is None and z.abs is None
    assert [z.cmp_modulus(t, "x") for t in (Fraction(1, 4), Fraction(1, 2), Fraction(3, 4))] == [1, 0, -1]
    assert z.cmp_modulus(Fraction(-1), "x") == 1 and z.cmp_modulus(Fraction(-1, 2), "x") == 1   # |z| > t < 0
    assert z.cmp_modulus(Fraction(0), "x") == 1 and rs._Root(F.zero, 1, {}).cmp_modulus(Fraction(0), "x") == 0
    s = rs._Root(F.sqrt_rational(3) * F.zeta(3), 1, {})               # i sqrt 3: |s| = sqrt 3
    assert s.cmp_modulus(Fraction(17, 10), "x") == 1 and s.cmp_modulus(Fraction(7, 4), "x") == -1
    c = z.conjugate()
    assert c.value == z.value.conj() and c.mult == 2 and c.by_piece == {0: 2}


def _factor(discs, real=False):
    return rs._Factor([F8.one] * (len(discs) + 1), 1, discs, real)


def test_disc_modulus_decisions():
    h = Fraction(1, 2)
    f = _factor([(Fraction(3, 10), Fraction(4, 10), Fraction(1, 100))])   # |centre| = 1/2, rho = 1/100
    assert f.cc == [Fraction(1, 4)] and f.ok and f.degree == 1
    assert rs._lt("disc", (f, 0), Fraction(52, 100), "x") is True          # 0.51 < 0.52
    assert rs._lt("disc", (f, 0), Fraction(51, 100), "x") is None          # touches: not proven
    assert rs._lt("disc", (f, 0), Fraction(49, 100), "x") is False         # 0.49 <= 0.49 (the inner edge)
    assert rs._lt("disc", (f, 0), Fraction(495, 1000), "x") is None
    assert rs._covered("disc", (f, 0), Fraction(51, 100), "x")
    assert not rs._covered("disc", (f, 0), Fraction(509, 1000), "x")
    assert not rs._covered("disc", (f, 0), Fraction(1, 200), "x")          # bound below the radius
    g = _factor([(Fraction(0), Fraction(0), Fraction(1))])                  # the disc |x| <= 1 around 0
    assert not rs._covered("disc", (g, 0), Fraction(0), "x") and not rs._covered("disc", (g, 0), Fraction(1, 2), "x")
    assert rs._covered("disc", (g, 0), Fraction(1), "x")
    assert rs._attains("disc", (f, 0), Fraction(49, 100), "x")
    assert not rs._attains("disc", (f, 0), Fraction(491, 1000), "x")
    assert rs._in_disc(f.discs[0], Fraction(3, 10), Fraction(41, 100))
    assert not rs._in_disc(f.discs[0], Fraction(3, 10), Fraction(411, 1000))
    r = rs._Root(F8(h), 1, {})
    assert rs._lt("exact", r, Fraction(1, 2), "x") is False and rs._lt("exact", r, Fraction(3, 4), "x") is True
    assert rs._covered("exact", r, h, "x") and not rs._covered("exact", r, Fraction(49, 100), "x")
    assert rs._attains("exact", r, h, "x") and not rs._attains("exact", r, Fraction(51, 100), "x")
    none = _factor([])
    assert not none.ok and rs._lt("disc", (none, 0), Fraction(1), "x") is None


def test_lt_lambda_with_an_interval():
    f = _factor([(Fraction(3, 10), Fraction(4, 10), Fraction(1, 100))])    # |root| in [0.49, 0.51]
    assert rs._lt_lambda("disc", (f, 0), (Fraction(52, 100), Fraction(53, 100)), "x") is True
    assert rs._lt_lambda("disc", (f, 0), (Fraction(40, 100), Fraction(49, 100)), "x") is False
    assert rs._lt_lambda("disc", (f, 0), (Fraction(50, 100), Fraction(60, 100)), "x") is None
    assert rs._lt_lambda("disc", (f, 0), Fraction(52, 100), "x") is True


def test_is_real_root():
    assert _factor([(Fraction(1), Fraction(0), Fraction(1, 10))], real=True).is_real_root(0) is True
    assert _factor([(Fraction(1), Fraction(0), Fraction(1, 10))], real=False).is_real_root(0) is None
    assert _factor([(Fraction(1), Fraction(1, 20), Fraction(1, 10))], real=True).is_real_root(0) is None
    assert _factor([(Fraction(1), Fraction(1, 5), Fraction(1, 10))], real=True).is_real_root(0) is False
    assert _factor([(Fraction(1), Fraction(-1, 5), Fraction(1, 10))], real=True).is_real_root(0) is False
    assert _factor([(Fraction(1), Fraction(1, 10), Fraction(1, 10))], real=True).is_real_root(0) is None


def test_cauchy_bound_bounds_every_root():
    rng = random.Random(4)
    for _ in range(20):
        roots = [(Fraction(rng.randint(-30, 30), rng.randint(1, 9)), Fraction(rng.randint(-30, 30), rng.randint(1, 9)))
                 for _ in range(rng.randint(1, 4))]
        coeffs = poly_from_roots(roots)
        f = rs._Factor(as_field(coeffs), 1, [], False)
        bound = f.cauchy_bound()
        assert all(abs2(r) <= bound * bound for r in roots)
        exact = 1 + sum(isqrt(int(abs2(c) * 2 ** 512)) for c in coeffs[:-1]) / Fraction(2 ** 256)
        assert bound >= exact - len(coeffs) * Fraction(1, 2 ** 250)
    f = rs._Factor([F8(-6), F8(11), F8(-6), F8.one], 1, [], True)           # (x-1)(x-2)(x-3)
    assert f.cauchy_bound() == 24
    f = rs._Factor([-SQRT2, F8.one], 1, [], True)
    assert 1 + Fraction(141, 100) < f.cauchy_bound() < 1 + Fraction(142, 100)


def test_cauchy_bound_of_a_linear_factor_is_above_one_plus_the_modulus():
    """x + c with c = a + bi (not rational): the bound is >= 1 + |c| exactly ((bound - 1)^2 >= a^2 + b^2),
    and within 2^-250 of it."""
    rng = random.Random(12)
    i = F8.zeta(2)
    for _ in range(200):
        a = Fraction(rng.randint(-10 ** 6, 10 ** 6), rng.randint(1, 10 ** 6))
        b = Fraction(rng.randint(1, 10 ** 6), rng.randint(1, 10 ** 6)) * rng.choice([1, -1])
        bound = rs._Factor([F8(a) + F8(b) * i, F8.one], 1, [], False).cauchy_bound()
        assert (bound - 1) ** 2 >= a * a + b * b
        assert (bound - 1 - Fraction(1, 2 ** 250)) ** 2 < a * a + b * b
