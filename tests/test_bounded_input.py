"""Bounded input: every bad input of a scheme file is a one-line error, in bounded time and memory.

Each case is a scheme file written to tmp_path (the shipped novara-romani.toml with one edit) and
evaluated with load_scheme(path).weights(N); the error type and message are asserted, and that the
call returns within a few seconds and without allocating much (tracemalloc peak).  The same files
through the command line must exit with status 2, one line "certify: error: ..." on stderr and no
file written.  Valid extreme inputs (sqrt(10^1000), complex weights when declared) must give their
exact values quickly.
"""

import io
import resource
import time
import tracemalloc
from contextlib import redirect_stderr, redirect_stdout
from fractions import Fraction

import pytest

from certify import cli
from certify.model import expr, scheme as scheme_module
from certify.model.expr import MAX_CONDUCTOR, ExpressionError, evaluate, parse
from certify.model.field import CyclotomicField, field
from certify.model.scheme import MAX_SCHEME_BYTES, MAX_VALENCE, SCHEMES_DIR, SchemeError, load_scheme, scheme_from_data

SECONDS = 5.0
PEAK_BYTES = 200 * 2 ** 20
TEMPLATE = (SCHEMES_DIR / "novara-romani.toml").read_text()
BETA_3 = '"3" = "(N-38)/(512*(N-2))"'          # weight beta_5 (j=3) of the general table
assert BETA_3 in TEMPLATE


def scheme_text(beta3=None, replace=(), top=""):
    """The template with the expression of beta_5 (j=3) replaced (a TOML string) and other edits."""
    text = TEMPLATE.replace('name = "novara-romani"', 'name = "bad"' + ("\n" + top if top else ""))
    if beta3 is not None:
        text = text.replace(BETA_3, f'"3" = {beta3}')
    for old, new in replace:
        assert old in text, old
        text = text.replace(old, new)
    return text


def write(tmp_path, text):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    return path


def bounded(call):
    """call() within SECONDS and PEAK_BYTES of Python allocations; returns (result or exception, seconds)."""
    rss_before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    tracemalloc.start()
    t0 = time.perf_counter()
    try:
        outcome = call()
    except Exception as exc:          # the caller asserts the type
        outcome = exc
    seconds = time.perf_counter() - t0
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    rss_growth = (resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - rss_before) * 1024
    assert seconds < SECONDS, f"took {seconds:.1f} s"
    assert peak < PEAK_BYTES and rss_growth < PEAK_BYTES, f"peak {peak} bytes, rss growth {rss_growth} bytes"
    return outcome, seconds


def expr_string(text):
    return '"' + text + '"'


LABEL = "[valence.general] beta_5 (j=3) at N=5: "
NESTED = "(" * 1000 + "1" + ")" * 1000
VALENCE_3 = TEMPLATE[TEMPLATE.index("[valence.3]"):TEMPLATE.index("[valence.general]")]

