"""Direct tests of the checker's reading primitives and decision rules: every decoder of
certify.check.decode (valid inputs give exact values; each invalid one raises CheckFailure naming the
datum), the envelope reader certify.check.envelope.read_envelope (bad JSON, nesting, size limit,
schema, hash), and the decision rules of certify.check.decisions (exact expected outputs).
The interval, Condition 5.a and spectrum primitives are tested in test_check_intervals.py,
test_check_regularity_primitives.py and test_check_spectrum_primitives.py.
"""

import itertools
import json
from fractions import Fraction

import pytest

from certify.check import decisions as D
from certify.check import decode as dc
from certify.check import envelope as env
from certify.check.errors import CheckFailure, expect, fail
from certify.model.canonical import canonical_json, content_hash


def rejects(fn, *args, what="the datum", match="", **kwargs):
    """fn(*args, what, **kwargs) raises CheckFailure whose one-line message starts with 'what: '."""
    with pytest.raises(CheckFailure) as info:
        fn(*args, what, **kwargs)
    message = str(info.value)
    assert message.startswith(f"{what}: ") and "\n" not in message, message
    assert match in message, message
    return message


# ------------------------------------------------------------------------------------ errors

def test_errors_fail_and_expect():
    with pytest.raises(CheckFailure, match="^boom$"):
        fail("boom")
    expect(True, "never")
    for bad in (False, 1, "yes", None, [True]):
        with pytest.raises(CheckFailure, match="^named$"):
            expect(bad, "named")


# ------------------------------------------------------------------------------------ decode: rational, decimal

@pytest.mark.parametrize("text,value", [
    ("0", Fraction(0)), ("-0", Fraction(0)), ("7", Fraction(7)), ("007", Fraction(7)), ("-3/4", Fraction(-3, 4)),
    ("6/4", Fraction(3, 2)), ("-10/5", Fraction(-2)), ("1/1", Fraction(1)), ("0/9", Fraction(0)),
    ("123456789012345678901234567890/7", Fraction(123456789012345678901234567890, 7)),
])
def test_rational_valid(text, value):
    got = dc.rational(text, "x")
    assert got == value and type(got) is Fraction


@pytest.mark.parametrize("text,match", [
    (3, "expected a rational 'p/q', found int"), (None, "found NoneType"), (1.5, "found float"),
    (b"1", "found bytes"), (["1"], "found list"), (Fraction(1, 2), "found Fraction"),
    ("", "'' is not a rational"), ("1/", "is not a rational"), ("/2", "is not a rational"), ("+1", "is not a rational"),
    ("1.5", "is not a rational"), (" 1", "is not a rational"), ("1 ", "is not a rational"), ("1/-2", "is not a rational"),
    ("--1", "is not a rational"), ("1e5", "is not a rational"), ("1/2/3", "is not a rational"),
    ("1\n", "is not a rational"), ("\u0661", "is not a rational"), ("0x10", "is not a rational"),
    ("1_000", "is not a rational"), ("-", "is not a rational"),
    ("1/0", "'1/0' has a zero denominator"), ("0/0", "has a zero denominator"), ("-5/000", "has a zero denominator"),
])
def test_rational_invalid(text, match):
    rejects(dc.rational, text, match=match)


def test_rational_length_limit():
    ok = "1" * 4000 + "/" + "3" * 4000
    assert dc.rational(ok, "x") == Fraction(int("1" * 4000), int("3" * 4000))
    msg = rejects(dc.rational, "1" * (dc.MAX_DIGITS + 1), match=f"exceeds the limit {dc.MAX_DIGITS}")
    assert f"a rational of {dc.MAX_DIGITS + 1} characters" in msg and len(msg) < 200
    rejects(dc.rational, "x" * dc.MAX_DIGITS, match="is not a rational")      # at the limit: the format decides
    long_bad = "x" * 5000
    assert len(rejects(dc.rational, long_bad)) < 200                      # the message quotes 40 characters


def _repunit(n, digit):
    return digit * (10 ** n - 1) // 9                    # the integer written as n times the digit


@pytest.mark.parametrize("text,value", [
    ("1" * 4301, Fraction(_repunit(4301, 1))),
    ("1/" + "7" * 4301, Fraction(1, _repunit(4301, 7))),
    ("-" + "9" * (dc.MAX_DIGITS - 1), Fraction(-_repunit(dc.MAX_DIGITS - 1, 9))),
])
def test_rational_long_digit_strings_fail_closed(text, value):
    """Up to MAX_DIGITS characters: the exact Fraction or a CheckFailure, never another exception."""
    try:
        assert dc.rational(text, "x") == value
    except CheckFailure:
        pass


