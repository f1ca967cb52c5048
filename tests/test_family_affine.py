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
from certify.family import FamilyError, analyse, analyse_affine, classify, delta_scheme, family_certificate, segments
from certify.family_cli import UsageError, family_data, family_file
from certify.model.blocks import fourier_block
from certify.model.family import ModeError, delta_definition, mode_definition
from certify.model.canonical import content_hash
from certify.model.scheme import load_scheme, scheme_from_data

from helpers import family_refusal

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
    _as_ordinary_scheme(MODES23, t, 9, certified)


def _as_ordinary_scheme(delta, t, N, certified):
    """S + t Delta certified from scratch as an ordinary scheme, as ``certified`` says; when not, by
    bounded_curvature_spectrum with C1's spectrum holding."""
    res = certify_valence(delta_scheme(NR, delta, t), N)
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
    """A failing segment reaching into the certified t (-1/1920 is admissible) is refused at its end; one that
    ends at the lower a4 end of block 3 (t = -11/1920 exactly, where a4 of block 3 vanishes) is refused,
    though block 2's a4 keeps its sign there."""
    def edit(c):
        c["segments"] = [{"from": "-1/16", "to": "-1/1920", "verdict": "fails", "witness": "0"},
                         {"from": "-1/1920", "to": "1/32", "verdict": "undecided"}]
    assert _forge(edit) == "segment 0: admissible at its end -1/1920"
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


@pytest.mark.parametrize("edit, message", [
    (lambda c: c["family"].__setitem__("name", 3), 'family: name: expected a string, found int'),
    (lambda c: c["family"].__setitem__("name", "x" * 65), 'family: name: a string of 65 characters exceeds the limit 64'),
    (lambda c: c["family"].__setitem__("name", "Upper"), "family: name 'Upper' is not a safe name"),
    (lambda c: c["family"].__setitem__("delta", []), 'family: delta must be a table of one or more of alpha, beta, gamma'),
    (lambda c: c["family"].__setitem__("delta", {"gamma": {"2": "1"}}), 'family: delta gamma: a table with a default and at most 63 index overrides'),
    (lambda c: c["family"].__setitem__("delta", {"gamma": {"default": "cos("}}), "family: delta gamma[default]: expected a number, name or '(', found end of text in 'cos('"),
    (lambda c: c["family"].__setitem__("delta", {"gamma": {"default": "1"}}), 'family: Delta changes B_0 + C_0 (Condition 1)'),
    (lambda c: c.__setitem__("moved", []), 'moved: expected an object, found list'),
    (lambda c: c["moved"].__setitem__("x", 1), "moved: unknown field(s) ['x']"),
    (lambda c: c["moved"].pop("couplings"), "moved: missing 'couplings'"),
    (lambda c: c["moved"].__setitem__("k3", "x"), 'moved: k3: expected a list, found str'),
    (lambda c: c["moved"].__setitem__("k3", c["moved"]["k3"] * 3), 'moved: k3: 12 entries exceed the limit 9'),
    (lambda c: c["moved"]["k3"].__setitem__(0, []), 'moved: k3[0]: expected an object, found list'),
    (lambda c: c["moved"]["k3"][0].__setitem__("nu", "2"), 'moved: k3[0] nu: expected an integer, found str'),
    (lambda c: c["moved"]["k3"][0].__setitem__("nu", 1 << 21), 'moved: k3[0] nu: 2097152 is outside 0..1048576'),
    (lambda c: c["moved"]["k3"][0].__setitem__("entry", 43), 'moved: k3[0] entry: 43 is outside 0..42'),
    (lambda c: c["moved"]["k3"][0].__setitem__("entry", -1), 'moved: k3[0] entry: -1 is outside 0..42'),
    (lambda c: c["moved"]["k3"][0].__setitem__("piece", [2, 4, 5]), 'moved: k3[0] piece: 3 entries, 4 required'),
    (lambda c: c["moved"]["k3"][0].__setitem__("piece", [2, 4, 5, 43]), 'moved: k3[0] piece index 3: 43 is outside 0..42'),
    (lambda c: c["moved"]["k3"][0].__setitem__("piece", [-1, 4, 5, 6]), 'moved: k3[0] piece index 0: -1 is outside 0..42'),
    (lambda c: c["moved"]["k3"][0].__setitem__("s", 4), 'moved: k3[0] s: expected a string, found int'),
    (lambda c: c["moved"]["k3"][0].__setitem__("s", "x"), "moved: k3[0] s: 'x' is not a rational 'p' or 'p/q'"),
    (lambda c: c["moved"]["k3"][0].pop("s"), "moved: k3[0]: missing 's'"),
    (lambda c: c["moved"].__setitem__("couplings", "x"), 'moved: couplings: expected a list, found str'),
    (lambda c: c["moved"].__setitem__("couplings", ["2"]), 'moved: couplings[0]: expected an integer, found str'),
    (lambda c: c["moved"].__setitem__("couplings", [9]), 'moved: couplings[0]: 9 is outside 0..8'),
    (lambda c: c["moved"].__setitem__("couplings", [-1]), 'moved: couplings[0]: -1 is outside 0..8'),
    (lambda c: c["moved"].__setitem__("couplings", list(range(10))), 'moved: couplings: 10 entries exceed the limit 9'),
])
def test_affine_records_refused_by_whole_message(edit, message):
    """Each datum of an affine family record (N = 9, mode 2 - mode 3), malformed, refused by its whole
    one-line message: the name, Delta (through delta_definition and the Conditions 1-3 check), moved's fields,
    every field of a moving K3 and the couplings, with their bounds."""
    content = json.loads(json.dumps(family_certificate(analyse_affine(NR, MODES23, ("-1/16", "1/32"), 9, name="x"))))
    edit(content)
    assert family_refusal(content) == message


