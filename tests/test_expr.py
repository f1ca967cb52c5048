"""Weight expressions: exact values, ball values from the same tree, and the whitelist."""

from fractions import Fraction

import pytest

from certify.expr import ExpressionError, conductor, evaluate, parse
from certify.field import evaluate_ball, field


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
