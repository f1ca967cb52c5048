"""Fourier blocks S-hat_nu of the local subdivision matrix (Section 3, eqs. (3.1)-(3.3)).

The local subdivision matrix S^[N] of size 42N+1 maps the 42 points of each sector
(rings 1..6, :data:`certify.topology.POINTS`) and the centre to their refined
positions.  It is block-circulant, and its discrete Fourier transform gives the
43x43 blocks

    S-hat_nu = sum_k R_k omega^(k nu),   omega = exp(2 pi i / N),

where R_k holds the weights with which a fine point of sector 0 uses the coarse
points of sector k (NOTES section 1).  The centre row of S-hat_nu is
(delta_{nu,0}, 0, ..., 0) and its centre column is w delta_{nu,0} (3.3).  The spectrum of
S^[N] is the union of the spectra of the blocks, less one zero (the centre entry
w_{0,nu} = 0) of each block nu != 0.

All entries are exact elements of the weights' field Q(zeta_M) (N | M).  A block is
a :class:`Block`: dense rows of field elements plus the sparsity pattern, which is
structural (an entry is zero exactly when ``is_zero()`` says so).
"""

from dataclasses import dataclass

from flint import acb_mat, ctx

from .topology import CENTRE, INDEX, POINTS, stencil

__all__ = ["Block", "FourierBlocks", "dependency_pieces", "fourier_block", "fourier_blocks", "full_matrix", "SIZE"]

SIZE = len(POINTS) + 1  # 43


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
    """One exact 43x43 Fourier block S-hat_nu."""

    N: int
    nu: int
    field: object
    rows: tuple  # rows[i][j]: exact entry

    def entry(self, i, j):
        return self.rows[i][j]

    def nonzero(self, i, j):
        return not self.rows[i][j].is_zero()

    def size(self):
        return len(self.rows)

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
    succ = {i: [j for j in nodes if j in inside and not block.rows[i][j].is_zero()] for i in nodes}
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


def fourier_block(weights, nu, stencils=None):
    """The exact block S-hat_nu of the scheme's weights at valence weights.N."""
    N, F = weights.N, weights.field
    stencils = stencils or _sector_stencils(weights)
    omega_powers = [F.zeta(F.M // N * k * nu) for k in range(N)]  # omega^(k nu)
    rows = []
    for i, terms in enumerate(stencils):
        row = [F.zero] * SIZE
        for value, k, col in terms:
            if col == 0:
                if nu == 0:
                    row[0] = row[0] + value
            else:
                row[col] = row[col] + value * omega_powers[k]
        rows.append(tuple(row))
    return Block(N, nu, F, tuple(rows))


class FourierBlocks:
    """The blocks S-hat_0 .. S-hat_{N-1} as a sequence, each built on first use and kept."""

    def __init__(self, weights):
        self.weights = weights
        self._stencils = _sector_stencils(weights)
        self._blocks = {}

    def __len__(self):
        return self.weights.N

    def __getitem__(self, nu):
        if not 0 <= nu < self.weights.N:
            raise IndexError(nu)
        if nu not in self._blocks:
            self._blocks[nu] = fourier_block(self.weights, nu, self._stencils)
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