def test_a_zero_delta_of_alpha_is_accepted_by_the_checker():
    """Delta of alpha = 0 moves nothing (A_nu unchanged): the record stays true and replays (the family file
    reader refuses alpha outright)."""
    content = json.loads(json.dumps(family_certificate(analyse_affine(NR, MODES23, ("-1/16", "1/32"), 9, name="x"))))
    content["family"]["delta"] = {"alpha": {"default": "0"}, **MODES23}
    assert RF.verify_family_content(content).segments == RF.verify_family_content(
        json.loads(json.dumps(family_certificate(analyse_affine(NR, MODES23, ("-1/16", "1/32"), 9, name="x"))))).segments


class _Block:
    """A made-up 43x43 block {(i, j): value} whose rows sum to 1 unless ``entries`` change that (diagonal 1
    unless given, 0 on a cycle); indices 0..3 in a cycle (one piece of four) where ``cycle``."""

    def __init__(self, entries, cycle=False):
        ring = {(0, 1): Fr(1), (1, 2): Fr(1), (2, 3): Fr(1), (3, 0): Fr(1)} if cycle else {}
        self.entries = {(i, i): Fr(int(not (cycle and i < 4))) for i in range(43)} | ring | entries
        self.support = [sorted(j for (r, j), v in self.entries.items() if r == i and v != 0) for i in range(43)]

    def entry(self, i, j):
        return self.entries.get((i, j), Fr(0))

    def size(self):
        return 43

    def rows_not_summing_to_one(self):
        return [i for i in range(43) if sum(v for (r, _), v in self.entries.items() if r == i) != 1]


