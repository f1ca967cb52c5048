"""Scheme files: the published weights, exactly, and one-line errors for malformed files."""

from fractions import Fraction

import pytest

from certify.scheme import SchemeError, load_scheme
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
