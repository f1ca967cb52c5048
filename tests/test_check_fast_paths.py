"""The checker's fast paths (issue 10 item 3) decide exactly what the slower formulas they replace
decide: integer forms of the Smith test and of the disc modulus comparisons against the Fraction
formulas, integer enclosures against the Fraction boxes, the decoders' integer pairs against the
Fractions, the kept conjugates / hashes / angles of the model, and the per-certificate piece record
cache, which must not let a value of another type share a genuine record."""

import random
from fractions import Fraction

import pytest

from certify.check import decode as dc
from certify.check import replay_spectrum as rs
from certify.check.errors import CheckFailure
from certify.check.intervals import enclose, enclose_grid, enclose_ints
from certify.model import expr
from certify.model.field import field
from certify.model.poly import poly_mul


# ------------------------------------------------------------------------------------ intervals


@pytest.mark.parametrize("M", [1, 4, 7, 12, 40])
def test_enclose_ints_is_the_box_of_enclose(M):
    F, rnd = field(M), random.Random(M)
    for _ in range(20):
        x = F.element([Fraction(rnd.randrange(-10 ** 6, 10 ** 6), rnd.randrange(1, 999)) for _ in range(F.degree)])
        for prec in (64, 128, 136):
            a, b, c, d, D = enclose_ints(x, prec)
            box, s = enclose(x, prec), D << prec
            assert D > 0 and box.re == (Fraction(a, s), Fraction(b, s)) and box.im == (Fraction(c, s), Fraction(d, s))
            g = enclose_grid(x, prec)                 # floor / ceiling at 2^-prec of the enclosure at prec + 8
            e = enclose(x, prec + 8)
            t = 1 << prec
            assert g[0] == (e.re[0] * t).__floor__() and g[1] == (e.re[1] * t).__ceil__()
            assert g[2] == (e.im[0] * t).__floor__() and g[3] == (e.im[1] * t).__ceil__()


# ------------------------------------------------------------------------------------ decoders


@pytest.mark.parametrize("text", ["0", "-0", "7", "-3/4", "6/8", "0/5", "00012/0003", "1" * 4500 + "/3"])
def test_ratio_is_the_rational_read(text):
    n, d = dc.ratio(text, "x")
    assert d > 0 and Fraction(n, d) == dc.rational(text, "x")


@pytest.mark.parametrize("bad", ["1/0", "1.5", "a", "", "+1", "1/-2", " 1", "\u0661", 3, None, ["1"]])
def test_ratio_refuses_what_rational_refuses(bad):
    with pytest.raises(CheckFailure) as a:
        dc.ratio(bad, "x")
    with pytest.raises(CheckFailure) as b:
        dc.rational(bad, "x")
    assert str(a.value) == str(b.value)


def test_exact_ratios_and_element_from_ratios_are_the_exact_element():
    F = field(12)
    obj = {"M": 12, "coeffs": ["1/2", "-6/4", "0", "5"]}
    m, pairs = dc.exact_ratios(obj, "x", M=12, max_coeffs=F.degree)
    m2, fractions = dc.exact_coeffs(obj, "x", M=12, max_coeffs=F.degree)
    assert m == m2 == 12 and [Fraction(n, d) for n, d in pairs] == fractions
    assert F.element_from_ratios(pairs) == F.element(fractions)
    assert F.element_from_ratios([(3, 6)]) == F(Fraction(1, 2)) and F.element_from_ratios([(0, 7)]) == F.zero
    with pytest.raises(CheckFailure):
        dc.exact_ratios({"M": 12, "coeffs": ["1"] * 5}, "x", M=12, max_coeffs=F.degree)


# ------------------------------------------------------------------------------------ the model's kept values


def test_kept_conjugate_and_hash_are_the_exact_ones():
    F = field(20)
    x = F.zeta(3) * Fraction(2, 3) + F.zeta(7) - F(5)
    c = x.conj()
    assert x.conj() is c and c.conj() == x and (x * c).is_real() and (x + c).is_real()
    y = F.zeta(3) * Fraction(2, 3) + F.zeta(7) - F(5)          # equal, another object
    assert hash(x) == hash(y) and {x: 1}[y] == 1 and x.integer_coefficients() == y.integer_coefficients()
    assert F.zeta(23) == F.zeta(3) and F.cos_turns(Fraction(1, 4)) == F.zero


def test_kept_angles_charge_the_same_work_and_refuse_the_same_allowance():
    tree = expr.parse("cos(2*pi*(j-1)/N)/(4*N)")
    assert expr.parse("cos(2*pi*(j-1)/N)/(4*N)") is tree          # the tree of a text is kept
    env, F = {"N": 7, "j": 3}, field(7)
    used = []
    for _ in range(3):                                             # first walk, then the kept angle
        meter = expr.Meter()
        value = expr.evaluate(tree, env, F, meter)
        used.append(meter.used)
    assert used[0] == used[1] == used[2] and value == F.cos_turns(Fraction(2, 7)) * Fraction(1, 28)
    for limit in (used[0] - 1, used[0]):
        meter = expr.Meter()
        meter.limit = limit
        if limit < used[0]:
            with pytest.raises(expr.ExpressionError, match="units of work"):
                expr.evaluate(tree, env, F, meter)
        else:
            assert expr.evaluate(tree, env, F, meter) == value


