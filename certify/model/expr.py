"""Whitelisted weight expressions in N and j, evaluated within documented limits.

A weight expression is a string over this grammar (nothing else is accepted; no
Python code is ever evaluated)::

    expr   := term (("+" | "-") term)*
    term   := unary (("*" | "/") unary)*
    unary  := ("+" | "-") unary | power
    power  := atom (("^" | "**") unary)?          exponent must be an integer
    atom   := integer | decimal | "N" | "j" | "t" | "u" | "pi" | "(" expr ")"
            | ("cos" | "sin" | "sqrt") "(" expr ")"

The variables t and u are a family's parameters: a file with ``[parameters]`` (:mod:`certify.model.parametric`)
uses them, and replaces them by rational literals before any scheme is built; evaluated anywhere else each
is an ExpressionError ("variable t is not defined here").

Decimals are read as exact rationals ("0.125" is 1/8).  The argument of cos and sin
must be a rational multiple of pi; the argument of sqrt must be a rational number
(then sqrt lies in a cyclotomic field).  Every parsed expression can be evaluated

- exactly, in any cyclotomic field that contains it (:func:`conductor` gives the
  order M of the smallest Q(zeta_M) this construction needs), and
- to a complex ball, with :func:`certify.model.field.evaluate_ball`.

This module does not use python-flint, so the independent checker can use it.

Both evaluations walk the same syntax tree.

Limits.  Every input is bounded before the work it would cause is done, and a
violation is an :class:`ExpressionError` with a one-line message (never a hang, a
traceback or a large allocation):

- the text: at most :data:`MAX_EXPRESSION_CHARS` characters, literals of at most
  :data:`MAX_LITERAL_DIGITS` digits, at most :data:`MAX_NESTING` nested parentheses,
  calls or exponents (counted by the parser, never by Python's recursion limit) and a
  syntax tree at most :data:`MAX_DEPTH` levels deep (so every recursive walk below is
  bounded too);
- exponents: integers of absolute value at most :data:`MAX_EXPONENT`;
- rational numbers (every intermediate of :func:`evaluate_rational`, of the angles of
  cos/sin and of the coefficients of exact field elements): numerator and denominator
  of at most :data:`MAX_BITS` bits; a power is refused when its result must exceed the
  limit, predicted from the bit sizes of its operands before it is computed;
- fields: the conductor M of cos, sin and sqrt is at most :data:`MAX_CONDUCTOR`, decided
  from the rational argument before any field is built (sqrt factors its argument only by
  the primes up to MAX_CONDUCTOR);
- work: a :class:`Meter` charges every visited node and every exact operation with a
  deterministic estimate of its cost, computed from the operands' sizes before the operation
  runs (the estimates are those of :class:`certify.model.field.CyclotomicField`, in units of
  about a nanosecond), and refuses to go beyond :data:`MAX_WORK_PER_WEIGHT` per weight; the
  3N weights of one valence share one meter of 3N times that.

>>> e = parse("cos(2*pi*(j-1)/N)/(4*N)")
>>> conductor(e, {"N": 5, "j": 2})
5
>>> from certify.model.field import field
>>> v = evaluate(e, {"N": 6, "j": 2}, field(6)); v == field(6)(Fraction(1, 48))
True
>>> evaluate(parse("0.125 + 1/8"), {}, field(1)).to_fraction()
Fraction(1, 4)
>>> try:
...     evaluate(parse("2^10^10"), {}, field(1))
... except ExpressionError as exc:
...     print(exc)
exponent 10000000000 is larger than 1000 (MAX_EXPONENT) in absolute value
"""

import math
import re
from fractions import Fraction
from functools import lru_cache

from .numtheory import lcm, sqrt_conductor

_ZERO, _ONE = Fraction(0), Fraction(1)
_TURNS, _TURNS_KEPT = {}, 1 << 14      # angles evaluated before (_Walk.turns)

__all__ = ["ExpressionError", "Meter", "parse", "evaluate", "evaluate_rational", "conductor", "real_by_construction",
           "MAX_EXPRESSION_CHARS", "MAX_LITERAL_DIGITS", "MAX_NESTING", "MAX_DEPTH", "MAX_EXPONENT", "MAX_BITS",
           "MAX_CONDUCTOR", "MAX_WORK_PER_WEIGHT", "NODE_WORK"]

MAX_EXPRESSION_CHARS = 2000
"""Longest weight expression (characters).  The longest shipped one has about 200 characters."""