@pytest.mark.parametrize("nu, moved, cycle, message", [
    (0, {(5, 6): Fr(1)}, False, "block 0: a row of S_1's does not sum to 1"),
    (1, {(5, 6): Fr(1)}, False, "block 1 moves with t"),
    (6, {(5, 6): Fr(1)}, False, "block 6 moves with t"),
    (3, {(0, 1): Fr(2)}, True, "block 3: entries inside its pieces move"),
    (3, {(0, 0): Fr(1, 4), (1, 1): Fr(1, 4)}, True, "block 3: entries inside its pieces move"),
    (3, {(5, 5): Fr(1, 4)}, True, "block 3: the moving entry (5, 5) lies in a piece of 1 indices"),
    (3, {(5, 6): Fr(1), (6, 5): Fr(1)}, False, "block 3: the moving entries join pieces"),
])
def test_classify_on_made_up_blocks(monkeypatch, nu, moved, cycle, message):
    """The checker's classification: blocks 1, N - 1 may not move (N = 7), block 0 only with rows summing to 1;
    inside a piece only one diagonal entry, of a piece of four; the moving entries keep the pieces."""
    monkeypatch.setattr(RF, "fourier_block", lambda w, v: _Block(moved if (w == "w1" and v == nu) else {}, cycle))
    with pytest.raises(CheckFailure) as info:
        RF._classify("w0", "w1", 7)
    assert str(info.value) == message


def test_classify_couplings_on_made_up_blocks(monkeypatch):
    monkeypatch.setattr(RF, "fourier_block", lambda w, v: _Block({(5, 6): Fr(1), (5, 7): Fr(-1)} if (w == "w1" and v == 0) else {}))
    assert RF._classify("w0", "w1", 7) == ([], [0])                 # block 0 moves, its rows still sum to 1
    monkeypatch.setattr(RF, "fourier_block", lambda w, v: _Block({(5, 6): Fr(1)} if (w == "w1" and v in (2, 4)) else {}))
    assert RF._classify("w0", "w1", 7) == ([], [2, 4])
    monkeypatch.setattr(RF, "fourier_block", lambda w, v: _Block({}))
    assert RF._classify("w0", "w1", 7) == ([], [])


def test_delta_definition_limits():
    """64 entries per family (a default and 63 overrides), 400 characters per expression, 40 per key; a scheme
    without a general rule; an override key named in a message by its first 20 characters."""
    ok = {"default": "0", **{str(j): "0" for j in range(1, 64)}}
    delta_definition(NR.data, {"gamma": ok}, 1)
    with pytest.raises(ModeError, match=re.escape("delta gamma: a table with a default and at most 63 index overrides")):
        delta_definition(NR.data, {"gamma": {**ok, "64": "0"}}, 1)
    delta_definition(NR.data, {"gamma": {"default": "0" * 400}}, 1)
    with pytest.raises(ModeError, match=re.escape("delta gamma: entries are strings (an expression of at most 400 characters)")):
        delta_definition(NR.data, {"gamma": {"default": "0" * 401}}, 1)
    delta_definition(NR.data, {"gamma": {"default": "0", "N-" + "0" * 38: "0"}}, 1)
    with pytest.raises(ModeError, match="entries are strings"):
        delta_definition(NR.data, {"gamma": {"default": "0", "N-" + "0" * 39: "0"}}, 1)
    with pytest.raises(ModeError) as info:
        delta_definition(NR.data, {"gamma": {"default": "0", "N-0000000000000000000000": "cos("}}, 1)
    assert str(info.value).startswith("delta gamma[N-000000000000000000]: ")
    explicit = load_scheme("deng-ma").data
    explicit = {k: v for k, v in explicit.items() if k != "valence"} | {"valence": {"3": explicit["valence"]["3"]}} \
        if "3" in explicit.get("valence", {}) else {"name": "x", "valence": {}}
    for data in (explicit, {"name": "x"}, {"name": "x", "valence": []}):
        with pytest.raises(ModeError, match=re.escape("delta gamma: the scheme needs a general rule whose gamma has a default expression")):
            delta_definition(data, {"gamma": {"default": "0"}}, 1)


# ------------------------------------------------------------------ mutation run 9 (docs/mutation-testing.md)