# (id, scheme text, fragment of the message, N)
BAD = [
    ("tower", scheme_text(expr_string("2^10^10")), LABEL + "exponent 10000000000 is larger than 1000 (MAX_EXPONENT)", 5),
    ("third-power", scheme_text(expr_string("(1/3)^10000")), LABEL + "exponent 10000 is larger than 1000", 5),
    ("two-power", scheme_text(expr_string("2^20000")), LABEL + "exponent 20000 is larger than 1000", 5),
    ("power-bits", scheme_text(expr_string("(2^1000)^5")), LABEL + "a power needs more than 4096 bits (MAX_BITS)", 5),
    ("product-bits", scheme_text(expr_string("(1/3)^1000*(1/3)^1000*(1/3)^1000")),
     LABEL + "an intermediate value has a coefficient of more than 4096 bits (MAX_BITS)", 5),
    ("field-power-bits", scheme_text(expr_string("((1+cos(2*pi/N))^1000)^1000")),
     LABEL + "an intermediate value has a coefficient of more than 4096 bits (MAX_BITS)", 5),
    ("index-bits", scheme_text(replace=[('"N" = "(N-38)', '"(2^1000)^5" = "(N-38)')]),
     'beta[(2^1000)^5]: bad index expression (a power needs more than 4096 bits', 5),
    ("nested-1000", scheme_text(expr_string(NESTED)),
     'beta[3]: an expression of 2001 characters, more than 2000 (MAX_EXPRESSION_CHARS)', 5),
    ("nested-60", scheme_text(expr_string("(" * 60 + "1" + ")" * 60)),
     'beta[3]: more than 50 nested parentheses, calls or exponents (MAX_NESTING)', 5),
    ("nested-calls", scheme_text(expr_string("cos(" * 60 + "pi" + ")" * 60)), "(MAX_NESTING)", 5),
    ("exponent-chain", scheme_text(expr_string("2^" * 60 + "1")), "(MAX_NESTING)", 5),
    ("sign-chain", scheme_text(expr_string("-" * 300 + "1")), "nests more than 200 operations deep (MAX_DEPTH)", 5),
    ("long-sum", scheme_text(expr_string("+".join(["1"] * 300))), "(MAX_DEPTH)", 5),
    ("ten-megabytes", scheme_text(expr_string("1+" * 5_000_000 + "1")),
     f"larger than {MAX_SCHEME_BYTES} bytes (MAX_SCHEME_BYTES)", 5),
    ("digits-100000", scheme_text(expr_string("1" * 100_000)),
     "an expression of 100000 characters, more than 2000 (MAX_EXPRESSION_CHARS)", 5),
    ("digits-1500", scheme_text(expr_string("7" * 1500)),
     "a number of 1500 digits, more than 1000 (MAX_LITERAL_DIGITS)", 5),
    ("decimal-1500", scheme_text(expr_string("0." + "0" * 1499 + "1")), "(MAX_LITERAL_DIGITS)", 5),
    ("cos-conductor", scheme_text(expr_string("cos(pi/10^9)")),
     LABEL + "cos(2 pi * 1/2000000000) needs the field Q(zeta_M) with M = 2000000000, more than 20000 (MAX_CONDUCTOR)", 5),
    ("sin-conductor", scheme_text(expr_string("sin(2*pi/19997)")), "M = 79988, more than 20000 (MAX_CONDUCTOR)", 5),
    ("lcm-conductor", scheme_text(expr_string("cos(2*pi/149)*cos(2*pi/151)")),
     LABEL + "the expression needs the field Q(zeta_M) with M = 22499, more than 20000 (MAX_CONDUCTOR)", 5),
    ("weights-conductor", scheme_text(expr_string("cos(2*pi/101)"),
                                      replace=[('"2" = "-9/256"', '"2" = "cos(2*pi/103)"')]),
     "[valence.general] gamma_4 (j=2) at N=5: with N and the weights before it, the field Q(zeta_M) needs M = 52015, "
     "more than 20000 (MAX_CONDUCTOR)", 5),
    ("sqrt-prime", scheme_text(expr_string("sqrt(2^61-1)")),
     LABEL + "sqrt(2305843009213693951) needs a field Q(zeta_M) with M > 20000 (MAX_CONDUCTOR)", 5),
    ("sqrt-big-prime", scheme_text(expr_string("sqrt((2^1000)^2*2^203-1)")), "(MAX_CONDUCTOR)", 5),   # a prime
    ("sqrt-3-mod-4", scheme_text(expr_string("sqrt(19991)")), "M = 79964, more than 20000 (MAX_CONDUCTOR)", 5),
    ("zero-power", scheme_text(expr_string("0^-1")), LABEL + "division by zero", 5),
    ("one-over-zero", scheme_text(expr_string("1/0")), LABEL + "division by zero", 5),
    ("pole-at-5", scheme_text(expr_string("1/(N-5)")), LABEL + "division by zero", 5),
    ("field-zero", scheme_text(expr_string("1/(cos(2*pi/N) + cos(4*pi/N) + 1/2)")), LABEL + "division by zero", 5),
    ("valence-key", scheme_text(replace=[("[valence.3]", "[valence.1000000]")]),
     "[valence.1000000]: a valence must be an integer in 3..1000 (MAX_VALENCE) or 'general'", 5),
    ("valence-key-digits", scheme_text(replace=[("[valence.3]", "[valence." + "9" * 5000 + "]")]),
     "a valence must be an integer in 3..1000 (MAX_VALENCE)", 5),
    ("valence-twice", scheme_text(replace=[("[valence.3]", VALENCE_3.replace("[valence.3]", "[valence.03]") + "[valence.3]")]),
     "valence 3 is given twice", 5),
    ("min-N", scheme_text(replace=[("min_N = 5", "min_N = 1000000000")]),
     "[valence.general]: min_N must be an integer in 3..1000 (MAX_VALENCE), not 1000000000", 5),
    ("min-N-digits", scheme_text(replace=[("min_N = 5", "min_N = " + "9" * 5000)]), "not a valid TOML scheme file", 5),
    ("index-decimal", scheme_text(replace=[('"N" = "(N-38)', '"1.5" = "(N-38)')]),
     '[valence.general] beta[1.5] at N=5: the index "1.5" is 3/2, not an integer', 5),
    ("index-out", scheme_text(replace=[('"N" = "(N-38)', '"N+1" = "(N-38)')]),
     '[valence.general] beta[N+1] at N=5: the index "N+1" is 6, outside 1..5', 5),
    ("sqrt-minus-one", scheme_text(expr_string("sqrt(-1)")),
     "[valence.general] weight beta_5 (j=3) at N=5 is not real (add 'complex_weights = true'", 5),
    ("complex-product", scheme_text(expr_string("sin(pi/4) * sqrt(-3)")), "weight beta_5 (j=3) at N=5 is not real", 5),
    ("complex-alpha", scheme_text(replace=[('"1" = "1/2 + 1/(4*N)"', '"2" = "1/2 + sqrt(-2)"')]),
     "[valence.general] weight alpha_3 (j=2) at N=5 is not real", 5),
    ("complex-flag-type", scheme_text(top='complex_weights = "yes"'), "complex_weights must be true or false", 5),
    ("toml-nesting", scheme_text(top="x = " + "[" * 2000 + "]" * 2000), "not a valid TOML scheme file", 5),
    ("work", scheme_text(expr_string("1/(2 + cos(2*pi/3989))")),
     LABEL + "evaluating 15 weight(s) needs more than 125829120 units of work (15 x MAX_WORK_PER_WEIGHT)", 5),
    ("work-powers", scheme_text(expr_string("+".join(["(1+cos(2*pi/3989))^200"] * 60))),
     "(15 x MAX_WORK_PER_WEIGHT)", 5),
    ("valence-limit", scheme_text(), f"valence N={MAX_VALENCE + 1}: valences are integers up to 1000 (MAX_VALENCE)",
     MAX_VALENCE + 1),
]


