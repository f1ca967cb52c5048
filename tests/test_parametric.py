"""One-parameter scheme files (certify/model/parametric.py): the syntactic degree in t, the translation to
S + t Delta, and the showcase file, which certifies exactly the t of the same family written with
[family.delta]; files outside the affine class are refused with one line."""

import copy
import json
import re
from fractions import Fraction as Fr
from pathlib import Path

import pytest

from certify.api import certify_valence
from certify.family import analyse_affine, delta_scheme
from certify.family_cli import UsageError, family_data, family_file
from certify.model.expr import ExpressionError, evaluate, parse
from certify.model.field import field
from certify.model.scheme import load_scheme, scheme_from_data
from certify.model.parametric import ParameterError, degree, parametric_box, parametric_family, substitute
from helpers import edited_copy, family_refusal

ROOT = Path(__file__).resolve().parent.parent
FILE = ROOT / "schemes" / "families" / "novara-romani-t.toml"
NR = load_scheme("novara-romani")


@pytest.mark.parametrize("text, d", [
    ("1", 0), ("N*j", 0), ("cos(2*pi*j/N)", 0), ("t", 1), ("-t", 1), ("2*t + 1", 1), ("t*cos(pi/N) - 3", 1),
    ("t/N", 1), ("(1 + t)/4 - t", 1), ("sqrt(2)*t", 1), ("t^1", 2), ("t*t", 2), ("t*(t - 1)", 2), ("1/t", 2),
    ("N/(1 + t)", 2), ("cos(pi*t)", 2), ("sqrt(t)", 2), ("2^t", 2), ("(t + 1)*(t - 1)", 2), ("t - t", 1),
    ("N^2", 0), ("t*2^3", 1), ("t*N^(-1)", 1),
])
def test_degree(text, d):
    assert degree(parse(text)) == d


def test_substitute_replaces_t_only():
    assert substitute("t*sqrt(2) + t", Fr(-1, 3)) == "(-1/3)*sqrt(2) + (-1/3)"
    assert substitute("sqrt(t)", 1) == "sqrt((1/1))"


@pytest.mark.parametrize("text", ["2*t - 1/3", "t*cos(2*pi*j/N) + 1", "(1 - t)/5"])
def test_affine_expressions_are_s_plus_t_delta(text):
    """e(t) = e(0) + t (e(1) - e(0)) at t = -7/3 and 5/8, exactly (N = 7, j = 3)."""
    F, env = field(7), {"N": 7, "j": 3}
    for t in (Fr(-7, 3), Fr(5, 8)):
        e0, e1 = (evaluate(parse(substitute(text, v)), env, F) for v in (0, 1))
        assert evaluate(parse(substitute(text, t)), env, F) == e0 + (e1 - e0) * t


def test_t_is_not_defined_in_an_ordinary_scheme():
    with pytest.raises(ExpressionError, match="variable t is not defined here"):
        evaluate(parse("t + 1"), {"N": 5, "j": 1}, field(5))


def test_the_showcase_file_is_the_delta_family():
    """The file's S is Novara-Romani's weights, its Delta has those of mode 2 - mode 3: the same certified t as
    [family.delta] (N = 7, 9)."""
    scheme, kind, (name, delta, source), box, resolution = family_file(str(FILE), family_data(str(FILE)))
    assert kind == "affine" and name == "novara-romani-t" and scheme.name == "novara-romani-t-at-t0"
    assert box == (Fr(-1, 16), Fr(1, 32)) and set(delta) == {"gamma"} and source == family_data(str(FILE))
    modes23 = {"gamma": {"default": "cos(2*pi*2*(j-1)/N) - cos(2*pi*3*(j-1)/N)"}}
    for N in (7, 9):
        assert scheme.weights(N).values == NR.weights(N).values
        assert delta_scheme(scheme, delta, 1).weights(N).values == delta_scheme(NR, modes23, 1).weights(N).values
        a, b = analyse_affine(scheme, delta, box, N, name=name), analyse_affine(NR, modes23, box, N, name="x")
        assert a.certified == b.certified and a.ends["lower"][0] == a.ends["upper"][0] == "a4"   # exact ends


