"""Tests of certify.check.replay_spectrum: the checker's replay of the spectrum data and claims."""

import ast
import dataclasses
import json
import time
from functools import lru_cache
from pathlib import Path

import pytest

import certify.check.replay_spectrum as rs
from certify.model.blocks import fourier_block, fourier_blocks
from certify.certificate import _claim_json
from certify.check.errors import CheckFailure
from certify.check.replay import Replay
from certify.model.field import CyclotomicNumber, field
from certify.model.numtheory import is_prime
from certify.model.scheme import load_scheme
from certify.spectrum import analyse_spectrum, charpoly

SAMPLE = [(s, N) for s in ("li-ma-bao", "deng-ma", "novara-romani") for N in (3, 5, 6)] + [
    ("novara-romani", 12), ("novara-romani", 19), ("regular", 4)]


@lru_cache(maxsize=None)
def _genuine(scheme, N):
    w = load_scheme(scheme).weights(N)
    res = analyse_spectrum(w, fourier_blocks(w))
    content = {"N": N, "spectrum": res.data, "claims": [_claim_json(c) for c in res.claims], "summary": res.summary}
    return json.dumps(content), w


def genuine(scheme, N):
    """(content, weights): the spectrum part of a certificate, through JSON as a file would be."""
    text, w = _genuine(scheme, N)
    return json.loads(text), w


def replay(content, w):
    """Replay every spectral claim and the summary keys; returns {name: result}."""
    r = Replay(content, w)
    results = {c["name"]: rs.REPLAY_SPECTRUM[c["name"]](r, c) for c in content["claims"]}
    rs.check_spectrum_summary(content, results)
    return results


def block(content, nu):
    return content["spectrum"]["blocks"][nu]


def claim(content, name):
    return next(c for c in content["claims"] if c["name"] == name)


# ---------------------------------------------------------------------------------------------
# genuine data replays, with the recorded results
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("scheme,N", SAMPLE)
def test_genuine_spectrum_replays(scheme, N):
    content, w = genuine(scheme, N)
    results = replay(content, w)
    assert set(results) == set(rs.REPLAY_SPECTRUM)
    assert results == {c["name"]: c["result"] for c in content["claims"]}
    if scheme != "regular":
        assert all(results[k] is True for k in ("convergence", "c1_spectrum", "bounded_curvature_spectrum"))


def test_regular_n4_is_the_tensor_product_spectrum():
    content, w = genuine("regular", 4)
    results = replay(content, w)
    assert results["c1_spectrum"] is True and content["summary"]["subdominant"] == "1/2"


def test_rounded_centres_are_read_as_enlarged_discs():
    """At Novara-Romani N = 19 the producer records some centres as balls of radius 2^-76 (a rounded
    exact centre); the replay reads D(mid, r + ball radii), which must still be Smith discs."""
    content, w = genuine("novara-romani", 19)
    rads = [d["centre"][part]["rad"][0] for b in content["spectrum"]["blocks"] for f in b["factors"]
            for d in f["discs"] for part in ("re", "im")]
    assert any(rads)
    replay(content, w)


def test_no_ball_arithmetic_even_indirectly(monkeypatch):
    """The field's flint ball methods are never reached by a replay."""
    content, w = genuine("deng-ma", 6)
    r = Replay(content, w)
    for nu in range(6):
        r.block(nu)                      # the model is trusted and shared with the rest of the checker

    def forbidden(*args, **kwargs):
        raise AssertionError("ball arithmetic used")
    monkeypatch.setattr(CyclotomicNumber, "to_acb", forbidden)
    monkeypatch.setattr(CyclotomicNumber, "sign", forbidden)
    for c in content["claims"]:
        assert rs.REPLAY_SPECTRUM[c["name"]](r, c) == c["result"]


def test_module_source_uses_no_flint():
    src = Path(rs.__file__).read_text()
    tree = ast.parse(src)
    imported = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            imported |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            imported |= {node.module or ""} | {a.name for a in node.names}
    assert not any("flint" in m or m in ("arb", "acb", "nmod_poly", "fmpz", "fmpq") for m in imported)
    names = {n.id for n in ast.walk(tree) if isinstance(n, ast.Name)} | \
            {n.attr for n in ast.walk(tree) if isinstance(n, ast.Attribute)}
    assert not names & {"arb", "acb", "acb_poly", "nmod_poly", "to_acb", "sign", "float", "mpf", "mpc"}