MAX_LITERAL_DIGITS = 1000
"""Most digits in one number literal: such a literal has fewer than MAX_BITS bits (1000 digits are
3322 bits), and Python converts it without reaching its 4300-digit conversion limit."""

MAX_NESTING = 50
"""Most parentheses, function calls and exponents open at one point of the text (the shipped
expressions nest 4 deep); the parser counts them, so its recursion stays far from Python's limit."""

MAX_DEPTH = 200
"""Most levels of a syntax tree (``1+1+...+1`` with k terms has k levels): every evaluation walks
the tree recursively, at most this deep (Python's default recursion limit is 1000)."""

MAX_EXPONENT = 1000
"""Largest |n| of an integer exponent ``x^n`` (the shipped schemes use none)."""

MAX_BITS = 4096
"""Most bits of the numerator and of the denominator of any rational intermediate, and of any
coefficient (or common denominator) of an exact field element.  The shipped weights need fewer
than 20 bits; 4096-bit numbers still multiply in microseconds."""

MAX_CONDUCTOR = 20000
"""Largest M of the field Q(zeta_M) of the weights.  The shipped schemes use M <= 4N (sin needs
4 | M); 20000 covers every valence N <= 1000 times 4 (sin) times 5 (sqrt(5)), e.g. 997*20 = 19940.
Beyond it single operations become slow (at M = 99991 one product of dense elements takes
0.26 s and sqrt of a prime near 20000 a Gauss sum of 20000 roots of unity)."""

MAX_WORK_PER_WEIGHT = 2 ** 23
"""Work allowance per weight (units of about a nanosecond, see :class:`Meter`); a valence N gets
3N times this for all its weights together.  Measured on the development machine (shared, so
times are high): weights that use it all are stopped after 0.1-0.5 s at N = 5 and 25-65 s at
N = 1000; the shipped schemes use at most a quarter of it (Li-Ma-Bao at N = 997, in
Q(zeta_3988): 6.5e9 of 2.5e10, 5-10 s)."""

NODE_WORK = 8192
"""Work charged for visiting one syntax-tree node (the interpreter's overhead, about 8 us)."""

FUNCTIONS = ("cos", "sin", "sqrt")
VARIABLES = ("N", "j", "t", "u")
_TOKEN = re.compile(r"\s*(?:(\d+\.\d*|\.\d+|\d+)|(\*\*|[-+*/^()])|([A-Za-z_]+))")


class ExpressionError(ValueError):
    """A weight expression that is malformed or cannot be evaluated (message is one line)."""


def _quote(text, width=60):
    """repr(text), shortened to about width characters (one line, for messages)."""
    if len(text) <= width:
        return repr(text)
    return f"{text[:width - 20]!r}... ({len(text)} characters)"


def _shown(value, width=40):
    """A number (int or Fraction, at most a few thousand bits) for a message, shortened to about width characters."""
    text = str(value)
    return text if len(text) <= width else f"{text[:width // 2]}...{text[-8:]} ({len(text)} characters)"


# -- parsing ---------------------------------------------------------------------------------

def _literal(number, text):
    digits = len(number) - number.count(".")
    if digits > MAX_LITERAL_DIGITS:
        raise ExpressionError(f"a number of {digits} digits, more than {MAX_LITERAL_DIGITS} (MAX_LITERAL_DIGITS), "
                              f"in {_quote(text)}")
    return Fraction(number)


def _tokens(text):
    pos, out = 0, []
    text = text.rstrip()
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if not m:
            raise ExpressionError(f"unexpected character {text[pos:].strip()[:1]!r} in {_quote(text)}")
        number, op, name = m.groups()
        if number is not None:
            out.append(("num", _literal(number, text)))
        elif op is not None:
            out.append(("op", "^" if op == "**" else op))
        else:
            if name not in FUNCTIONS + VARIABLES + ("pi",):
                raise ExpressionError(f"unknown name {_quote(name, 30)} in {_quote(text)}")
            out.append(("name", name))
        pos = m.end()
    return out


