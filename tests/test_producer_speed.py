"""The producer's fast paths decide and record exactly what the formulas they replace do.

Issue 10 item 3 (producer speed): the index rows of certificates a run wrote come from their
summaries in memory, the weights of all but each scheme's first valence are evaluated in the worker
that certifies the valence, the garbage collector runs less often during a run, the spectral analysis
decides |z| < t for a disc in flint rationals, dyadic roundings are done in integers, derived blocks
record nothing of their source's, and the initial nets are formed once per eigenvector.  Each test
compares a fast path with the plain formula (Fractions, a fresh read of the file) or with the archive.
"""

import gc
import json
import random
from fractions import Fraction
from math import ceil
from pathlib import Path

import numpy as np
import pytest
from flint import arb

from certify import cli
from certify.archive import _scheme_files, index_markdown, known_rows
from certify.check.pool import GC_THRESHOLD
from certify.certificate import build_certificate
from certify.model.blocks import fourier_blocks
from certify.model.canonical import content_hash
from certify.model.poly import poly_conj
from certify.model.scheme import load_scheme
from certify.regularity import initial_nets
from certify.report import row_of
from certify.spectrum import (_ConjugatePolys, _arb_to_fraction, _disc_mod_lt, _lt_disc, _pairwise_disjoint,
                              _round_up_dyadic, analyse_spectrum, decimal_up)
from helpers import write_variant

ARCHIVE = Path(__file__).resolve().parent.parent / "certificates"


# ------------------------------------------------------------------ plain formulas (Fractions)

def plain_round_up_dyadic(q, bits=40):
    if q <= 0:
        return Fraction(0)
    e = q.numerator.bit_length() - q.denominator.bit_length() - bits
    scaled = q / Fraction(2) ** e
    return Fraction(ceil(scaled)) * Fraction(2) ** e


