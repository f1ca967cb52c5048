"""Fail-closed on random edits: a family certificate (each kind: mode, beta mode, affine with block 0, from a
[parameters] file, two-parameter box) with one datum of its family record replaced by a hostile value
(wrong type, huge or negative number, malformed rational, expression, empty or long container) is refused
with a CheckFailure, never another exception, and never accepted unless it is unchanged.  Not edited: the
embedded base certificate (the valence checker's own tests edit it; its replay is computed once per file)
and an affine family's name, a label (another safe name is accepted and shown in the OK line, with Delta's
digest).  Removing an optional datum (``source``, a source's ``depth``) is not an edit here either: the
certificate then claims less, and is accepted."""

import copy
import json
import random
from pathlib import Path

import pytest

import certify.check.verify as V
from certify.check import replay_family as RF
from certify.check.errors import CheckFailure

ROOT = Path(__file__).resolve().parent.parent
FILES = ["novara-romani-mode2/N005.json", "novara-romani-beta-mode2/N007.json", "novara-romani-transfer/N005.json",
         "novara-romani-t/N006.json", "novara-romani-tu/N007.json"]
HOSTILE = [None, True, 0, -1, 2 ** 70, -2 ** 70, 1.5, float("nan"), "", "x", "1/0", "-1/3", "9" * 500, [], {},
           [0] * 5, {"a": 1}, "t", "u", [None], ["0", "1"], ["1", "0"], "cos(pi/3)", "2^10^10"]


def _places(obj, prefix=()):
    """Every path into the record except the embedded base certificate (first 50 items of a list)."""
    if prefix and prefix != ("family", "name"):
        yield prefix
    items = obj.items() if isinstance(obj, dict) else enumerate(obj[:50]) if isinstance(obj, list) else ()
    for key, value in items:
        if prefix or key != "base":
            yield from _places(value, prefix + (key,))


@pytest.mark.parametrize("name", FILES)
def test_random_edits_of_a_family_record_are_refused(name, monkeypatch):
    content = json.loads((ROOT / "certificates" / "families" / name).read_text())["certificate"]
    base = content["base"]
    replayed = V.verify_content(base)
    original = V.verify_content
    monkeypatch.setattr(V, "verify_content", lambda b: replayed if b == base else original(b))
    rng = random.Random(name)
    places = list(_places(content))
    for _ in range(40):
        edited = copy.deepcopy({k: v for k, v in content.items() if k != "base"})
        edited["base"] = base
        place, value = rng.choice(places), copy.deepcopy(rng.choice(HOSTILE))
        parent = edited
        for key in place[:-1]:
            parent = parent[key]
        parent[place[-1]] = value
        try:
            RF.verify_family_content(edited)
        except CheckFailure as exc:
            assert "\n" not in str(exc) and str(exc)
        else:
            assert edited == content, (place, value)