def test_decimal_long_digit_strings_fail_closed():
    try:
        assert dc.decimal("0." + "1" * 4301, "x") == Fraction(_repunit(4301, 1), 10 ** 4301)
    except CheckFailure:
        pass


@pytest.mark.parametrize("text,value", [
    ("0.5", Fraction(1, 2)), ("-0.25", Fraction(-1, 4)), ("0.0802498815266", Fraction(802498815266, 10 ** 13)),
    ("3/4", Fraction(3, 4)), ("12", Fraction(12)), ("10.000", Fraction(10)), ("-0.0", Fraction(0)),
])
def test_decimal_valid(text, value):
    assert dc.decimal(text, "x") == value and type(dc.decimal(text, "x")) is Fraction


@pytest.mark.parametrize("text", ["1.", ".5", "1.5e3", "1,5", "0.5.1", " 0.5", "+0.5", "1.-5", 0.5, None, 1])
def test_decimal_invalid(text):
    rejects(dc.decimal, text)


def test_decimal_nonnegative():
    assert dc.decimal("0.0", "x", nonnegative=True) == 0 and dc.decimal("-0", "x", nonnegative=True) == 0
    assert dc.decimal("1/3", "x", nonnegative=True) == Fraction(1, 3)
    rejects(dc.decimal, "-0.5", nonnegative=True, match="-0.5 is negative")
    rejects(dc.decimal, "-1/3", nonnegative=True, match="-1/3 is negative")
    assert dc.decimal("-1/3", "x") == Fraction(-1, 3)
    rejects(dc.decimal, "1." + "0" * dc.MAX_DIGITS, match="exceeds the limit")


# ------------------------------------------------------------------------------------ decode: integers, keys

def test_integer():
    assert dc.integer(0, "x") == 0 and dc.integer(-10 ** 30, "x") == -10 ** 30
    assert dc.integer(5, "x", 5, 5) == 5 and dc.integer(1, "x", lo=1) == 1 and dc.integer(9, "x", hi=9) == 9
    for bad, name in ((True, "bool"), (False, "bool"), (1.0, "float"), ("1", "str"), (None, "NoneType"), ([1], "list")):
        rejects(dc.integer, bad, match=f"expected an integer, found {name}")
    rejects(dc.integer, 4, lo=5, match="4 is outside 5..inf")
    rejects(dc.integer, 10, hi=9, match="10 is outside -inf..9")
    rejects(dc.integer, 0, lo=1, hi=43, match="0 is outside 1..43")
    rejects(dc.integer, 44, lo=1, hi=43, match="44 is outside 1..43")
    assert len(rejects(dc.integer, 10 ** 5000, hi=3)) < 200               # a huge integer is not printed in full


@pytest.mark.parametrize("text,size,value", [("0", 1, 0), ("12", 36, 12), ("35", 36, 35), ("999999999", 10 ** 9, 999999999)])
def test_index_key_valid(text, size, value):
    assert dc.index_key(text, "k", size) == value


@pytest.mark.parametrize("text,size,match", [
    ("012", 36, "'012' is not an index"), ("-1", 36, "is not an index"), ("1e3", 36, "is not an index"),
    ("", 36, "is not an index"), (" 1", 36, "is not an index"), (5, 36, "'5' is not an index"),
    ("1234567890", 10 ** 12, "is not an index"), ("+1", 36, "is not an index"),
    ("36", 36, "36 is outside 0..35"), ("0", 0, "0 is outside 0..-1"),
])
def test_index_key_invalid(text, size, match):
    rejects(dc.index_key, text, what="k", match=match, size=size)


# ------------------------------------------------------------------------------------ decode: bool, str, list, dict

def test_boolean():
    assert dc.boolean(True, "x") is True and dc.boolean(False, "x") is False
    for bad, name in ((0, "int"), (1, "int"), ("true", "str"), (None, "NoneType")):
        rejects(dc.boolean, bad, match=f"expected true or false, found {name}")


