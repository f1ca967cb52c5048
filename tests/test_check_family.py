"""The checker's replay of family certificates (certify/check/replay_family.py): the archived showcase
replays; each forged datum is refused by name; the checker's admissibility agrees with the producer's;
points of certified and failing segments behave so as ordinary schemes."""

import copy
import json
import random
import shutil
from fractions import Fraction as Fr
from pathlib import Path

import pytest

from certify.api import certify_valence
from certify.check import replay_family as RF
from certify.check.errors import CheckFailure
from certify.check.replay_threshold import hurwitz_cC
from certify.check.verify import verify_paths
from certify.condition4 import admissible
from certify.family import analyse, family_certificate, mode_scheme
from certify.model.canonical import content_hash
from certify.model.scheme import load_scheme

ROOT = Path(__file__).resolve().parent.parent
SHOWCASE = ROOT / "certificates" / "families" / "novara-romani-mode2"
NR = load_scheme("novara-romani")


def _content(N=7):
    return json.loads((SHOWCASE / f"N{N:03d}.json").read_text())["certificate"]


def _failure(content):
    with pytest.raises(CheckFailure) as info:
        RF.verify_family_content(content)
    return str(info.value)


def _edited(edit, N=7):
    content = _content(N)
    edit(content)
    return content


def test_the_showcase_replays():
    """N = 5, 6, 7: the recorded segments, the base certificate, the moving entry (2, 2), K3 = piece [2, 4, 5, 6]."""
    for N in (5, 6, 7):
        got = RF.verify_family_content(_content(N))
        assert got.name == "novara-romani" and got.k == 2 and got.N == N
        assert [v for _, _, v in got.segments].count("certified") == 1
    assert RF.verify_family_content(_content(7)).line() == (
        "OK family novara-romani gamma mode k=2 N=7: fails [-1/4, -52461/262144], undecided [-52461/262144, "
        "-209843/1048576], certified [-209843/1048576, 11293/1048576], undecided [11293/1048576, 5647/524288], "
        "fails [5647/524288, 1/32]")


def _seg(n, key, value):
    return lambda c: c["segments"][n].__setitem__(key, value)


@pytest.mark.parametrize("edit,message", [
    (lambda c: c.__setitem__("schema", "x"), "unknown schema 'x' (expected certify-family/1)"),
    (lambda c: c.__setitem__("extra", 1), "content: unknown field(s) ['extra']"),
    (lambda c: c["tool"].__setitem__("version", "9.9"), "tool: not a certify version this checker reads"),
    (lambda c: c["family"].__setitem__("kind", "beta-mode"), "moved: unknown field(s) ['entry', 'piece', 's']"),
    (lambda c: c["family"].__setitem__("kind", "alpha-mode"),
     "family: kind 'alpha-mode' is not one of ['beta-mode', 'gamma-mode', 'affine']"),
    (lambda c: c["family"].__setitem__("mode", 4), "family: mode k = 4 is not below N/2 = 7/2"),
    (lambda c: c["family"].__setitem__("mode", 3), "moved: blocks must be [3, 4]"),
    (lambda c: c["family"].__setitem__("box", ["1", "0"]), "family: box [1, 0] is empty"),
    (lambda c: c["family"].__setitem__("resolution", "0"), "family: resolution must be > 0"),
    (lambda c: c.__setitem__("N", 4), "N: 4 is outside 5..1000"),
    (lambda c: c["moved"].__setitem__("s", "7/3"), "moved: the blocks move block 2: K3 entry (2, 2) of [2, 4, 5, 6] by 7/2; block 5: K3 entry (2, 2) of [2, 4, 5, 6] by 7/2, not the recorded entry (2, 2) of [2, 4, 5, 6] of blocks 2, 5 by 7/3"),
    (lambda c: c["moved"].__setitem__("entry", 3), "moved: the blocks move block 2: K3 entry (2, 2) of [2, 4, 5, 6] by 7/2; block 5: K3 entry (2, 2) of [2, 4, 5, 6] by 7/2, not the recorded entry (3, 3) of [2, 4, 5, 6] of blocks 2, 5 by 7/2"),
    (lambda c: c["moved"].__setitem__("piece", [2, 4, 5, 7]), "moved: the blocks move block 2: K3 entry (2, 2) of [2, 4, 5, 6] by 7/2; block 5: K3 entry (2, 2) of [2, 4, 5, 6] by 7/2, not the recorded entry (2, 2) of [2, 4, 5, 7] of blocks 2, 5 by 7/2"),
    (lambda c: c["moved"].__setitem__("s", "-7/2"), "moved: s must be > 0"),
    (lambda c: c["base"]["summary"].__setitem__("certified", False),
     "base certificate: summary: certified/c1/bounded_curvature disagree with the replayed claims (replay: c1 True, "
     "certified True)"),
    (lambda c: c.__setitem__("base", 3), "base: not a valence certificate of N"),
    (_seg(2, "to", "11294/1048576"), "segment 2: not admissible at an end"),
    (_seg(0, "to", "-209843/1048576"), "segment 0: the witness is not an admissible t outside"),
    (_seg(1, "from", "-1/8"), "segment 1: [-1/8, -209843/1048576] does not continue the segments at -52461/262144"),
    (_seg(3, "to", "5648/524288"), "segment 3: undecided over more than the resolution 1/1048576"),
    (_seg(4, "witness", "1/64"), "segment 4: the witness is not an admissible t outside"),
    (_seg(1, "verdict", "certified"), "segment 1: not admissible at an end"),
    (lambda c: c["segments"].pop(), "segments: they end at 5647/524288, not at the box's end 1/32"),
    (lambda c: c.__setitem__("segments", []), "segments: none recorded"),
    (lambda c: c["segments"][4].pop("witness"), "segment 4: missing 'witness'"),
    (lambda c: c["segments"][1].__setitem__("witness", "0"), "segment 1: unknown field(s) ['witness']"),
])
def test_forged_family_data_refused_by_name(edit, message):
    assert _failure(_edited(edit)) == message