def test_mode_definition_arguments_and_names():
    """mode_definition: k a positive int (0, -1, True, "2" refused by the whole message; 1 accepted); the
    weights moved named in the message by 20 characters at most; the family's name per kind."""
    for k in (0, -1, True, "2"):
        with pytest.raises(ModeError) as info:
            mode_definition(NR.data, k, 1)
        assert str(info.value) == f"mode k = {k!r}: a positive integer is required"
    assert mode_definition(NR.data, 1, 1)["name"] == "novara-romani-mode1"
    with pytest.raises(ModeError) as info:
        mode_definition(NR.data, 2, 1, "alpha" * 10)
    assert str(info.value) == f"family {('alpha' * 10)[:20]!r}: the mode moves gamma or beta"
    assert mode_definition(NR.data, 2, 1, "beta")["name"] == "novara-romani-beta-mode2"
    assert mode_definition(NR.data, 3, 1, "gamma")["name"] == "novara-romani-mode3"


def test_affine_check_names_and_line():
    """The FamilyCheck of an affine certificate: scheme name, kind, family name as k and folder, its OK line."""
    got = RF.verify_family_content(json.loads(json.dumps(
        family_certificate(analyse_affine(NR, MODES23, ("-1/16", "1/32"), 5, name="two-modes")))))
    assert (got.name, got.family, got.k, got.folder, got.N) == ("novara-romani", "affine", "two-modes", "two-modes", 5)
    assert got.delta_sha256 == content_hash(MODES23) and got.delta_sha256.startswith("5b4a840898414e11")
    assert got.line() == ("OK family two-modes (novara-romani + t Delta, Delta sha256 5b4a840898414e11) N=5: "
                          "certified [-1/16, 1/32]")


def test_the_ok_line_names_delta():
    """Another Delta under the same family name (a beta mode, certified for every t: a true record) replays,
    and its OK line shows another Delta digest: the name alone does not say what was certified."""
    content = json.loads(json.dumps(family_certificate(analyse_affine(NR, MODES23, ("-1/16", "1/32"), 7, name="x"))))
    beta = {"beta": {"default": "cos(2*pi*2*(j-1)/N) + cos(2*pi*2*(j-2)/N)"}}
    content["family"]["delta"] = beta
    content["moved"] = {"k3": [], "couplings": [2, 5]}
    content["segments"] = [{"from": "-1/16", "to": "1/32", "verdict": "certified"}]
    got = RF.verify_family_content(content)
    assert got.delta_sha256 == content_hash(beta) != content_hash(MODES23)
    assert f"Delta sha256 {content_hash(beta)[:16]}" in got.line()


def _content9():
    return json.loads(json.dumps(family_certificate(analyse_affine(NR, MODES23, ("-1/16", "1/32"), 9, name="x"))))


def test_affine_messages_in_full():
    """Whole messages: another kind's field in an affine record, a missing kind, the recorded K3 that do not
    match, A_nu changed, and Delta leaving the field (N = 7: cos(pi j / 7) needs Q(zeta_14)), on both sides."""
    cases = [
        (lambda c: c["family"].__setitem__("mode", 2), "family: unknown field(s) ['mode']"),
        (lambda c: c["family"].pop("kind"), "family: missing 'kind'"),
        (lambda c: c["moved"]["k3"][1].__setitem__("s", "-4"),
         "moved: the recorded moving K3 are not the blocks' (nu, entry, piece, s)"),
        (lambda c: c["family"].__setitem__("delta", {"alpha": {"default": "cos(2*pi*2*(j-1)/N)"}, **MODES23}),
         "family: Delta changes A_nu (Conditions 1-3)"),
    ]
    for edit, message in cases:
        content = _content9()
        edit(content)
        assert family_refusal(content) == message
    content = json.loads(json.dumps(family_certificate(analyse_affine(NR, MODE2, (0, Fr(1, 64)), 7, name="x"))))
    content["family"]["delta"] = {"gamma": {"default": "cos(pi*(j-1)/N)/1000"}}
    assert family_refusal(content) == "family: S_1 leaves the field of the scheme"
    with pytest.raises(FamilyError) as info:
        analyse_affine(NR, content["family"]["delta"], (0, 1), 7, name="x")
    assert str(info.value) == "Delta needs Q(zeta_14), the scheme Q(zeta_7)"