def test_string():
    assert dc.string("abc", "x") == "abc" and dc.string("", "x") == ""
    rejects(dc.string, 5, match="expected a string, found int")
    rejects(dc.string, ["a"], match="found list")
    assert dc.string("abcd", "x", max_len=4) == "abcd"
    rejects(dc.string, "abcde", max_len=4, match="a string of 5 characters exceeds the limit 4")
    assert dc.string("y", "x", allowed=("x", "y")) == "y"
    rejects(dc.string, "z", allowed=("x", "y"), match="'z' is not one of ['x', 'y']")
    rejects(dc.string, "X", allowed=("x", "y"), match="is not one of")
    assert dc.string("10x0", "x", alphabet="01x") == "10x0" and dc.string("", "x", alphabet="01x") == ""
    rejects(dc.string, "1020", alphabet="01x", match="the symbol '2' (position 2) is not one of '01x'")
    rejects(dc.string, "2000", alphabet="01x", match="(position 0)")
    rejects(dc.string, "0001 ", alphabet="01x", match="the symbol ' ' (position 4)")
    rejects(dc.string, "00\u00e9", alphabet="01x", match="(position 2)")
    assert dc.string("x" * dc.MAX_LIST, "x") is not None
    rejects(dc.string, "x" * (dc.MAX_LIST + 1), match="exceeds the limit")


def test_array():
    assert dc.array([], "x") == [] and dc.array([1, 2], "x", length=2) == [1, 2]
    for bad, name in (((1, 2), "tuple"), ("ab", "str"), ({"a": 1}, "dict"), (None, "NoneType")):
        rejects(dc.array, bad, match=f"expected a list, found {name}")
    rejects(dc.array, [1, 2, 3], length=2, match="3 entries, 2 required")
    rejects(dc.array, [], length=2, match="0 entries, 2 required")
    assert dc.array([0] * 5, "x", max_len=5) == [0] * 5
    rejects(dc.array, [0] * 6, max_len=5, match="6 entries exceed the limit 5")


def test_mapping():
    assert dc.mapping({}, "x") == {} and dc.mapping({"a": 1, "b": 2}, "x", ("a", "b")) == {"a": 1, "b": 2}
    rejects(dc.mapping, [], match="expected an object, found list")
    rejects(dc.mapping, "a", match="found str")
    rejects(dc.mapping, {"b": 1}, required=("a", "b", "c"), match="missing 'a'")
    rejects(dc.mapping, {"a": 1}, required=("a", "b", "c"), match="missing 'b'")


# ------------------------------------------------------------------------------------ decode: dyadic, balls

@pytest.mark.parametrize("pair,value", [
    ([3, -1], Fraction(3, 2)), ([3, 2], Fraction(12)), ([-5, 0], Fraction(-5)), ([0, 100], Fraction(0)),
    ([1, -dc.MAX_EXPONENT], Fraction(1, 2 ** dc.MAX_EXPONENT)), ([-1, dc.MAX_EXPONENT], Fraction(-(2 ** dc.MAX_EXPONENT))),
    ([(1 << dc.MAX_MANTISSA_BITS) - 1, -3], Fraction((1 << dc.MAX_MANTISSA_BITS) - 1, 8)),
    ([-((1 << dc.MAX_MANTISSA_BITS) - 1), 0], Fraction(-((1 << dc.MAX_MANTISSA_BITS) - 1))),
])
def test_dyadic_valid(pair, value):
    got = dc.dyadic(pair, "d")
    assert got == value and type(got) is Fraction


@pytest.mark.parametrize("pair,match", [
    ((3, 1), "expected a list, found tuple"), ([3], "1 entries, 2 required"), ([3, 1, 0], "3 entries, 2 required"),
    ([True, 0], "expected an integer, found bool"), ([1, False], "found bool"), ([1.0, 0], "found float"),
    (["1", 0], "found str"), ([1, None], "found NoneType"),
    ([1, dc.MAX_EXPONENT + 1], f"is outside -{dc.MAX_EXPONENT}..{dc.MAX_EXPONENT}"),
    ([1, -dc.MAX_EXPONENT - 1], "is outside"),
    ([1 << dc.MAX_MANTISSA_BITS, 0], f"a mantissa of {dc.MAX_MANTISSA_BITS + 1} bits exceeds the limit"),
    ([-(1 << dc.MAX_MANTISSA_BITS), 0], "exceeds the limit"),
])
def test_dyadic_invalid(pair, match):
    rejects(dc.dyadic, pair, what="d", match=match)


def test_dyadic_nonnegative():
    assert dc.dyadic([0, -3], "r", nonnegative=True) == 0 and dc.dyadic([7, -2], "r", nonnegative=True) == Fraction(7, 4)
    rejects(dc.dyadic, [-7, -2], what="r", nonnegative=True, match="negative radius -7 2^-2")
    assert dc.dyadic([-7, -2], "r") == Fraction(-7, 4)