def test_a_failing_segment_may_not_reach_an_a4_end():
    """N = 9, k = 3: the upper end t = 11/1920 is exact (a root lambda = 1/4, still certified there).  A
    'fails' segment starting at it is not admissible at its near end, but a4 vanishes there: refused.  From
    just above it, it replays."""
    r = analyse(NR, 3, (Fr(-1, 100), Fr(1, 100)), 9)
    content = json.loads(json.dumps(family_certificate(r)))
    segs = content["segments"]
    assert segs[-1]["verdict"] == "fails"
    segs[-2]["to"] = segs[-1]["from"] = "11/1920"
    assert _failure(copy.deepcopy(content)) == "segment 2: a4 vanishes on the segment (a root lambda = 1/4)"
    assert certify_valence(mode_scheme(NR, 3, Fr(11, 1920)), 9).certified is True     # why it must be refused
    segs[-2]["to"] = segs[-1]["from"] = str(Fr(11, 1920) + Fr(1, 10 ** 7))
    RF.verify_family_content(content)


def test_checker_admissibility_agrees_with_the_producer():
    """At random rational C and c = cos(2 pi k / N), the checker's Routh-Hurwitz signs and the producer's
    condition4.admissible agree (both exact)."""
    rng = random.Random(7)
    conds = hurwitz_cC()
    w = NR.weights(7)
    F = w.field
    for _ in range(60):
        k = rng.randrange(0, 7)
        c = F.cos_turns(Fr(k, 7))
        C = Fr(rng.randrange(-600, 600), 1000)
        assert RF._admissible(conds, [(c, F.zero, F.one)], C) == admissible(c, F(C))


@pytest.mark.parametrize("N", [5, 7])
def test_segment_points_as_ordinary_schemes(N):
    """A rational inside the certified segment certifies as an ordinary scheme; one inside each failing
    segment fails bounded_curvature_spectrum (with C1's claims still proven)."""
    segs = RF.verify_family_content(_content(N)).segments
    for p, q, verdict in segs:
        if verdict == "undecided":
            continue
        t = (p + q) / 2
        res = certify_valence(mode_scheme(NR, 2, t), N)
        results = {x["name"]: x["result"] for x in res.content["claims"]}
        assert res.certified is (verdict == "certified"), (t, res.reason)
        assert results["bounded_curvature_spectrum"] is (verdict == "certified")
        assert results["c1_spectrum"] is True and results["regularity"] is True


