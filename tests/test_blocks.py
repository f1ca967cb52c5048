"""Fourier blocks: the tensor-product case, eq. (3.1), the characteristic polynomial of Section 4,
and the block decomposition of the full matrix."""

import copy
from fractions import Fraction

import numpy as np
import pytest

from certify.model.blocks import fourier_block, fourier_blocks, fourier_sums, full_matrix
from certify.conditions import fourier_sum
from certify.model.scheme import load_scheme, scheme_from_data
from certify.model.topology import INDEX, POINTS
from helpers import PAPER_SCHEMES, VALENCES, charpoly, polymul

# ---------------------------------------------------------------- N = 4: tensor product


def dd_weight(X, x):
    """1D Dubuc-Deslauriers 4-point weight of coarse index x in fine index X."""
    if X % 2 == 0:
        return Fraction(1) if x == X // 2 else Fraction(0)
    offsets = {(X - 3) // 2: -1, (X - 1) // 2: 9, (X + 1) // 2: 9, (X + 3) // 2: -1}
    return Fraction(offsets.get(x, 0), 16)


def plane_point(k, p):
    """Point p of sector k of the valence-4 mesh, as a point of Z^2 (rotation by k * 90 degrees)."""
    x, y = p
    for _ in range(k % 4):
        x, y = -y, x
    return x, y


def tensor_product_matrix():
    """The 169x169 tensor-product DD matrix, in the order of blocks.full_matrix."""
    order = [(0, 0)] + [plane_point(s, p) for s in range(4) for p in POINTS]
    return [[dd_weight(X, x) * dd_weight(Y, y) for (x, y) in order] for (X, Y) in order]


def test_regular_full_matrix_is_tensor_product():
    w = load_scheme("regular").weights(4)
    S = full_matrix(w)
    T = tensor_product_matrix()
    assert len(S) == 169
    for i in range(169):
        for j in range(169):
            assert S[i][j] == T[i][j], (i, j)


def test_regular_blocks_are_dft_of_tensor_product():
    w = load_scheme("regular").weights(4)
    F = w.field
    T = tensor_product_matrix()
    for nu in range(4):
        B = fourier_block(w, nu)
        omega = [F.zeta(F.M // 4 * k * nu) for k in range(4)]
        for i in range(1, 43):
            for j in range(1, 43):
                expected = sum((F(T[i][1 + 42 * k + j - 1]) * omega[k] for k in range(4)), F.zero)
                assert B.entry(i, j) == expected
            assert B.entry(i, 0) == (F(T[i][0]) if nu == 0 else F.zero)
        assert B.entry(0, 0) == (F.one if nu == 0 else F.zero)


# ---------------------------------------------------------------- (3.1) and Section 4


def expected_31(w, nu):
    """The 7x7 matrix (3.1)."""
    F, N = w.field, w.N
    o = F.zeta(F.M // N * nu)
    oN1 = F.zeta(F.M // N * (N - 1) * nu)
    A, B, C = (fourier_sum(w, f, nu) for f in ("alpha", "beta", "gamma"))
    d = F.one if nu == 0 else F.zero
    q = lambda a, b: F(Fraction(a, b))
    return [
        [d, F.zero, F.zero, F.zero, F.zero, F.zero, F.zero],
        [q(9, 16) * d, A, F.zero, q(-1, 16), F.zero, F.zero, F.zero],
        [q(81, 256) * d, B, C, -(9 + 9 * o) / 256, (-9 + o) / 256, q(1, 256), (-9 + oN1) / 256],
        [F.zero, F.one, F.zero, F.zero, F.zero, F.zero, F.zero],
        [F.zero, q(9, 16), (9 - oN1) / 16, F.zero, F.zero, F.zero, q(-1, 16)],
        [F.zero, F.zero, F.one, F.zero, F.zero, F.zero, F.zero],
        [F.zero, q(9, 16) * o, (9 - o) / 16, F.zero, q(-1, 16), F.zero, F.zero],
    ]


def expected_charpoly(w, nu):
    """(lambda^2 - A lambda + 1/16)(lambda^4 - C lambda^3 + g lambda^2 + h lambda + 2^-16), Section 4."""
    F, N = w.field, w.N
    o = F.zeta(F.M // N * nu)
    A, C = fourier_sum(w, "alpha", nu), fourier_sum(w, "gamma", nu)
    g = -3 * (3 * o ** 2 - 22 * o + 3) / (2 ** 11 * o)
    h = (-1 + 18 * o + 256 * C * o ** 2 - 162 * o ** 2 + 18 * o ** 3 - o ** 4) / (2 ** 16 * o ** 2)
    return polymul([F(Fraction(1, 16)), -A, F.one], [F(Fraction(1, 2 ** 16)), h, g, -C, F.one], F)


@pytest.mark.parametrize("name", PAPER_SCHEMES)
def test_first_rows_are_31_and_charpoly_is_section_4(name):
    scheme = load_scheme(name)
    for N in VALENCES:
        w = scheme.weights(N)
        for B in fourier_blocks(w):
            E = expected_31(w, B.nu)
            for i in range(7):
                for j in range(7):
                    assert B.entry(i, j) == E[i][j], (N, B.nu, i, j)
            # rows 1..6 use nothing outside the 2-ring
            for i in range(1, 7):
                assert all(B.entry(i, j).is_zero() for j in range(7, 43))
            M6 = [[B.entry(i, j) for j in range(1, 7)] for i in range(1, 7)]
            assert charpoly(M6, w.field) == expected_charpoly(w, B.nu), (N, B.nu)


def test_acb_matrix_contains_exact_entries():
    w = load_scheme("li-ma-bao").weights(7)
    B = fourier_block(w, 2)
    A = B.to_acb_mat(96)
    for i, j in [(1, 1), (2, 1), (2, 2), (1, 3), (8, 2), (20, 7)]:
        tight = B.entry(i, j).to_acb(300)       # radius ~1e-80: inside any valid 96-bit ball
        assert A[i, j].contains(tight)
        assert A[i, j].rad() < 1e-25
    assert A[1, 1].overlaps(fourier_sum(w, "alpha", 2).to_acb(200))


def test_rings_5_and_6_are_unused():
    w = load_scheme("deng-ma").weights(7)
    ring56 = [INDEX[p] for p in POINTS if max(p) >= 5]
    for B in fourier_blocks(w):
        assert all(B.entry(i, j).is_zero() for i in range(43) for j in ring56)


def test_mutated_weight_breaks_31_check():
    """Negative control for the (3.1) comparison: a block of other weights differs."""
    w = load_scheme("novara-romani").weights(5)
    other = load_scheme("deng-ma").weights(5)
    assert fourier_block(other, 1).entry(2, 1) != expected_31(w, 1)[2][1]


# ---------------------------------------------------------------- spectrum of S = union of blocks


def as_complex(rows, prec=64):
    """Float matrix for a numerical cross-check only (midpoints of the exact entries' balls)."""
    return np.array([[complex(e.to_acb(prec).mid()) for e in row] for row in rows])


@pytest.mark.parametrize("name, N", [("novara-romani", 3), ("li-ma-bao", 5), ("deng-ma", 6)])
def test_full_spectrum_is_union_of_blocks(name, N):
    """Float cross-check: eig(S^[N]) = union of eig(S-hat_nu), less one zero per nu != 0."""
    w = load_scheme(name).weights(N)
    full = np.linalg.eigvals(as_complex(full_matrix(w)))
    parts = [np.linalg.eigvals(as_complex(B.rows)) for B in fourier_blocks(w)]
    union = np.concatenate(parts)
    assert len(union) - (N - 1) == len(full) == 42 * N + 1
    # match the nonzero eigenvalues (defective zeros scatter numerically) greedily
    big = sorted([z for z in full if abs(z) > 1e-3], key=lambda z: (round(z.real, 5), round(z.imag, 5)))
    ubig = sorted([z for z in union if abs(z) > 1e-3], key=lambda z: (round(z.real, 5), round(z.imag, 5)))
    assert len(big) == len(ubig)
    remaining = list(ubig)
    for z in big:
        k = min(range(len(remaining)), key=lambda t: abs(remaining[t] - z))
        assert abs(remaining[k] - z) < 1e-5
        remaining.pop(k)


@pytest.mark.parametrize("name,N", [("novara-romani", 6), ("deng-ma", 7), ("li-ma-bao", 5), ("li-ma-bao", 12)])
def test_fourier_sums_equal_the_definition(name, N):
    """blocks.fourier_sums (one reduction mod Phi_M per nu, used by Table 3 and the spectrum) gives the
    elements of (3.2) as sums of field products (conditions.fourier_sum), for every family and nu."""
    w = load_scheme(name).weights(N)
    for family in ("alpha", "beta", "gamma"):
        assert fourier_sums(w, family) == [fourier_sum(w, family, nu) for nu in range(N)]
        assert fourier_sums(w, family, [N - 1, 0]) == [fourier_sum(w, family, N - 1), fourier_sum(w, family, 0)]


def _gamma_mode(name, k, t):
    """The scheme with gamma_j + t cos(2 pi k (j - 1) / N) in its general rule (a symmetric Fourier mode
    of the face weights, centred on the symmetry axis j = 1; docs/families.md)."""
    base = load_scheme(name)
    data = copy.deepcopy(base.data)
    gamma = data["valence"]["general"]["gamma"]
    data["valence"]["general"]["gamma"] = {
        key: f"{value} + ({t})*cos(2*pi*{k}*({'j' if key == 'default' else key}-1)/N)" for key, value in gamma.items()}
    data["name"] = f"{name}-mode{k}"
    return base, scheme_from_data(data, "a Fourier-mode variant")


@pytest.mark.parametrize("N,k", [(7, 2), (8, 3), (8, 4), (9, 2)])
def test_a_fourier_mode_of_the_gammas_moves_only_its_blocks(N, k):
    """Block nu depends on the weights only through their nu-th Fourier sums (3.2): adding t cos(2 pi k
    (j - 1) / N) to every gamma_j changes C_nu by t N / 2 at nu = k, N - k (by t N at k = N/2) and by 0
    elsewhere, and leaves every entry of every other block exactly unchanged (docs/families.md: the
    first family class of issue 11)."""
    t = Fraction(1, 64)
    base, moved = _gamma_mode("novara-romani", k, t)
    w0, w1 = base.weights(N), moved.weights(N)
    assert w0.field.M == w1.field.M
    C0, C1 = fourier_sums(w0, "gamma"), fourier_sums(w1, "gamma")
    shift = t * N if 2 * k == N else t * N / 2
    assert [C1[nu] - C0[nu] for nu in range(N)] == [shift if nu in (k, N - k) else 0 for nu in range(N)]
    for nu in range(N):
        b0, b1 = fourier_block(w0, nu), fourier_block(w1, nu)
        same = all(b0.entry(i, j) == b1.entry(i, j) for i in range(43) for j in range(43))
        assert same == (nu not in (k, N - k)), nu


def test_rows_not_summing_to_one():
    """S-hat_0 1 = 1 for every shipped scheme (Section 5.2: the constant eigenvector of 1); block 1 (entries
    with the factors omega^k) has rows that do not sum to 1; moving gamma alone (B_0 + C_0 changed) breaks
    row 2 of S-hat_0, the face rule's row."""
    from certify.model.family import delta_definition
    for name in ("novara-romani", "deng-ma", "li-ma-bao"):
        S = load_scheme(name)
        for N in (5, 7):
            assert fourier_block(S.weights(N), 0).rows_not_summing_to_one() == []
            assert fourier_block(S.weights(N), 1).rows_not_summing_to_one() != []
    S = load_scheme("novara-romani")
    moved = scheme_from_data(delta_definition(S.data, {"gamma": {"default": "1/64"}}, 1), "x")
    assert fourier_block(moved.weights(5), 0).rows_not_summing_to_one() == [2]