def test_the_file_at_a_point_is_the_family_at_that_point():
    """Replacing t by 1/100 in the file gives the scheme S + (1/100) Delta (N = 9), which certifies."""
    data = family_data(str(FILE))
    base, delta, _, _ = parametric_family(data)
    point = {k: v for k, v in data.items() if k != "parameters"}
    point = json.loads(substitute(json.dumps(point), Fr(1, 100)))
    at = scheme_from_data({**point, "name": "p"}, "p").weights(9)
    assert at.values == delta_scheme(scheme_from_data({**base, "name": "b"}, "b"), delta, Fr(1, 100)).weights(9).values
    assert certify_valence(scheme_from_data({**point, "name": "p"}, "p"), 9).certified


def _variant(tmp_path, old, new):
    return edited_copy(FILE, tmp_path, old, new)


@pytest.mark.parametrize("old, new, message", [
    ('"-9/256 + t*(cos(2*pi*2/N) - cos(2*pi*3/N))"', '"-9/256 + t*t"', "gamma[2]: '-9/256 + t*t' is not affine in t"),
    ('"-9/256 + t*(cos(2*pi*2/N) - cos(2*pi*3/N))"', '"cos(pi*t)"', "is not affine in t"),
    ('"1" = "1/2 + 1/(4*N)"', '"1" = "1/2 + 1/(4*N) + t"', "alpha uses t"),
    ('t = ["-1/16", "1/32"]', 't = ["-1/16", "1/32"]\ns = ["0", "1"]', "or t and u (and optionally depth)"),
    ('t = ["-1/16", "1/32"]', 't = "0..1"', "two rationals as strings"),
    ('name = "novara-romani-t"', 'name = "Bad"', "safe name"),
    ('[parameters]', '[family]\nbase = "x"\n[parameters]', "not both"),
    ('"-9/256 + t*(cos(2*pi*2/N) - cos(2*pi*3/N))"', '"-9/256 + t*("', "gamma[2]: expected"),
])
def test_files_outside_the_class_are_refused(tmp_path, old, new, message):
    path = _variant(tmp_path, old, new)
    with pytest.raises(UsageError, match=re.escape(message)):
        family_file(str(path), family_data(str(path)))


def test_explicit_valences_and_files_without_t(tmp_path):
    path = _variant(tmp_path, "[valence.general]", '[valence.3]\nalpha = ["7/12", "-1/24", "-1/24"]\nbeta = ["79/256", "79/256", "-19/256"]\ngamma = ["85/256 + t", "-1/32", "-1/32"]\n\n[valence.general]')
    with pytest.raises(UsageError, match=r"\[valence.3\] uses t"):
        family_file(str(path), family_data(str(path)))
    noted = _variant(tmp_path, "[valence.general]", '[valence.3]\nnotes = "t is not used here"\nalpha = ["7/12", "-1/24", "-1/24"]\nbeta = ["79/256", "79/256", "-19/256"]\ngamma = ["85/256", "-1/32", "-1/32"]\n\n[valence.general]')
    assert family_file(str(noted), family_data(str(noted)))[1] == "affine"      # a note may say t
    text = FILE.read_text().replace("t*(cos(2*pi*2*(j-1)/N) - cos(2*pi*3*(j-1)/N))", "0")
    for old in (' + t*(cos(2*pi*2/N) - cos(2*pi*3/N))', ' + (cos(2*pi*2*(N-1)/N) - cos(2*pi*3*(N-1)/N))*t'):
        assert old in text
        text = text.replace(old, '')
    (tmp_path / "g.toml").write_text(text)
    with pytest.raises(UsageError, match="no weight of the general rule uses t"):
        family_file(str(tmp_path / "g.toml"), family_data(str(tmp_path / "g.toml")))