def test_verify_places_family_certificates(tmp_path, capsys):
    """certify verify replays a family certificate (by its schema) with the family replay; one under another
    name or N or outside a families folder, and a valence certificate in a family's folder, fail."""
    fam = tmp_path / "families" / "novara-romani-mode2"
    fam.mkdir(parents=True)
    shutil.copy(SHOWCASE / "N007.json", fam / "N007.json")
    assert verify_paths([str(tmp_path)]) == 0
    assert "OK   family novara-romani gamma mode k=2 N=7" in capsys.readouterr().out
    shutil.copy(SHOWCASE / "N007.json", fam / "N006.json")
    other = tmp_path / "families" / "novara-romani-mode3"
    other.mkdir()
    shutil.copy(SHOWCASE / "N005.json", other / "N005.json")
    shutil.copy(ROOT / "certificates" / "novara-romani" / "N005.json", fam / "N005.json")
    loose = tmp_path / "novara-romani"
    loose.mkdir()
    shutil.copy(SHOWCASE / "N007.json", loose / "N007.json")
    assert verify_paths([str(tmp_path)]) == 1
    out = capsys.readouterr().out
    assert out.count("not where the family novara-romani-mode2 N=7 belongs") == 2        # N006.json, and loose
    assert "not where the family novara-romani-mode2 N=5 belongs" in out                 # under mode3/
    assert ("N005.json: a certificate of scheme 'novara-romani' must be in a folder named novara-romani/ "
            "(found in novara-romani-mode2/)") in out                                   # a valence one among them
    assert "1 of 5 certificates verified" in out


def test_family_file_envelope(tmp_path):
    """The envelope is read by envelope.read_document: an edited file without a new hash is refused."""
    doc = json.loads((SHOWCASE / "N007.json").read_text())
    doc["certificate"]["family"]["box"] = ["-1/4", "1/16"]
    bad = tmp_path / "N007.json"
    bad.write_text(json.dumps(doc))
    with pytest.raises(CheckFailure, match="content_sha256 does not match"):
        RF.verify_family_file(bad)
    doc["content_sha256"] = content_hash(doc["certificate"])
    bad.write_text(json.dumps(doc))
    with pytest.raises(CheckFailure, match="segments: they end at 1/32, not at the box's end 1/16"):
        RF.verify_family_file(bad)


# ------------------------------------------------------------------ mutation run 8 (replay_family.py)


def _genuine(k, box, N, scheme=NR):
    return json.loads(json.dumps(family_certificate(analyse(scheme, k, box, N))))


def _fam(key, value):
    return lambda c: c["family"].__setitem__(key, value)


def _mov(key, value):
    return lambda c: c["moved"].__setitem__(key, value)


LONG = "s" * 70


