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
    (lambda c: c["family"].__setitem__("kind", "beta-mode"), "family: kind 'beta-mode' is not gamma-mode"),
    (lambda c: c["family"].__setitem__("mode", 4), "family: mode k = 4 is not below N/2 = 7/2"),
    (lambda c: c["family"].__setitem__("mode", 3), "moved: blocks must be [3, 4]"),
    (lambda c: c["family"].__setitem__("box", ["1", "0"]), "family: box [1, 0] is empty"),
    (lambda c: c["family"].__setitem__("resolution", "0"), "family: resolution must be > 0"),
    (lambda c: c.__setitem__("N", 4), "N: 4 is outside 5..1000"),
    (lambda c: c["moved"].__setitem__("s", "7/3"), "block 2: entry (2, 2) does not move by s"),
    (lambda c: c["moved"].__setitem__("entry", 3), "block 2: entry (2, 2) moves with t"),
    (lambda c: c["moved"].__setitem__("piece", [2, 4, 5, 7]), "moved: [2, 4, 5, 7] is not a piece of block 2"),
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
        assert RF._admissible(conds, c, F.zero, F.one, C) == admissible(c, F(C))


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
    """certify verify dispatches families/<name>/NXXX.json to the family replay; a family certificate under
    another name or N, a valence certificate in a families folder and a family certificate outside one fail."""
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
    assert "not where the family novara-romani-mode2 N=7 belongs" in out
    assert "not where the family novara-romani-mode2 N=5 belongs" in out
    assert "FAIL family novara-romani-mode2 N=5" in out and "unknown schema 'certify-certificate/1'" in out
    assert "unknown schema 'certify-family/1' (expected certify-certificate/1)" in out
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
