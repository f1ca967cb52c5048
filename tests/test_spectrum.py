"""Tests of certify.spectrum: exact spectra of the Fourier blocks and Sections 5.1-5.2."""

import json
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
from flint import fmpq, fmpq_mat, fmpq_poly

from certify.model.blocks import fourier_block, fourier_blocks, full_matrix
from certify.check.decode import ball, exact_coeffs
from certify.model.field import field
from certify.model.scheme import load_scheme
from certify.spectrum import (analyse_spectrum, block_spectrum, decimal_up, modular_coprime,
                              modular_squarefree, squarefree_decomposition)
from certify.model.poly import poly_mul

SCHEMES = ("li-ma-bao", "deng-ma", "novara-romani")
VALENCES = [3] + list(range(5, 51))
NR_TOML = Path(__file__).resolve().parent.parent / "schemes" / "novara-romani.toml"


def analyse(scheme, N, max_prec=2048):
    w = load_scheme(scheme).weights(N)
    return w, analyse_spectrum(w, fourier_blocks(w), max_prec=max_prec)


def claim(result, name):
    return next(c for c in result.claims if c.name == name)


def _float_matrix(rows):
    return np.array([[complex(e.to_acb(64).mid()) for e in row] for row in rows])


# ---------------------------------------------------------------------------------------------
# helpers
# ---------------------------------------------------------------------------------------------
def test_polynomial_helpers_and_yun():
    F = field(5)
    z = F.zeta(1)
    a = [F(Fraction(-1, 3)) * z, F.one]         # x - z/3
    b = [F(2), F.one]                            # x + 2
    f = poly_mul(poly_mul(a, a), poly_mul(b, poly_mul(b, b)))
    parts = squarefree_decomposition(f)
    assert sorted((len(g) - 1, k) for g, k in parts) == [(1, 2), (1, 3)]
    assert not modular_squarefree(f)
    assert modular_squarefree(poly_mul(a, b))
    assert modular_coprime(a, b) and not modular_coprime(a, poly_mul(a, b))


def test_decimal_up():
    assert decimal_up(Fraction(1, 4)) == "0.25"
    assert decimal_up(Fraction(1, 3), 5) == "0.33334"
    assert Fraction(decimal_up(Fraction(2, 3), 4)) >= Fraction(2, 3)
    assert decimal_up(Fraction(0)) == "0"