@pytest.mark.parametrize("edit,message", [
    (lambda c: c.update({f"x{i}": 1 for i in range(5)} | {"k" * 40: 1}),
     "content: unknown field(s) ['kkkkkkkkkkkkkkkkkkkkkkkkkkkkkk', 'x0', 'x1', 'x2']"),
    (lambda c: c.__setitem__("schema", LONG), f"unknown schema {LONG[:60]!r} (expected certify-family/1)"),
    (lambda c: c.__setitem__("tool", []), "tool: expected an object, found list"),
    (lambda c: c["tool"].pop("version"), "tool: missing 'version'"),
    (lambda c: c.__setitem__("family", []), "family: expected an object, found list"),
    (lambda c: c["family"].__setitem__("x", 1), "family: unknown field(s) ['x']"),
    (_fam("kind", "k" * 40), f"family: kind {'k' * 30!r} is not one of ['beta-mode', 'gamma-mode', 'affine']"),
    (_fam("mode", "2"), "family: mode: expected an integer, found str"),
    (_fam("mode", 1), "family: mode: 1 is outside 2..7"),
    (_fam("mode", 8), "family: mode: 8 is outside 2..7"),
    (_fam("box", "x"), "family: box: expected a list, found str"),
    (_fam("box", ["0", "1", "2"]), "family: box: 3 entries, 2 required"),
    (_fam("box", [0, "1"]), "family: box (lower): expected a string, found int"),
    (_fam("box", ["x", "1"]), "family: box (lower): 'x' is not a rational 'p' or 'p/q'"),
    (_fam("box", ["0", 1]), "family: box (upper): expected a string, found int"),
    (_fam("box", ["0", "1" * 201]), "family: box (upper): a string of 201 characters exceeds the limit 200"),
    (_fam("resolution", 1), "family: resolution: expected a string, found int"),
    (_mov("x", 1), "moved: unknown field(s) ['x']"),
    (lambda c: c.__setitem__("moved", []), "moved: expected an object, found list"),
    (_mov("entry", "2"), "moved: entry: expected an integer, found str"),
    (_mov("entry", 43), "moved: entry: 43 is outside 0..42"),
    (_mov("entry", -1), "moved: entry: -1 is outside 0..42"),
    (_mov("entry", 0), "moved: the blocks move block 2: K3 entry (2, 2) of [2, 4, 5, 6] by 7/2; block 5: K3 entry (2, 2) of [2, 4, 5, 6] by 7/2, not the recorded entry (0, 0) of [2, 4, 5, 6] of blocks 2, 5 by 7/2"),
    (_mov("piece", "x"), "moved: piece: expected a list, found str"),
    (_mov("piece", [2, 4, 5]), "moved: piece: 3 entries, 4 required"),
    (_mov("piece", [2, 4, 5, "6"]), "moved: piece index 3: expected an integer, found str"),
    (_mov("piece", [2, 4, 5, 43]), "moved: piece index 3: 43 is outside 0..42"),
    (_mov("piece", [2, 4, 5, -1]), "moved: piece index 3: -1 is outside 0..42"),
    (_mov("piece", [2, 4, 5, 0]), "moved: the blocks move block 2: K3 entry (2, 2) of [2, 4, 5, 6] by 7/2; block 5: K3 entry (2, 2) of [2, 4, 5, 6] by 7/2, not the recorded entry (2, 2) of [2, 4, 5, 0] of blocks 2, 5 by 7/2"),
    (_mov("piece", [0, 4, 5, 6]), "moved: the blocks move block 2: K3 entry (2, 2) of [2, 4, 5, 6] by 7/2; block 5: K3 entry (2, 2) of [2, 4, 5, 6] by 7/2, not the recorded entry (2, 2) of [0, 4, 5, 6] of blocks 2, 5 by 7/2"),
    (_mov("s", 1), "moved: s: expected a string, found int"),
    (_mov("s", "0"), "moved: s must be > 0"),
    (_mov("s", "1/2"), "moved: the blocks move block 2: K3 entry (2, 2) of [2, 4, 5, 6] by 7/2; block 5: K3 entry (2, 2) of [2, 4, 5, 6] by 7/2, not the recorded entry (2, 2) of [2, 4, 5, 6] of blocks 2, 5 by 1/2"),
    (lambda c: c.__setitem__("segments", "x"), "segments: expected a list, found str"),
    (lambda c: c.__setitem__("segments", c["segments"] * 13), "segments: 65 entries exceed the limit 64"),
    (_seg(2, "verdict", "maybe"), "segment 2 verdict: 'maybe' is not one of ['certified', 'fails', 'undecided']"),
    (lambda c: c["segments"].__setitem__(2, []), "segment 2: expected an object, found list"),
    (lambda c: c["segments"][2].pop("to"), "segment 2: missing 'to'"),
    (_seg(0, "from", 0), "segment 0 from: expected a string, found int"),
    (_seg(0, "to", 0), "segment 0 to: expected a string, found int"),
    (_seg(0, "witness", 0), "segment 0 witness: expected a string, found int"),
    (_seg(1, "from", "-1/3"), "segment 1: [-1/3, -209843/1048576] does not continue the segments at -52461/262144"),
])
def test_family_records_refused_by_whole_message(edit, message):
    """Each datum of a family certificate, malformed, refused by its whole one-line message (kills the
    message, bound and length mutants of _keys, _t, _header, _moved_entry, _segments of run 8)."""
    assert _failure(_edited(edit)) == message


def test_k_at_half_the_valence_is_refused():
    """k = N/2 (blocks k and N - k are one) is outside the theorem: N = 6, mode 3 (kills _header 116)."""
    c = _content(6)
    c["family"]["mode"] = 3
    assert _failure(c) == "family: mode k = 3 is not below N/2 = 3"


def test_degenerate_box_and_single_segment_replay():
    """A box of one point, [0, 0], is one certified segment [0, 0]; a box inside the certified interval is
    one certified segment (kills _header 153, _segments 18, 84)."""
    for box in ((Fr(0), Fr(0)), (Fr(-1, 100), Fr(1, 1000))):
        got = RF.verify_family_content(_genuine(2, box, 7))
        assert got.segments == [(box[0], box[1], "certified")]