def test_an_irrational_move_of_k3_is_refused():
    """N = 8, Delta = sqrt(2) times mode 2 (sqrt(2) lies in Q(zeta_8)): C_2 moves by 2 sqrt(2), irrational: the
    producer refuses it, and a record claiming it is refused by the checker's classification."""
    delta = {"gamma": {"default": "sqrt(2)*cos(2*pi*2*(j-1)/N)"}}
    with pytest.raises(FamilyError, match="moves by"):
        analyse_affine(NR, delta, (0, 1), 8, name="x")
    content = json.loads(json.dumps(family_certificate(analyse_affine(NR, MODE2, (0, Fr(1, 64)), 8, name="x"))))
    content["family"]["delta"] = delta
    assert family_refusal(content) == "block 2: the entry (2, 2) moves by an irrational amount"


def test_mode_blocks_messages(monkeypatch):
    """_mode_blocks names at most three moving K3 and three coupling blocks, and says "nothing" when no block
    moves; a gamma mode record checked against four moving K3 (mode 2 - mode 3 at N = 9)."""
    from certify.check.replay_family import _mode_blocks
    mode9 = json.loads(json.dumps(family_certificate(analyse(NR, 2, (0, Fr(1, 64)), 9))))
    w0, w1 = NR.weights(9), delta_scheme(NR, MODES23, 1).weights(9)
    with pytest.raises(CheckFailure) as info:
        _mode_blocks(mode9, w0, w1, 9, 2, "gamma")
    assert str(info.value) == (
        "moved: the blocks move block 2: K3 entry (2, 2) of [2, 4, 5, 6] by 9/2; block 3: K3 entry (2, 2) of "
        "[2, 4, 5, 6] by -9/2; block 6: K3 entry (2, 2) of [2, 4, 5, 6] by -9/2, not the recorded entry (2, 2) of "
        "[2, 4, 5, 6] of blocks 2, 7 by 9/2")
    beta = json.loads(json.dumps(family_certificate(analyse(NR, 2, (-1, 1), 7, family="beta"))))
    monkeypatch.setattr(RF, "fourier_block", lambda w, v: _Block({(5, 6): Fr(1)} if (w == "w1" and 2 <= v <= 5) else {}))
    with pytest.raises(CheckFailure) as info:
        _mode_blocks(beta, "w0", "w1", 7, 2, "beta")
    assert str(info.value) == ("moved: the blocks move block 2: couplings; block 3: couplings; block 4: couplings, "
                               "not only couplings of blocks 2, 5")
    monkeypatch.setattr(RF, "fourier_block", lambda w, v: _Block({}))
    with pytest.raises(CheckFailure) as info:
        _mode_blocks(beta, "w0", "w1", 7, 2, "beta")
    assert str(info.value) == "moved: the blocks move nothing, not only couplings of blocks 2, 5"


@pytest.mark.parametrize("family, moving, message", [
    ("beta", {2: (2, [2, 4, 5, 6], Fr(1)), 5: None},
     "the mode moves block 2: K3 entry (2, 2) by 1; block 5: couplings, not only couplings of blocks 2, 5"),
    ("gamma", {2: None, 5: None}, "the mode moves block 2: couplings; block 5: couplings, not only K3 of blocks 2, 5"),
    ("gamma", {}, "the mode moves nothing, not only K3 of blocks 2, 5"),
    ("gamma", {2: (2, [2, 4, 5, 6], Fr(1)), 5: (2, [2, 4, 5, 6], Fr(2))},
     "the mode moves block 2: K3 entry (2, 2) by 1; block 5: K3 entry (2, 2) by 2, not only K3 of blocks 2, 5"),
])
def test_the_producer_checks_a_mode_by_the_classification(monkeypatch, family, moving, message):
    """analyse() of a mode takes the classification of every block (certify.family.classify): a beta mode must
    move only couplings of blocks k, N - k, a gamma mode only their K3, alike."""
    import certify.family as fam
    monkeypatch.setattr(fam, "classify", lambda w0, w1, N: moving)
    with pytest.raises(FamilyError) as info:
        analyse(NR, 2, (0, Fr(1, 64)), 7, family=family)
    assert str(info.value) == message