@pytest.mark.parametrize("text, message, N", [case[1:] for case in BAD], ids=[case[0] for case in BAD])
def test_bad_input_is_a_one_line_error_in_bounded_time(tmp_path, text, message, N):
    path = write(tmp_path, text)
    outcome, _ = bounded(lambda: load_scheme(path).weights(N))
    assert isinstance(outcome, SchemeError), repr(outcome)
    text = str(outcome)
    assert "\n" not in text and len(text) < 500, text
    assert text.startswith(f"{path}: "), text
    assert message in text, text


CLI_CASES = [case for case in BAD if case[3] == 5]


@pytest.mark.parametrize("text, message", [case[1:3] for case in CLI_CASES], ids=[case[0] for case in CLI_CASES])
def test_bad_input_through_the_command_line(tmp_path, text, message):
    path = write(tmp_path, text)
    out = tmp_path / "o"
    stdout, stderr = io.StringIO(), io.StringIO()
    with redirect_stdout(stdout), redirect_stderr(stderr):
        status, _ = bounded(lambda: cli.main(["--scheme", str(path), "--N", "5", "--out", str(out)]))
    assert status == 2
    lines = stderr.getvalue().splitlines()
    assert len(lines) == 1 and lines[0].startswith("certify: error: ") and message in lines[0], lines
    assert stdout.getvalue() == ""                  # no empty table: the error is the whole answer
    assert not out.exists() or not any(out.rglob("*"))