class _Parser:
    def __init__(self, text):
        self.text = text
        self.toks = _tokens(text)
        self.i = 0
        self.open = 0          # parentheses, calls and exponents being parsed (bounded by MAX_NESTING)

    def peek(self):
        return self.toks[self.i] if self.i < len(self.toks) else (None, None)

    def take(self, kind=None, value=None):
        tok = self.peek()
        if tok[0] is None or (kind and tok[0] != kind) or (value and tok[1] != value):
            want = value or kind or "a token"
            got = "end of text" if tok[0] is None else repr(tok[1])
            raise ExpressionError(f"expected {want!r}, found {got} in {_quote(self.text)}")
        self.i += 1
        return tok

    def nested(self, parse):
        """parse() one level deeper; refuses beyond MAX_NESTING before recursing."""
        if self.open >= MAX_NESTING:
            raise ExpressionError(f"more than {MAX_NESTING} nested parentheses, calls or exponents (MAX_NESTING) "
                                  f"in {_quote(self.text)}")
        self.open += 1
        node = parse()
        self.open -= 1
        return node

    def parse(self):
        if not self.toks:
            raise ExpressionError("empty expression")
        node = self.expr()
        if self.i != len(self.toks):
            raise ExpressionError(f"unexpected {self.peek()[1]!r} in {_quote(self.text)}")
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
        """Signs, read in a loop (the tree is the one of the recursive rule)."""
        negations = 0
        while self.peek() in (("op", "-"), ("op", "+")):
            negations += self.take()[1] == "-"
        node = self.power()
        for _ in range(negations):
            node = ("neg", node)
        return node

    def power(self):
        node = self.atom()
        if self.peek() == ("op", "^"):
            self.take()
            node = ("pow", node, self.nested(self.unary))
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
                arg = self.nested(self.expr)
                self.take("op", ")")
                return ("call", value, arg)
            return ("pi",) if value == "pi" else ("var", value)
        if (kind, value) == ("op", "("):
            self.take()
            node = self.nested(self.expr)
            self.take("op", ")")
            return node
        got = "end of text" if kind is None else repr(value)
        raise ExpressionError(f"expected a number, name or '(', found {got} in {_quote(self.text)}")


def _children(node):
    return [child for child in node[1:] if isinstance(child, tuple)]


def _depth(tree):
    """Number of levels of a syntax tree (computed without recursion)."""
    deepest, stack = 0, [(tree, 1)]
    while stack:
        node, level = stack.pop()
        deepest = max(deepest, level)
        stack.extend((child, level + 1) for child in _children(node))
    return deepest


def parse(text):
    """Parse a weight expression into a syntax tree (nested tuples); raises ExpressionError.

    The limits MAX_EXPRESSION_CHARS, MAX_LITERAL_DIGITS, MAX_NESTING and MAX_DEPTH are checked here.
    """
    if not isinstance(text, str):
        small = isinstance(text, (float, bool)) or (isinstance(text, int) and text.bit_length() <= 64)
        raise ExpressionError(f"expected an expression string, found {type(text).__name__}"
                              + (f" {text!r}" if small else ""))
    if len(text) > MAX_EXPRESSION_CHARS:
        raise ExpressionError(f"an expression of {len(text)} characters, more than {MAX_EXPRESSION_CHARS} "
                              f"(MAX_EXPRESSION_CHARS): {_quote(text)}")
    return _parse_text(str(text))


@lru_cache(maxsize=1 << 12)
def _parse_text(text):
    """The tree of a text (kept: a tree is immutable, and every certificate and scheme file of a run
    repeats the same few expressions; an error is raised anew each time)."""
    tree = _Parser(text).parse()
    if _depth(tree) > MAX_DEPTH:
        raise ExpressionError(f"the expression nests more than {MAX_DEPTH} operations deep (MAX_DEPTH): {_quote(text)}")
    return tree


# -- bounded rational arithmetic ------------------------------------------------------------------

def _bits(q):
    return max(q.numerator.bit_length(), q.denominator.bit_length())


def _bounded(q):
    """q, if its numerator and denominator have at most MAX_BITS bits."""
    if _bits(q) > MAX_BITS:
        raise ExpressionError(f"a rational intermediate needs more than {MAX_BITS} bits (MAX_BITS)")
    return q


def _exponent(e):
    """The integer exponent e, within MAX_EXPONENT."""
    if e.denominator != 1:
        raise ExpressionError("exponents must be integers")
    if abs(e) > MAX_EXPONENT:
        raise ExpressionError(f"exponent {_shown(e)} is larger than {MAX_EXPONENT} (MAX_EXPONENT) in absolute value")
    return int(e)