def test_a_family_file_outside_the_classes_is_a_one_line_error(tmp_path, capsys):
    """certify --scheme FILE with a Delta that changes Condition 1, or too long an expression: exit 2, one line
    (a FamilyError of the analysis is the command's error, not a traceback), nothing written."""
    from certify.cli import main
    for delta, message in (('"1"', "Delta changes B_0 + C_0 (Condition 1)"),
                           ('"' + "(" * 250 + "1" + ")" * 250 + '"', "entries are strings")):
        path = tmp_path / "f.toml"
        path.write_text(f'format = 1\nname = "f"\n[family]\nbase = "novara-romani"\nt = ["0", "1/64"]\n'
                        f'[family.delta]\ngamma = {{ default = {delta} }}\n')
        assert main(["--scheme", str(path), "--N", "7", "--out", str(tmp_path / "out")]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and err[0].startswith("certify: error: ") and message in err[0]
        assert not (tmp_path / "out").exists()


from hypothesis import given, settings, strategies as st


@settings(max_examples=12, deadline=None)
@given(N=st.sampled_from([6, 7, 9]), t=st.fractions(min_value=Fr(-1, 50), max_value=Fr(1, 50), max_denominator=4096))
def test_the_affine_verdict_agrees_with_ordinary_certification(N, t):
    """For random rational t, the affine family's verdict (t in the intersection of the intervals of the moving K3,
    Delta = mode 2 - mode 3) is the ordinary certification of S + t Delta from scratch (its own spectrum,
    Condition 5.a and Jacobian)."""
    r = analyse_affine(NR, MODES23, (t, t), N, name="x")
    assert r.why == ""
    assert certify_valence(delta_scheme(NR, MODES23, t), N).certified is (r.certified is not None)


@settings(max_examples=6, deadline=None)
@given(N=st.sampled_from([6, 7, 9]), a=st.fractions(min_value=Fr(-1, 20), max_value=Fr(1, 100), max_denominator=256),
       w=st.fractions(min_value=Fr(0), max_value=Fr(1, 20), max_denominator=256))
def test_random_boxes_of_the_affine_family_replay(N, a, w):
    """The producer's segments of random boxes replay in the checker and cover the box."""
    got = _replayed(analyse_affine(NR, MODES23, (a, a + w), N, name="x"))
    assert got.segments[0][0] == a and got.segments[-1][1] == a + w


def test_a_direction_that_reverses_a_coupling_is_refused(monkeypatch):
    """S's block 2 has the coupling 0 -> 1 between the pieces {0} and {1}; S_1 (t = 1) cancels it exactly
    and adds 1 -> 0.  S_1's graph alone has S's pieces, but every block(t) with t != 0, 1 has both edges,
    which join {0} and {1}: refused, because the joint graph of S and S_1 is the one read (run 9g)."""
    blocks = {"S": _Block({(0, 1): Fr(1, 8)}), "S1": _Block({(1, 0): Fr(1, 8)})}
    monkeypatch.setattr(RF, "fourier_block", lambda w, nu: blocks[w] if nu == 2 else blocks["S"])
    with pytest.raises(CheckFailure) as info:
        RF._classify("S", "S1", 5)
    assert str(info.value) == "block 2: the moving entries join pieces"
    blocks["S1"] = _Block({(0, 1): Fr(1, 4)})                        # the coupling only scaled: accepted
    assert RF._classify("S", "S1", 5) == ([], [2])


# ---------------------------------------------------------------- block 0: weight moved from the gammas to the betas

TRANSFER = {"beta": {"default": "1"}, "gamma": {"default": "-1"}}


def _quartic_4_5(z, c, C):
    """p(z) of (4.5), written out here from the paper: z^4 - C z^3 + g z^2 + h z + 2^-16."""
    g = Fr(-3, 2 ** 10) * (3 * c - 11)
    h = (128 * C - 80 + 18 * c - 2 * c * c) / Fr(2 ** 15)
    return z ** 4 - C * z ** 3 + g * z ** 2 + h * z + Fr(1, 2 ** 16)


def test_the_transfer_moves_only_block_0_and_keeps_its_rows():
    """beta_j + t, gamma_j - t (every j) keeps B_0 + C_0 and moves block 0 only: its K3 entry C_0 by -N t and
    the coupling (2, 1) by N t, so each row of S-hat_0 still sums to 1."""
    for N in (5, 8):
        w0, w1 = NR.weights(N), delta_scheme(NR, TRANSFER, 1).weights(N)
        assert classify(w0, w1, N) == {0: (2, [2, 4, 5, 6], Fr(-N))}
        b0, b1 = fourier_block(w0, 0), fourier_block(w1, 0)
        assert b1.rows_not_summing_to_one() == [] and b0.rows_not_summing_to_one() == []
        moved = {(i, j) for i in range(43) for j in range(43) if b0.entry(i, j) != b1.entry(i, j)}
        assert moved == {(2, 1), (2, 2)}
    broken = fourier_block(delta_scheme(NR, {"gamma": {"default": "-1"}}, 1).weights(5), 0)
    assert broken.rows_not_summing_to_one() == [2]                      # B_0 + C_0 changed: row 2 of S-hat_0


@pytest.mark.parametrize("N", [5, 6, 8, 13, 20])
def test_the_transfer_interval_is_known_exactly(N):
    """Novara-Romani's C_0 = 63/256 (gammas 81/256, -9/256, -9/256) moves to 63/256 - N t.  At c = 1 the
    admissible C of K3 are (-77/192, 107/320]: the quartic (4.5) has the root -1/4 at C = -77/192 (an a0 end,
    open) and 1/4 at C = 107/320 (an a4 end, closed), checked here on the paper's formula; so the certified t
    are [-113/(1280 N), 497/(768 N)), and the checker replays it."""
    assert _quartic_4_5(Fr(-1, 4), 1, Fr(-77, 192)) == 0 and _quartic_4_5(Fr(1, 4), 1, Fr(107, 320)) == 0
    r = analyse_affine(NR, TRANSFER, (-1, 1), N, name="transfer")
    assert r.certified == (Fr(-113, 1280 * N), Fr(497, 768 * N), True, False)
    assert Fr(63, 256) - N * r.certified[0] == Fr(107, 320) and Fr(63, 256) - N * r.certified[1] == Fr(-77, 192)
    got = _replayed(r)
    assert [v for _, _, v in got.segments][::2] == ["fails", "certified", "fails"]


@pytest.mark.parametrize("t, certified", [(Fr(-113, 6400), True), (Fr(1, 16), True), (Fr(-1, 50), False),
                                          (Fr(497, 3840), False)])
def test_transfer_points_as_ordinary_schemes(t, certified):
    """N = 5: the closed a4 end, an inner point; below the a4 end and the open a0 end are not certified, by
    bounded_curvature_spectrum with C1 holding, each as an ordinary scheme from scratch."""
    _as_ordinary_scheme(TRANSFER, t, 5, certified)


def test_a_transfer_certificate_without_block_0_is_refused():
    content = json.loads(json.dumps(family_certificate(analyse_affine(NR, TRANSFER, (-1, 1), 6, name="transfer"))))
    content["moved"]["k3"] = []
    assert family_refusal(content).startswith("moved: the recorded moving K3 are not")


_coeff = st.fractions(min_value=-3, max_value=3, max_denominator=9)


@settings(max_examples=8, deadline=None)
@given(name=st.sampled_from(["novara-romani", "deng-ma", "li-ma-bao"]), N=st.integers(5, 8), c=_coeff,
       gs=st.lists(_coeff, min_size=3, max_size=3), bs=st.lists(_coeff, min_size=3, max_size=3))
def test_every_direction_without_a_nu_1_part_is_in_the_classes(name, N, c, gs, bs):
    """Conditions 1-3 fix A_nu for every nu (alpha cannot move) and B_0 + C_0; a symmetric Delta of beta and
    gamma with no nu = 1 part (a transfer c between them and modes k = 2..4) moves, in every block, only the
    entries (2, 1) (a coupling, B_nu) and (2, 2) (K3's C_nu), so it is in the classes (blocks 0, 2..N-2)."""
    S = load_scheme(name)
    modes = [k for k in (2, 3, 4) if k % N not in (1, N - 1)]          # k = 4 at N = 5 is the mode nu = 1
    gamma = " + ".join([f"-({c})"] + [f"({g})*cos(2*pi*{k}*(j-1)/N)" for k, g in zip(modes, gs)])
    beta = " + ".join([f"({c})"] + [f"({b})*(cos(2*pi*{k}*(j-1)/N) + cos(2*pi*{k}*(j-2)/N))" for k, b in zip(modes, bs)])
    w0, w1 = S.weights(N), delta_scheme(S, {"beta": {"default": beta}, "gamma": {"default": gamma}}, 1).weights(N)
    moving = classify(w0, w1, N)
    assert not {1, N - 1} & set(moving)
    for nu in moving:
        b0, b1 = fourier_block(w0, nu), fourier_block(w1, nu)
        assert {(i, j) for i in range(43) for j in range(43) if b0.entry(i, j) != b1.entry(i, j)} <= {(2, 1), (2, 2)}
    with pytest.raises(FamilyError, match="^block 1 moves with t"):
        classify(w0, delta_scheme(S, {"gamma": {"default": "cos(2*pi*(j-1)/N)"}}, 1).weights(N), N)


def test_a_table_of_the_family_for_a_paper(capsys):
    """certify family --table: one row per valence with the exact certified t and what bounds it (md), the
    same as CSV, and a booktabs tabular with LaTeX's specials escaped (a valence not analysed says why)."""
    from certify.family_cli import family_main
    path = str(ROOT / "schemes" / "families" / "novara-romani-transfer.toml")
    assert family_main(["--scheme", path, "--N", "5,6", "--table", "md"]) == 0
    assert capsys.readouterr().out == (
        "| N | certified t | lower end | upper end |\n| --- | --- | --- | --- |\n"
        "| 5 | [-113/6400, 1/8] | a4 at -113/6400 | a0 at 497/3840 |\n"
        "| 6 | [-113/7680, 497/4608) | a4 at -113/7680 | a0 at 497/4608 |\n")
    assert family_main(["--scheme", path, "--N", "6", "--table", "csv"]) == 0
    assert capsys.readouterr().out == "N,certified t,lower end,upper end\n6,\"[-113/7680, 497/4608)\",a4 at -113/7680,a0 at 497/4608\n"
    assert family_main(["--scheme", "novara-romani", "--mode", "2", "--t=0..1/64", "--N", "4", "--table", "tex"]) == 1
    tex = capsys.readouterr().out.splitlines()
    assert tex[0] == r"\begin{tabular}{llll}" and tex[-1] == r"\end{tabular}"
    assert tex[4] == r"4 & not analysed: the theorem needs 2 \textless{}= k \textless{} N/2 (k = 2, N = 4) &  &  \\"


def test_a_table_of_a_box_family():
    from certify.family_box import analyse_box
    from certify.family_cli import family_file, family_data, render_table
    path = str(ROOT / "schemes" / "families" / "novara-romani-tu.toml")
    scheme, _, (name, deltas, _, _), box, _ = family_file(path, family_data(path))
    r = analyse_box(scheme, deltas, box, 9, name=name, depth=6)
    assert render_table([r], "csv") == ("N,certified,failing,undecided,sub-boxes (certified / failing / undecided)\n"
                                        "9,323/1024,337/512,27/1024,128 / 83 / 108\n")
    assert r.area("c") + r.area("f") + r.area("u") == 1
