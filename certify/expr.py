"""Whitelisted weight expressions in N and j.

A weight expression is a string over this grammar (nothing else is accepted; no
Python code is ever evaluated)::

    expr   := term (("+" | "-") term)*
    term   := unary (("*" | "/") unary)*
    unary  := ("+" | "-") unary | power
    power  := atom (("^" | "**") unary)?          exponent must be an integer
    atom   := integer | decimal | "N" | "j" | "pi" | "(" expr ")"
            | ("cos" | "sin" | "sqrt") "(" expr ")"

Decimals are read as exact rationals ("0.125" is 1/8).  The argument of cos and sin
must be a rational multiple of pi; the argument of sqrt must be a rational number
(then sqrt lies in a cyclotomic field).  Every parsed expression can be evaluated

- exactly, in any cyclotomic field that contains it (:func:`conductor` gives the
  order M of the smallest Q(zeta_M) this construction needs), and
- to a complex ball, with :func:`certify.field.evaluate_ball`.

This module does not use python-flint, so the independent checker can use it.

Both evaluations walk the same syntax tree.

>>> e = parse("cos(2*pi*(j-1)/N)/(4*N)")
>>> conductor(e, {"N": 5, "j": 2})
5
>>> from certify.field import field
>>> v = evaluate(e, {"N": 6, "j": 2}, field(6)); v == field(6)(Fraction(1, 48))
True
>>> evaluate(parse("0.125 + 1/8"), {}, field(1)).to_fraction()
Fraction(1, 4)
"""

import re
from fractions import Fraction

from .numtheory import lcm, sqrt_conductor

__all__ = ["ExpressionError", "parse", "evaluate", "evaluate_rational", "conductor"]

FUNCTIONS = ("cos", "sin", "sqrt")
VARIABLES = ("N", "j")
_TOKEN = re.compile(r"\s*(?:(\d+\.\d*|\.\d+|\d+)|(\*\*|[-+*/^()])|([A-Za-z_]+))")


class ExpressionError(ValueError):
    """A weight expression that is malformed or cannot be evaluated (message is one line)."""


def _tokens(text):
    pos, out = 0, []
    text = text.rstrip()
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if not m:
            raise ExpressionError(f"unexpected character {text[pos:].strip()[:1]!r} in {text!r}")
        number, op, name = m.groups()
        if number is not None:
            out.append(("num", Fraction(number)))
        elif op is not None:
            out.append(("op", "^" if op == "**" else op))
        else:
            if name not in FUNCTIONS + VARIABLES + ("pi",):
                raise ExpressionError(f"unknown name {name!r} in {text!r}")
            out.append(("name", name))
        pos = m.end()
    return out


class _Parser:
    def __init__(self, text):
        self.text = text
        self.toks = _tokens(text)
        self.i = 0

    def peek(self):
        return self.toks[self.i] if self.i < len(self.toks) else (None, None)

    def take(self, kind=None, value=None):
        tok = self.peek()
        if tok[0] is None or (kind and tok[0] != kind) or (value and tok[1] != value):
            want = value or kind or "a token"
            got = "end of text" if tok[0] is None else repr(tok[1])
            raise ExpressionError(f"expected {want!r}, found {got} in {self.text!r}")
        self.i += 1
        return tok

    def parse(self):
        if not self.toks:
            raise ExpressionError("empty expression")
        node = self.expr()
        if self.i != len(self.toks):
            raise ExpressionError(f"unexpected {self.peek()[1]!r} in {self.text!r}")
        return node

    def _left_associative(self, operand, ops):
        node = operand()
        while self.peek()[0] == "op" and self.peek()[1] in ops:
            node = (ops[self.take()[1]], node, operand())
        return node

    def expr(self):
        return self._left_associative(self.term, {"+": "add", "-": "sub"})

    def term(self):
        return self._left_associative(self.unary, {"*": "mul", "/": "div"})

    def unary(self):
        if self.peek() == ("op", "-"):
            self.take()
            return ("neg", self.unary())
        if self.peek() == ("op", "+"):
            self.take()
            return self.unary()
        return self.power()

    def power(self):
        node = self.atom()
        if self.peek() == ("op", "^"):
            self.take()
            node = ("pow", node, self.unary())
        return node

    def atom(self):
        kind, value = self.peek()
        if kind == "num":
            self.take()
            return ("num", value)
        if kind == "name":
            self.take()
            if value in FUNCTIONS:
                self.take("op", "(")
                arg = self.expr()
                self.take("op", ")")
                return ("call", value, arg)
            return ("pi",) if value == "pi" else ("var", value)
        if (kind, value) == ("op", "("):
            self.take()
            node = self.expr()
            self.take("op", ")")
            return node
        got = "end of text" if kind is None else repr(value)
        raise ExpressionError(f"expected a number, name or '(', found {got} in {self.text!r}")