def test_the_field_is_never_built_beyond_max_conductor(tmp_path, monkeypatch):
    built = []
    monkeypatch.setattr(scheme_module, "field", lambda M: built.append(M) or field(M))
    for text in ("cos(pi/10^9)", "sqrt(2^61-1)", "cos(2*pi/101)*cos(2*pi/103)", "sin(2*pi/19997)", "sqrt(19991)"):
        with pytest.raises(SchemeError, match="MAX_CONDUCTOR"):
            load_scheme(write(tmp_path, scheme_text(expr_string(text)))).weights(5)
    assert built == []
    outcome, _ = bounded(lambda: CyclotomicField(MAX_CONDUCTOR + 1))
    assert isinstance(outcome, ValueError) and "MAX_CONDUCTOR" in str(outcome)


def test_ten_megabyte_expression_in_a_definition(tmp_path):
    """The same expression given as data (the checker's embedded definition): refused by its length."""
    import tomllib
    data = tomllib.loads(scheme_text())
    data["valence"]["general"]["beta"]["3"] = "1+" * 5_000_000 + "1"
    outcome, _ = bounded(lambda: scheme_from_data(data, "certified definition"))
    assert isinstance(outcome, SchemeError)
    assert 'beta[3]: an expression of 10000001 characters, more than 2000 (MAX_EXPRESSION_CHARS)' in str(outcome)


def test_reading_an_endless_file_stops_at_the_size_limit():
    outcome, _ = bounded(lambda: load_scheme("/dev/zero"))
    assert isinstance(outcome, SchemeError) and "(MAX_SCHEME_BYTES)" in str(outcome)


@pytest.mark.parametrize("text, value", [
    ("sqrt(10^1000)", Fraction(10 ** 500)),
    ("sqrt((2^61-1)^2)", Fraction(2 ** 61 - 1)),
    ("sqrt(4/10^600)", Fraction(2, 10 ** 300)),
    ("2^1000 * 2^-1000", Fraction(1)),
    ("(2^1000)^4 / (2^999)^4", Fraction(16)),
    ("sqrt(-1)*sqrt(-1)", Fraction(-1)),           # real, though not by construction: decided exactly
    ("cos(pi*10^1000 + pi/3)", Fraction(1, 2)),
])
def test_extreme_valid_weights_are_exact_and_fast(tmp_path, text, value):
    path = write(tmp_path, scheme_text(expr_string(text)))
    weights, _ = bounded(lambda: load_scheme(path).weights(5))
    assert weights.beta(3).to_fraction() == value


def test_sqrt_of_a_large_number_with_a_squarefree_part():
    w = load_scheme_text_weights(scheme_text(expr_string("sqrt(10*100^500)")))
    F = w.field
    assert w.field.M % 40 == 0 and w.beta(3) == F(10 ** 500) * F.sqrt_rational(10)
    assert w.beta(3) * w.beta(3) == F(10 ** 1001)


def load_scheme_text_weights(text, N=5):
    return scheme_module.scheme_from_text(text, "<test>").weights(N)


def test_complex_weights_when_declared():
    w = load_scheme_text_weights(scheme_text(expr_string("sin(pi/4) * sqrt(-3)"), top="complex_weights = true"))
    F = w.field
    i = F.root_of_unity(Fraction(1, 4))
    assert w.beta(3) == F.sqrt_rational(2) / 2 * F.sqrt_rational(3) * i
    assert w.beta(3).is_imaginary() and not w.beta(3).is_real()
    w = load_scheme_text_weights(scheme_text(expr_string("sqrt(-1)"), top="complex_weights = true"))
    assert w.beta(3) == w.field.root_of_unity(Fraction(1, 4))
    assert load_scheme_text_weights(scheme_text(top="complex_weights = false")).beta(3).to_fraction() == Fraction(-33, 1536)


