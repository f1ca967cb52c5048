"""The fast paths of certify/model against the formulas they replace (kept here, not in the package).

Each new function must give exactly the same objects as the old formula: the same block entries and
supports, the same Fourier sums, the same integer coefficients, the same weight values, the same
meter charges and the same errors.
"""

import random
from dataclasses import replace
from fractions import Fraction

import pytest
from flint import fmpq, fmpq_poly

from certify.model import blocks
from certify.model.blocks import SIZE, Block, _grouped_terms, _shifted_sum, _summands, fourier_sums
from certify.model.expr import ExpressionError, Meter, conductor, evaluate, evaluate_rational, parse
from certify.model.field import field
from certify.model.poly import element
from certify.model.scheme import load_scheme


# ---------------------------------------------------------------- the old formulas (before P2)

def old_block_from_terms(weights, nu, grouped):
    """blocks._block_from_terms as of 74d39c6 (terms: lists [(k, fmpq_poly)])."""
    N, F = weights.N, weights.field
    M, shift = F.M, F.M // N * nu % F.M
    zero = F.zero
    rows, support = [], []
    for cols in grouped:
        row = [zero] * SIZE
        for col, value, terms in cols:
            if value is not None:
                if col or nu == 0:
                    row[col] = value
                continue
            raw = None
            for k, p in terms:
                s = shift * k % M
                q = p.left_shift(s) if s else p
                raw = q if raw is None else raw + q
            row[col] = element(F, raw if raw is not None else fmpq_poly())
        rows.append(tuple(row))
        support.append(tuple(col for col, _, _ in cols if not row[col].is_zero()))
    return Block(N, nu, F, tuple(rows), tuple(support))


def old_grouped_terms(weights):
    """blocks._grouped_terms as of 74d39c6."""
    out = []
    for terms in blocks._sector_stencils(weights):
        cols = {}
        for value, k, col in terms:
            by_k = cols.setdefault(col, {})
            key = 0 if col == 0 else k
            by_k[key] = by_k[key] + value if key in by_k else value
        out.append([(col, by_k[0] if set(by_k) == {0} else None, [(k, v.poly) for k, v in by_k.items()])
                    for col, by_k in sorted(cols.items())])
    return out


def old_fourier_sums(weights, family, nus=None):
    """blocks.fourier_sums as of 74d39c6."""
    N, F = weights.N, weights.field
    M, step = F.M, F.M // N
    terms = [(j, w.poly) for j, w in enumerate(weights.values[family]) if not w.is_zero()]
    out = []
    for nu in range(N) if nus is None else nus:
        raw = fmpq_poly()
        for j, p in terms:
            s = step * j * nu % M
            raw += p.left_shift(s) if s else p
        out.append(element(F, raw))
    return out


def old_integer_coefficients(x):
    return tuple(int(c) for c in x.poly.numer().coeffs()), int(x.poly.denom())


# ---------------------------------------------------------------- random inputs

def random_element(rng, F, zero_chance=0.2):
    """A random element of F: zero, a rational, or a dense polynomial in zeta with random denominators."""
    r = rng.random()
    if r < zero_chance:
        return F.zero
    if r < zero_chance + 0.2:
        return F(Fraction(rng.randint(-50, 50), rng.randint(1, 64)))
    coeffs = [fmpq(rng.randint(-10 ** rng.randint(1, 6), 10 ** 6), rng.choice([1, 2, 3, 8, 16, 45, 1024, 7 ** 5]))
              for _ in range(rng.randint(1, F.M))]
    return element(F, fmpq_poly(coeffs))


def randomised_weights(weights, rng):
    """The weights with every value replaced by a random element of the same field (zeros included)."""
    F = weights.field
    values = {family: [random_element(rng, F) for _ in vals] for family, vals in weights.values.items()}
    return replace(weights, values=values)


CASES = [("novara-romani", 3), ("deng-ma", 5), ("li-ma-bao", 5), ("novara-romani", 6), ("deng-ma", 7),
         ("li-ma-bao", 12), ("novara-romani", 15), ("deng-ma", 18), ("li-ma-bao", 23)]


