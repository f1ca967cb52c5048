"""Table 3 exactly: Propositions 6.1-6.4, 6.7, 6.8, 6.10, Remarks 6.5, 6.9, and negative controls."""

from fractions import Fraction

import pytest

from certify.conditions import fourier_sum, sigma, symmetry_claim, table3
from certify.model.scheme import load_scheme
from helpers import PAPER_SCHEMES, VALENCES, write_variant

Q = Fraction


def sums(w):
    N = w.N
    A = [fourier_sum(w, "alpha", nu) for nu in range(N)]
    B = [fourier_sum(w, "beta", nu) for nu in range(N)]
    C = [fourier_sum(w, "gamma", nu) for nu in range(N)]
    return A, B, C


def cos(w, k):
    return w.field.cos_turns(Q(k, w.N))


def omega(w, k):
    return w.field.zeta(w.field.M // w.N * k)


@pytest.mark.parametrize("name", PAPER_SCHEMES)
def test_common_alphas(name):
    """Props 6.1-6.3 (and Remark 6.6): A_0 = 1/2, A_1 = A_{N-1} = 5/8, A_nu = 1/2 otherwise."""
    scheme = load_scheme(name)
    for N in VALENCES:
        A, _, _ = sums(scheme.weights(N))
        assert A[0] == Q(1, 2) and A[1] == A[N - 1] == Q(5, 8)
        assert all(A[nu] == Q(1, 2) for nu in range(2, N - 1))


def test_li_ma_bao_propositions():
    scheme = load_scheme("li-ma-bao")
    for N in VALENCES[1:]:
        w = scheme.weights(N)
        A, B, C = sums(w)
        assert B[0] == Q(9, 16) and C[0] == Q(1, 4)                         # Prop. 6.1
        for nu in (1, N - 1):                                             # Prop. 6.4
            assert C[nu] == Q(5, 16) - Q(3, 128) * (omega(w, 1) + omega(w, N - 1))
            assert sigma(w, nu) == Q(3, 64) + 1 / (32 * (1 + cos(w, 1)))
        for nu in range(2, N - 1):
            assert C[nu] == Q(11, 32) - Q(3, 128) * (omega(w, nu) + omega(w, (N - 1) * nu))
            if 2 * nu != N:
                assert sigma(w, nu) == Q(3, 64)
        assert sigma(w, 0) == Q(9, 128)
        if N % 2 == 0:
            assert C[N // 2] == Q(25, 64)
    w = scheme.weights(3)                                                 # Remark 6.5
    A, B, C = sums(w)
    assert (A[0], B[0], C[0], A[1], A[2]) == (Q(1, 2), Q(9, 16), Q(1, 4), Q(5, 8), Q(5, 8))
    assert C[1] == C[2] == Q(43, 128)
    assert sigma(w, 0) == Q(9, 128) and sigma(w, 1) == Q(7, 64)


def test_deng_ma_propositions():
    scheme = load_scheme("deng-ma")
    for N in VALENCES[1:]:
        w = scheme.weights(N)
        A, B, C = sums(w)
        assert B[0] == Q(9, 16) and C[0] == Q(1, 4)                         # Prop. 6.7
        for nu in range(N):                                               # Prop. 6.8
            assert C[nu] == Q(81, 256) - Q(9, 128) * cos(w, nu) + Q(1, 256) * cos(w, 2 * nu)
            if 2 * nu != N:
                assert sigma(w, nu) == (10 - cos(w, nu)) / 128
    w = scheme.weights(3)                                                 # Remark 6.9
    A, B, C = sums(w)
    assert (A[0], B[0], C[0]) == (Q(1, 2), Q(9, 16), Q(1, 4))
    assert C[1] == C[2] == Q(179, 512) and sigma(w, 1) == Q(21, 256)


def test_novara_romani_proposition_6_10():
    scheme = load_scheme("novara-romani")
    for N in VALENCES[1:]:
        w = scheme.weights(N)
        A, B, C = sums(w)
        assert B[0] == Q(145, 256) and C[0] == Q(63, 256)
        for nu in range(N):
            assert C[nu] == Q(81, 256) - Q(9, 128) * cos(w, nu)
            if 2 * nu != N:
                # the paper prints 9/128 + 1/(256 cos); the exact value is 9/128 + 1/(256 (1 + cos))
                assert sigma(w, nu) == Q(9, 128) + 1 / (256 * (1 + cos(w, nu)))
        if N % 2 == 0:
            assert C[N // 2] == Q(99, 256) and sigma(w, N // 2) is None
    w = scheme.weights(3)
    A, B, C = sums(w)
    assert B[0] + C[0] == Q(13, 16) and C[0] == Q(69, 256) and C[1] == C[2] == Q(93, 256)
    assert sigma(w, 0) == Q(31, 512) and sigma(w, 1) == Q(7, 128)


@pytest.mark.parametrize("name", PAPER_SCHEMES)
def test_table3_and_symmetry_hold(name):
    scheme = load_scheme(name)
    for N in VALENCES:
        w = scheme.weights(N)
        claims = {c.name: c for c in table3(w)}
        for number in (1, 2, 3):
            assert claims[f"{number}.{'b' if N == 3 else 'a'}"].result is True
        fourth = claims[f"4.{'b' if N == 3 else 'a'}"]
        if name == "novara-romani" and N % 2 == 0:
            assert fourth.result is False and "undefined" in fourth.reason
            assert fourth.values["per_nu"][N // 2] == "undefined"
        else:
            assert fourth.result is True
        assert symmetry_claim(w).result is True


EPS = "2^-60"


@pytest.mark.parametrize("edit, broken", [
    ((r'"1" = "1/2 \+ 1/\(4\*N\)"', f'"1" = "1/2 + 1/(4*N) + {EPS}"'), {"1.a", "2.a", "3.a"}),
    ((r'gamma = \{ default = "0", "1" = "81/256"', f'gamma = {{ default = "0", "1" = "81/256 + {EPS}"'), {"1.a"}),
    ((r'"3" = "\(N-38\)', f'"3" = "{EPS} + (N-38)'), {"1.a"}),
])
def test_perturbation_by_2_pow_minus_60_is_caught(tmp_path, edit, broken):
    scheme = load_scheme(write_variant(tmp_path, "novara-romani", [edit]))
    w = scheme.weights(7)
    failed = {c.name for c in table3(w) if c.result is not True}
    assert failed == broken


def test_asymmetric_change_breaks_symmetry(tmp_path):
    scheme = load_scheme(write_variant(tmp_path, "novara-romani",
                                       [(r'"2" = "81/256", "3"', f'"2" = "81/256 + {EPS}", "3"')]))
    claim = symmetry_claim(scheme.weights(6))
    assert claim.result is False and "beta_1 != beta_3" in claim.reason
    scheme = load_scheme(write_variant(tmp_path, "deng-ma",
                                       [(r'"3" = "1/512", "N-1" = "1/512"', f'"3" = "1/512", "N-1" = "1/512 + {EPS}"')]))
    claim = symmetry_claim(scheme.weights(8))
    assert claim.result is False and "gamma_6 != gamma_14" in claim.reason


def test_sigma_family_below_threshold_fails_condition_4(tmp_path):
    """gamma from the sigma family with sigma = 13/2^10 (Fig. 3): C_nu = 25/64 - sigma (1 + cos)."""
    # inverse DFT of C_nu = 25/64 - s - s cos(2 pi nu/N): gamma_2 = 25/64 - s, gamma_4 = gamma_2N = -s/2
    s = "13/1024"
    edit = (r'gamma = \{ default = "0", "1" = "81/256", "2" = "-9/256", "N" = "-9/256" \}',
            f'gamma = {{ default = "0", "1" = "25/64 - {s}", "2" = "-{s}/2", "N" = "-{s}/2" }}')
    scheme = load_scheme(write_variant(tmp_path, "novara-romani", [edit]))
    w = scheme.weights(7)
    for nu in range(7):
        assert sigma(w, nu) == Q(13, 1024)
    fourth = {c.name: c for c in table3(w)}["4.a"]
    assert fourth.result is False and "sigma_0 < 29/2^10" in fourth.reason