def test_ball_parts_ball_cball():
    b = {"mid": [3, -1], "rad": [1, -4]}
    assert dc.ball_parts(b, "b") == (Fraction(3, 2), Fraction(1, 16))
    assert dc.ball(b, "b") == (Fraction(23, 16), Fraction(25, 16))
    assert dc.ball({"mid": [-3, 0], "rad": [0, 0]}, "b") == (-3, -3)
    assert dc.ball_parts({"mid": [-3, 0], "rad": [0, 0]}, "b") == (-3, 0)
    rejects(dc.ball_parts, {"mid": [-3, 0], "rad": [0, 0]}, what="b", nonnegative=True, match="negative radius -3 2^0")
    rejects(dc.ball, {"mid": [3, -1], "rad": [-1, -4]}, what="b", match="negative radius -1 2^-4")
    rejects(dc.ball, {"mid": [3, -1]}, what="b", match="missing 'rad'")
    rejects(dc.ball, {"rad": [3, -1]}, what="b", match="missing 'mid'")
    rejects(dc.ball, [[3, -1], [1, 0]], what="b", match="expected an object")
    c = dc.cball({"re": b, "im": {"mid": [-1, 0], "rad": [1, -1]}}, "c")
    assert c == ((Fraction(23, 16), Fraction(25, 16)), (Fraction(-3, 2), Fraction(-1, 2)))
    with pytest.raises(CheckFailure, match=r"^c \(im\): negative radius"):
        dc.cball({"re": b, "im": {"mid": [-1, 0], "rad": [-1, -1]}}, "c")
    with pytest.raises(CheckFailure, match=r"^c \(re\): missing 'mid'"):
        dc.cball({"re": {}, "im": b}, "c")
    rejects(dc.cball, {"re": b}, what="c", match="missing 'im'")


# ------------------------------------------------------------------------------------ decode: exact_coeffs

def test_exact_coeffs_valid():
    assert dc.exact_coeffs("-2/6", "e") == (1, [Fraction(-1, 3)])
    assert dc.exact_coeffs({"M": 5, "coeffs": ["1", "0", "-1/2"]}, "e") == (5, [Fraction(1), Fraction(0), Fraction(-1, 2)])
    assert dc.exact_coeffs({"M": 1, "coeffs": []}, "e") == (1, [])
    assert dc.exact_coeffs({"M": 5, "coeffs": ["1"] * 4}, "e", M=5, max_coeffs=4) == (5, [Fraction(1)] * 4)
    assert dc.exact_coeffs({"M": dc.MAX_FIELD, "coeffs": ["1"]}, "e")[0] == dc.MAX_FIELD
    assert dc.exact_coeffs({"M": 5, "coeffs": ["1"] * 5}, "e") == (5, [Fraction(1)] * 5)       # at most M


def test_exact_coeffs_invalid():
    rejects(dc.exact_coeffs, "1/0", what="e", match="zero denominator")
    rejects(dc.exact_coeffs, 3, what="e", match="expected an object, found int")
    rejects(dc.exact_coeffs, {"coeffs": []}, what="e", match="missing 'M'")
    rejects(dc.exact_coeffs, {"M": 5}, what="e", match="missing 'coeffs'")
    with pytest.raises(CheckFailure, match=rf"^e \(M\): 0 is outside 1\.\.{dc.MAX_FIELD}$"):
        dc.exact_coeffs({"M": 0, "coeffs": []}, "e")
    with pytest.raises(CheckFailure, match=rf"^e \(M\): {dc.MAX_FIELD + 1} is outside"):
        dc.exact_coeffs({"M": dc.MAX_FIELD + 1, "coeffs": []}, "e")
    with pytest.raises(CheckFailure, match=r"^e \(M\): expected an integer, found bool"):
        dc.exact_coeffs({"M": True, "coeffs": []}, "e")
    with pytest.raises(CheckFailure, match=r"^e \(coeffs\): 6 entries exceed the limit 5"):
        dc.exact_coeffs({"M": 5, "coeffs": ["1"] * 6}, "e")
    with pytest.raises(CheckFailure, match=r"^e \(coeffs\): 5 entries exceed the limit 4"):
        dc.exact_coeffs({"M": 5, "coeffs": ["1"] * 5}, "e", M=5, max_coeffs=4)
    with pytest.raises(CheckFailure, match=r"^e \(coeffs\): expected a list, found str"):
        dc.exact_coeffs({"M": 5, "coeffs": "1"}, "e")
    with pytest.raises(CheckFailure, match=r"^e \(coefficient 2\): '1\.5' is not a rational"):
        dc.exact_coeffs({"M": 5, "coeffs": ["1", "0", "1.5"]}, "e")
    with pytest.raises(CheckFailure, match=r"^e \(coefficient 0\): expected a rational"):
        dc.exact_coeffs({"M": 5, "coeffs": [1]}, "e")
    rejects(dc.exact_coeffs, {"M": 7, "coeffs": ["1"]}, what="e", M=5,
            match="an element of Q(zeta_7), not in the form reduced in Q(zeta_5)")