@pytest.mark.parametrize("name,N", CASES)
def test_blocks_equal_the_old_formula(name, N):
    """Every block S-hat_nu (entries and supports) of the shipped weights and of random weights in the same
    field equals the one of the old formula; the supports equal those Block computes from the rows."""
    rng = random.Random(N * 7919 + len(name))
    w = load_scheme(name).weights(N)
    for weights in (w, randomised_weights(w, rng)):
        new_grouped, old_grouped = _grouped_terms(weights), old_grouped_terms(weights)
        for nu in range(N):
            new = blocks._block_from_terms(weights, nu, blocks._layout(weights, new_grouped))
            old = old_block_from_terms(weights, nu, old_grouped)
            assert new.rows == old.rows
            assert new.support == old.support
            assert new.support == Block(N, nu, weights.field, new.rows).support


@pytest.mark.parametrize("name,N", CASES)
def test_fourier_sums_equal_the_old_formula(name, N):
    rng = random.Random(N * 104729 + len(name))
    w = load_scheme(name).weights(N)
    for weights in (w, randomised_weights(w, rng)):
        for family in ("alpha", "beta", "gamma"):
            assert fourier_sums(weights, family) == old_fourier_sums(weights, family)
            assert fourier_sums(weights, family, [N - 1, 0, 1]) == old_fourier_sums(weights, family, [N - 1, 0, 1])


def test_shifted_sum_both_paths_on_random_terms():
    """_shifted_sum gives the sum of the shifted rational polynomials exactly, below and above the number
    of terms where it switches to integer polynomials over a common denominator (empty sums too)."""
    rng = random.Random(5)
    for _ in range(300):
        M = rng.randint(2, 60)
        F = field(M)
        n = rng.randint(0, 3 * blocks._COMMON_TERMS)
        terms = [(rng.randint(0, 40), random_element(rng, F, zero_chance=0.1).poly) for _ in range(n)]
        shift = rng.randint(0, M - 1)
        expected = fmpq_poly()
        for k, p in terms:
            expected = expected + p.left_shift(shift * k % M)
        got = _shifted_sum(_summands(terms), shift, M)
        assert got == expected
        assert got.denom() == expected.denom() and got.coeffs() == expected.coeffs()


def test_integer_coefficients_equal_the_old_formula():
    rng = random.Random(11)
    for M in (1, 2, 5, 12, 47, 188):
        F = field(M)
        for _ in range(40):
            x = random_element(rng, F)
            assert x.integer_coefficients() == old_integer_coefficients(x)
            assert all(type(c) is int for c in x.integer_coefficients()[0])


# ---------------------------------------------------------------- the variables of one walk, formed once


def _old_rational_var(walk, name):
    from certify.model.expr import _bounded
    if name not in walk.env:
        raise ExpressionError(f"variable {name} is not defined here")
    return _bounded(Fraction(walk.env[name]))


EXPRESSIONS = ["cos(2*pi*(j-1)/N)/(4*N)", "sin(4*pi*j/N) * sqrt(5) - j/N", "(N - j)^3 / (N + j)^2",
               "1/N + cos(2*pi/N)^2 - 0.125", "-(-j) * (N - 2*j) / 7", "sqrt(N*j) + j^-2",
               "cos(2*pi*j/N)/(N-N)", "x + 1", "2^j^j"]


@pytest.mark.parametrize("text", [t for t in EXPRESSIONS if "x" not in t])
def test_walks_give_the_same_values_charges_and_errors(text, monkeypatch):
    """evaluate, conductor and evaluate_rational give the same values, charge the same work and raise the
    same errors with the variables formed once per walk as with a new Fraction per visit."""
    from certify.model import expr
    tree = parse(text)
    envs = [{"N": N, "j": j} for N in (3, 5, 8, 12) for j in range(1, N + 1)] + [{"N": 5}, {"N": 2 ** 5000, "j": 1}]

    def run():
        out = []
        for env in envs:
            expr._TURNS.clear()
            meter = Meter(weights=3)
            try:
                M = conductor(tree, env, meter)
                value = evaluate(tree, env, field(M), meter)
                out.append((M, value, meter.used))
            except ExpressionError as exc:
                out.append((str(exc), meter.used))
            try:
                out.append(evaluate_rational(tree, env, Meter()))
            except ExpressionError as exc:
                out.append(str(exc))
        return out

    new = run()
    original = expr._Walk.rational

    def old_rational(self, node):
        if node[0] == "var":
            self.meter.charge(expr.NODE_WORK)
            return _old_rational_var(self, node[1])
        return original(self, node)

    monkeypatch.setattr(expr._Walk, "rational", old_rational)
    assert run() == new