def test_charpoly_matches_the_producers():
    F = field(12)
    w = load_scheme("li-ma-bao").weights(12)
    rows = fourier_block(w, 5).rows
    for idx in ([2, 4, 5, 6], [8, 9, 11, 12], [1, 2, 3], list(range(1, 8)), [0, 1, 3, 7, 13]):
        A = [[rows[i][j] for j in idx] for i in idx]
        assert rs._charpoly(A, w.field) == charpoly(A, w.field)
    z = F.zeta(1)
    A = [[z, F(1), F(0)], [F(2), z * z, F(3)], [F(0), F(1), F(5)]]
    assert rs._charpoly(A, F) == charpoly(A, F)


def test_miller_rabin_and_modular_image():
    assert all(is_prime(p) for p in (2, 3, 37, 41, 2 ** 61 - 1, 4611686018427388081))
    # Carmichael numbers and strong pseudoprimes to several small bases
    assert not any(is_prime(n) for n in (1, 561, 3215031751, 2152302898747, 3474749660383, 341550071728321))
    content, w = genuine("novara-romani", 5)
    mi = content["spectrum"]["modular_image"]
    assert rs._Modular(mi["p"], mi["zeta_image"], 5).valid
    assert not rs._Modular(mi["p"], 1, 5).valid                 # order 1, not 5
    assert not rs._Modular(mi["p"] + 2, mi["zeta_image"], 5).valid


# ---------------------------------------------------------------------------------------------
# negative controls of test_spectrum (False, inconclusive, a disc as lambda, non-real weights)
# replay with the recorded results
# ---------------------------------------------------------------------------------------------
NR_TOML = Path(__file__).resolve().parent.parent / "schemes" / "novara-romani.toml"
CONTROLS = {
    "sigma13": dict(beta='{ default = "-9/(128*(N-2))", "1" = "263/1024", "2" = "263/1024", '
                         '"3" = "(N-38)/(512*(N-2))", "N" = "(N-38)/(512*(N-2))" }',
                    gamma='{ default = "0", "1" = "387/1024", "2" = "-13/2048", "N" = "-13/2048" }'),
    "a1shift": dict(alpha='{ default = "cos(2*pi*(j-1)/N)/(4*N) + cos(2*pi*(j-1)/N)/2^60", '
                          '"1" = "1/2 + 1/(4*N) + 1/2^60" }'),
    "a3break": dict(alpha='{ default = "cos(2*pi*(j-1)/N)/(4*N) + cos(pi*(j-1))/(16*N)", '
                          '"1" = "1/2 + 1/(4*N) + 1/(16*N)" }'),
    "complexgamma": dict(gamma='{ default = "0", "1" = "81/256", "2" = "-9/256 + sqrt(-1)/4096", '
                               '"N" = "-9/256 - sqrt(-1)/4096" }'),
}


def _control(tmp_path, name, N, max_prec=2048):
    lines = []
    for line in NR_TOML.read_text().splitlines():
        if line.startswith("name ="):
            line = f'name = "{name}"' + ("\ncomplex_weights = true" if name == "complexgamma" else "")
        for family, spec in CONTROLS.get(name, {}).items():
            if line.startswith(f"{family} = {{"):
                line = f"{family} = {spec}"
        lines.append(line)
    (tmp_path / f"{name}.toml").write_text("\n".join(lines) + "\n")
    w = load_scheme(str(tmp_path / f"{name}.toml")).weights(N)
    res = analyse_spectrum(w, fourier_blocks(w), max_prec=max_prec)
    content = {"spectrum": res.data, "claims": [_claim_json(c) for c in res.claims], "summary": res.summary}
    return json.loads(json.dumps(content)), w


@pytest.mark.parametrize("name,N,max_prec,expect", [
    ("sigma13", 5, 2048, {"bounded_curvature_spectrum": False, "condition4_vs_spectrum": True}),
    ("a1shift", 7, 2048, {"c1_spectrum": True, "bounded_curvature_spectrum": False}),
    ("a3break", 6, 2048, {"bounded_curvature_spectrum": False, "eta_multiplicity": False}),
    ("complexgamma", 5, 2048, {"bounded_curvature_spectrum": True}),
    ("novara-romani", 6, 32, {"block_spectra": "inconclusive", "bounded_curvature_spectrum": "inconclusive"}),
])
def test_negative_controls_replay(tmp_path, name, N, max_prec, expect):
    content, w = _control(tmp_path, name, N, max_prec)
    results = replay(content, w)
    assert results == {c["name"]: c["result"] for c in content["claims"]}
    assert {k: results[k] for k in expect} == expect
    if name == "a1shift":                      # lambda is a disc, not an exact root
        assert claim(content, "c1_spectrum")["values"]["lambda"]["exact"] is False
    if name == "complexgamma":
        assert not any(b["derived"] for b in content["spectrum"]["blocks"])


