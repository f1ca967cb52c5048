"""Weight expressions: exact values, ball values from the same tree, and the whitelist."""

from fractions import Fraction

import pytest

from certify.model.expr import ExpressionError, conductor, evaluate, parse
from certify.model.field import evaluate_ball, field


def exact(text, **env):
    tree = parse(text)
    return evaluate(tree, env, field(conductor(tree, env)))


def test_rational_arithmetic_and_decimals():
    assert exact("0.125 + 1/8").to_fraction() == Fraction(1, 4)
    assert exact("2^-3 * 2**3").to_fraction() == 1
    assert exact("-(N-38)/(512*(N-2))", N=5).to_fraction() == Fraction(33, 1536)


def test_trig_and_sqrt_exact():
    assert exact("cos(2*pi*(j-1)/N)", N=6, j=2).to_fraction() == Fraction(1, 2)
    assert exact("sin(pi/6)").to_fraction() == Fraction(1, 2)
    assert exact("cos(pi/6)*2") == exact("sqrt(3)")
    assert exact("sqrt(8)") == exact("2*sqrt(2)")
    assert conductor(parse("cos(2*pi/N)"), {"N": 7}) == 7
    assert conductor(parse("sin(2*pi/N)"), {"N": 7}) == 28


def test_ball_evaluation_contains_exact():
    text = "3/(32*N)*(1 + cos(2*pi*(j-1)/N) + sin(2*pi*(j-1)/N)) + sqrt(3)/64"
    env = {"N": 7, "j": 3}
    ball = evaluate_ball(parse(text), env, 200)
    x = exact(text, **env).to_acb(200)
    assert ball.overlaps(x)
    assert ball.real.rad() < 1e-50


@pytest.mark.parametrize("text", [
    "__import__('os')", "N.__class__", "exec(1)", "open", "lambda: 1", "1; 2", "N j", "cos 1",
    "[1]", "tan(pi)", "e", "", "1 +", "((1)", "2 ** (1/2)", "cos(1)", "cos(pi*pi)", "pi", "sqrt(cos(pi/3))",
])
def test_whitelist_rejects(text):
    with pytest.raises(ExpressionError):
        tree = parse(text)
        env = {"N": 5, "j": 1}
        evaluate(tree, env, field(conductor(tree, env)))


def test_division_by_zero():
    with pytest.raises(ExpressionError, match="division by zero"):
        exact("1/(N-7)", N=7)
    with pytest.raises(ExpressionError, match="division by zero"):
        exact("1/(cos(pi/2))")


# -- limits and the bounded evaluation ---------------------------------------------------------------

import random
import time

from certify.model.expr import MAX_CONDUCTOR, Meter, real_by_construction
from certify.model.expr import _sqrt_split
from certify.model.numtheory import prime_factors


@pytest.mark.parametrize("text, limit", [
    ("(" * 51 + "1" + ")" * 51, "MAX_NESTING"), ("sqrt(" * 51 + "1" + ")" * 51, "MAX_NESTING"),
    ("2^" * 51 + "2", "MAX_NESTING"), ("-" * 200 + "1", "MAX_DEPTH"), ("*".join(["j"] * 201), "MAX_DEPTH"),
    ("1" * 1001, "MAX_LITERAL_DIGITS"), ("1." + "0" * 1000, "MAX_LITERAL_DIGITS"), ("1" * 2001, "MAX_EXPRESSION_CHARS"),
])
def test_text_limits_are_checked_while_parsing(text, limit):
    with pytest.raises(ExpressionError, match=limit) as info:
        parse(text)
    assert "\n" not in str(info.value) and len(str(info.value)) < 200


def test_parser_keeps_the_trees_of_the_grammar():
    assert parse("--2") == ("neg", ("neg", ("num", 2)))
    assert parse("-+-2^-3") == ("neg", ("neg", ("pow", ("num", 2), ("neg", ("num", 3)))))
    assert parse("2^3^2") == ("pow", ("num", 2), ("pow", ("num", 3), ("num", 2)))
    assert exact("2^3^2").to_fraction() == 512 and exact("-2^2").to_fraction() == -4