# ------------------------------------------------------------------------------------ envelope

def _certificate(**extra):
    content = {"schema": env.SCHEMA, "N": 5, "claims": [{"name": "x", "result": True}], **extra}
    return {"certificate": content, "content_sha256": content_hash(content), "run": {"date": "today"}}


def _write(tmp_path, doc, name="c.json"):
    path = tmp_path / name
    path.write_text(doc if isinstance(doc, str) else json.dumps(doc))
    return path


def envelope_fails(path, match):
    with pytest.raises(CheckFailure) as info:
        env.read_envelope(path)
    assert match in str(info.value) and "\n" not in str(info.value), str(info.value)
    return str(info.value)


def test_envelope_valid(tmp_path):
    doc = _certificate()
    assert env.read_envelope(_write(tmp_path, doc)) == doc
    assert env.read_envelope(str(_write(tmp_path, doc))) == doc                   # a str path too
    doc["run"] = {"anything": [1, 2, {"x": None}]}                                  # run is not hashed
    assert env.read_envelope(_write(tmp_path, doc)) == doc
    other = dict(doc)
    del other["run"]
    assert env.read_envelope(_write(tmp_path, other)) == other


@pytest.mark.parametrize("text", ['{"certificate": {', "", "not json", '{"a": 1} trailing', "[1, 2,]", "{'a': 1}",
                                  "NaN?"])
def test_envelope_bad_json(tmp_path, text):
    envelope_fails(_write(tmp_path, text), "not a JSON file (truncated or corrupted)")


def test_envelope_bad_bytes_and_huge_integer(tmp_path):
    path = tmp_path / "b.json"
    path.write_bytes(b'{"certificate": "\xff\xfe"}')
    envelope_fails(path, "not a JSON file")
    envelope_fails(_write(tmp_path, '{"certificate": ' + "9" * 5000 + "}"), "not a JSON file")
    msg = envelope_fails(_write(tmp_path, "x" * 10000), "not a JSON file")
    assert len(msg) < 250


def _nested(depth):
    """A value nested `depth` levels (a list of a list ... of 0): depth 1 is [0]."""
    v = 0
    for _ in range(depth):
        v = [v]
    return v


def test_envelope_depth_limit(tmp_path):
    # the document is level 1, the certificate object level 2, its key "deep" holds levels 3..
    ok = _certificate(deep=_nested(env.MAX_DEPTH - 2))
    assert env.depth_ok(ok) and env.read_envelope(_write(tmp_path, ok)) == ok
    bad = _certificate(deep=_nested(env.MAX_DEPTH - 1))
    assert not env.depth_ok(bad)
    envelope_fails(_write(tmp_path, bad), f"JSON nested deeper than the limit {env.MAX_DEPTH}")
    dicts = {"a": 0}
    for _ in range(env.MAX_DEPTH - 2):
        dicts = {"a": dicts}
    envelope_fails(_write(tmp_path, _certificate(deep=dicts)), "nested deeper")
    envelope_fails(_write(tmp_path, "[" * 200000 + "]" * 200000), "nested deeper")     # json recursion
    assert env.depth_ok(_nested(env.MAX_DEPTH)) and not env.depth_ok(_nested(env.MAX_DEPTH + 1))   # containers
    assert env.depth_ok([[], {}, [[0]]]) and env.depth_ok({})


def test_envelope_size_limit(tmp_path, monkeypatch):
    doc = _certificate()
    path = _write(tmp_path, doc)
    size = path.stat().st_size
    monkeypatch.setattr(env, "MAX_FILE_BYTES", size)
    assert env.read_envelope(path) == doc                                        # exactly at the limit
    monkeypatch.setattr(env, "MAX_FILE_BYTES", size - 1)
    msg = envelope_fails(path, f"file of {size} bytes exceeds the limit of {size - 1} bytes")
    assert msg.startswith("file of")


def test_envelope_file_growing_after_stat(tmp_path, monkeypatch):
    """The read is bounded too: a file that is larger than its stat said is refused."""
    doc = _certificate()
    path = _write(tmp_path, doc)
    size = path.stat().st_size
    monkeypatch.setattr(env, "MAX_FILE_BYTES", size - 1)

    class Small(type(path)):
        def stat(self, *args, **kwargs):
            real = super().stat(*args, **kwargs)
            return type("S", (), {"st_size": 1, "st_mode": real.st_mode})()
    monkeypatch.setattr(env, "Path", Small)
    envelope_fails(path, f"file exceeds the limit of {size - 1} bytes")