def _power_fits(bits, n):
    """False if x^n must have more than MAX_BITS bits, for a rational x of `bits` bits (numerator or
    denominator); x^n then has at least |n| (bits - 1) + 1 bits.  When True, x^n has at most
    MAX_BITS + MAX_EXPONENT bits, so computing it is cheap."""
    return abs(n) * (bits - 1) + 1 <= MAX_BITS


def _rational_power(a, n):
    if a == 0 and n < 0:
        raise ExpressionError("division by zero")
    if not _power_fits(_bits(a), n):
        raise ExpressionError(f"a power needs more than {MAX_BITS} bits (MAX_BITS): base of {_bits(a)} bits, "
                              f"exponent {n}")
    return _bounded(a ** n)


@lru_cache(maxsize=1)
def _small_primes():
    """The primes up to MAX_CONDUCTOR (sieve of Eratosthenes)."""
    sieve = bytearray([1]) * (MAX_CONDUCTOR + 1)
    sieve[0:2] = b"\0\0"
    for p in range(2, math.isqrt(MAX_CONDUCTOR) + 1):
        if sieve[p]:
            sieve[p * p::p] = bytearray(len(range(p * p, MAX_CONDUCTOR + 1, p)))
    return [p for p, flag in enumerate(sieve) if flag]


