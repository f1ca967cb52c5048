"""WIP (branch wip/nu1-charmap): the exact eigenvector of 1/2 along a nu = 1 direction, quadratic in t."""

from fractions import Fraction as Fr

import pytest

from certify.family import delta_scheme
from certify.model.blocks import fourier_block
from certify.model.charmap_t import affine_half_eigenvector, block_at
from certify.model.linalg import half_eigenvector
from certify.model.nets import V37
from certify.model.scheme import load_scheme

NR = load_scheme("novara-romani")
MODE1 = {"gamma": {"default": "cos(2*pi*(j-1)/N)"}}


@pytest.mark.parametrize("N, delta", [(7, MODE1), (5, MODE1),
                                      (8, {"beta": {"default": "cos(2*pi*(j-1)/N) + cos(2*pi*(j-2)/N)"}})])
def test_the_polynomial_eigenvector_is_the_eigenvector(N, delta):
    """P(t) / P_37(t) is the normalised eigenvector of the block at t = 1/7 and -3/100, exactly."""
    b0 = fourier_block(NR.weights(N), 1)
    b1 = fourier_block(delta_scheme(NR, delta, 1).weights(N), 1)
    P0, P1, P2 = affine_half_eigenvector(b0, b1)
    F = b0.field
    for t in (Fr(1, 7), Fr(-3, 100)):
        T = F(t)
        P = [p0 + T * p1 + T * T * p2 for p0, p1, p2 in zip(P0, P1, P2)]
        v = half_eigenvector(block_at(b0, b1, t)).values
        assert [x / P[V37] for x in P[1:]] == list(v)


def test_a_block_moving_two_diagonal_entries_of_k3_is_refused():
    """Two moving diagonal entries of K3 make det(1/2 I - K3(t)) quadratic: no quadratic P exists."""
    from certify.model.blocks import Block
    b0 = fourier_block(NR.weights(7), 1)
    F = b0.field
    rows = [list(r) for r in b0.rows]
    rows[2][2] += F(Fr(1, 8))
    rows[4][4] += F(Fr(1, 8))
    b1 = Block(7, 1, F, tuple(tuple(r) for r in rows))
    with pytest.raises(ValueError, match="not quadratic in t"):
        affine_half_eigenvector(b0, b1)


BOTH = {"gamma": {"default": "cos(2*pi*(j-1)/N)"}, "beta": {"default": "cos(2*pi*(j-1)/N) + cos(2*pi*(j-2)/N)"}}


def test_with_both_entries_moving_the_eigenvector_is_affine():
    """gamma and beta of the mode nu = 1 together move K3's C_1 and the coupling B_1, both in row 2, and
    column 2 of adj(1/2 I - K3(t)) avoids row 2: the numerator P is affine in t (P2 = 0; the code allows
    degree 2), and P(t) / P_37(t) is the exact eigenvector (N = 7, t = 1/9)."""
    b0 = fourier_block(NR.weights(7), 1)
    b1 = fourier_block(delta_scheme(NR, BOTH, 1).weights(7), 1)
    P0, P1, P2 = affine_half_eigenvector(b0, b1)
    assert all(x.is_zero() for x in P2) and any(not x.is_zero() for x in P1)
    F, t = b0.field, Fr(1, 9)
    T = F(t)
    P = [p0 + T * p1 + T * T * p2 for p0, p1, p2 in zip(P0, P1, P2)]
    assert [x / P[V37] for x in P[1:]] == list(half_eigenvector(block_at(b0, b1, t)).values)


@pytest.mark.parametrize("e", [3, 0, -3])
def test_the_tau_coefficients_are_the_scaled_mesh(e):
    """tau_nets at tau = 0, 1/2, 1 is 2^-e omega^k v_idx(t) |P_37(t)|^2 with v the exact normalised eigenvector at
    t = a + w tau (a = -1/50, w = 1/30), for every net key; the centre is 0."""
    from certify.model.charmap_t import tau_nets
    N = 7
    b0 = fourier_block(NR.weights(N), 1)
    b1 = fourier_block(delta_scheme(NR, BOTH, 1).weights(N), 1)
    P = affine_half_eigenvector(b0, b1)
    F, a, w = b0.field, Fr(-1, 50), Fr(1, 30)
    nets = tau_nets(P, N, a, w, e)
    for tau in (Fr(0), Fr(1, 2), Fr(1)):
        t = a + w * tau
        T, X = F(t), F(tau)
        v = half_eigenvector(block_at(b0, b1, t)).values
        p37 = P[0][V37] + T * P[1][V37] + T * T * P[2][V37]
        factor = p37 * p37.conj() * (F(Fr(1, 2 ** e)) if e >= 0 else F(2 ** -e))
        for (k, idx), cs in nets.items():
            value = sum((c * X ** j for j, c in enumerate(cs)), F.zero)
            expected = F.zero if idx == 0 else F.zeta(F.M // N * k) * v[idx - 1] * factor
            assert value == expected, (k, idx, tau)