def test_envelope_unreadable(tmp_path):
    envelope_fails(tmp_path / "missing.json", "cannot read")
    envelope_fails(tmp_path, "cannot read")                                      # a directory


@pytest.mark.parametrize("doc", [[1, 2], "text", 5, None, {"certificate": [1]}, {"certificate": "x"}, {"other": {}},
                                 {"certificate": None}])
def test_envelope_not_a_certificate(tmp_path, doc):
    envelope_fails(_write(tmp_path, json.dumps(doc)), "not a certify certificate (no 'certificate' object)")


def test_envelope_schema_and_hash(tmp_path):
    doc = _certificate()
    doc["certificate"]["schema"] = "certify-certificate/2"
    doc["content_sha256"] = content_hash(doc["certificate"])
    envelope_fails(_write(tmp_path, doc), "unknown schema 'certify-certificate/2' (expected certify-certificate/1)")
    del doc["certificate"]["schema"]
    doc["content_sha256"] = content_hash(doc["certificate"])
    envelope_fails(_write(tmp_path, doc), "unknown schema 'None'")
    doc = _certificate()
    doc["certificate"]["N"] = 6                                                  # edited after hashing
    envelope_fails(_write(tmp_path, doc), "content_sha256 does not match the content")
    doc = _certificate()
    doc["content_sha256"] = doc["content_sha256"].upper()
    envelope_fails(_write(tmp_path, doc), "content_sha256 does not match")
    del doc["content_sha256"]
    envelope_fails(_write(tmp_path, doc), "content_sha256 does not match")
    doc = _certificate()
    assert doc["content_sha256"] == content_hash(json.loads(canonical_json(doc["certificate"])))
    text = json.dumps(doc, indent=3, sort_keys=False)                            # formatting is irrelevant
    assert env.read_envelope(_write(tmp_path, text)) == doc


def test_envelope_limits():
    assert env.MAX_DEPTH == 40 and env.MAX_FILE_BYTES == 256 << 20 and env.SCHEMA == "certify-certificate/1"


# ------------------------------------------------------------------------------------ decisions

CLAIMS_5 = {"1.a", "2.a", "3.a", "4.a", "symmetry", "real_weights", "block_spectra", "eigenvector_1", "convergence",
            "c1_spectrum", "geometric_multiplicity_half", "bounded_curvature_spectrum", "eta_multiplicity",
            "jordan_eta", "condition4_vs_spectrum", "eigenvector", "condition_5a", "jacobian", "regularity"}


def test_claim_names():
    assert D.condition_names(5) == ["1.a", "2.a", "3.a", "4.a"]
    assert D.condition_names(3) == ["1.b", "2.b", "3.b", "4.b"]
    assert D.condition_names(4) == D.condition_names(50) == D.condition_names(5)
    assert D.required_claims(5) == CLAIMS_5 and len(D.required_claims(5)) == 19
    assert D.required_claims(3) == (CLAIMS_5 - {"1.a", "2.a", "3.a", "4.a"}) | {"1.b", "2.b", "3.b", "4.b"}
    assert D.VERDICTS == (True, False, "not proven", "inconclusive")
    assert D.REPLAY_ORDER[:3] == ("table3", "symmetry", "real_weights") and D.REPLAY_ORDER[-4:] == D.REGULARITY
    assert (set(D.REPLAY_ORDER) - {"table3"}) | set(D.condition_names(5)) == D.required_claims(5)
    assert len(D.REPLAY_ORDER) == len(set(D.REPLAY_ORDER)) == 16
    assert D.REGULARITY == ("eigenvector", "condition_5a", "jacobian", "regularity")


