"""The exact subdominant eigenvector of M-hat_1 and the characteristic mesh (Section 5.3, steps 2-7)."""

from fractions import Fraction

import pytest

from certify.model.blocks import fourier_block
from certify.charmap import characteristic_mesh, net_values_exact, point_balls, subdominant_eigenvector
from certify.model.linalg import exact_rref, fast_inverse
from certify.model.nets import CHECKS, PATCHES, V37, net_keys, net_layout
from certify.conditions import fourier_sum
from certify.model.scheme import load_scheme
from certify.model.topology import INDEX, POINTS, normalize
from helpers import PAPER_SCHEMES, write_variant

SAMPLE = [(s, N) for s in PAPER_SCHEMES for N in (3, 5, 6, 12)] + [("li-ma-bao", 47), ("deng-ma", 41)]


def _eig(name, N):
    w = load_scheme(name).weights(N)
    block = fourier_block(w, 1)
    return w, block, subdominant_eigenvector(block)


@pytest.mark.parametrize("name,N", SAMPLE)
def test_exact_eigenvector(name, N):
    """M v = v/2 exactly (recomputed here, independently of the module's own check) and v_37 = 1."""
    w, block, eig = _eig(name, N)
    assert eig.ok, eig.claim.reason
    F = w.field
    v = eig.values
    assert len(v) == 42 and v[V37 - 1] == F.one
    for i in range(1, 43):
        total = F.zero
        for j in range(1, 43):
            if not block.rows[i][j].is_zero():
                total = total + block.rows[i][j] * v[j - 1]
        assert total == v[i - 1] * Fraction(1, 2), f"row {i}"
    assert any(not x.is_zero() for x in v)


@pytest.mark.parametrize("name,N", [(s, N) for s in PAPER_SCHEMES for N in (3, 7)])
def test_structure_and_known_values(name, N):
    """Exact identities every such eigenvector satisfies.

    - interpolation: fine (2x, 2y) = coarse (x, y), so v_(2x,2y) = 2 v_(x,y); hence v_(3,3) = 1/2;
    - the source block is K1 = {(1,0), (2,0)} with M_K1 = [[A_1, -1/16], [1, 0]], A_1 = 5/8;
    - the rules are reflection-symmetric about the diagonal, which the normalisation puts on the
      real axis: v_(y,x) = conj(v_(x,y)), so the diagonal entries are real.
    """
    w, block, eig = _eig(name, N)
    F = w.field
    val = lambda p: eig.values[INDEX[p] - 1]
    for (x, y) in POINTS:
        if 2 * x <= 6 and 2 * y <= 6:
            assert val((2 * x, 2 * y)) == 2 * val((x, y))
    assert val((3, 3)) == F(Fraction(1, 2))
    assert eig.source == [(1, 0), (2, 0)]
    i1, i2 = INDEX[(1, 0)], INDEX[(2, 0)]
    assert fourier_sum(w, "alpha", 1) == F(Fraction(5, 8))
    assert [[block.rows[i][j] for j in (i1, i2)] for i in (i1, i2)] == [
        [F(Fraction(5, 8)), F(Fraction(-1, 16))], [F.one, F.zero]]
    for (x, y) in POINTS:
        if (y, x) in INDEX:
            assert val((y, x)) == val((x, y)).conj()
    for k in range(1, 7):
        assert val((k, k)).is_real()


