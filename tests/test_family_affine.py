"""Affine families S + t Delta (kind "affine", certify.family.analyse_affine; the checker's
certify/check/replay_family._affine): Delta = one mode agrees with the mode theorem; two modes give the
intersection, with exact ends that are known values; points inside certify and points outside fail as
ordinary schemes; forged records and directions outside the two classes are refused by both sides."""

import json
import re
from fractions import Fraction as Fr
from pathlib import Path

import pytest

from certify.api import certify_valence
from certify.check import replay_family as RF
from certify.check.errors import CheckFailure
from certify.check.verify import verify_paths
from certify.family import FamilyError, analyse, analyse_affine, delta_scheme, family_certificate, segments
from certify.family_cli import UsageError, family_data, family_file
from certify.model.family import ModeError, delta_definition, mode_definition
from certify.model.scheme import load_scheme, scheme_from_data

NR = load_scheme("novara-romani")
MODE2 = {"gamma": {"default": "cos(2*pi*2*(j-1)/N)"}}
MODES23 = {"gamma": {"default": "cos(2*pi*2*(j-1)/N) - cos(2*pi*3*(j-1)/N)"}}
ROOT = Path(__file__).resolve().parent.parent


def _replayed(r):
    return RF.verify_family_content(json.loads(json.dumps(family_certificate(r))))


def test_delta_definition_of_a_mode_is_the_mode():
    """S + t Delta with Delta the gamma mode k = 2 has exactly the weights of mode_definition (N = 7, 8, t = 1/64)."""
    for N in (7, 8):
        a = scheme_from_data(delta_definition(NR.data, MODE2, Fr(1, 64)), "a").weights(N)
        b = scheme_from_data(mode_definition(NR.data, 2, Fr(1, 64)), "b").weights(N)
        assert a.values == b.values
    d = delta_definition(NR.data, {"gamma": {"default": "0", "3": "1/8"}}, Fr(-1, 2))["valence"]["general"]["gamma"]
    assert d == {"1": "(81/256) + (-1/2)*(0)", "2": "(-9/256) + (-1/2)*(0)", "3": "(0) + (-1/2)*(1/8)",
                 "N": "(-9/256) + (-1/2)*(0)", "default": "(0) + (-1/2)*(0)"}


@pytest.mark.parametrize("delta, message", [
    ({}, "delta must be a table"), ({"alphas": {"default": "1"}}, "delta must be a table"),
    ({"gamma": {"3": "1"}}, "a table with a default"), ({"gamma": {"default": "1)+(2"}}, "delta gamma[default]:"),
    ({"gamma": {"default": 1}}, "a table with a default"), ({"gamma": {"default": "0", 3: "1"}}, "entries are strings"), ({"gamma": {"default": "j" * 401}}, "entries are strings"),
])
def test_delta_definition_refuses(delta, message):
    with pytest.raises(ModeError, match=re.escape(message)):
        delta_definition(NR.data, delta, 1)


def test_one_mode_as_delta_agrees_with_the_mode_theorem():
    """N = 7: the same exact interval, (-0.200122, 0.0107704], D3 and a4 ends, blocks 2 and 5."""
    r, m = analyse_affine(NR, MODE2, ("-1/4", "1/32"), 7, name="x"), analyse(NR, 2, ("-1/4", "1/32"), 7)
    assert r.certified[2:] == m.certified[2:] == (False, True)
    assert r.certified[1] == m.certified[1] and [k.nu for k in r.k3] == [2, 5] and r.moved["couplings"] == []
    assert [k.s for k in r.k3] == [Fr(7, 2)] * 2
    assert _replayed(r).segments == RF.verify_family_content(json.loads(json.dumps(family_certificate(m)))).segments


