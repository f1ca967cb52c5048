"""The control nets of the characteristic map (Section 5.3, steps 5-7; docs/reading-notes.md section 3): which
grid points form the 6x6 net of each of the 12 patches of sector 0, and the 24 checks.

Pure topology: no numbers.  Shared by the producer and the checker (the specification).

V (7x6) has row i = grid y = i - 1 and column j = grid x = j (1-based, the matrix of
step 4); a grid point of sector k has the value omega^k times its sector-0 entry
(omega = exp(2 pi i / N)); the centre is 0; x = Re, y = Im.  The 12 patches of sector 0
are the faces [a, a+1] x [b, b+1], 0 <= a, b <= 3, max(a, b) >= 2, in the order
:data:`PATCHES`; the 6x6 control net of face (a, b) is net[m][n] = value at grid
(x, y) = (a - 2 + n, b - 2 + m), m = row = grid y (the "u direction" of Remark 5.3),
n = column = grid x, points outside sector 0 mapped by :func:`certify.model.topology.normalize`.
The 24 checks of a valence are :data:`CHECKS` = (patch, 'x') and (patch, 'y') for each patch.

>>> PATCHES[:3], len(CHECKS)
([(0, 2), (0, 3), (1, 2)], 24)
>>> net_layout(2, 2)[0][:2]      # grid (0, 0) is the centre, grid (1, 0) is v_1 of sector 0
[(0, 0), (0, 1)]
"""

from functools import lru_cache

from .topology import CENTRE, INDEX, POINTS, normalize

__all__ = ["V37", "N_POINTS", "PATCHES", "CHECKS", "layout", "net_layout", "net_keys"]

V37 = INDEX[(6, 6)]          # 37: the normalising entry
N_POINTS = len(POINTS)      # 42
PATCHES = [(a, b) for a in range(4) for b in range(4) if max(a, b) >= 2]
CHECKS = [(patch, coord) for patch in PATCHES for coord in ("x", "y")]


@lru_cache(maxsize=None)
def layout(a, b):
    """The net of face (a, b) as a tuple of 6 rows of (k, idx) (see :func:`net_layout`), cached."""
    out = []
    for m in range(6):
        row = []
        for n in range(6):
            k, p = normalize(a - 2 + n, b - 2 + m)
            row.append((0, 0) if p == CENTRE else (k, INDEX[p]))
        out.append(tuple(row))
    return tuple(out)


def net_layout(a, b):
    """net[m][n] = (k, idx): the net point (m, n) of face (a, b) is entry idx of sector k.

    Grid (x, y) = (a - 2 + n, b - 2 + m) mapped by :func:`certify.model.topology.normalize`;
    k is a sector offset (not reduced mod N); idx is the 43-vector index (0 = centre, then k = 0).
    """
    return [list(row) for row in layout(a, b)]


@lru_cache(maxsize=None)
def net_keys():
    """All (k, idx) pairs used by the 12 nets, sorted (sector offsets -1..2)."""
    return tuple(sorted({key for (a, b) in PATCHES for row in layout(a, b) for key in row}))