def _segs(*rows):
    return [{"from": str(p), "to": str(q), "verdict": v, **({"witness": str(w)} if w is not None else {})}
            for p, q, v, w in rows]


def test_failing_segments_are_checked_at_the_end_near_their_witness():
    """A failing segment that reaches into the admissible t is refused at the end next to its witness, on
    either side; a witness at the segment's own end is not outside it (kills _segments 129, 142, 143)."""
    c = _content(7)
    x_lo, x_hi = Fr(-209843, 1048576), Fr(11293, 1048576)
    y_hi, a, b = Fr(5647, 524288), Fr(-1, 4), Fr(1, 32)
    c["segments"] = _segs((a, x_lo, "fails", x_hi), (x_lo, x_hi, "certified", None), (x_hi, y_hi, "undecided", None),
                          (y_hi, b, "fails", x_hi))
    assert _failure(copy.deepcopy(c)) == f"segment 0: admissible at its end {x_lo}"
    c["segments"] = _segs((a, Fr(-52461, 262144), "fails", x_lo), (Fr(-52461, 262144), x_lo, "undecided", None),
                          (x_lo, x_hi, "certified", None), (x_hi, b, "fails", x_lo))
    assert _failure(copy.deepcopy(c)) == f"segment 3: admissible at its end {x_hi}"
    c["segments"][3]["witness"] = str(x_hi)
    assert _failure(copy.deepcopy(c)) == "segment 3: the witness is not an admissible t outside"


def test_base_that_replays_but_is_not_certified(tmp_path):
    """The divergent variant of the review (gamma_{2j} += (-1)^(j-1)/4) at N = 6: its own certificate
    replays, not certified; as the base of a family it is refused by name (kills _schemes 20)."""
    from forgery import divergent_scheme
    scheme = load_scheme(str(divergent_scheme(tmp_path)))
    base = certify_valence(scheme, 6)
    assert base.certified is False
    c = _content(6)
    c["base"] = json.loads(json.dumps(base.content))
    assert _failure(c) == f"base: {scheme.name} is not certified at N = 6"


def test_a_base_the_mode_cannot_be_added_to():
    """A certified base whose gamma default, 0 written as a difference of two 990-digit literals, is too long
    to take the mode's term (the grammar's 2000 characters): refused by name, the grammar's error shown
    (kills _schemes 30, 32, 40, 41, 45)."""
    from certify.api import scheme_from_dict
    long = copy.deepcopy(NR.data)
    long["valence"]["general"]["gamma"]["default"] = f"({'1' * 990} - {'1' * 990})"
    long["name"] = "nr-long"
    base = certify_valence(scheme_from_dict(long, "nr-long"), 7)
    assert base.certified is True
    c = _content(7)
    c["base"] = json.loads(json.dumps(base.content))
    msg = _failure(c)
    assert msg.startswith("family: the family at t = 1: [valence.general] gamma[default]: ") and "2000" in msg, msg


def _tiny(F):
    """cos(2 pi / 7) minus a rational within 2^-2200 of it: nonzero, below every enclosure the checker forms."""
    import mpmath
    with mpmath.workprec(2400):
        q = Fr(int(mpmath.nint(mpmath.cos(2 * mpmath.pi / 7) * mpmath.mpf(2) ** 2200)), 2 ** 2200)
    return F.cos_turns(Fr(1, 7)) - q, q


def test_interval_sign():
    """intervals.sign: 0 exactly, the sign of nonzero values, None where 2048 bits leave it undecided."""
    from certify.check.intervals import sign
    F = NR.weights(7).field
    x, _ = _tiny(F)
    assert not x.is_zero() and sign(x) is None
    assert [sign(v) for v in (F.zero, F(Fr(-1, 3)), F.cos_turns(Fr(1, 7)), -F.cos_turns(Fr(1, 7)))] == [0, -1, 1, -1]