def test_two_modes_give_the_intersection_with_known_ends():
    """N = 9, Delta = mode 2 - mode 3: C_3 decreases (s = -9/2), so its a4 end (C = upper, the root 1/4) is
    the lower end of t, exactly -11/1920 (the mode 3 end 11/1920 of the README, mirrored), closed; the
    upper end is mode 2's own end at N = 9 (block 2)."""
    r = analyse_affine(NR, MODES23, ("-1/16", "1/32"), 9, name="x")
    assert [(k.nu, k.s) for k in r.k3] == [(2, Fr(9, 2)), (3, Fr(-9, 2)), (6, Fr(-9, 2)), (7, Fr(9, 2))]
    lo, hi, lo_closed, hi_closed = r.certified
    assert lo == Fr(-11, 1920) and lo_closed and hi_closed and r.binding == {"lower": 3, "upper": 2}
    assert hi == analyse(NR, 2, ("-1/16", "1/32"), 9).certified[1]
    got = _replayed(r)
    assert [v for _, _, v in got.segments] == ["fails", "undecided", "certified", "undecided", "fails"]


@pytest.mark.parametrize("t, certified", [(Fr(-11, 1920), True), (Fr(1, 100), True), (Fr(-1, 100), False),
                                          (Fr(1, 50), False)])
def test_points_as_ordinary_schemes(t, certified):
    """N = 9: the closed a4 end and an inner point certify; a point of each failing segment is not certified,
    by bounded_curvature_spectrum (C1 holds), as the family says."""
    r = analyse_affine(NR, MODES23, ("-1/16", "1/32"), 9, name="x")
    seg = next(s for s in segments(r) if s["from"] <= t <= s["to"])
    if t == r.certified[0]:                                    # the exact end: in an undecided grid segment
        assert seg["verdict"] == "undecided" and r.certified[2]
    else:
        assert seg["verdict"] == ("certified" if certified else "fails")
    res = certify_valence(delta_scheme(NR, MODES23, t), 9)
    assert res.certified is certified
    if not certified:
        claims = {c["name"]: c["result"] for c in res.content["claims"]}
        assert claims["bounded_curvature_spectrum"] is False and claims["c1_spectrum"] is True


def test_couplings_only_and_a_block_that_vanishes():
    """A beta mode as Delta moves only couplings (every t certified); at N = 5 mode 2 - mode 3 is zero."""
    r = analyse_affine(NR, {"beta": {"default": "cos(2*pi*2*(j-1)/N) + cos(2*pi*2*(j-2)/N)"}}, (-10, 10), 7, name="b")
    assert r.certified == (-10, 10, True, True) and r.k3 == [] and r.moved["couplings"] == [2, 5]
    assert _replayed(r).segments == [(-10, 10, "certified")]
    z = analyse_affine(NR, MODES23, (-1, 1), 5, name="z")
    assert z.moved == {"k3": [], "couplings": []} and z.certified == (-1, 1, True, True)


@pytest.mark.parametrize("delta, message", [
    ({"gamma": {"default": "cos(2*pi*(j-1)/N)"}}, "block 1 moves with t"),
    ({"gamma": {"default": "1"}}, "B_0 + C_0"),
    ({"gamma": {"default": "cos(2*pi*2*(j-1)/N)", "2": "0"}}, "not real and reflection-symmetric"),
    ({"gamma": {"default": "cos(2*pi*2*j/N)"}}, "not real and reflection-symmetric"),
])
def test_directions_outside_the_classes_are_refused(delta, message):
    with pytest.raises(FamilyError, match=re.escape(message)):
        analyse_affine(NR, delta, (0, 1), 7, name="x")


def test_alpha_moving_is_refused_by_both_sides():
    """Delta on alpha changes A_nu: the producer refuses it; a record claiming it is refused by the checker."""
    delta = {"alpha": {"default": "cos(2*pi*2*(j-1)/N)"}}
    with pytest.raises(FamilyError, match="A_nu"):
        analyse_affine(NR, delta, (0, 1), 7, name="x")
    content = family_certificate(analyse_affine(NR, MODE2, (0, Fr(1, 64)), 7, name="x"))
    content["family"]["delta"] = delta
    with pytest.raises(CheckFailure, match="Delta changes A_nu"):
        RF.verify_family_content(content)


def _forge(edit):
    content = json.loads(json.dumps(family_certificate(analyse_affine(NR, MODES23, ("-1/16", "1/32"), 9, name="x"))))
    edit(content)
    with pytest.raises(CheckFailure) as info:
        RF.verify_family_content(content)
    return str(info.value)