def test_the_command_line(tmp_path, capsys):
    from certify.cli import main
    assert main(["--scheme", str(FILE), "--N", "9", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "N=9 novara-romani-t: certified for t in [-11/1920, 0.0120955086819]" in out
    assert (tmp_path / "families" / "novara-romani-t" / "N009.json").exists()


def test_certify_family_takes_a_family_file(tmp_path, capsys):
    """certify family --scheme FILE: the file gives the family and the box (--json per valence); --mode or --t
    with a file, or neither with a scheme, is a one-line error, exit 2."""
    from certify.family_cli import family_main
    assert family_main(["--scheme", str(FILE), "--N", "5,9", "--json"]) == 0
    rows = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert [(r["N"], r["family"], r["certified"]["lo"]) for r in rows] == [(5, "affine", "-1/16"), (9, "affine", "-11/1920")]
    assert family_main(["--scheme", str(FILE), "--N", "9", "--mode", "2"]) == 2
    assert "a family file gives the family and the box" in capsys.readouterr().err
    assert family_main(["--scheme", "novara-romani", "--N", "9"]) == 2
    assert "--mode and --t are required with a scheme" in capsys.readouterr().err


def _source_content():
    """The family certificate of the showcase file at N = 7 (its family record holds the file as ``source``)."""
    from certify.family import family_certificate
    scheme, _, (name, delta, source), box, _ = family_file(str(FILE), family_data(str(FILE)))
    return json.loads(json.dumps(family_certificate(analyse_affine(scheme, delta, box, 7, name=name, source=source))))


def test_the_checker_translates_the_source_again():
    from certify.check import replay_family as RF
    content = _source_content()
    assert content["family"]["source"]["parameters"] == {"t": ["-1/16", "1/32"]}
    got = RF.verify_family_content(content)
    assert got.from_source and "translated from its [parameters] file" in got.line()


def _gamma(c):
    return c["family"]["source"]["valence"]["general"]["gamma"]


@pytest.mark.parametrize("edit, message", [
    (lambda c: c["family"]["source"].__setitem__("name", "other"), "family: the source file's name is not the family's"),
    (lambda c: _gamma(c).__setitem__("default", "2*t*(cos(2*pi*2*(j-1)/N) - cos(2*pi*3*(j-1)/N))"),
     "family: Delta is not the translation of the source file"),
    (lambda c: c["family"]["source"]["parameters"].__setitem__("t", ["-1/16", "1/64"]),
     "family: the box is not the source file's"),
    (lambda c: _gamma(c).__setitem__("1", "81/256 + 1/1024"), "family: the base scheme is not the source file at t = 0"),
    (lambda c: _gamma(c).__setitem__("default", "t*t"), "family: source: gamma[default]: 't*t' is not affine in t"),
    (lambda c: c["family"].__setitem__("source", []), "family: source: expected an object, found list"),
    (lambda c: c["family"]["source"].pop("parameters"), "family: source: missing 'parameters'"),
    (lambda c: c["family"]["source"]["parameters"].__setitem__("t", ["-1/16", 2]),
     "family: source: [parameters] t must be two rationals as strings, [\"a\", \"b\"]"),
])
def test_a_forged_source_is_refused(edit, message):
    """The source file, edited (its name, Delta, box, S, affinity, shape), no longer translates to what the
    certificate records: refused by the whole message."""
    content = _source_content()
    edit(content)
    assert family_refusal(content) == message



def test_degree_of_an_unknown_node():
    with pytest.raises(ParameterError) as info:
        degree(("xyz", 1))
    assert str(info.value) == "unknown syntax node 'xyz'"


def _data(**changes):
    data = family_data(str(FILE))
    for key, value in changes.items():
        data[key] = value
    return data


def _gamma_table(data):
    return data["valence"]["general"]["gamma"]


def test_parametric_family_messages_in_full():
    """Every refusal of parametric_family, by its whole message (run 9d), and the optional resolution."""
    cases = [
        (_data(parameters={"t": ["0", "1"], "u": ["0", "1"]}),
         '[parameters] declares t = ["a", "b"] (and optionally resolution), or t and u (and optionally depth)'),
        (_data(parameters=[]), '[parameters] declares t = ["a", "b"] (and optionally resolution), or t and u (and optionally depth)'),
        (_data(valence=[]), "a [parameters] file needs a [valence.general] rule that uses t"),
        (_data(valence={"3": {}}), "a [parameters] file needs a [valence.general] rule that uses t"),
    ]
    data = _data()
    data["valence"]["general"]["alpha"]["default"] = "cos(2*pi*(j-1)/N)/(4*N) + t"
    cases.append((data, "alpha uses t: moving alpha changes A_nu, which Conditions 2-3 fix"))
    data = _data()
    _gamma_table(data).pop("default")
    _gamma_table(data)["3"] = "t"
    cases.append((data, "gamma: a general rule that uses t needs a default expression"))
    data = _data()
    data["valence"]["general"]["gamma"] = {"default": "0", "N-" + "0" * 30: "t*t" + " + 0" * 30}
    cases.append((data, f"gamma[N-{'0' * 18}]: {('t*t' + ' + 0' * 30)[:60]!r} is not affine in t"))
    data = _data()
    data["valence"]["general"]["gamma"] = {"default": "0", "N-" + "0" * 30: "t*("}
    cases.append((data, f"gamma[N-{'0' * 18}]: expected a number, name or '(', found end of text in 't*('"))
    data = _data()
    data["valence"]["general"]["gamma"] = {"default": "0"}
    data["valence"]["general"]["beta"] = {"default": "0"}
    cases.append((data, "no weight of the general rule uses t"))
    for data, message in cases:
        with pytest.raises(ParameterError) as info:
            parametric_family(data)
        assert str(info.value) == message
    assert parametric_family(_data(parameters={"t": ["0", "1"], "resolution": "1/1024"}))[3] == "1/1024"
    assert parametric_family(_data())[3] is None


def test_a_source_box_that_is_not_rational_and_the_ok_line():
    from certify.check import replay_family as RF
    content = _source_content()
    assert RF.verify_family_content(content).line().startswith(
        "OK family novara-romani-t (novara-romani-t-at-t0 + t Delta, Delta sha256 505ac68f40f0c0fd, translated "
        "from its [parameters] file) N=7: fails [-1/16, ")
    content["family"]["source"]["parameters"]["t"] = ["a", "1/32"]
    assert family_refusal(content) == "family: source box t: 'a' is not a rational 'p' or 'p/q'"


@pytest.mark.parametrize("family", ["alpha", "beta", "gamma"])
def test_t_in_any_weight_of_an_explicit_valence_is_refused(family):
    """[valence.3] may not use t in alpha, beta or gamma (run 9e: each family is searched)."""
    data = _data()
    data["valence"]["3"] = {"alpha": ["7/12", "-1/24", "-1/24"], "beta": ["79/256", "79/256", "-19/256"],
                            "gamma": ["85/256", "-1/32", "-1/32"]}
    data["valence"]["3"][family][1] += " + t"
    with pytest.raises(ParameterError) as info:
        parametric_family(data)
    assert str(info.value) == "[valence.3] uses t: only the general rule may"


def test_a_malformed_explicit_valence_is_left_to_the_scheme_reader():
    """A [valence.3] that is not a table does not use t: the translation goes on (the scheme reader refuses it
    later with its own message), it does not fail on it."""
    data = _data()
    data["valence"]["3"] = 5
    base, delta, _, _ = parametric_family(data)
    assert base["valence"]["3"] == 5 and set(delta) == {"gamma"}



def test_resolution_on_the_command_line_overrides_the_file(tmp_path, capsys):
    from certify.family_cli import family_main
    assert family_main(["--scheme", str(FILE), "--N", "9", "--out", str(tmp_path), "--resolution", "1/1024"]) == 0
    doc = json.loads((tmp_path / "families" / "novara-romani-t" / "N009.json").read_text())
    assert doc["certificate"]["family"]["resolution"] == "1/1024"
    assert family_main(["--scheme", str(FILE), "--N", "9", "--out", str(tmp_path / "b")]) == 0
    doc = json.loads((tmp_path / "b" / "families" / "novara-romani-t" / "N009.json").read_text())
    assert doc["certificate"]["family"]["resolution"] == "1/1048576"


# ---------------------------------------------------------------- two parameters: t and u (parametric_box)

TU = ROOT / "schemes" / "families" / "novara-romani-tu.toml"
TU_BOX = ROOT / "schemes" / "families" / "novara-romani-modes2-3-box.toml"


@pytest.mark.parametrize("text, d", [
    ("t + u", 1), ("u", 1), ("t*u", 2), ("u*u", 2), ("2*u - t/3 + 1", 1), ("cos(pi*u)", 2), ("u/(1 + t)", 2),
    ("(t + u)*N", 1), ("(t + u)*(t - u)", 2), ("N*j", 0), ("-u", 1), ("u + 1", 1), ("-(u*u)", 2), ("u*u + 1", 2),
    ("u*u/2", 2), ("1/(1 + u)", 2), ("u^2", 2), ("2^u", 2),
])
def test_degree_in_t_and_u(text, d):
    """The total degree in t and u; in t alone, u is a constant (degree 0)."""
    assert degree(parse(text), ("t", "u")) == d
    assert degree(parse("u*u"), ("t",)) == 0 and degree(parse("t*u"), ("t",)) == 1


@pytest.mark.parametrize("text", ["2*t - u/3", "t*cos(2*pi*j/N) + u*cos(2*pi*3*j/N) + 1", "(1 - t + u)/5"])
def test_jointly_affine_expressions_are_s_plus_t_delta_t_plus_u_delta_u(text):
    """e(t, u) = e(0, 0) + t (e(1, 0) - e(0, 0)) + u (e(0, 1) - e(0, 0)) at two points, exactly (N = 7, j = 3)."""
    F, env = field(7), {"N": 7, "j": 3}

    def at(t, u):
        return evaluate(parse(substitute(substitute(text, t), u, "u")), env, F)
    e00, e10, e01 = at(0, 0), at(1, 0), at(0, 1)
    for t, u in ((Fr(-7, 3), Fr(5, 8)), (Fr(1, 64), Fr(-3, 2))):
        assert at(t, u) == e00 + (e10 - e00) * t + (e01 - e00) * u


def test_the_two_parameter_file_is_the_box_family():
    """The tu file's S is Novara-Romani, Delta_t and Delta_u have the weights of modes 2 and 3, and its
    partition of the box (N = 9, depth 6) is that of the family file with [family.delta.t] and .u, leaf by
    leaf."""
    from certify.family_box import analyse_box
    from certify.model.family import deltas_definition
    scheme, kind, (name, deltas, depth, source), box, _ = family_file(str(TU), family_data(str(TU)))
    assert kind == "affine-box" and name == "novara-romani-tu" and depth == 6 and source == family_data(str(TU))
    other, _, (_, deltas2, _, none), box2, _ = family_file(str(TU_BOX), family_data(str(TU_BOX)))
    assert none is None and box == box2 == {"t": (Fr(-1, 4), Fr(1, 32)), "u": (Fr(-1, 16), Fr(1, 16))}
    for N in (7, 9):
        assert scheme.weights(N).values == NR.weights(N).values
        for p in ("t", "u"):
            point = {q: int(q == p) for q in ("t", "u")}
            mine = scheme_from_data(deltas_definition(scheme.data, deltas, point), "a").weights(N)
            assert mine.values == scheme_from_data(deltas_definition(NR.data, deltas2, point), "b").weights(N).values
    a = analyse_box(scheme, deltas, box, 9, name=name, depth=6, source=source)
    b = analyse_box(other, deltas2, box2, 9, name="b", depth=6)
    assert a.tree == b.tree and a.leaves == b.leaves and a.fails == b.fails


def _tu_content(depth=3):
    from certify.family_box import analyse_box, box_certificate
    scheme, _, (name, deltas, _, source), box, _ = family_file(str(TU), family_data(str(TU)))
    source = {**source, "parameters": {**source["parameters"], "depth": depth}}
    return json.loads(json.dumps(box_certificate(analyse_box(scheme, deltas, box, 7, name=name, depth=depth,
                                                             source=source))))


def _tu_gamma(c):
    return c["family"]["source"]["valence"]["general"]["gamma"]


def test_the_checker_translates_a_two_parameter_source_again():
    from certify.check import replay_family as RF
    got = RF.verify_family_content(_tu_content())
    assert got.from_source and got.line().startswith(
        f"OK family novara-romani-tu (novara-romani-tu-at-t0 + t Delta_t + u Delta_u, Delta sha256 "
        f"{got.delta_sha256[:16]}, translated from its [parameters] file) N=7: ")


@pytest.mark.parametrize("edit, message", [
    (lambda c: _tu_gamma(c).__setitem__("default", "t*cos(2*pi*2*(j-1)/N) + 2*u*cos(2*pi*3*(j-1)/N)"),
     "family: Delta is not the translation of the source file"),
    (lambda c: c["family"]["source"]["parameters"].__setitem__("u", ["-1/16", "1/32"]),
     "family: the box is not the source file's"),
    (lambda c: c["family"]["source"]["parameters"].__setitem__("t", ["-1/4", "1/16"]),
     "family: the box is not the source file's"),
    (lambda c: c["family"]["source"]["parameters"].__setitem__("depth", 4), "family: the depth is not the source file's"),
    (lambda c: c["family"]["source"]["parameters"].__setitem__("depth", 3.0), "family: the depth is not the source file's"),
    (lambda c: c["family"].__setitem__("depth", 1) or c["family"]["source"]["parameters"].__setitem__("depth", True),
     "family: the depth is not the source file's"),
    (lambda c: c["family"]["source"]["valence"]["general"]["beta"].__setitem__("1", "81/256 + 1/1024"),
     "family: the base scheme is not the source file at t = 0"),
    (lambda c: _tu_gamma(c).__setitem__("default", "t*u"), "family: source: gamma[default]: 't*u' is not affine in t and u"),
    (lambda c: c["family"]["source"]["parameters"].pop("u"),
     'family: source: [parameters] declares t = ["a", "b"] (and optionally resolution), or t and u (and optionally depth)'),
    (lambda c: c["family"]["source"]["parameters"].__setitem__("u", ["0", 1]),
     'family: source: [parameters] u must be two rationals as strings, ["a", "b"]'),
    (lambda c: c["family"]["source"]["parameters"].__setitem__("u", ["x", "1"]),
     "family: source box u: 'x' is not a rational 'p' or 'p/q'"),
])
def test_a_forged_two_parameter_source_is_refused(edit, message):
    content = _tu_content()
    edit(content)
    assert family_refusal(content) == message


def test_parametric_box_messages_in_full():
    """Refusals of a two-parameter file by their whole message: u in an explicit valence or in alpha, a
    product t*u, a parameter no weight uses, a default missing; and the optional depth."""
    base = family_data(str(TU))
    cases = []
    data = copy.deepcopy(base)
    data["valence"]["3"] = {"alpha": ["7/12", "-1/24", "-1/24"], "beta": ["79/256", "79/256", "-19/256"],
                            "gamma": ["85/256", "-1/32 + u", "-1/32"]}
    cases.append((data, "[valence.3] uses u: only the general rule may"))
    data = copy.deepcopy(base)
    data["valence"]["general"]["alpha"]["default"] = "cos(2*pi*(j-1)/N)/(4*N) + u"
    cases.append((data, "alpha uses u: moving alpha changes A_nu, which Conditions 2-3 fix"))
    data = copy.deepcopy(base)
    data["valence"]["general"]["gamma"]["2"] = "-9/256 + t*u"
    cases.append((data, "gamma[2]: '-9/256 + t*u' is not affine in t and u"))
    data = copy.deepcopy(base)
    data["valence"]["general"]["gamma"] = {"default": "t*cos(2*pi*2*(j-1)/N)", "1": "81/256 + t"}
    cases.append((data, "no weight of the general rule uses u"))
    data = copy.deepcopy(base)
    data["valence"]["general"]["gamma"] = {"1": "81/256 + u"}
    data["valence"]["general"]["beta"]["1"] = "81/256 + t"
    cases.append((data, "gamma: a general rule that uses u needs a default expression"))
    data = copy.deepcopy(base)
    data["parameters"]["resolution"] = "1/1024"
    cases.append((data, '[parameters] declares t = ["a", "b"] (and optionally resolution), or t and u (and optionally depth)'))
    for data, message in cases:
        with pytest.raises(ParameterError) as info:
            parametric_box(data)
        assert str(info.value) == message
    assert parametric_box(base)[3] == 6
    data = copy.deepcopy(base)
    data["parameters"].pop("depth")
    assert parametric_box(data)[3] is None
    with pytest.raises(ParameterError) as info:
        parametric_family(base)
    assert str(info.value) == '[parameters] declares t = ["a", "b"] (and optionally resolution), or t and u (and optionally depth)'


@pytest.mark.parametrize("depth, ok", [(11, False), ("6", False), (0, True)])
def test_the_depth_of_a_two_parameter_file(tmp_path, depth, ok):
    path = edited_copy(TU, tmp_path, "depth = 6", f"depth = {json.dumps(depth)}")
    if ok:
        assert family_file(str(path), family_data(str(path)))[2][2] == depth
    else:
        with pytest.raises(UsageError, match=re.escape("[parameters] depth must be an integer in 0..10")):
            family_file(str(path), family_data(str(path)))


def test_what_the_translation_leaves_to_the_scheme_reader():
    """A general rule's table entry that is not a string, or a general weight written as a list, is not the
    translation's to judge (it does not use a parameter as an expression): the translation goes on, and the
    scheme reader refuses the file with its own one-line message (run 9i)."""
    data = copy.deepcopy(family_data(str(TU)))
    data["valence"]["general"]["gamma"]["3"] = 5
    base, deltas, _, _ = parametric_box(data)
    assert base["valence"]["general"]["gamma"]["3"] == 5 and deltas["t"]["gamma"]["3"] == "0"
    data = copy.deepcopy(family_data(str(FILE)))
    data["valence"]["general"]["beta"] = ["t", "0"]
    base, delta, _, _ = parametric_family(data)
    assert base["valence"]["general"]["beta"] == ["t", "0"] and set(delta) == {"gamma"}



@pytest.mark.parametrize("old, new, message", [
    ('u = ["-1/16", "1/16"]', 'u = ["1", "0"]', "f.toml: [parameters] u: empty box '1..0' (1 > 0)"),
    ('t = ["-1/4", "1/32"]', 't = ["1/0", "1"]', "f.toml: [parameters] t: cannot read '1/0..1' (a zero denominator)"),
])
def test_a_bad_box_names_the_file_and_the_parameter(tmp_path, capsys, old, new, message):
    from certify.cli import main
    path = edited_copy(TU, tmp_path, old, new)
    assert main(["--scheme", str(path), "--N", "9", "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].endswith(message) and not (tmp_path / "out").exists()