def test_max_valence_is_a_valence():
    zeros = "[" + ", ".join(['"0"'] * MAX_VALENCE) + "]"
    table = f"[valence.{MAX_VALENCE}]\nalpha = {zeros}\nbeta = {zeros}\ngamma = {zeros}\n\n[valence.3]"
    text = scheme_text(replace=[("[valence.3]", table)])
    s = scheme_module.scheme_from_text(text, "<test>")
    assert MAX_VALENCE in s.explicit_valences()
    w, seconds = bounded(lambda: s.weights(MAX_VALENCE))
    assert w.field.M == MAX_VALENCE and all(v.is_zero() for v in w.values["beta"])


def test_expression_limits_at_their_boundary():
    """One below each limit is accepted (with its exact value), one above is refused."""
    ok = [("(" * 50 + "1" + ")" * 50, 1), ("-" * 199 + "1", -1), ("+".join(["1"] * 200), 200),
          ("2^1000", 2 ** 1000), ("2^-1000", Fraction(1, 2 ** 1000)), ("9" * 1000, int("9" * 1000)),
          ("(2^1000)^4", 2 ** 4000), ("(2^1000)^4 * 2^95", 2 ** 4095)]
    for text, value in ok:
        assert evaluate(parse(text), {}, field(1)).to_fraction() == value, text
    bad = ["(" * 51 + "1" + ")" * 51, "-" * 200 + "1", "+".join(["1"] * 201), "2^1001", "2^-1001",
           "9" * 1001, "(2^1000)^5", "(2^1000)^4 * 2^96", "1" * 2001]
    for text in bad:
        with pytest.raises(ExpressionError):
            evaluate(parse(text), {}, field(1))
    assert len("1" * 2000) == expr.MAX_EXPRESSION_CHARS and parse("1" * 1000 + " " * 1000)


# -- the faster field operations (bounded time at large M) give the same exact values ------------------

def reference_conj(x):
    """conj by the definition: sum c_k zeta^(-k), each power reduced (the former implementation)."""
    F = x.field
    total = F.zero
    for k, c in enumerate(x.coefficients()):
        total = total + F.zeta(-k) * F(c)
    return total


@pytest.mark.parametrize("M", [1, 2, 3, 4, 5, 8, 12, 15, 20, 36, 84, 97, 105, 210])
def test_conj_cos_sin_against_their_definitions(M):
    import random
    rng = random.Random(M)
    F = field(M)
    for _ in range(5):
        x = F.element([Fraction(rng.randint(-9, 9), rng.randint(1, 5)) for _ in range(max(F.degree, 1))])
        assert x.conj() == reference_conj(x) and x.conj().conj() == x
        assert (x * x.conj()).is_real() and (x + x.conj()).is_real() and (x - x.conj()).is_imaginary()
    for k in range(M):
        t = Fraction(k, M)
        z = F.root_of_unity(t)
        assert F.cos_turns(t) == (z + z.inverse()) / 2
        if M % 4 == 0:
            i = F.root_of_unity(Fraction(1, 4))
            s = F.sin_turns(t)
            assert s == (z - z.inverse()) / (2 * i) and s * s + F.cos_turns(t) ** 2 == F.one


@pytest.mark.parametrize("M", [5, 7, 12, 20, 31, 60, 97])
def test_inverse_bits_bound_the_inverse(M):
    """CyclotomicField.inverse_bits (Hadamard's bound, known before the extended gcd) is an upper bound."""
    import random
    rng = random.Random(M)
    F = field(M)
    for _ in range(6):
        x = F.element([Fraction(rng.randint(-40, 40), rng.randint(1, 9)) for _ in range(rng.randint(2, F.degree))])
        if x.is_zero():
            continue
        inverse = x.inverse()
        assert inverse * x == F.one
        assert F.size(inverse)[1] <= F.inverse_bits(x)


def test_work_estimates_grow_with_the_operands():
    F = field(97)
    small = F.cos_turns(Fraction(1, 97))
    large = (small + 3) ** 60
    assert F.size(large)[1] > 128 > F.size(small)[1]
    assert F.work_product(small, small) < F.work_product(large, large)
    assert F.work_inverse(small) < F.work_inverse(large)
    assert F.work_sum(F(1), F(2)) < F.work_sum(small, large)
    assert field(7).work_trig(Fraction(1, 7)) < field(9973).work_trig(Fraction(1, 9973))
