"""Skipped valences are said once per scheme, as runs (certify.valences)."""

from certify.cli import parse_valences
from certify.model.scheme import load_scheme
from certify.valences import show_valences, skip_notes


def test_show_valences_runs():
    assert show_valences([]) == ""
    assert show_valences([7]) == "7"
    assert show_valences([9, 3, 5, 6, 7, 7]) == "3, 5..7, 9"
    assert show_valences(range(3, 501)) == "3..500"
    ns = [3, 5, 6, 7, 10, 12, 13]
    assert parse_valences(show_valences(ns)) == ns          # what the note says can be typed back as --N


def test_skip_notes_one_line_per_kind():
    regular = load_scheme("regular")
    kept, notes = skip_notes(regular, [3, 4, 5, 6, 7, 50])
    assert kept == [4] and notes == ["regular: no weights for N = 3, 5..7, 50; skipped"]
    nr = load_scheme("novara-romani")
    kept, notes = skip_notes(nr, [3, 4, 5])
    assert kept == [3, 5] and notes == ["novara-romani: N = 4 is the regular valence; skipped"]
    assert skip_notes(nr, [5, 6]) == ([5, 6], [])