def test_regularity_hypotheses_and_verdict():
    hyp5 = ["1.a", "2.a", "3.a", "real_weights", "geometric_multiplicity_half", "eigenvector", "condition_5a",
            "symmetry"]
    jac = ["real_weights", "geometric_multiplicity_half", "eigenvector", "jacobian"]
    assert D.regularity_hypotheses(5) == hyp5 and D.jacobian_hypotheses(5) == jac
    assert D.regularity_hypotheses(3) == ["1.b", "2.b", "3.b"] + hyp5[3:]
    every = hyp5 + ["jacobian"]
    good = {name: True for name in every}
    result, values, reason = D.regularity_verdict(good, 5)
    assert result is True and values == dict({name: True for name in every}, route="both")
    assert list(values) == every + ["route"] and "regular by Condition 5.a" in reason
    assert D.regularity_verdict(dict(good, **{"4.a": False, "convergence": False}), 5)[0] is True   # not hypotheses
    for name in every:
        for bad in (False, "inconclusive", "not proven", 1, "True", None):
            results = dict(good, **{name: bad}) if bad is not None else {n: v for n, v in good.items() if n != name}
            result, values, reason = D.regularity_verdict(results, 5)
            assert values[name] is False and all(values[n] for n in every if n != name)
            a_ok, b_ok = name not in hyp5, name not in jac
            expected_route = "both" if a_ok and b_ok else "condition_5a" if a_ok else "jacobian" if b_ok else "none"
            assert values["route"] == expected_route
            assert result == (True if expected_route != "none" else "not proven")
            if expected_route == "none":
                assert reason == f"Condition 5.a route: {D._why(name)}; direct route: {D._why(name)}"
    result, values, reason = D.regularity_verdict(dict(good, symmetry=False, jacobian=False), 5)
    assert result == "not proven" and reason == (f"Condition 5.a route: {D._WHY['symmetry']}; "
                                                 f"direct route: {D._WHY['jacobian']}")
    result, _, reason = D.regularity_verdict({"symmetry": False, "eigenvector": False}, 5)
    assert reason.startswith("Condition 5.a route: Condition 1.a of Table 3 does not hold; direct route: ")
    assert D.regularity_verdict(dict(good, jacobian=False), 3)[0] == "not proven"    # needs 1.b-3.b at N = 3
    assert D.regularity_verdict(dict(good, symmetry=False), 5)[1]["route"] == "jacobian"   # asymmetric rules
    result, values, reason = D.regularity_verdict(dict(good, real_weights=False), 5)    # complex weights: neither
    assert result == "not proven" and values["route"] == "none" and reason.count("not proven real") == 2


def test_regularity_skipped():
    assert D.regularity_skipped({}) == ""
    assert D.regularity_skipped({"convergence": True, "c1_spectrum": "inconclusive"}) == ""
    assert D.regularity_skipped({"c1_spectrum": False}) == \
        "skipped: c1_spectrum does not hold, so C1 is ruled out by the spectrum"
    assert D.regularity_skipped({"convergence": False, "c1_spectrum": False}) == \
        "skipped: convergence does not hold, so C1 is ruled out by the spectrum"
    assert D.regularity_skipped({"convergence": 0, "c1_spectrum": None}) == ""


@pytest.mark.parametrize("bits", list(itertools.product([True, False, "inconclusive"], repeat=4)))
def test_properties_exact(bits):
    names = ("convergence", "c1_spectrum", "regularity", "bounded_curvature_spectrum")
    results = dict(zip(names, bits))
    t = [b is True for b in bits]
    conv, c1 = t[0], t[0] and t[1] and t[2]
    curv = c1 and t[3]
    assert D.properties(results) == {"convergence": conv, "c1": c1, "bounded_curvature": curv, "certified": curv}
    assert D.certified_from(results) == (c1, curv)


def test_properties_only_true_counts():
    everything = {name: True for name in CLAIMS_5}
    assert D.properties(everything) == {"convergence": True, "c1": True, "bounded_curvature": True, "certified": True}
    assert D.properties({}) == {"convergence": False, "c1": False, "bounded_curvature": False, "certified": False}
    truthy = {name: 1 for name in CLAIMS_5}
    assert D.properties(truthy)["convergence"] is False and D.certified_from(truthy) == (False, False)
    assert D.properties(dict(everything, **{"4.a": False, "eta_multiplicity": False}))["certified"] is True


def test_gating_and_first_unproven():
    gate5 = ["1.a", "2.a", "3.a", "convergence", "c1_spectrum", "bounded_curvature_spectrum",
             "geometric_multiplicity_half", "eigenvector", "regularity"]
    assert D.gating_claims(5) == gate5
    assert D.gating_claims(3) == ["1.b", "2.b", "3.b"] + gate5[3:]
    good = {name: True for name in gate5}
    assert D.first_unproven(good, 5) is None
    for k, name in enumerate(gate5):
        for bad in (False, "inconclusive", 1, None):
            results = dict(good, **{name: bad}) if bad is not None else {n: v for n, v in good.items() if n != name}
            assert D.first_unproven(results, 5) == name
        assert D.first_unproven({n: v for n, v in good.items() if gate5.index(n) < k}, 5) == name
    assert D.first_unproven(dict(good, regularity=False, eigenvector=False), 5) == "eigenvector"
    assert D.first_unproven(good, 3) == "1.b"


def test_tri():
    assert D.tri(False, False) is True
    assert D.tri(False, True) == "inconclusive"
    assert D.tri(True, False) is False and D.tri(True, True) is False


