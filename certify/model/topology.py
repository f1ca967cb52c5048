"""Sector topology and stencils of the local subdivision matrix (docs/reading-notes.md section 1).

Grid points of sector s are (x, y) with x >= 1, y >= 0 in that sector's coordinates;
the centre P0 is the origin.  :func:`normalize` maps any (x, y) written in one
sector's coordinates to (sector offset, point) by the rules of docs/reading-notes.md section 1.
The 42 points with 1 <= x <= 6, 0 <= y <= 6 of one sector, ring by ring, are
:data:`POINTS` (the order of v_1..v_42 in step 4 of Section 5.3); index 0 is the
centre in every 43-vector.

:func:`stencil` gives, for a fine point of sector 0, the coarse points it depends on
and their weights: the regular rules (2.1)-(2.2) everywhere except the edge rule
E_N (2.4) at fine (1, 0) and the face rule F_N (2.6) at fine (1, 1).

>>> POINTS[:6]
[(1, 0), (1, 1), (2, 0), (2, 1), (2, 2), (1, 2)]
>>> normalize(-1, 0)          # (-1, 0) of sector s is the ray point (1, 0) of sector s+2
(2, (1, 0))
>>> normalize(2, -1)          # P_{-2N} = (1, 2) of sector N-1
(-1, (1, 2))
"""

from fractions import Fraction

__all__ = ["CENTRE", "POINTS", "INDEX", "RINGS", "normalize", "stencil", "weight_symbol"]

CENTRE = (0, 0)
RINGS = 6


def _ring_points(k):
    return [(k, y) for y in range(k)] + [(x, k) for x in range(k, 0, -1)]


POINTS = [p for k in range(1, RINGS + 1) for p in _ring_points(k)]
INDEX = {p: i + 1 for i, p in enumerate(POINTS)}  # position in a 43-vector (0 = centre)

EDGE4 = (Fraction(-1, 16), Fraction(9, 16), Fraction(9, 16), Fraction(-1, 16))  # (2.1)


def normalize(x, y):
    """Map (x, y) of sector 0's coordinates to (k, (x', y')): the point (x', y') of sector k.

    The centre maps to (0, CENTRE).  Raises ValueError for points with x < 0 and y < 0,
    which no stencil of the class uses.
    """
    if x < 0 and y < 0:
        raise ValueError(f"grid point ({x}, {y}) lies in no neighbouring sector")
    k = 0
    while not (x >= 1 and y >= 0):
        if (x, y) == (0, 0):
            return 0, CENTRE
        if x <= 0 and y >= 0:
            k, x, y = k + 1, y, -x
        else:
            k, x, y = k - 1, -y, x
    return k, (x, y)


def weight_symbol(family, j):
    """A symbolic weight of the extraordinary rules: ('alpha', j), ('beta', j) or ('gamma', j)."""
    return (family, j)


def _edge_rule(N):
    """E_N (2.4): -1/16 P_{-1} + 9/16 P0 + sum_j alpha_{2j-1} P_{2j-1}; P_{2j-1} = (1,0) of sector j-1."""
    terms = [(Fraction(-1, 16), (0, (2, 0))), (Fraction(9, 16), (0, CENTRE))]
    terms += [(weight_symbol("alpha", j), (j - 1, (1, 0))) for j in range(1, N + 1)]
    return terms


def _face_rule(N):
    """F_N (2.6) for the face P0 P1 P2 P3 (also (2.5) at N = 3, with P_{-2N} read as (1,2) of sector N-1)."""
    c, e = Fraction(1, 256), Fraction(-9, 256)
    terms = [(c, (0, (2, 2))), (c, (1, (2, 1))), (c, ((N - 1), (1, 2))),  # P_{-3}, P_{-6}, P_{-2N}
             (Fraction(81, 256), (0, CENTRE)),
             (e, (0, (2, 0))), (e, (0, (2, 1))), (e, (0, (1, 2))), (e, (1, (2, 0)))]  # P_{-1,-2,-4,-5}
    terms += [(weight_symbol("beta", j), (j - 1, (1, 0))) for j in range(1, N + 1)]
    terms += [(weight_symbol("gamma", j), (j - 1, (1, 1))) for j in range(1, N + 1)]
    return terms


def _located(points_weights):
    return [(w, normalize(x, y)) for w, (x, y) in points_weights]


def stencil(x, y, N):
    """Stencil of the fine point (x, y) of sector 0 (fine-grid coordinates, x >= 1, y >= 0).

    Returns a list of (weight, (k, point)): weight a Fraction or a :func:`weight_symbol`,
    and the coarse point ``point`` of sector k (k is an offset, not reduced mod N;
    ``point`` is CENTRE for P0).  Terms on the same coarse point are not merged.
    """
    if (x, y) == (1, 0):
        return _edge_rule(N)
    if (x, y) == (1, 1):
        return _face_rule(N)
    if x % 2 == 0 and y % 2 == 0:                       # old vertex: interpolation
        return _located([(Fraction(1), (x // 2, y // 2))])
    if y % 2 == 0:                                      # edge in x direction, 4-point rule (2.1)
        a, b = (x - 1) // 2, y // 2
        return _located([(w, (a - 1 + t, b)) for t, w in enumerate(EDGE4)])
    if x % 2 == 0:                                      # edge in y direction
        a, b = x // 2, (y - 1) // 2
        return _located([(w, (a, b - 1 + t)) for t, w in enumerate(EDGE4)])
    a, b = (x - 1) // 2, (y - 1) // 2                   # face: tensor product (2.2)
    return _located([(wx * wy, (a - 1 + s, b - 1 + t))
                     for s, wx in enumerate(EDGE4) for t, wy in enumerate(EDGE4)])