def plain_decimal_up(q, digits=12):
    q = Fraction(q)
    if q <= 0:
        return "0"
    e = len(str(q.numerator // q.denominator)) - 1 if q >= 1 else -len(str(q.denominator // q.numerator))
    k = digits - 1 - e
    while True:
        n = ceil(q * Fraction(10) ** k)
        if len(str(n)) <= digits + 1:
            break
        k -= 1
    if k <= 0:
        return str(n * 10 ** (-k))
    s = str(n).rjust(k + 1, "0")
    out = s[:-k] + "." + s[-k:]
    return out.rstrip("0").rstrip(".") if "." in out else out


def random_fraction(rng, digits=60):
    return Fraction(rng.randint(1, 10 ** rng.randint(1, digits)), rng.randint(1, 10 ** rng.randint(1, digits)))


def random_dyadic(rng, bits=200):
    return Fraction(rng.randint(-2 ** 60, 2 ** 60), 2 ** rng.randint(0, bits))


# ------------------------------------------------------------------ exact helpers

def test_dyadic_rounding_in_integers_is_the_fraction_formula():
    rng = random.Random(10)
    for _ in range(5000):
        q, bits = random_fraction(rng), rng.choice([10, 40, 64])
        up = _round_up_dyadic(q, bits)
        assert up == plain_round_up_dyadic(q, bits)
        assert up >= q and up.denominator & (up.denominator - 1) == 0          # dyadic, an upper bound
    assert _round_up_dyadic(Fraction(0)) == 0 and _round_up_dyadic(Fraction(-3, 7)) == 0
    assert _round_up_dyadic(Fraction(1, 3), 4) == Fraction(11, 32)              # ceil(32/3) / 32


def test_arb_midpoint_as_fraction():
    rng = random.Random(11)
    for _ in range(2000):
        x = arb(rng.uniform(-1e6, 1e6)) * arb(2) ** rng.randint(-300, 300)
        m, e = x.mid().man_exp()
        assert _arb_to_fraction(x) == Fraction(int(m)) * Fraction(2) ** int(e)
    assert _arb_to_fraction(arb("0.375")) == Fraction(3, 8) and _arb_to_fraction(arb(-12)) == -12


def test_decimal_up_in_integers_is_the_fraction_formula():
    rng = random.Random(12)
    for _ in range(5000):
        q = random_fraction(rng) if rng.random() < 0.8 else random_dyadic(rng) + 1
        digits = rng.choice([3, 12, 25])
        assert decimal_up(q, digits) == plain_decimal_up(q, digits)
        assert Fraction(decimal_up(q, digits)) >= q
    assert decimal_up(Fraction(1, 3)) == "0.333333333334" and decimal_up(Fraction(2, 1)) == "2"


def test_disc_test_in_flint_rationals_decides_as_fractions():
    class Factor:      # a BallFactor's interface for _lt_disc
        ok = True

        def __init__(self, centre, radius):
            self.centres, self.radii = [centre], [radius]

        def disc_squares(self, i):
            from flint import fmpq
            (a, b), r = self.centres[i], self.radii[i]
            a, b = fmpq(a.numerator, a.denominator), fmpq(b.numerator, b.denominator)
            return a * a + b * b, fmpq(r.numerator, r.denominator)

    rng = random.Random(13)
    seen = set()
    for _ in range(4000):
        t = rng.choice([Fraction(1), Fraction(1, 4), Fraction(1, 2), random_dyadic(rng, 40) / 2 ** 60 + 1])
        c = (random_dyadic(rng, 62), random_dyadic(rng, 62))
        r = abs(random_dyadic(rng, 70)) if rng.random() < 0.9 else abs(t - abs(c[0]))   # near the boundary too
        got = _lt_disc((Factor(c, r), 0), t)
        assert got == _disc_mod_lt(c, r, t)
        seen.add(got)
    assert seen == {True, False, None}
    # on the boundary |c| + r = t: neither inside (strict) nor outside
    assert _lt_disc((Factor((Fraction(1, 8), Fraction(0)), Fraction(1, 8)), 0), Fraction(1, 4)) is None
    bad = Factor((Fraction(0), Fraction(0)), Fraction(1))
    bad.ok = False
    assert _lt_disc((bad, 0), Fraction(1)) is None


def test_pairwise_disjointness_in_flint_rationals():
    rng = random.Random(14)
    for _ in range(500):
        d = rng.randint(2, 6)
        centres = [(random_dyadic(rng, 20), random_dyadic(rng, 20)) for _ in range(d)]
        radii = [abs(random_dyadic(rng, 22)) for _ in range(d)]
        plain = all((radii[i] + radii[j]) ** 2 < (centres[i][0] - centres[j][0]) ** 2 + (centres[i][1] - centres[j][1]) ** 2
                    for i in range(d) for j in range(i + 1, d))
        assert _pairwise_disjoint(centres, radii) == plain
    # touching discs are not disjoint
    assert not _pairwise_disjoint([(Fraction(0), Fraction(0)), (Fraction(1), Fraction(0))], [Fraction(1, 2)] * 2)
    assert _pairwise_disjoint([(Fraction(0), Fraction(0)), (Fraction(1), Fraction(0))], [Fraction(1, 3)] * 2)


# ------------------------------------------------------------------ spectrum records

def test_derived_blocks_record_only_their_eigenvalues_and_conjugate_lazily():
    w = load_scheme("li-ma-bao").weights(7)
    res = analyse_spectrum(w, fourier_blocks(w))
    for spec, entry in zip(res.spectra, res.data["blocks"]):
        derived = spec.derived_from is not None
        assert derived == (spec.nu > 7 - spec.nu)
        assert ("pieces" in entry) == ("certificates" in entry) == ("centre_row_zero" in entry) == (not derived)
        assert all(("coeffs" in f) == (not derived) for f in entry["factors"])
        if derived:
            source = res.spectra[spec.derived_from]
            assert isinstance(spec.piece_charpolys, _ConjugatePolys)
            assert len(spec.piece_charpolys) == len(source.piece_charpolys)
            assert list(spec.piece_charpolys) == [poly_conj(p) for p in source.piece_charpolys]
            assert spec.piece_charpolys[-1] == poly_conj(source.piece_charpolys[-1])
            # the conjugate discs: the same radius and real part, the imaginary part negated
            for f, g in zip(entry["factors"], res.data["blocks"][spec.derived_from]["factors"]):
                for a, b in zip(f["discs"], g["discs"]):
                    assert a["radius"] == b["radius"] and a["centre"]["re"] == b["centre"]["re"]
                    assert a["modulus_upper"] == b["modulus_upper"]
                    assert a["centre"]["im"]["mid"][0] == -b["centre"]["im"]["mid"][0]


@pytest.mark.parametrize("scheme, N", [("li-ma-bao", 5), ("deng-ma", 8), ("novara-romani", 13), ("novara-romani", 6)])
def test_certificate_content_equals_the_archive(scheme, N):
    """The whole content (spectrum, Condition 5.a, Jacobian records) is the archive's, byte for byte."""
    content, _ = build_certificate(load_scheme(scheme), N)
    archived = json.loads((ARCHIVE / scheme / f"N{N:03d}.json").read_text())
    assert content_hash(content) == archived["content_sha256"]
    assert json.loads(json.dumps(content)) == archived["certificate"]


def test_initial_nets_are_kept_and_returned_as_copies():
    from certify.charmap import subdominant_eigenvector
    w = load_scheme("novara-romani").weights(5)
    eig = subdominant_eigenvector(fourier_blocks(w)[1])
    lo, hi = initial_nets(eig)
    fresh = type(eig)(eig.N, eig.field, eig.values, eig.claim)          # nothing kept
    assert np.array_equal(lo, initial_nets(fresh)[0]) and np.array_equal(hi, initial_nets(fresh)[1])
    assert (lo <= hi).all() and (hi - lo <= 1).all()
    lo[0, 0, 0] += 1000                                                   # the kept nets are not touched
    assert np.array_equal(initial_nets(eig)[0], initial_nets(fresh)[0])
    coarse = initial_nets(eig, 36)
    assert not np.array_equal(coarse[0], initial_nets(eig)[0])            # kept per P


# ------------------------------------------------------------------ the run

def test_index_rows_from_memory_equal_rows_read_from_the_files(tmp_path):
    rows, notes, errors, computed, _ = cli.run_valences([load_scheme("novara-romani")], [3, 5, 6], tmp_path)
    assert computed == 3 and not errors
    written = [(name, N, summary) for name, N, summary, _, how in rows]
    known = known_rows(tmp_path, written)
    assert sorted(known) == sorted(_scheme_files(tmp_path, ["novara-romani"]))
    for path, row in known.items():
        assert row == row_of(path)
    folder = tmp_path / "novara-romani"
    assert (folder / "INDEX.md").read_text() == index_markdown(_scheme_files(tmp_path, ["novara-romani"]))
    # a wrong summary in memory would show in the index: the rows are taken from it
    forged = known_rows(tmp_path, [("novara-romani", 3, dict(written[0][2], subdominant="1/3"))])
    assert next(iter(forged.values()))["subdominant"] == "1/3" != row_of(folder / "N003.json")["subdominant"]


def test_a_bad_weight_found_by_a_worker_skips_that_valence_only(tmp_path):
    path = write_variant(tmp_path, "novara-romani",
                         [(r'^beta = \{ default = "-9/\(128\*\(N-2\)\)"', 'beta = { default = "-9/(128*(N-9))"')])
    out = tmp_path / "out"
    rows, _, errors, computed, _ = cli.run_valences([load_scheme(path)], [3, 5, 9, 10], out, jobs=2)
    assert computed == 3 and sorted(r[1] for r in rows) == [3, 5, 10]
    assert len(errors) == 1 and "beta_7 (j=4) at N=9: division by zero" in errors[0] and str(path) in errors[0]
    assert sorted(p.name for p in (out / "variant").glob("N*.json")) == ["N003.json", "N005.json", "N010.json"]
    assert "N009" not in (out / "variant" / "INDEX.md").read_text()


def test_a_bad_first_valence_is_found_before_any_file_is_written(tmp_path):
    path = write_variant(tmp_path, "novara-romani",
                         [(r'^beta = \{ default = "-9/\(128\*\(N-2\)\)"', 'beta = { default = "-9/(128*(N-5))"')])
    out = tmp_path / "out"
    tasks_errors = []
    tasks = cli._plan([load_scheme(path)], [5, 6], _args(out), [], tasks_errors)
    assert [t[2] for t in tasks] == [6] and "at N=5: division by zero" in tasks_errors[0]
    assert not out.exists()


def _args(out):
    import argparse
    return argparse.Namespace(out=out, jobs=1, max_depth=10, max_nets=cli.DEFAULT_MAX_NETS, force=False)


def test_tasks_ordered_by_estimated_cost():
    assert [cli._cost(N) for N in (3, 5, 6, 8, 12, 49)] == [6, 20, 12, 32, 48, 49 * 42]
    tasks = cli._plan([load_scheme("deng-ma")], [3, 5, 6, 7, 8], _args(Path("/nonexistent")), [], [])
    assert [t[2] for t in tasks] == [7, 8, 5, 6, 3]          # 42, 32, 20, 12, 6


def test_collector_thresholds_restored_after_a_run(tmp_path):
    before, frozen = gc.get_threshold(), gc.get_freeze_count()
    inside = []
    real = cli.open_executor

    def spy(spec):
        inside.append((gc.get_threshold(), gc.get_freeze_count()))
        return real(spec)

    cli.open_executor = spy
    try:
        cli.run_valences([load_scheme("novara-romani")], [3], tmp_path)
    finally:
        cli.open_executor = real
    assert inside[0][0] == GC_THRESHOLD and inside[0][1] >= frozen
    assert gc.get_threshold() == before and gc.get_freeze_count() == frozen


def test_single_point_pieces_encoded_as_the_general_encoder_does():
    from certify.spectrum import _Encoder, _piece_charpoly, block_spectrum
    w = load_scheme("li-ma-bao").weights(9)
    spec = block_spectrum(fourier_blocks(w)[2])
    fast = 0
    for cp in spec.piece_charpolys:
        assert _piece_charpoly(cp, spec.field.one, _Encoder()) == _Encoder().poly(cp)
        fast += len(cp) == 2 and cp[1] is spec.field.one and cp[0].poly.is_zero()
    assert fast == 31 and len(spec.pieces) == 36                 # the single points with a zero diagonal entry
    F = spec.field
    assert _piece_charpoly([F(Fraction(-1, 8)), F.one], F.one, _Encoder()) == ["-1/8", "1"]
    assert _piece_charpoly([F.zero, F(1)], F.one, _Encoder()) == ["0", "1"]      # another 1: the general path


@pytest.mark.parametrize("scheme", ["li-ma-bao", "novara-romani"])
def test_row_sums_and_products_as_field_sums(scheme):
    """The eigenvector-of-1 row test and the Jordan-structure products equal the sums of field elements."""
    from certify.spectrum import _matmul, _sums_to_one
    w = load_scheme(scheme).weights(10)
    blocks = fourier_blocks(w)
    F = w.field
    for nu in (0, 1, 2):
        rows = blocks[nu].rows
        assert [_sums_to_one(r) for r in rows] == [sum(r, F.zero) == 1 for r in rows]
    assert all(_sums_to_one(r) for r in blocks[0].rows)                        # Condition 1: S-hat_0 1 = 1
    assert not _sums_to_one([F(Fraction(1, 2)), F(Fraction(1, 2)), F.zeta(1) - F.zeta(1) + F(Fraction(1, 64))])
    A = [r[:16] for r in blocks[2].rows[:16]]
    plain = [[sum((A[i][t] * A[t][j] for t in range(16) if not A[i][t].is_zero()), F.zero) for j in range(16)]
             for i in range(16)]
    assert _matmul(A, A, F) == plain