def test_convexity_and_admissibility_primitives():
    """_convex refuses a condition of degree 2 in C, a D3 of degree 3 and a D3 whose C^2 coefficient is not
    negative (or undecided), each by its message; _admissible fails on an undecided sign (kills _convex 8,
    13, 14, 18, 26, 30, 41-48, _admissible 3, _sign 5)."""
    F = NR.weights(7).field
    c = F.cos_turns(Fr(2, 7))
    good = hurwitz_cC()
    RF._convex(good, c)
    tiny, q = _tiny(F)
    cases = [({**good, "a0": {(0, 2): Fr(1)}}, "condition a0 has degree 2 in C"),
             ({**good, "a3": {(0, 2): Fr(-1)}}, "condition a3 has degree 2 in C"),
             ({**good, "D3": {(0, 3): Fr(-1)}}, "condition D3 has degree 3 in C"),
             ({**good, "D3": {(0, 2): Fr(1)}}, "D3's C^2 coefficient is not negative"),
             ({**good, "D3": {(0, 1): Fr(1)}}, "D3's C^2 coefficient is not negative"),
             ({**good, "D3": {(0, 2): Fr(0)} | {(0, 0): Fr(1)}}, "D3's C^2 coefficient is not negative"),
             ({**good, "D3": {(1, 2): Fr(1), (0, 2): -q}}, "D3's C^2 coefficient: sign undecided by intervals")]
    for conds, message in cases:
        with pytest.raises(CheckFailure) as info:
            RF._convex(conds, F.cos_turns(Fr(1, 7)))
        assert str(info.value) == message
    with pytest.raises(CheckFailure) as info:
        RF._admissible({"x": {(1, 0): Fr(1), (0, 0): -q}}, [(F.cos_turns(Fr(1, 7)), F.zero, F.one)], Fr(0))
    assert str(info.value) == "condition x at t = 0: sign undecided by intervals"


def test_bases_outside_the_theorem():
    """A base certified through the Jacobian route but not reflection-symmetric (S_1 is not symmetric) and a
    base whose K3 already has the root 1/4 (Novara-Romani's mode 3 at the a4 end t = 11/1920, N = 9): both
    refused by name (kills _schemes 54, 57, 63-65, verify_family_content 36, 55-57)."""
    from certify.api import scheme_from_dict
    d = copy.deepcopy(NR.data)
    d["valence"]["general"]["gamma"]["2"] = "-9/256 + 1/100000"
    d["valence"]["general"]["gamma"]["3"] = "-1/100000"
    d["name"] = "nr-asym"
    base = certify_valence(scheme_from_dict(d, "nr-asym"), 7)
    assert base.certified is True and base.summary["regularity"]["route"] == "jacobian"
    c = _content(7)
    c["base"] = json.loads(json.dumps(base.content))
    assert _failure(c) == "family: S_1 is not real and reflection-symmetric"
    edge = certify_valence(mode_scheme(NR, 3, Fr(11, 1920)), 9)
    assert edge.certified is True
    c = _genuine(3, (Fr(-1, 100), Fr(1, 1000)), 9)
    c["base"] = json.loads(json.dumps(edge.content))
    assert _failure(c) == "moved: K3 of the scheme has the root 1/4"


def test_segment_without_a_verdict_and_the_ok_line_of_a_certified_certificate(capsys):
    """A segment without its verdict is refused by name (kills _segments 36: a KeyError instead); the OK line
    of a certified valence certificate says certified (kills _verify_one 27, 29, 30 of run 8b)."""
    assert _failure(_edited(lambda c: c["segments"][2].pop("verdict"))) == "segment 2: missing 'verdict'"
    path = ROOT / "certificates" / "novara-romani" / "N005.json"
    assert verify_paths([str(path)]) == 0
    assert capsys.readouterr().out.splitlines() == [
        f"OK   novara-romani N=5 {path}: certified [scheme file: matches]", "1 of 1 certificates verified"]


def _beta(N=7, box=(Fr(-10), Fr(10))):
    return json.loads(json.dumps(family_certificate(analyse(NR, 2, box, N, family="beta"))))


@pytest.mark.parametrize("edit,message", [
    (lambda c: c["moved"].__setitem__("entry", 2), "moved: unknown field(s) ['entry']"),
    (lambda c: c["moved"].__setitem__("blocks", [2, 4]), "moved: blocks must be [2, 5]"),
    (lambda c: c["segments"].append(dict(c["segments"][0])), "segments: 2 entries, 1 required"),
    (lambda c: c["segments"][0].__setitem__("verdict", "fails"),
     "segments: with no moving K3, one certified segment, the box [-10, 10]"),
    (lambda c: c["segments"][0].__setitem__("to", "11"), "segments: with no moving K3, one certified segment, the box [-10, 10]"),
    (lambda c: c["segments"][0].__setitem__("x", 1), "segment 0: unknown field(s) ['x']"),
    (lambda c: c["family"].__setitem__("kind", "gamma-mode"), "moved: missing 'entry'"),
    (lambda c: c["family"].__setitem__("mode", 3), "moved: blocks must be [3, 4]"),
])
def test_beta_family_forgeries(edit, message):
    c = _beta()
    edit(c)
    assert _failure(c) == message