# ------------------------------------------------------------------------------------ Smith and disc decisions


def _smith_reference(coeffs, discs, prec):
    """The Fraction formulas of Smith's test (disjointness and d^2 |f(z_i)|^2 <= rho_i^2 prod |z_i - z_j|^2)."""
    d = len(coeffs) - 1
    dist2 = [[(xi - xj) ** 2 + (yi - yj) ** 2 for xj, yj, _ in discs] for xi, yi, _ in discs]
    for i in range(d):
        for j in range(i + 1, d):
            if not (discs[i][2] + discs[j][2]) ** 2 < dist2[i][j]:
                return f"discs {i} and {j} are not disjoint"
    todo, P = list(range(d)), min(max(int(prec or 64), 64) + 64, rs.MAX_PREC)
    while todo and P <= rs.MAX_PREC:
        boxes = [enclose_grid(c, P) for c in coeffs]
        still = []
        for i in todo:
            den = Fraction(1)
            for j in range(d):
                if j != i:
                    den *= dist2[i][j]
            x, y, rho = discs[i]
            if not d * d * rs._abs2_upper(boxes, x, y, P) <= rho * rho * den:
                still.append(i)
        todo, P = still, 2 * P
    return f"disc {todo[0]}: Smith's radius exceeds the recorded radius" if todo else None


def test_smith_test_in_integers_decides_as_the_fraction_formulas():
    F, rnd, passing = field(8), random.Random(7), 0
    for _ in range(400):
        d = rnd.randrange(1, 5)
        roots = [(Fraction(rnd.randrange(-40, 40), 8), Fraction(rnd.randrange(-40, 40), 8)) for _ in range(d)]
        f = [F.one]
        for x, y in roots:
            f = poly_mul(f, [-(F(x) + F(y) * F.zeta(2)), F.one])
        discs = [(x + Fraction(rnd.randrange(-3, 4), 64), y + Fraction(rnd.randrange(-3, 4), 1 << rnd.randrange(9)),
                  Fraction(rnd.randrange(0, 40), rnd.choice([1, 3, 64, 100]))) for x, y in roots]
        got = rs._smith_failure(f, discs, 64)
        assert got == _smith_reference(f, discs, 64)
        passing += got is None
    assert 50 < passing < 350                                      # both outcomes are exercised


class _Disc:
    def __init__(self, x, y, r):
        self.discs, self.cc, self.memo = [(x, y, r)], [x * x + y * y], {}


def test_disc_comparisons_in_integers_decide_as_the_fraction_formulas():
    rnd, seen = random.Random(2), set()
    for _ in range(20000):
        r = Fraction(rnd.randrange(0, 50), rnd.choice([1, 2, 4, 1024, 3, 7]))
        x, y = Fraction(rnd.randrange(-60, 60), rnd.choice([1, 2, 16, 256])), Fraction(rnd.randrange(-60, 60), 16)
        cc = x * x + y * y
        t = abs(rnd.choice([Fraction(1), Fraction(1, 4), Fraction(rnd.randrange(80), rnd.randrange(1, 20)), r,
                            abs(x) + r, abs(x) - r]))
        expected = {"lt": True if r < t and cc < (t - r) ** 2 else (False if cc >= (t + r) ** 2 else None),
                    "le": t >= r and (t - r) ** 2 >= cc, "ge": cc >= (t + r) ** 2}
        for op, want in expected.items():
            assert rs._disc_cmp(_Disc(x, y, r), 0, op, t) is want
            seen.add((op, want))
    assert len(seen) == 7                                          # every outcome of every comparison occurs


# ------------------------------------------------------------------------------------ piece records


def test_piece_record_cache_keeps_exact_types():
    F = field(4)
    dec = rs._Decoder(F)
    genuine = {"indices": [1], "label": "(1,0)", "charpoly": ["-1/16", "1"]}
    a = rs._read_piece(genuine, "piece", dec)
    b = rs._read_piece(dict(genuine), "piece", dec)                # the kept record: the same values
    assert (a.indices, a.label, a.charpoly) == (b.indices, b.label, b.charpoly) == ([1], "(1,0)", [F(Fraction(-1, 16)), F.one])
    assert a.indices is not b.indices
    for forged in ({**genuine, "indices": [True]}, {**genuine, "indices": [1.0]}, {**genuine, "indices": [43]},
                   {**genuine, "charpoly": ["-1/16", "1/0"]}, {"indices": [1], "label": "(1,0)"}):
        with pytest.raises(CheckFailure):
            rs._read_piece(forged, "piece", dec)
