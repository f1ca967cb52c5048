"""Fourier blocks S-hat_nu of the local subdivision matrix (Section 3, eqs. (3.1)-(3.3)).

The local subdivision matrix S^[N] of size 42N+1 maps the 42 points of each sector
(rings 1..6, :data:`certify.model.topology.POINTS`) and the centre to their refined
positions.  It is block-circulant, and its discrete Fourier transform gives the
43x43 blocks

    S-hat_nu = sum_k R_k omega^(k nu),   omega = exp(2 pi i / N),

where R_k holds the weights with which a fine point of sector 0 uses the coarse
points of sector k (docs/reading-notes.md section 1).  The centre row of S-hat_nu is
(delta_{nu,0}, 0, ..., 0) and its centre column is w delta_{nu,0} (3.3).  The spectrum of
S^[N] is the union of the spectra of the blocks, less one zero (the centre entry
w_{0,nu} = 0) of each block nu != 0.

All entries are exact elements of the weights' field Q(zeta_M) (N | M).  A block is
a :class:`Block`: dense rows of field elements plus the sparsity pattern, which is
structural (an entry is zero exactly when ``is_zero()`` says so).
"""

import math
from dataclasses import dataclass

from flint import acb_mat, ctx, fmpq_poly, fmpz_poly

from .poly import element, reduce_mod_phi
from .topology import CENTRE, INDEX, POINTS, stencil

__all__ = ["Block", "FourierBlocks", "dependency_pieces", "fourier_block", "fourier_blocks", "fourier_sums",
           "full_matrix", "SIZE"]

SIZE = len(POINTS) + 1  # 43
_COMMON_TERMS = 4        # sums of at least this many shifted polynomials are added over a common denominator


def _resolve(weight, weights):
    if isinstance(weight, tuple):
        family, j = weight
        return weights.values[family][j - 1]
    return weights.field(weight)


def _sector_stencils(weights):
    """For each fine point of sector 0 (43-vector order, centre first): [(value, k, column)]."""
    N = weights.N
    rows = [[(weights.field.one, 0, 0)]]  # the centre is interpolated
    for x, y in POINTS:
        terms = []
        for w, (k, p) in stencil(x, y, N):
            terms.append((_resolve(w, weights), k % N, 0 if p == CENTRE else INDEX[p]))
        rows.append(terms)
    return rows


@dataclass(frozen=True)
class Block:
    """One exact 43x43 Fourier block S-hat_nu.  ``support[i]``: the columns j of the exactly nonzero
    entries of row i (decided by ``is_zero``; computed from the rows when not given)."""

    N: int
    nu: int
    field: object
    rows: tuple  # rows[i][j]: exact entry
    support: tuple = None

    def __post_init__(self):
        if self.support is None:
            object.__setattr__(self, "support", tuple(tuple(j for j, e in enumerate(row) if not e.is_zero())
                                                      for row in self.rows))

    def entry(self, i, j):
        return self.rows[i][j]

    def nonzero(self, i, j):
        return not self.rows[i][j].is_zero()

    def size(self):
        return len(self.rows)

    def rows_not_summing_to_one(self):
        """The rows i whose entries do not sum to 1 exactly (for S-hat_0: the constant vector is the
        eigenvector of 1 iff there are none; Section 5.2).  The entries' reduced polynomials are added (a sum
        of reduced elements is reduced) and compared with the polynomial 1."""
        zero, unit = self.field.zero.poly, self.field.one.poly
        return [i for i, row in enumerate(self.rows) if sum((x.poly for x in row), zero) != unit]

    def submatrix(self, indices):
        return [[self.rows[i][j] for j in indices] for i in indices]

    def to_acb_mat(self, prec):
        """An acb_mat whose balls contain the exact entries (computed at prec bits)."""
        with ctx.workprec(prec):
            return acb_mat([[e.to_acb(prec) for e in row] for row in self.rows])


