"""Which valences of a request a scheme skips, said once per scheme (the main job and the frontier).

>>> show_valences([3, 5, 6, 7, 9])
'3, 5..7, 9'
"""

__all__ = ["show_valences", "skip_notes"]


def show_valences(ns):
    """Sorted distinct valences as runs: [3, 5, 6, 7] -> '3, 5..7' (the inverse of ``--N``'s syntax)."""
    runs = []
    for n in sorted(set(ns)):
        if runs and runs[-1][1] == n - 1:
            runs[-1][1] = n
        else:
            runs.append([n, n])
    return ", ".join(f"{a}" if a == b else f"{a}..{b}" for a, b in runs)


def skip_notes(scheme, valences):
    """(the valences of ``valences`` that ``scheme`` defines, one note per kind of skip): N = 4 when the
    file does not define it explicitly (the regular valence), and the valences it gives no weights for,
    listed as runs in one line."""
    kept, undefined, regular = [], [], False
    for N in valences:
        if N == 4 and 4 not in scheme.explicit_valences():
            regular = True
        elif not scheme.defines(N):
            undefined.append(N)
        else:
            kept.append(N)
    notes = [f"{scheme.name}: N = 4 is the regular valence; skipped"] if regular else []
    if undefined:
        notes.append(f"{scheme.name}: no weights for N = {show_valences(undefined)}; skipped")
    return kept, notes