def test_convergence_verdict():
    v = D.convergence_verdict
    assert v(True, [True, True], True, True) is True
    assert v(True, [], True, True) is True
    assert v(False, [True], True, True) is False
    assert v(True, [True, False], True, True) is False
    assert v(True, [True], False, True) is False
    assert v(True, [True, None], True, True) == "inconclusive"
    assert v(True, [True], True, False) == "inconclusive"
    assert v(True, [None, False], True, True) is False                          # disproven beats undecided
    assert v(False, [None], True, False) is False


def test_c1_spectrum_verdict():
    v = D.c1_spectrum_verdict
    assert v([], [], [True, True], True, True) is True
    assert v(["multiplicity"], [], [True], True, True) is False
    assert v([], [], [True, False], True, True) is False
    assert v([], [], [True], True, False) is False
    assert v([], ["real positive"], [True], True, True) == "inconclusive"
    assert v([], [], [None], True, True) == "inconclusive"
    assert v([], [], [True], False, True) == "inconclusive"
    assert v([], [], [True], True, "inconclusive") == "inconclusive"
    assert v(["x"], ["y"], [None], False, "inconclusive") is False


def test_required_eta_indices():
    assert D.required_eta_indices(3) == {0}
    assert D.required_eta_indices(4) == {0, 2}
    assert D.required_eta_indices(5) == {0, 2, 3}
    assert D.required_eta_indices(6) == {0, 2, 4}
    assert D.required_eta_indices(50) == {0, 2, 48}


def test_bounded_curvature_verdict():
    v = D.bounded_curvature_verdict
    ok = dict(c1_spectrum=True, lambda_half=True, lambda_found=True, eta_indices=[0, 2, 3], eta_multiplicity=3,
              below_quarter=[True, True])
    assert v(5, **ok) is True
    assert v(5, **dict(ok, c1_spectrum=False)) is False
    assert v(5, **dict(ok, c1_spectrum="inconclusive")) == "inconclusive"
    assert v(5, **dict(ok, lambda_half=False)) is False                          # a lambda other than 1/2
    assert v(5, **dict(ok, lambda_half=False, lambda_found=False)) == "inconclusive"
    assert v(5, **dict(ok, eta_indices=[0, 2])) is False
    assert v(5, **dict(ok, eta_indices=[0, 1, 2, 3])) is True
    assert v(5, **dict(ok, eta_multiplicity=2)) is False
    assert v(3, **dict(ok, eta_indices=[0], eta_multiplicity=1)) is True        # N = 3: {0}, no count rule
    assert v(4, **dict(ok, eta_indices=[0, 2], eta_multiplicity=2)) is False     # N >= 4 needs 3
    assert v(5, **dict(ok, below_quarter=[True, False])) is False
    assert v(5, **dict(ok, below_quarter=[True, None])) == "inconclusive"
    assert v(5, **dict(ok, below_quarter=[None, False])) is False
    assert v(5, **dict(ok, c1_spectrum="inconclusive", below_quarter=[False])) is False


@pytest.mark.parametrize("M_value,M_field", [(1, 12), (5, 5), (5, 20), (4, 12), (12, 12)])
def test_decode_element_embeds_q_zeta_m_into_the_field(M_value, M_field):
    """replay.decode_element: sum_k c_k zeta_m^k recorded in Q(zeta_m) is the element
    sum_k c_k zeta_M^(k M/m) of the certificate's field Q(zeta_M), exactly (checked against field products)."""
    from certify.check.replay import decode_element
    from certify.model.field import CyclotomicField
    F = CyclotomicField(M_field)
    coeffs = [Fraction(k * k - 3, 2 * k + 7) for k in range(max(M_value - 1, 1))]
    obj = coeffs[0] if M_value == 1 else {"M": M_value, "coeffs": [str(c) for c in coeffs]}
    expected = sum((F(c) * F.zeta(M_field // M_value * k) for k, c in enumerate(coeffs)), F.zero)
    assert decode_element(str(obj) if M_value == 1 else obj, F) == expected
    with pytest.raises(CheckFailure):
        decode_element({"M": 7, "coeffs": ["1", "2"]}, F)                    # 7 does not divide M


def test_replay_fourier_sums_are_the_definition():
    """Replay.fourier (the checker's A_nu, B_nu, C_nu of (3.2)) against sums of field products."""
    from certify.check.replay import Replay
    from certify.model.scheme import load_scheme
    w = load_scheme("li-ma-bao").weights(6)
    r, F = Replay({}, w), w.field
    for family in ("alpha", "beta", "gamma"):
        for nu in range(6):
            direct = sum((x * F.zeta(F.M // 6 * j * nu) for j, x in enumerate(w.values[family])), F.zero)
            assert r.fourier(family, nu) == direct