@pytest.mark.parametrize("edit, message", [
    (lambda c: c["moved"]["k3"][1].__setitem__("s", "-4"), "moved: the recorded moving K3 are not"),
    (lambda c: c["moved"]["k3"].pop(), "moved: the recorded moving K3 are not"),
    (lambda c: c["moved"]["k3"][0].__setitem__("piece", [2, 4, 5, 7]), "moved: the recorded moving K3 are not"),
    (lambda c: c["moved"]["k3"][0].__setitem__("nu", -1), "moved: k3[0] nu"),
    (lambda c: c["moved"]["k3"][0].__setitem__("extra", 1), "unknown field"),
    (lambda c: c["moved"].__setitem__("couplings", [4]), "moved: the blocks whose couplings only move are []"),
    (lambda c: c["family"].__setitem__("name", "../x"), "is not a safe name"),
    (lambda c: c["family"].__setitem__("delta", MODE2), "moved: the recorded moving K3 are not"),
    (lambda c: c["family"].__setitem__("mode", 2), "unknown field"),
    (lambda c: c["segments"][2].__setitem__("to", "1/32"), "not admissible at an end"),
    (lambda c: c["segments"][0].__setitem__("witness", "1/32"), "the witness is not an admissible t outside"),
    (lambda c: c["segments"][0].update({"to": "-1/200", "witness": "0"}), "admissible at its end"),
])
def test_forged_affine_records_are_refused(edit, message):
    assert message in _forge(edit)


def test_a_failing_segment_is_checked_for_every_moving_k3():
    """A failing segment over the lower a4 end of block 3 (t = -11/1920 exactly, where a4 of block 3 vanishes):
    refused, though block 2's a4 keeps its sign there."""
    def edit(c):
        c["segments"] = [{"from": "-1/16", "to": "-1/1920", "verdict": "fails", "witness": "0"},
                         {"from": "-1/1920", "to": "1/32", "verdict": "undecided"}]
    assert "a4 vanishes on the segment" in _forge(edit) or "admissible at its end" in _forge(edit)
    def edit2(c):
        c["segments"] = [{"from": "-1/16", "to": "-11/1920", "verdict": "fails", "witness": "0"},
                         {"from": "-11/1920", "to": "1/32", "verdict": "undecided"}]
    assert "a4 vanishes on the segment" in _forge(edit2)


def test_the_family_file_and_verify(tmp_path, capsys):
    """The showcase file: certificates written for N = 6, 9, replayed by certify verify in their folder."""
    from certify.cli import main
    path = ROOT / "schemes" / "families" / "novara-romani-gamma-modes23.toml"
    assert main(["--scheme", str(path), "--N", "6,9", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "N=9 novara-romani-gamma-modes23: certified for t in [-11/1920, 0.0120955086819]" in out
    folder = tmp_path / "families" / "novara-romani-gamma-modes23"
    assert sorted(p.name for p in folder.iterdir()) == ["N006.json", "N009.json"]
    assert verify_paths([str(tmp_path)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[-1] == "2 of 2 certificates verified" and all(line.startswith("OK   family") for line in lines[:-1])
    moved = tmp_path / "families" / "elsewhere"
    folder.rename(moved)
    assert verify_paths([str(tmp_path)]) == 1


@pytest.mark.parametrize("extra, message", [
    ('weights = "gamma"\n', "either delta"), ('mode = 2\n', "either delta"),
])
def test_family_file_errors(tmp_path, extra, message):
    text = (ROOT / "schemes" / "families" / "novara-romani-gamma-modes23.toml").read_text()
    bad = tmp_path / "f.toml"
    bad.write_text(text.replace("[family]\n", "[family]\n" + extra))
    with pytest.raises(UsageError, match=message):
        family_file(str(bad), family_data(str(bad)))
    bad.write_text(text.replace('gamma = {', 'alpha = {'))
    with pytest.raises(UsageError, match="moves beta and/or gamma"):
        family_file(str(bad), family_data(str(bad)))
    bad.write_text(text.replace('name = "novara-romani-gamma-modes23"', 'name = "Bad Name"'))
    with pytest.raises(UsageError, match="safe name"):
        family_file(str(bad), family_data(str(bad)))