@pytest.mark.parametrize("text, limit", [
    ("2^1001", "MAX_EXPONENT"), ("j^(10^100)", "MAX_EXPONENT"), ("(3^1000)^3", "MAX_BITS"),
    ("(2^1000)^4*(2^1000)^4", "MAX_BITS"), ("cos(pi/(2^1000)^5)", "MAX_BITS"), ("sqrt((3^1000)^3)", "MAX_BITS"),
    ("cos(pi/20001)", "MAX_CONDUCTOR"), ("sin(pi/5001)", "MAX_CONDUCTOR"), ("sqrt(20011)", "MAX_CONDUCTOR"),
    ("sqrt(3*7*11*23)", "MAX_CONDUCTOR"), ("sqrt(3*7*11*19)", "MAX_WORK_PER_WEIGHT"), ("sqrt(2^89-1)", "MAX_CONDUCTOR"),
])
def test_value_limits(text, limit):
    with pytest.raises(ExpressionError, match=limit):
        exact(text, N=5, j=2)


def test_conductor_stays_below_max_conductor():
    assert conductor(parse("cos(2*pi/20000)"), {}) == MAX_CONDUCTOR
    assert conductor(parse("sqrt(19997)"), {}) == 19997                # 19997 = 1 mod 4, a prime
    assert conductor(parse("sqrt(5*3989)"), {}) == 5 * 3989
    with pytest.raises(ExpressionError, match="M = 20002"):
        conductor(parse("cos(2*pi/20002)"), {})


def test_sqrt_split_is_exact():
    rng = random.Random(7)
    for _ in range(300):
        square = Fraction(rng.randint(1, 10 ** 6), rng.randint(1, 10 ** 6))
        free = 1
        for p in rng.sample([2, 3, 5, 7, 11, 13, 17, 19, 23], rng.randint(0, 3)):
            free *= p
        if free > MAX_CONDUCTOR:
            continue
        q = square ** 2 * free * rng.choice([1, -1])
        s, d = _sqrt_split(q)
        assert s > 0 and s * s * d == q and abs(d) == free and (d > 0) == (q > 0)
        assert all(e == 1 for e in prime_factors(abs(d)).values())
    p = 2 ** 61 - 1                                                    # a prime: only its square is allowed
    assert _sqrt_split(Fraction(p * p, 9)) == (Fraction(p, 3), 1)
    with pytest.raises(ExpressionError, match="MAX_CONDUCTOR"):
        _sqrt_split(Fraction(p))


@pytest.mark.parametrize("q", [Fraction(2), Fraction(-3), Fraction(8, 9), Fraction(-45, 7), Fraction(12), Fraction(1, 20)])
def test_sqrt_is_the_principal_root(q):
    tree = parse(f"sqrt({q.numerator}/{q.denominator})")
    F = field(conductor(tree, {}))
    root = evaluate(tree, {}, F)
    assert root == F.sqrt_rational(q) and root * root == F(q)


def test_powers_by_squaring_are_exact():
    F = field(7)
    x = F(1) + F.cos_turns(Fraction(1, 7))
    for n in range(-6, 40):
        assert exact(f"(1+cos(2*pi/7))^{n}".replace("^-", "^(-") + (")" if n < 0 else "")) == x ** n
    assert exact("0^0").to_fraction() == 1


def test_meter_refuses_before_a_costly_inverse():
    """1/(2 + cos(2 pi/3989)) in Q(zeta_3989): the extended gcd would take about a minute; the estimate
    from Hadamard's bound refuses it at once."""
    F = field(3989)
    tree = parse("1/(2 + cos(2*pi/3989))")
    t0 = time.perf_counter()
    with pytest.raises(ExpressionError, match="MAX_WORK_PER_WEIGHT"):
        evaluate(tree, {}, F, Meter(weights=15))
    assert time.perf_counter() - t0 < 2


def test_meter_allows_and_accounts():
    meter = Meter(weights=1)
    exact_tree = parse("1/(2 + cos(2*pi/7))")
    value = evaluate(exact_tree, {}, field(7), meter)
    assert value * (2 + field(7).cos_turns(Fraction(1, 7))) == field(7).one
    assert 0 < meter.used < meter.limit
    used = meter.used
    evaluate(parse("sqrt(5) + sqrt(5)"), {}, field(5), meter)   # one Gauss sum charged, once
    once = meter.used - used
    evaluate(parse("sqrt(5)"), {}, field(5), meter)
    assert meter.used - used - once < once / 2


def test_real_by_construction():
    env = {"N": 5, "j": 2}
    assert real_by_construction(parse("cos(2*pi*j/N) + sqrt(3) * sin(pi/4) - 1/N"), env)
    assert not real_by_construction(parse("1 + sqrt(-2)^2"), env)       # real, but only decided exactly
    assert not real_by_construction(parse("sqrt(j - N)"), env)
    assert real_by_construction(parse("sqrt(N - j)"), env)