@lru_cache(maxsize=1024)
def _sqrt_split(q):
    """(s, d) with q = s^2 d, s > 0 rational, d a squarefree integer of the sign of q, |d| <= MAX_CONDUCTOR.

    sqrt(q) = s sqrt(d) lies in Q(zeta_M) only for M >= |d|, so a larger squarefree part is refused.
    Only primes up to MAX_CONDUCTOR are tried (bounded time); the rest of |numerator| * denominator
    must be a perfect square, or its squarefree part has a prime factor > MAX_CONDUCTOR.
    """
    n = abs(q.numerator) * q.denominator          # |q| = n / denominator^2
    square, free = 1, 1
    for p in _small_primes():
        if n == 1:
            break
        e = 0
        while n % p == 0:
            n //= p
            e += 1
        square *= p ** (e // 2)
        free *= p if e % 2 else 1
    rest = math.isqrt(n)
    if rest * rest != n or free > MAX_CONDUCTOR:
        raise ExpressionError(f"sqrt({_shown(q)}) needs a field Q(zeta_M) with M > {MAX_CONDUCTOR} (MAX_CONDUCTOR)")
    return Fraction(square * rest, q.denominator), (free if q > 0 else -free)


def _bounded_conductor(M, what):
    if M > MAX_CONDUCTOR:
        raise ExpressionError(f"{what} needs the field Q(zeta_M) with M = {_shown(Fraction(M))}, "
                              f"more than {MAX_CONDUCTOR} (MAX_CONDUCTOR)")
    return M


class Meter:
    """A work allowance for evaluating `weights` weights: weights * MAX_WORK_PER_WEIGHT units.

    Work is charged before it is done (for every node, and for every exact operation an estimate
    from its operands' sizes), so the limit stops an evaluation before an operation that would
    exceed it.  Work that is cached (a square root of the same number in the same field) is
    charged once per meter.
    """

    def __init__(self, weights=1):
        self.weights = weights
        self.limit = weights * MAX_WORK_PER_WEIGHT
        self.used = 0
        self._paid = set()

    def charge(self, work):
        """Account for work about to be done; raises ExpressionError beyond the limit."""
        self.used += work
        if self.used > self.limit:
            raise ExpressionError(f"evaluating {self.weights} weight(s) needs more than {self.limit} units of work "
                                  f"({self.weights} x MAX_WORK_PER_WEIGHT)")

    def charge_once(self, key, estimate):
        """charge(estimate()), unless work under the same key was charged before (cached results)."""
        if key not in self._paid:
            self.charge(estimate())
            self._paid.add(key)


# -- evaluation -----------------------------------------------------------------------------------

class _Walk:
    """One evaluation: variables env, arithmetic F (None for rational-only walks), and a Meter."""

    def __init__(self, env, F=None, meter=None):
        self.env = env
        self.F = F
        self._variables = {}           # Fraction(env[name]) within MAX_BITS, formed on first use
        self.meter = meter if meter is not None else Meter()

    # rational values ----------------------------------------------------------------------------
    def rational(self, node):
        self.meter.charge(NODE_WORK)
        tag = node[0]
        if tag == "num":
            return node[1]
        if tag == "var":
            value = self._variables.get(node[1])
            if value is None:
                if node[1] not in self.env:
                    raise ExpressionError(f"variable {node[1]} is not defined here")
                value = self._variables[node[1]] = _bounded(Fraction(self.env[node[1]]))
            return value
        if tag == "neg":
            return -self.rational(node[1])
        if tag in ("pi", "call"):
            raise ExpressionError("pi, cos, sin and sqrt are not allowed where a rational number is needed")
        a, b = self.rational(node[1]), self.rational(node[2])
        if tag == "add":
            return _bounded(a + b)
        if tag == "sub":
            return _bounded(a - b)
        if tag == "mul":
            return _bounded(a * b)
        if tag == "div":
            if b == 0:
                raise ExpressionError("division by zero")
            return _bounded(a / b)
        return _rational_power(a, _exponent(b))

    def linear_pi(self, node):
        """node as a + b*pi with rational a, b (arguments of cos and sin).  A sum or product with a
        zero part is not formed (every part returned is already within MAX_BITS, so the result and
        the errors are those of the full formulas)."""
        tag = node[0]
        if tag == "pi":
            return _ZERO, _ONE
        if tag in ("num", "var") or tag == "call" or tag == "pow":
            return self.rational(node), _ZERO
        self.meter.charge(NODE_WORK)
        if tag == "neg":
            a, b = self.linear_pi(node[1])
            return -a, -b
        a1, b1 = self.linear_pi(node[1])
        a2, b2 = self.linear_pi(node[2])
        if tag == "add":
            return _bounded(a1 + a2), (b2 if not b1 else b1 if not b2 else _bounded(b1 + b2))
        if tag == "sub":
            return _bounded(a1 - a2), (-b2 if not b1 else b1 if not b2 else _bounded(b1 - b2))
        if tag == "mul":
            if b1 and b2:
                raise ExpressionError("pi*pi is not allowed in an angle")
            a = _bounded(a1 * a2)
            return a, (_ZERO if not (b1 or b2) else _bounded(a1 * b2) if b2 else _bounded(b1 * a2))
        if b2:
            raise ExpressionError("division by pi is not allowed in an angle")
        if a2 == 0:
            raise ExpressionError("division by zero")
        return _bounded(a1 / a2), (_bounded(b1 / a2) if b1 else _ZERO)

    def turns(self, node):
        """The argument of cos/sin as a rational number of turns (angle = 2 pi * turns).

        The value and the work charged for it are kept per (node, variables) (:data:`_TURNS`, the node
        held so that its id stays its own): the field's conductor and the value walk ask for the same
        angle, and a second time the same work is charged at once (the same total, the same error
        beyond the allowance)."""
        key = (id(node), tuple(sorted(self.env.items())))
        kept = _TURNS.get(key)
        if kept is not None and kept[0] is node:
            self.meter.charge(kept[2])
            return kept[1]
        used = self.meter.used
        a, b = self.linear_pi(node)
        if a != 0:
            raise ExpressionError("the argument of cos/sin must be a rational multiple of pi")
        if len(_TURNS) >= _TURNS_KEPT:
            _TURNS.clear()
        _TURNS[key] = (node, b / 2, self.meter.used - used)
        return b / 2

    # conductor ---------------------------------------------------------------------------------
    def conductor(self, node):
        self.meter.charge(NODE_WORK)
        tag = node[0]
        if tag in ("num", "var"):
            return 1
        if tag == "pi":
            raise ExpressionError("pi may appear only inside cos() or sin()")
        if tag == "neg":
            return self.conductor(node[1])
        if tag == "call":
            name, arg = node[1], node[2]
            if name == "sqrt":
                q = self.rational(arg)
                if q == 0:
                    return 1
                return _bounded_conductor(sqrt_conductor(_sqrt_split(q)[1]), f"sqrt({_shown(q)})")
            turns = self.turns(arg)
            order = turns.denominator
            return _bounded_conductor(lcm(order, 4) if name == "sin" else order, f"{name}(2 pi * {_shown(turns)})")
        if tag == "pow":
            _exponent(self.rational(node[2]))
            return self.conductor(node[1])
        return _bounded_conductor(lcm(self.conductor(node[1]), self.conductor(node[2])), "the expression")

    # values in F ---------------------------------------------------------------------------------
    def checked(self, x):
        """x, if its coefficients have at most MAX_BITS bits."""
        if self.F.size(x)[1] > MAX_BITS:
            raise ExpressionError(f"an intermediate value has a coefficient of more than {MAX_BITS} bits (MAX_BITS)")
        return x

    def sum(self, a, b, subtract=False):
        self.meter.charge(self.F.work_sum(a, b))
        return self.checked(a - b if subtract else a + b)

    def product(self, a, b):
        self.meter.charge(self.F.work_product(a, b))
        return self.checked(a * b)

    def inverse(self, x):
        if self.F.is_zero(x):
            raise ExpressionError("division by zero")
        self.meter.charge(self.F.work_inverse(x))
        return self.checked(self.F.rational(1) / x)

    def power(self, base, n):
        """base^n by squaring and multiplying; each product is charged (and refused) before it is computed,
        and a rational base is refused at once if base^n must exceed MAX_BITS."""
        if n < 0:
            base, n = self.inverse(base), -n
        length, bits = self.F.size(base)
        if length <= 1 and not _power_fits(bits, n):
            raise ExpressionError(f"a power needs more than {MAX_BITS} bits (MAX_BITS): base of {bits} bits, "
                                  f"exponent {n}")
        result = None
        while n:
            if n & 1:
                result = base if result is None else self.product(result, base)
            n >>= 1
            if n:
                base = self.product(base, base)
        return self.F.rational(1) if result is None else result

    def call(self, name, arg):
        F = self.F
        if name == "sqrt":
            q = self.rational(arg)
            if q == 0:
                return F.rational(0)
            s, d = _sqrt_split(q)
            self.meter.charge_once(("sqrt", id(F), d), lambda: F.work_sqrt(d))    # sqrt_rational is cached per field
            root = self.checked(F.sqrt_rational(Fraction(d)))
            return root if s == 1 else self.product(F.rational(s), root)
        turns = self.turns(arg)
        self.meter.charge(F.work_trig(turns, sine=name == "sin"))
        return self.checked(F.cos_turns(turns) if name == "cos" else F.sin_turns(turns))

    def value(self, node):
        self.meter.charge(NODE_WORK)
        tag = node[0]
        F = self.F
        if tag in ("num", "var"):
            return F.rational(self.rational(node))
        if tag == "pi":
            raise ExpressionError("pi may appear only inside cos() or sin()")
        if tag == "neg":
            return self.product(F.rational(-1), self.value(node[1]))
        if tag == "call":
            return self.call(node[1], node[2])
        if tag == "pow":
            n = _exponent(self.rational(node[2]))
            return self.power(self.value(node[1]), n)
        a, b = self.value(node[1]), self.value(node[2])
        if tag in ("add", "sub"):
            return self.sum(a, b, subtract=tag == "sub")
        if tag == "mul":
            return self.product(a, b)
        return self.product(a, self.inverse(b))

    def real_by_construction(self, node):
        """True if node is real because every sqrt in it has a nonnegative argument (N, j, numbers,
        cos and sin are real, and so are sums, products, quotients and powers of reals)."""
        stack = [node]
        while stack:
            item = stack.pop()
            self.meter.charge(NODE_WORK // 8)      # a walk without arithmetic
            if item[0] == "call" and item[1] == "sqrt":
                if self.rational(item[2]) < 0:
                    return False
            elif item[0] != "call":
                stack.extend(_children(item))
        return True


def evaluate_rational(node, env, meter=None):
    """Evaluate an expression that must be rational (no pi, cos, sin or sqrt)."""
    return _Walk(env, meter=meter).rational(node)


def conductor(node, env, meter=None):
    """The M of the cyclotomic field Q(zeta_M) in which :func:`evaluate` computes node (M <= MAX_CONDUCTOR)."""
    return _Walk(env, meter=meter).conductor(node)


def real_by_construction(node, env, meter=None):
    """True if the value of node is real by construction (no sqrt of a negative number in it); False
    means that it may be non-real (decide it exactly, e.g. with CyclotomicNumber.is_real)."""
    return _Walk(env, meter=meter).real_by_construction(node)


def evaluate(node, env, F, meter=None):
    """Evaluate node with variables env in the arithmetic F.

    F is a :class:`certify.model.field.CyclotomicField` (exact result) or :class:`BallArithmetic`
    (a ball containing the exact value).  Raises ExpressionError on division by zero and when a
    limit of this module is reached; meter (default: a new :class:`Meter`) is charged with the work.
    """
    return _Walk(env, F, meter).value(node)