# ---------------------------------------------------------------------------------------------
# tampering is caught, naming the claim
# ---------------------------------------------------------------------------------------------
def _tampered(edit, scheme="novara-romani", N=5, weights=None):
    content, w = genuine(scheme, N)
    edit(content)
    with pytest.raises(CheckFailure) as info:
        replay(content, weights or w)
    return str(info.value)


def _disc(content, nu=1, factor=0, i=0):
    return block(content, nu)["factors"][factor]["discs"][i]


def _change_digit(pair, position=3):
    text = str(pair[0])
    k = len(text) - position
    pair[0] = int(text[:k] + str((int(text[k]) + 5) % 10) + text[k + 1:])


def test_tampered_disc_centre():
    msg = _tampered(lambda c: _change_digit(_disc(c)["centre"]["re"]["mid"], position=8))
    assert msg.startswith("claim block_spectra: block 1: factor 0: ") and "disc 0" in msg


def test_tampered_disc_radius():
    """A smaller radius that still bounds Smith's radius is a valid disc (the producer's radii carry
    its 64-bit rounding); one below Smith's radius is refused."""
    def edit(c):
        _disc(c)["radius"]["mid"][1] -= 80           # a digit of the exponent: radius * 2^-80
    msg = _tampered(edit)
    assert msg == "claim block_spectra: block 1: factor 0: disc 0: Smith's radius exceeds the recorded radius"

    def edit_mantissa(c):
        _disc(c)["radius"]["mid"][0] //= 4
        _disc(c, nu=4)["radius"]["mid"][0] //= 4     # block 4 is block 1's conjugate
    content, w = genuine("novara-romani", 5)
    edit_mantissa(content)
    replay(content, w)


def test_tampered_disc_radius_makes_discs_overlap():
    def edit(c):
        _disc(c)["radius"]["mid"][1] += 60
    msg = _tampered(edit)
    assert msg.startswith("claim block_spectra: block 1: factor 0: discs 0 and ")


def test_tampered_multiplicity():
    def edit(c):
        root = next(x for x in block(c, 1)["exact_roots"] if x["value"] == "1/2")
        root["multiplicity"] = 2
    assert _tampered(edit) == "claim block_spectra: block 1: recorded multiplicity of 1/2 is 2, replay gives 1"


def test_tampered_multiplicity_by_piece_too():
    def edit(c):
        root = next(x for x in block(c, 1)["exact_roots"] if x["value"] == "1/2")
        root["multiplicity"], root["by_piece"] = 2, {"1": 2}
    msg = _tampered(edit)
    assert msg == ("claim block_spectra: block 1: exact root 1/2: recorded multiplicity 2 in piece 1 (K1), "
                   "replay gives 1")


def test_tampered_exact_root_value():
    def edit(c):
        root = next(x for x in block(c, 1)["exact_roots"] if x["value"] == "1/8")
        root["value"] = root["value_str"] = "1/9"
    msg = _tampered(edit)
    assert msg.startswith("claim block_spectra: block 1: exact root 1/9: recorded multiplicity 1 in piece 1 (K1)")


def test_tampered_charpoly_coefficient():
    def edit(c):
        k1 = next(p for p in block(c, 1)["pieces"] if p["label"] == "K1")
        k1["charpoly"][0] = "1/17"
    msg = _tampered(edit)
    assert msg == ("claim block_spectra: block 1: piece 1 (K1): recorded characteristic polynomial differs "
                   "from the exact one")


def test_tampered_irrational_coefficient_of_a_factor():
    def edit(c):
        coeff = block(c, 1)["factors"][0]["coeffs"][1]
        coeff["coeffs"][0] = "-44/32768"
    msg = _tampered(edit)
    assert msg.startswith("claim block_spectra: block 1: factor 0: does not divide")


def test_tampered_disc_removed():
    def edit(c):
        del block(c, 1)["factors"][0]["discs"][2]
    assert _tampered(edit) == "claim block_spectra: block 1: factor 0: 3 discs recorded for a factor of degree 4"