def parse(text):
    """Parse a weight expression into a syntax tree (nested tuples); raises ExpressionError."""
    if not isinstance(text, str):
        raise ExpressionError(f"expected an expression string, found {type(text).__name__} {text!r}")
    return _Parser(text).parse()


def _linear_pi(node, env):
    """Evaluate node as a + b*pi with rational a, b (arguments of cos and sin)."""
    tag = node[0]
    if tag == "pi":
        return Fraction(0), Fraction(1)
    if tag in ("num", "var") or tag == "call" or tag == "pow":
        return evaluate_rational(node, env), Fraction(0)
    if tag == "neg":
        a, b = _linear_pi(node[1], env)
        return -a, -b
    a1, b1 = _linear_pi(node[1], env)
    a2, b2 = _linear_pi(node[2], env)
    if tag == "add":
        return a1 + a2, b1 + b2
    if tag == "sub":
        return a1 - a2, b1 - b2
    if tag == "mul":
        if b1 and b2:
            raise ExpressionError("pi*pi is not allowed in an angle")
        return a1 * a2, a1 * b2 + b1 * a2
    if b2:
        raise ExpressionError("division by pi is not allowed in an angle")
    if a2 == 0:
        raise ExpressionError("division by zero")
    return a1 / a2, b1 / a2


def _angle_turns(node, env):
    """The argument of cos/sin as a rational number of turns (angle = 2 pi * turns)."""
    a, b = _linear_pi(node, env)
    if a != 0:
        raise ExpressionError("the argument of cos/sin must be a rational multiple of pi")
    return b / 2


def evaluate_rational(node, env):
    """Evaluate an expression that must be rational (no pi, cos, sin or sqrt)."""
    tag = node[0]
    if tag == "num":
        return node[1]
    if tag == "var":
        if node[1] not in env:
            raise ExpressionError(f"variable {node[1]} is not defined here")
        return Fraction(env[node[1]])
    if tag == "neg":
        return -evaluate_rational(node[1], env)
    if tag in ("pi", "call"):
        raise ExpressionError("pi, cos, sin and sqrt are not allowed where a rational number is needed")
    a, b = evaluate_rational(node[1], env), evaluate_rational(node[2], env)
    if tag == "add":
        return a + b
    if tag == "sub":
        return a - b
    if tag == "mul":
        return a * b
    if tag == "div":
        if b == 0:
            raise ExpressionError("division by zero")
        return a / b
    if b.denominator != 1:
        raise ExpressionError("exponents must be integers")
    if a == 0 and b < 0:
        raise ExpressionError("division by zero")
    return a ** int(b)


def conductor(node, env):
    """The M of the cyclotomic field Q(zeta_M) in which :func:`evaluate` computes node."""
    tag = node[0]
    if tag in ("num", "var"):
        return 1
    if tag == "pi":
        raise ExpressionError("pi may appear only inside cos() or sin()")
    if tag == "neg":
        return conductor(node[1], env)
    if tag == "call":
        name, arg = node[1], node[2]
        if name == "sqrt":
            q = evaluate_rational(arg, env)
            if q == 0:
                return 1
            return sqrt_conductor(q)
        order = _angle_turns(arg, env).denominator
        return lcm(order, 4) if name == "sin" else order
    if tag == "pow":
        evaluate_rational(node[2], env)
        return conductor(node[1], env)
    return lcm(conductor(node[1], env), conductor(node[2], env))


def evaluate(node, env, F):
    """Evaluate node with variables env in the arithmetic F.

    F is a :class:`certify.field.CyclotomicField` (exact result) or :class:`BallArithmetic`
    (a ball containing the exact value).  Raises ExpressionError on division by zero.
    """
    tag = node[0]
    if tag in ("num", "var"):
        return F.rational(evaluate_rational(node, env))
    if tag == "pi":
        raise ExpressionError("pi may appear only inside cos() or sin()")
    if tag == "neg":
        return -evaluate(node[1], env, F)
    if tag == "call":
        name, arg = node[1], node[2]
        if name == "sqrt":
            q = evaluate_rational(arg, env)
            return F.rational(0) if q == 0 else F.sqrt_rational(q)
        turns = _angle_turns(arg, env)
        return F.cos_turns(turns) if name == "cos" else F.sin_turns(turns)
    if tag == "pow":
        e = evaluate_rational(node[2], env)
        if e.denominator != 1:
            raise ExpressionError("exponents must be integers")
        base = evaluate(node[1], env, F)
        if e < 0 and F.is_zero(base):
            raise ExpressionError("division by zero")
        return base ** int(e)
    a, b = evaluate(node[1], env, F), evaluate(node[2], env, F)
    if tag == "add":
        return a + b
    if tag == "sub":
        return a - b
    if tag == "mul":
        return a * b
    if F.is_zero(b):
        raise ExpressionError("division by zero")
    return a / b