def dependency_pieces(block, indices=None):
    """Strongly connected components ("pieces") of a block's dependency graph, dependencies first.

    Nodes are ``indices`` (default: all 43); i depends on j when entry (i, j) is exactly
    nonzero (edges leaving ``indices`` are ignored).  Tarjan's algorithm emits a component only
    after every component it depends on, so in this order the block restricted to ``indices``
    is block-lower-triangular.  Each piece is a sorted list of indices.
    """
    nodes = list(range(block.size()) if indices is None else indices)
    inside = set(nodes)
    succ = {i: [j for j in block.support[i] if j in inside] for i in nodes}
    index, low, on_stack, stack, out = {}, {}, set(), [], []

    def visit(v):  # recursion depth <= 43
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in succ[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            piece = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                piece.append(w)
                if w == v:
                    break
            out.append(sorted(piece))

    for v in nodes:
        if v not in index:
            visit(v)
    return out


def _summands(terms):
    """The terms [(k, p_k)] (rational polynomials p_k, fmpq_poly) prepared for :func:`_shifted_sum`:
    (None, terms) when they are few (fewer than _COMMON_TERMS), else (L, [(k, Z_k)]) with L the least
    common denominator of the p_k and Z_k = L p_k integer polynomials (fmpz_poly), so that
    sum_k p_k x^(s_k) = (sum_k Z_k x^(s_k)) / L exactly for any shifts s_k (a sum of integer
    polynomials needs no gcd of denominators)."""
    if len(terms) < _COMMON_TERMS:
        return None, terms
    L = 1
    for _, p in terms:
        L = math.lcm(L, int(p.denom()))
    return L, [(k, p.numer() * (L // int(p.denom()))) for k, p in terms]


def _shifted_sum(summands, shift, M):
    """sum_k p_k x^(shift k mod M), exactly (a rational polynomial, fmpq_poly), for summands =
    :func:`_summands` of the terms [(k, p_k)]: the same polynomial as the sum of the shifted p_k."""
    L, terms = summands
    if L is None:
        raw = fmpq_poly()
        for k, p in terms:
            s = shift * k % M
            raw = raw + p.left_shift(s) if s else raw + p
        return raw
    raw = fmpz_poly()
    for k, z in terms:
        s = shift * k % M
        raw += z.left_shift(s) if s else z
    return fmpq_poly(raw, L)


def _grouped_terms(weights, stencils=None):
    """Per row i, in column order: (j, value, terms) with terms = :func:`_summands` of
    [(k, polynomial in zeta of R_k[i][j])], R_k[i][j] the sum of the weights of the stencil terms
    (value, k, j); ``value`` is that sum when it does not depend on nu (only sector k = 0
    contributes), else None.  The centre column (j = 0) is the sum over all sectors (it is used for
    nu = 0 only, (3.3))."""
    stencils = stencils or _sector_stencils(weights)
    out = []
    for terms in stencils:
        cols = {}
        for value, k, col in terms:
            by_k = cols.setdefault(col, {})
            key = 0 if col == 0 else k
            by_k[key] = by_k[key] + value if key in by_k else value
        out.append([(col, by_k[0] if set(by_k) == {0} else None, _summands([(k, v.poly) for k, v in by_k.items()]))
                    for col, by_k in sorted(cols.items())])
    return out


def _layout(weights, grouped):
    """Per row of the grouped terms (:func:`_grouped_terms`): (rows, nonzero, variable), the parts of the
    row that do not depend on nu formed once.  ``rows[0]`` (nu = 0) and ``rows[1]`` (nu != 0) are the
    row with the nu-independent entries in place and zero elsewhere (the centre column is used for
    nu = 0 only, (3.3)); ``nonzero[0]``, ``nonzero[1]`` their exactly nonzero columns (``is_zero``);
    ``variable``: [(column, summands)] of the entries that depend on nu."""
    zero = weights.field.zero
    out = []
    for cols in grouped:
        rows, nonzero = ([zero] * SIZE, [zero] * SIZE), ([], [])
        variable = []
        for col, value, terms in cols:
            if value is None:
                variable.append((col, terms))
                continue
            for t in (0, 1):
                if col or t == 0:
                    rows[t][col] = value
                    if not value.is_zero():
                        nonzero[t].append(col)
        out.append((rows, nonzero, variable))
    return out


def _block_from_terms(weights, nu, layout):
    """S-hat_nu from the row layout (:func:`_layout`): entry (i, j) = sum_k R_k[i][j] omega^(k nu),
    omega^(k nu) = zeta_M^(k shift), shift = nu M / N; each product by a power of zeta is a shift of
    the polynomial in zeta, the sum is reduced once modulo Phi_M (:func:`certify.model.poly.element`):
    the same exact entry as the sum of field products.  ``support[i]`` lists, in column order, the
    columns whose entry is exactly nonzero (``is_zero``), as :class:`Block` would compute it."""
    N, F = weights.N, weights.field
    M, shift = F.M, F.M // N * nu % F.M
    number, degree, t = type(F.zero), F.degree, 0 if nu == 0 else 1
    rows, support = [], []
    for fixed, fixed_nonzero, variable in layout:
        row = list(fixed[t])
        nonzero = list(fixed_nonzero[t])
        for col, terms in variable:
            raw = _shifted_sum(terms, shift, M)
            entry = row[col] = number(F, raw if raw.degree() < degree else reduce_mod_phi(F, raw))  # = element(F, raw)
            if not entry.is_zero():
                nonzero.append(col)
        rows.append(tuple(row))
        support.append(tuple(sorted(nonzero)))
    return Block(N, nu, F, tuple(rows), tuple(support))


def fourier_block(weights, nu, stencils=None):
    """The exact block S-hat_nu of the scheme's weights at valence weights.N."""
    return _block_from_terms(weights, nu, _layout(weights, _grouped_terms(weights, stencils)))


def fourier_sums(weights, family, nus=None):
    """[X_nu for nu in nus] (default nu = 0..N-1) with X_nu = sum_j w_j omega^((j-1) nu), the A_nu, B_nu,
    C_nu of (3.2) for family alpha, beta, gamma, exactly: each term is the polynomial in zeta of w_j
    shifted by (j-1) nu M/N, and the sum is reduced once modulo Phi_M (the same elements as the
    sums of field products)."""
    N, F = weights.N, weights.field
    M, step = F.M, F.M // N
    terms = _summands([(j, w.poly) for j, w in enumerate(weights.values[family]) if not w.is_zero()])
    return [element(F, _shifted_sum(terms, step * nu % M, M)) for nu in (range(N) if nus is None else nus)]


class FourierBlocks:
    """The blocks S-hat_0 .. S-hat_{N-1} as a sequence, each built on first use and kept."""

    def __init__(self, weights):
        self.weights = weights
        self._layout = _layout(weights, _grouped_terms(weights))
        self._blocks = {}

    def __len__(self):
        return self.weights.N

    def __getitem__(self, nu):
        if not 0 <= nu < self.weights.N:
            raise IndexError(nu)
        if nu not in self._blocks:
            self._blocks[nu] = _block_from_terms(self.weights, nu, self._layout)
        return self._blocks[nu]

    def __iter__(self):
        return (self[nu] for nu in range(len(self)))


def fourier_blocks(weights):
    """All blocks S-hat_0 .. S-hat_{N-1} (a :class:`FourierBlocks`: built lazily, on first use)."""
    return FourierBlocks(weights)


def full_matrix(weights):
    """The exact (42N+1)-square local subdivision matrix S^[N] (rows of field elements).

    Index 0 is the centre; point i (1-based in POINTS order) of sector s has index
    1 + 42 s + (i - 1).
    """
    N, F = weights.N, weights.field
    n = len(POINTS)
    size = 1 + n * N
    rows = [[F.zero] * size for _ in range(size)]
    rows[0][0] = F.one
    stencils = _sector_stencils(weights)
    for s in range(N):
        for i, terms in enumerate(stencils[1:], start=1):
            r = 1 + n * s + (i - 1)
            for value, k, col in terms:
                c = 0 if col == 0 else 1 + n * ((s + k) % N) + (col - 1)
                rows[r][c] = rows[r][c] + value
    return rows