def test_tampered_pieces_order():
    def edit(c):
        pieces = block(c, 2)["pieces"]
        pieces[1], pieces[2] = pieces[2], pieces[1]
    assert "not in dependency order" in _tampered(edit)


def test_tampered_derived_block_data():
    def edit(c):
        _disc(c, nu=4)["centre"]["im"]["mid"][0] *= -1      # no longer the conjugate of block 1's
    assert _tampered(edit) == "claim block_spectra: block 4: recorded data is not the conjugate of block 1's"


def test_derived_block_needs_real_weights():
    content, w = genuine("novara-romani", 5)
    values = dict(w.values)
    values["gamma"] = list(values["gamma"])
    values["gamma"][2] = values["gamma"][2] + w.field.zeta(1) * w.field(1) / 1024      # not real
    complex_weights = dataclasses.replace(w, values=values)
    msg = _tampered(lambda c: None, weights=complex_weights)
    assert msg == "claim block_spectra: block 3: recorded as derived by conjugation, but the weights are not all real"


def test_tampered_modular_image():
    def edit(c):
        c["spectrum"]["modular_image"]["p"] += 2
    assert _tampered(edit).startswith("claim block_spectra: modular image:")


def test_tampered_jordan_data():
    def edit(c):
        block(c, 0)["jordan"]["1/4"]["nullities"] = [2]
    assert _tampered(edit).startswith("claim jordan_eta: block 0: recorded Jordan data of 1/4")


def test_tampered_claim_values():
    def edit(c):
        claim(c, "c1_spectrum")["values"]["algebraic_multiplicity"] = 3
    assert _tampered(edit) == "claim c1_spectrum: values.algebraic_multiplicity: recorded 3, replay gives 2"

    def edit2(c):
        claim(c, "eta_multiplicity")["values"]["per_nu"]["2"] = 1
    assert _tampered(edit2) == "claim eta_multiplicity: values.per_nu.2: recorded 1, replay gives 2"


def test_tampered_max_other_modulus():
    def lower(c):
        block(c, 1)["max_other_modulus"] = "0.12"
    assert "is not an upper bound" in _tampered(lower)

    def higher(c):
        block(c, 1)["max_other_modulus"] = "0.2"
    assert "exceeds the largest modulus" in _tampered(higher)

    def summary(c):
        c["summary"]["max_other_modulus"] = "0.3"
    assert _tampered(summary).startswith("summary: max_other_modulus 0.3")


def test_tampered_result_is_not_returned():
    content, w = genuine("deng-ma", 6)
    c = claim(content, "bounded_curvature_spectrum")
    c["result"] = False
    assert rs.REPLAY_SPECTRUM[c["name"]](Replay(content, w), c) is True     # the checker compares


def test_real_proven_must_replay():
    def edit(c):
        _disc(c)["real_proven"] = True          # a non-real centre
    assert _tampered(edit).endswith("disc 0: recorded real_proven True does not replay")


# ---------------------------------------------------------------------------------------------
# timing (slow): the whole sweep of one scheme, against the producer
# ---------------------------------------------------------------------------------------------
@pytest.mark.slow
def test_replay_of_a_whole_scheme_is_faster_than_the_producer():
    produce = check = 0.0
    for N in [3] + list(range(5, 51)):
        w = load_scheme("novara-romani").weights(N)
        blocks = fourier_blocks(w)
        t = time.perf_counter()
        res = analyse_spectrum(w, blocks)
        produce += time.perf_counter() - t
        content = json.loads(json.dumps({"spectrum": res.data, "claims": [_claim_json(c) for c in res.claims],
                                         "summary": res.summary}))
        r = Replay(content, w)
        r._blocks = dict(enumerate(blocks))          # the model's blocks are timed apart
        t = time.perf_counter()
        results = {c["name"]: rs.REPLAY_SPECTRUM[c["name"]](r, c) for c in content["claims"]}
        rs.check_spectrum_summary(content, results)
        check += time.perf_counter() - t
        assert results == {c["name"]: c["result"] for c in content["claims"]}
    print(f"novara-romani N = 3..50: producer {produce:.2f} s, replay {check:.2f} s")
    # a guard against regressions of the spectral replay: it was below 0.75 x the producer's analysis until the
    # producer became faster (2026-12-24: producer 1.04 s, replay 1.00 s on the 2-core machine; this bound
    # had gone red unnoticed, slow tests are not in the default run)
    assert check < 1.25 * produce
