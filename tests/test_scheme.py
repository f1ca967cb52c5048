"""Scheme files: the published weights, exactly, and one-line errors for malformed files."""

from fractions import Fraction

import pytest

from certify.model.scheme import SchemeError, load_scheme
from helpers import PAPER_SCHEMES, write_variant


def test_all_schemes_load():
    for name in PAPER_SCHEMES + ("regular",):
        s = load_scheme(name)
        assert s.name == name and s.reference


@pytest.mark.parametrize("N", [5, 6, 11, 50])
def test_novara_romani_weights_are_the_papers(N):
    w = load_scheme("novara-romani").weights(N)
    beta = [b.to_fraction() for b in w.values["beta"]]
    assert beta[0] == beta[1] == Fraction(81, 256)
    assert beta[2] == beta[N - 1] == Fraction(N - 38, 512 * (N - 2))
    assert all(b == Fraction(-9, 128 * (N - 2)) for b in beta[3:N - 1])
    gamma = [g.to_fraction() for g in w.values["gamma"]]
    assert gamma[0] == Fraction(81, 256) and gamma[1] == gamma[N - 1] == Fraction(-9, 256)
    assert all(g == 0 for g in gamma[2:N - 1])
    assert w.alpha(1).to_fraction() == Fraction(1, 2) + Fraction(1, 4 * N)


def test_li_ma_bao_n3_is_marked_reconstructed():
    w = load_scheme("li-ma-bao").weights(3)
    assert w.reconstructed == ("beta",)
    F = w.field
    assert w.beta(1) == F(Fraction(75, 256)) + F.sqrt_rational(3) / 64
    assert load_scheme("li-ma-bao").weights(5).reconstructed == ()


def test_li_ma_bao_general_uses_sines():
    w = load_scheme("li-ma-bao").weights(7)
    assert w.field.M % 28 == 0
    F = w.field
    c, s = F.cos_turns(Fraction(1, 7)), F.sin_turns(Fraction(1, 7))
    assert w.beta(1) == F(Fraction(63, 256)) + F(Fraction(3, 224)) * (2 + c + s)


def test_regular_scheme_only_at_four():
    s = load_scheme("regular")
    assert s.defines(4) and not s.defines(5) and not s.defines(3)


BAD = [
    ([(r'^alpha = \["7/12", "-1/24", "-1/24"\]', 'alpha = ["7/12", "-1/24"]')], "alpha has 2 weights, valence 3 needs 3"),
    ([(r'"1" = "81/256", "2" = "81/256"', '"1" = "81/256", "2" = "81/256 + foo"')], "unknown name 'foo'"),
    ([(r'"1" = "81/256", "2" = "81/256"', '"1" = "__import__(\'os\').system(\'true\')", "2" = "81/256"')], "beta"),
    ([(r'^beta = \{ default = "-9/\(128\*\(N-2\)\)"', 'beta = { default = "-9/(128*(N-7))"')], "beta_7 (j=4) at N=7: division by zero"),
    ([(r'^min_N = 5', 'min_N = 5\ndelta = ["1"]')], "unknown key 'delta'"),
    ([(r'"N" = "\(N-38\)', '"N+1" = "(N-38)')], "outside 1.."),
    ([(r'"1" = "81/256", "2" = "81/256"', '"1" = "81/256", "N-N+1" = "81/256"')], "given twice"),
]


@pytest.mark.parametrize("edits, message", BAD)
def test_malformed_scheme_errors(tmp_path, edits, message):
    path = write_variant(tmp_path, "novara-romani", edits)
    with pytest.raises(SchemeError) as info:
        s = load_scheme(path)
        for N in (3, 5, 6, 7, 8):
            s.weights(N)
    text = str(info.value)
    assert "\n" not in text and str(path) in text and message in text


def test_not_toml_and_missing_file(tmp_path):
    p = tmp_path / "x.toml"
    p.write_text("name = [unclosed")
    with pytest.raises(SchemeError, match="not a valid TOML"):
        load_scheme(p)
    with pytest.raises(SchemeError, match="cannot read"):
        load_scheme(tmp_path / "missing.toml")
    with pytest.raises(SchemeError, match="cannot read"):
        load_scheme("no-such-scheme")


def test_hash_is_of_canonical_form(tmp_path):
    s = load_scheme("novara-romani")
    path = write_variant(tmp_path, "novara-romani", [(r"^# Novara", "#   a comment\n# Novara")], name="novara-romani")
    assert load_scheme(path).sha256() == s.sha256()
    path = write_variant(tmp_path, "novara-romani", [(r'"79/256"', '"79/257"')], name="novara-romani")
    assert load_scheme(path).sha256() != s.sha256()


# -- types, limits and complex weights -----------------------------------------------------------------

import tomllib