# ---------------------------------------------------------------------------------------------
# N = 4: the tensor-product scheme
# ---------------------------------------------------------------------------------------------
def _univariate_four_point():
    """The 13x13 local matrix of the Dubuc-Deslauriers 4-point scheme on the points -6..6."""
    size = 13
    U = [[Fraction(0)] * size for _ in range(size)]
    for k in range(-6, 7):
        if k % 2 == 0:
            U[k + 6][k // 2 + 6] = Fraction(1)
        else:
            i = (k - 1) // 2
            for t, wt in zip(range(i - 1, i + 3), (Fraction(-1, 16), Fraction(9, 16), Fraction(9, 16), Fraction(-1, 16))):
                U[k + 6][t + 6] += wt
    return U


def test_regular_n4_tensor_product_spectrum():
    w, res = analyse("regular", 4)
    assert all(c.result is True for c in res.claims), [(c.name, c.reason) for c in res.claims if c.result is not True]
    s = res.summary
    assert (s["convergence"], s["c1_spectrum"], s["bounded_curvature_spectrum"]) == (True, True, True)
    assert s["subdominant"] == "1/2" and s["subdominant_multiplicity"] == 2 and s["eta_multiplicity"] == 5
    assert s["max_other_modulus"] == "0.125"

    # every eigenvalue is exact here; collect the multiset of S^[4] (one centre zero less per nu != 0)
    spectrum = {}
    for spec in res.spectra:
        assert not spec.factors
        for r in spec.exact_roots:
            q = r.value.to_fraction()
            spectrum[q] = spectrum.get(q, 0) + r.multiplicity
    spectrum[Fraction(0)] -= 3
    assert sum(spectrum.values()) == 169
    assert spectrum[Fraction(1)] == 1 and spectrum[Fraction(1, 2)] == 2 and spectrum[Fraction(1, 4)] == 5

    # exact comparison with the tensor product U (x) U of the univariate 4-point matrix
    U = _univariate_four_point()
    kron = [[U[i1][j1] * U[i2][j2] for j1 in range(13) for j2 in range(13)] for i1 in range(13) for i2 in range(13)]
    K = fmpq_mat(169, 169, [fmpq(q.numerator, q.denominator) for row in kron for q in row])
    S = full_matrix(w)
    Sq = fmpq_mat(169, 169, [fmpq(e.to_fraction().numerator, e.to_fraction().denominator) for row in S for e in row])
    assert Sq.charpoly() == K.charpoly()
    ours = fmpq_poly([1])
    for q, m in spectrum.items():
        ours *= fmpq_poly([fmpq(-q.numerator, q.denominator), 1]) ** m
    assert ours == Sq.charpoly()

    # Jordan structure of 1/4: exact nullities of (S - I/4)^k on the 169x169 matrix, and numpy
    jordan = claim(res, "jordan_eta").values["per_nu"]
    assert jordan == {"0": {"nullities": [1, 2], "jordan_blocks": [2], "pieces": ["K1"]},
                      "2": {"nullities": [2, 3], "jordan_blocks": [2, 1], "pieces": ["K1", "K3"]}}
    B = Sq - fmpq_mat(169, 169, [fmpq(1, 4) if i == j else 0 for i in range(169) for j in range(169)])
    exact_null = [169 - (B ** k).rank() for k in (1, 2, 3)]
    assert exact_null == [3, 5, 5]
    A = _float_matrix(S).real - np.eye(169) / 4
    numeric = [int((np.linalg.svd(np.linalg.matrix_power(A, k), compute_uv=False) < 1e-9).sum()) for k in (1, 2, 3)]
    assert numeric == exact_null


# ---------------------------------------------------------------------------------------------
# The three schemes of the paper, N = 3..50 (N != 4)
# ---------------------------------------------------------------------------------------------
def _check_scheme(scheme, N):
    w, res = analyse(scheme, N)
    s = res.summary
    assert (s["convergence"], s["c1_spectrum"], s["bounded_curvature_spectrum"]) == (True, True, True), s["reason"]
    assert s["reason"] == ""
    assert s["subdominant"] == "1/2" and s["subdominant_multiplicity"] == 2
    assert Fraction(s["max_other_modulus"]) < Fraction(1, 4)
    for name in ("block_spectra", "eigenvector_1", "convergence", "c1_spectrum", "geometric_multiplicity_half",
                 "bounded_curvature_spectrum", "jordan_eta", "condition4_vs_spectrum"):
        assert claim(res, name).result is True, (scheme, N, name, claim(res, name).reason)
    assert claim(res, "geometric_multiplicity_half").values["nullity"] == {"1": 1, str(N - 1): 1}
    # multiplicity of eta = 1/4 (Remark 5.1): 2N-4 for odd N; 2N-3 for even N except Novara-Romani (2N-4)
    m = s["eta_multiplicity"]
    if N % 2 == 1 or scheme == "novara-romani":
        assert m == 2 * N - 4
    else:
        assert m == 2 * N - 3
    assert claim(res, "eta_multiplicity").result is (m == (2 * N - 4 if N % 2 else 2 * N - 3))
    eta_nus = set(claim(res, "bounded_curvature_spectrum").values["eta_fourier_indices"])
    assert ({0} <= eta_nus) if N == 3 else ({0, 2, N - 2} <= eta_nus)
    # docs/reading-notes.md section 4: A_nu = 1/2 makes 1/4 a double root of K1 with a 2x2 Jordan block
    jordan = claim(res, "jordan_eta").values["per_nu"]
    assert 2 in jordan["0"]["jordan_blocks"] and "K1" in jordan["0"]["pieces"]
    assert claim(res, "jordan_eta").values["semisimple"] is False
    per_nu = claim(res, "condition4_vs_spectrum").values["per_nu"]
    if N % 2 == 0:
        half = per_nu[str(N // 2)]
        if scheme == "novara-romani":
            # C_{N/2} = 99/256: sigma undefined, no exact 1/4 from K3, but the eigenvalue bound holds
            assert half["condition"] == "undefined" and half["K3_eta_multiplicity"] == 0
            assert half["spectral_bound"] is True
            assert claim(res, "condition4_vs_spectrum").values["notes"]
        else:
            # Prop. 6.4 / 6.8: C_{N/2} = 25/64, exact 1/4 from K3 at nu = N/2
            assert half["condition"] == "holds" and half["K3_eta_multiplicity"] == 1
    for nu, spec in enumerate(res.spectra):
        assert spec.total_multiplicity() == 43
        _check_pieces(spec)
        assert (spec.derived_from is not None) == (nu > N - nu)
    json.dumps(res.data)
    return res


@pytest.mark.parametrize("scheme", SCHEMES)
def test_spectral_conditions_all_valences(scheme):
    """Every spectral condition is proven for N = 3 and 5..50 (about 5 s per scheme)."""
    for N in VALENCES:
        _check_scheme(scheme, N)


NOTES_PIECES = [[0], [1, 3], [2, 4, 5, 6], [7], [8, 9, 11, 12], [10]]   # centre, K1, K3, (3,0), ring 3, (3,3)


def _check_pieces(spec):
    """docs/reading-notes.md section 4: the only pieces are these six and single points with zero diagonal."""
    pieces = sorted(spec.pieces)
    assert [p for p in pieces if p in NOTES_PIECES] == sorted(NOTES_PIECES)
    for p in pieces:
        if p not in NOTES_PIECES:
            assert len(p) == 1 and spec.piece_charpolys[spec.pieces.index(p)][0].is_zero()


def test_pieces_match_notes_section_4():
    w = load_scheme("li-ma-bao").weights(7)
    spec = block_spectrum(fourier_block(w, 2))
    _check_pieces(spec)
    labels = {spec.piece_label(k) for k in range(len(spec.pieces))}
    assert {"centre", "K1", "K3", "{(3,0)}", "{(3,1), (3,2), (2,3), (1,3)}", "{(3,3)}"} <= labels
    assert len(spec.pieces) == 6 + 30


def test_conjugate_blocks_agree_with_direct_computation():
    w = load_scheme("li-ma-bao").weights(7)
    blocks = fourier_blocks(w)
    res = analyse_spectrum(w, blocks)
    derived = res.spectra[5]
    assert derived.derived_from == 2 and "conj" in derived.derivation
    direct = block_spectrum(blocks[5])
    assert {(r.value, r.multiplicity) for r in direct.exact_roots} == {(r.value, r.multiplicity) for r in derived.exact_roots}
    assert sorted(f.coeffs == g.coeffs for f in direct.factors for g in derived.factors).count(True) == len(direct.factors)


# ---------------------------------------------------------------------------------------------
# numpy cross-check of the enclosures
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("scheme,N,nu", [("li-ma-bao", 3, 1), ("deng-ma", 6, 3), ("novara-romani", 7, 2),
                                         ("li-ma-bao", 12, 5), ("novara-romani", 10, 0), ("deng-ma", 9, 1)])
def test_enclosures_contain_numpy_eigenvalues(scheme, N, nu):
    w = load_scheme(scheme).weights(N)
    block = fourier_block(w, nu)
    spec = block_spectrum(block)
    regions = []   # (centre, radius, multiplicity)
    for r in spec.exact_roots:
        regions.append((complex(r.value.to_acb(64).mid()), 0.0, r.multiplicity))
    for f in spec.factors:
        assert f.ok
        for c, rad in f.discs():
            regions.append((complex(float(c[0]), float(c[1])), float(rad), f.multiplicity))
    assert sum(m for _, _, m in regions) == 43
    eig = np.linalg.eigvals(_float_matrix(block.rows))
    counts = [0] * len(regions)
    tol = 1e-4   # defective eigenvalues move by ~ eps^(1/k) in floating point
    for z in eig:
        hits = [i for i, (c, rad, _) in enumerate(regions) if abs(z - c) <= rad + tol]
        assert len(hits) == 1, (z, hits)
        counts[hits[0]] += 1
    assert counts == [m for _, _, m in regions]


def test_certificate_data_replays_without_flint():
    """Replay the recorded Smith discs with mpmath interval arithmetic and exact Fractions."""
    import mpmath
    from mpmath import iv
    w, res = analyse("li-ma-bao", 7)
    data = json.loads(json.dumps(res.data))
    assert data["eigenvalue_count"] == 42 * 7 + 1
    iv.prec = 200
    checked = 0
    for blk in data["blocks"]:
        total = sum(r["multiplicity"] for r in blk["exact_roots"])
        total += sum(f["degree"] * f["multiplicity"] for f in blk["factors"])
        assert total == 43
        if blk["derived"]:                        # eigenvalues only: the conjugates of its source's
            assert "pieces" not in blk and all("coeffs" not in f for f in blk["factors"])
            continue
        for f in blk["factors"]:
            coeffs = []
            for c in f["coeffs"]:
                M, q = exact_coeffs(c, "c")
                val = iv.mpc(0)
                for k, a in enumerate(q):
                    if a:
                        ang = 2 * iv.pi * k / M
                        val += (iv.mpf(a.numerator) / a.denominator) * iv.mpc(iv.cos(ang), iv.sin(ang))
                coeffs.append(val)
            d = f["degree"]
            centres = [(ball(disc["centre"]["re"], "re")[0], ball(disc["centre"]["im"], "im")[0]) for disc in f["discs"]]
            radii = [ball(disc["radius"], "r")[1] for disc in f["discs"]]
            for i, (cx, cy) in enumerate(centres):
                z = iv.mpc(iv.mpf(cx.numerator) / cx.denominator, iv.mpf(cy.numerator) / cy.denominator)
                val = coeffs[-1]
                for a in reversed(coeffs[:-1]):
                    val = val * z + a
                den = iv.mpf(1)
                for j, (ex, ey) in enumerate(centres):
                    if j != i:
                        dz = iv.mpc(iv.mpf(ex.numerator) / ex.denominator, iv.mpf(ey.numerator) / ey.denominator) - z
                        den *= abs(dz)
                smith = d * abs(val) / den
                man, exp = mpmath.mpf(smith.b).man_exp
                assert Fraction(man) * Fraction(2) ** exp <= radii[i]
            for i in range(d):
                for j in range(i + 1, d):
                    dx, dy = centres[i][0] - centres[j][0], centres[i][1] - centres[j][1]
                    assert (radii[i] + radii[j]) ** 2 < dx * dx + dy * dy
            checked += 1
    assert checked > 0


# ---------------------------------------------------------------------------------------------
# negative controls
# ---------------------------------------------------------------------------------------------
def _variant(tmp_path, name, **families):
    lines = []
    for line in NR_TOML.read_text().splitlines():
        if line.startswith("name ="):
            line = f'name = "{name}"' + ("\ncomplex_weights = true" if name == "complexgamma" else "")
        for family, spec in families.items():
            if line.startswith(f"{family} = {{"):
                line = f"{family} = {spec}"
        lines.append(line)
    path = tmp_path / f"{name}.toml"
    path.write_text("\n".join(lines) + "\n")
    return load_scheme(str(path))


def test_control_sigma_13_over_1024(tmp_path):
    # C_nu = 25/64 - sigma (1 + cos(2 pi nu / N)), sigma = 13/2^10 (eq. (5.2)): inverse DFT gives
    # gamma_2 = 25/64 - sigma, gamma_4 = gamma_2N = -sigma/2; beta_1 = beta_3 lowered so B_0 + C_0 = 13/16
    scheme = _variant(tmp_path, "sigma13",
                      beta='{ default = "-9/(128*(N-2))", "1" = "263/1024", "2" = "263/1024", '
                           '"3" = "(N-38)/(512*(N-2))", "N" = "(N-38)/(512*(N-2))" }',
                      gamma='{ default = "0", "1" = "387/1024", "2" = "-13/2048", "N" = "-13/2048" }')
    for N in (5, 6):
        w = scheme.weights(N)
        res = analyse_spectrum(w, fourier_blocks(w))
        s = res.summary
        assert s["convergence"] and s["c1_spectrum"]
        assert s["bounded_curvature_spectrum"] is False
        assert claim(res, "bounded_curvature_spectrum").result is False
        assert "modulus >= 1/4" in s["reason"]
        assert Fraction(s["max_other_modulus"]) > Fraction(1, 4)
        assert claim(res, "condition4_vs_spectrum").values["condition_result"] is False


def test_control_subdominant_shifted(tmp_path):
    # alpha_{2j-1} += 2^-60 cos(2 pi (j-1)/N): A_1 = A_{N-1} = 5/8 + N 2^-61, A_0 and A_nu (nu != 1, N-1) unchanged
    scheme = _variant(tmp_path, "a1shift",
                      alpha='{ default = "cos(2*pi*(j-1)/N)/(4*N) + cos(2*pi*(j-1)/N)/2^60", "1" = "1/2 + 1/(4*N) + 1/2^60" }')
    w = scheme.weights(7)
    res = analyse_spectrum(w, fourier_blocks(w))
    s = res.summary
    assert s["convergence"] is True
    assert s["c1_spectrum"] is True          # lambda is real, double, strictly dominant: (5.1) still holds
    assert s["bounded_curvature_spectrum"] is False
    assert "not exactly 1/2" in s["reason"]
    assert s["subdominant"] != "1/2" and s["subdominant"].startswith("[0.5000000000000000")
    lam = claim(res, "c1_spectrum").values["lambda"]
    assert lam["exact"] is False and Fraction(lam["disc"]["centre"][0]) > Fraction(1, 2)


def test_control_condition_3a_broken(tmp_path):
    # alpha_{2j-1} += (-1)^(j-1)/(16N): only A_{N/2} changes (N even), to 1/2 + 1/16
    scheme = _variant(tmp_path, "a3break",
                      alpha='{ default = "cos(2*pi*(j-1)/N)/(4*N) + cos(pi*(j-1))/(16*N)", "1" = "1/2 + 1/(4*N) + 1/(16*N)" }')
    w = scheme.weights(6)
    res = analyse_spectrum(w, fourier_blocks(w))
    s = res.summary
    assert s["convergence"] and s["c1_spectrum"]
    assert s["bounded_curvature_spectrum"] is False
    assert "at nu=3" in claim(res, "bounded_curvature_spectrum").reason
    assert 3 not in claim(res, "bounded_curvature_spectrum").values["eta_fourier_indices"]
    assert s["eta_multiplicity"] == 6


def test_precision_cap_gives_inconclusive_not_exception():
    w, res = analyse("deng-ma", 6, max_prec=32)
    assert claim(res, "block_spectra").result == "inconclusive"
    assert claim(res, "bounded_curvature_spectrum").result == "inconclusive"
    assert res.summary["bounded_curvature_spectrum"] is False and res.summary["reason"]
    json.dumps(res.data)


def test_non_real_weights_compute_every_block(tmp_path):
    # gamma_4 = conj(gamma_2N) non-real: conjugate pairing must not be used, every block is computed
    scheme = _variant(tmp_path, "complexgamma",
                      gamma='{ default = "0", "1" = "81/256", "2" = "-9/256 + sqrt(-1)/4096", "N" = "-9/256 - sqrt(-1)/4096" }')
    w = scheme.weights(5)
    res = analyse_spectrum(w, fourier_blocks(w))
    assert res.data["real_weights"] is False
    assert all(spec.derived_from is None for spec in res.spectra)
    assert res.summary["bounded_curvature_spectrum"] is True, res.summary["reason"]