def test_beta_family_replays():
    got = RF.verify_family_content(_beta())
    assert got.folder == "novara-romani-beta-mode2" and got.segments == [(Fr(-10), Fr(10), "certified")]
    assert got.delta_sha256 is None                       # a mode has no Delta (kills FamilyCheck.__init__ 10, run 9c)
    assert got.from_source is False                       # nor a source file (kills FamilyCheck.__init__ 1, run 9d)
    assert got.line() == "OK family novara-romani beta mode k=2 N=7: certified [-10, 10]"


class _FakeBlock:
    """A 43x43 block with the given nonzero entries {(i, j): value} (the diagonal 1/8 unless given)."""

    def __init__(self, entries):
        self.entries = {(i, i): Fr(1, 8) for i in range(43)} | entries
        self.support = [sorted(j for (r, j), v in self.entries.items() if r == i and v != 0) for i in range(43)]

    def entry(self, i, j):
        return self.entries.get((i, j), Fr(0))

    def size(self):
        return 43


@pytest.mark.parametrize("moved,message", [
    ({(0, 1): Fr(1), (1, 0): Fr(1)}, "block 2: the moving entries join pieces"),
    ({(0, 0): Fr(1, 4)}, "block 2: the moving entry (0, 0) lies in a piece of 1 indices"),
    ({(0, 0): Fr(1, 4), (1, 1): Fr(1, 4)}, "block 2: entries inside its pieces move"),
    ({(0, 1): Fr(1)}, None),                              # a coupling between two pieces: allowed
])
def test_couplings_step_on_made_up_blocks(monkeypatch, moved, message):
    """The classification on made-up blocks, for a beta mode: entries of block 2 (and 5) that merge two
    pieces, or that lie inside one, are refused; a coupling between pieces is accepted; another block that
    moves, or block 1, is refused."""
    def fake(w, nu):
        return _FakeBlock(moved if (w == "w1" and nu in (2, 5)) else {})
    monkeypatch.setattr(RF, "fourier_block", fake)
    c = _beta()
    if message is None:
        assert RF._mode_blocks(c, "w0", "w1", 7, 2, "beta") == []
    else:
        with pytest.raises(CheckFailure) as info:
            RF._mode_blocks(c, "w0", "w1", 7, 2, "beta")
        assert str(info.value) == message
    for nu, message in ((3, "moved: the blocks move block 3: couplings, not only couplings of blocks 2, 5"),
                        (1, "block 1 moves with t"), (6, "block 6 moves with t")):
        monkeypatch.setattr(RF, "fourier_block", lambda w, v: _FakeBlock({(0, 1): Fr(1)} if w == "w1" and v == nu else {}))
        with pytest.raises(CheckFailure) as info:
            RF._mode_blocks(c, "w0", "w1", 7, 2, "beta")
        assert str(info.value) == message


def test_a_forged_family_certificate_in_place_fails_the_run(tmp_path, capsys):
    """A family certificate in its place whose content is edited and re-hashed: a FAIL line naming the family
    folder, N and the reason, and exit status 1 (kills _verify_family_one 7, 8 of run 8e)."""
    fam = tmp_path / "families" / "novara-romani-mode2"
    fam.mkdir(parents=True)
    doc = json.loads((SHOWCASE / "N007.json").read_text())
    doc["certificate"]["moved"]["s"] = "7/3"
    doc["content_sha256"] = content_hash(doc["certificate"])
    path = fam / "N007.json"
    path.write_text(json.dumps(doc))
    assert verify_paths([str(tmp_path)]) == 1
    assert capsys.readouterr().out.splitlines() == [
        f"FAIL family novara-romani-mode2 N=7 {path}: moved: the blocks move block 2: K3 entry (2, 2) of [2, 4, 5, 6] by 7/2; block 5: K3 entry (2, 2) of [2, 4, 5, 6] by 7/2, not the recorded entry (2, 2) of [2, 4, 5, 6] of blocks 2, 5 by 7/3",
        "0 of 1 certificates verified"]