from certify.model.scheme import MAX_VALENCE, SCHEMES_DIR, scheme_from_data, scheme_from_text


def definition():
    return tomllib.loads((SCHEMES_DIR / "novara-romani.toml").read_text())


def edited(edit):
    data = definition()
    edit(data)
    return data


@pytest.mark.parametrize("edit, message", [
    (lambda d: d.update(format=True), "'format = 1' is required"),
    (lambda d: d.update(complex_weights=1), "complex_weights must be true or false"),
    (lambda d: d["valence"].update({3: d["valence"].pop("3")}), "a valence must be an integer in 3..1000"),
    (lambda d: d["valence"].update({"٣": d["valence"].pop("3")}), "a valence must be an integer in 3..1000"),
    (lambda d: d["valence"].update({"1001": d["valence"].pop("3")}), "[valence.1001]: a valence must be an integer"),
    (lambda d: d["valence"]["general"].update(min_N=True), "min_N must be an integer in 3..1000 (MAX_VALENCE), not True"),
    (lambda d: d["valence"]["general"].update(min_N=2 ** 200), "not an integer of 201 bits"),
    (lambda d: d["valence"]["3"].update(reconstructed="beta"), "reconstructed must be a list of family names"),
    (lambda d: d["valence"]["3"].update(reconstructed=["delta"]), 'reconstructed names an unknown family "delta"'),
    (lambda d: d["valence"]["3"].update(notes=[[["x"]]]), "notes must be a string"),
    (lambda d: d["valence"]["3"]["beta"].__setitem__(0, [[1]]), "beta_1 (j=1): expected an expression string, found list"),
    (lambda d: d["valence"]["general"]["beta"].update({str(k): "0" for k in range(4, 1005)}),
     "beta has 1006 entries, more than a default and 1000 (MAX_VALENCE) overrides"),
    (lambda d: d["valence"]["general"]["beta"].update({"a\nb": "0"}), 'beta["a\\nb"]: bad index expression'),
])
def test_definition_types_and_limits(edit, message):
    with pytest.raises(SchemeError) as info:
        scheme_from_data(edited(edit), "<def>")
    assert "\n" not in str(info.value) and message in str(info.value)


def test_valences_beyond_max_valence_are_refused():
    s = load_scheme("novara-romani")
    for N in (MAX_VALENCE + 1, 10 ** 9, "5", 5.0, True):
        with pytest.raises(SchemeError, match=r"valences are integers up to 1000 \(MAX_VALENCE\)"):
            s.weights(N)
    assert s.defines(MAX_VALENCE)


def test_index_messages_show_the_text_written(tmp_path):
    for index, shown in (("1.5", 'the index "1.5" is 3/2, not an integer'), ("N/2", 'the index "N/2" is 5/2, not an integer'),
                         ("N+1", 'the index "N+1" is 6, outside 1..5'), ("2-N", 'the index "2-N" is -3, outside 1..5')):
        path = write_variant(tmp_path, "novara-romani", [(r'"N" = "\(N-38\)', f'"{index}" = "(N-38)')])
        with pytest.raises(SchemeError) as info:
            load_scheme(path).weights(5)
        assert f"[valence.general] beta[{index}] at N=5: {shown}" in str(info.value)


def test_complex_weights_key():
    text = (SCHEMES_DIR / "novara-romani.toml").read_text()
    complex_text = text.replace('"3" = "(N-38)/(512*(N-2))"', '"3" = "(N-38)/(512*(N-2)) + sqrt(-1)/1024"')
    with pytest.raises(SchemeError, match=r"weight beta_5 \(j=3\) at N=6 is not real"):
        scheme_from_text(complex_text).weights(6)
    allowed = scheme_from_text(complex_text.replace("format = 1", "format = 1\ncomplex_weights = true"))
    w = allowed.weights(6)
    F = w.field
    assert w.beta(3) == F(Fraction(-32, 2048)) + F.root_of_unity(Fraction(1, 4)) / 1024
    assert w.beta(4).to_fraction() == Fraction(-9, 512)
    assert allowed.sha256() != scheme_from_text(complex_text).sha256()   # the declaration is part of the definition
    declared_real = scheme_from_text(text.replace("format = 1", "format = 1\ncomplex_weights = false"))
    assert declared_real.weights(6).beta(3) == load_scheme("novara-romani").weights(6).beta(3)


def test_real_weights_not_real_by_construction_are_decided_exactly():
    text = (SCHEMES_DIR / "novara-romani.toml").read_text()
    text = text.replace('"3" = "(N-38)/(512*(N-2))"', '"3" = "(N-38)/(512*(N-2)) + sqrt(-2)*sqrt(-8) + 4"')
    assert scheme_from_text(text).weights(7).beta(3).to_fraction() == Fraction(-31, 2560)