def test_regular_valence4_is_the_grid():
    """N = 4, regular weights: v_(x,y) = (x + i y) / (6 + 6 i) exactly, i.e. the characteristic mesh
    is the regular grid up to a similarity (rotation by -45 degrees, scale 1/(6 sqrt 2))."""
    w, block, eig = _eig("regular", 4)
    assert eig.ok
    F = w.field
    i = F.zeta(F.M // 4)
    for (x, y) in POINTS:
        assert eig.values[INDEX[(x, y)] - 1] * (6 + 6 * i) == x + y * i
    # the other sectors: a point of sector k is i^k times its sector-0 value, the rotated grid
    for a, b in PATCHES:
        for m, row in enumerate(net_values_exact(eig, a, b)):
            for n, z in enumerate(row):
                gx, gy = a - 2 + n, b - 2 + m
                assert z * (6 + 6 * i) == gx + gy * i


def test_mesh_matches_step4_matrix():
    """V of step 4: the paper's 7x6 matrix of indices, row i = grid y = i - 1, column j = grid x = j."""
    paper = [[1, 3, 7, 13, 21, 31], [2, 4, 8, 14, 22, 32], [6, 5, 9, 15, 23, 33], [12, 11, 10, 16, 24, 34],
             [20, 19, 18, 17, 25, 35], [30, 29, 28, 27, 26, 36], [42, 41, 40, 39, 38, 37]]
    _, _, eig = _eig("novara-romani", 5)
    V = characteristic_mesh(eig)
    assert [[V[r][c] for c in range(6)] for r in range(7)] == [[eig.values[k - 1] for k in row] for row in paper]


def test_patches_and_layout():
    assert len(PATCHES) == 12 and len(CHECKS) == 24
    assert all(max(a, b) >= 2 and 0 <= min(a, b) and max(a, b) <= 3 for a, b in PATCHES)
    for a, b in PATCHES:
        L = net_layout(a, b)
        assert len(L) == 6 and all(len(r) == 6 for r in L)
        for m in range(6):
            for n in range(6):
                k, p = normalize(a - 2 + n, b - 2 + m)
                assert L[m][n] == ((0, 0) if p == (0, 0) else (k, INDEX[p]))
    assert net_layout(2, 2)[0][0] == (0, 0)                      # the centre
    assert net_layout(0, 2)[0][0] == (2, INDEX[(2, 0)])           # (-2, 0) = ray point (2,0) of sector 2
    assert net_layout(2, 0)[0][2] == (-1, INDEX[(2, 2)])          # (2, -2) = (2, 2) of sector -1
    assert net_layout(3, 3)[5][5] == (0, V37)                    # (6, 6)
    assert {k for k, _ in net_keys()} == {-1, 0, 1, 2}


@pytest.mark.parametrize("name,N", [("li-ma-bao", 5), ("deng-ma", 7), ("novara-romani", 3)])
def test_point_balls_contain_exact_values(name, N):
    _, _, eig = _eig(name, N)
    balls = point_balls(eig, 128)
    for a, b in PATCHES[:4]:
        exact = net_values_exact(eig, a, b)
        for m, row in enumerate(net_layout(a, b)):
            for n, key in enumerate(row):
                ref = exact[m][n].to_acb(600)
                assert balls[key].overlaps(ref)
                assert balls[key].real.rad() < 2.0 ** -100 and balls[key].imag.rad() < 2.0 ** -100


def test_fast_inverse_and_rref():
    w = load_scheme("li-ma-bao").weights(47)
    F = w.field
    assert F.degree >= 16
    x = w.values["beta"][3] * w.values["gamma"][0] + F.zeta(5) - F(Fraction(1, 3))
    y = fast_inverse(x)
    assert x * y == F.one and y == x.inverse()
    with pytest.raises(ZeroDivisionError):
        fast_inverse(F.zero)
    one, zero = F.one, F.zero
    R, piv = exact_rref([[one, 2 * one], [2 * one, 4 * one]], F)
    assert piv == [0] and R[1] == [zero, zero]


def test_no_eigenvalue_one_half(tmp_path):
    """If A_1 != 5/8 (Condition 2.a fails), 1/2 is no eigenvalue of M-hat_1: no eigenvector is claimed."""
    path = write_variant(tmp_path, "novara-romani", [(r'"1" = "1/2 \+ 1/\(4\*N\)"', '"1" = "1/2"')], name="noeig")
    w = load_scheme(path).weights(7)
    eig = subdominant_eigenvector(fourier_block(w, 1))
    assert eig.claim.result is False and "1/2" in eig.claim.reason


def test_eigenvector_rejects_other_blocks():
    w = load_scheme("novara-romani").weights(5)
    with pytest.raises(ValueError):
        subdominant_eigenvector(fourier_block(w, 2))
