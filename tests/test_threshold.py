"""The Condition 4.a threshold as a theorem (issue 11 item 1): exact values, a float64 sweep that
must agree with them, forged certificates that must be rejected, byte-reproducibility, the
per-valence admissible C-intervals against the shipped schemes, and the checker's primitives."""

import copy
import json
import subprocess
import sys
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
from flint import fmpq, fmpq_mpoly_ctx, fmpq_poly

from certify.check import replay_threshold as R
from certify.check.errors import CheckFailure
from certify.condition4 import (PAPER_SIGMA, SIGMA_LOWER, SIGMA_UPPER, admissible, admissible_C_intervals,
                                approx_quartic_roots, build_threshold_certificate, conditions_cC)
from certify.conditions import fourier_sum
from certify.model.scheme import load_scheme
from certify.threshold_cli import threshold_main, threshold_text

ROOT = Path(__file__).resolve().parent.parent
ARCHIVED = ROOT / "certificates" / "condition4" / "threshold.json"


@pytest.fixture(scope="module")
def content():
    return build_threshold_certificate()


# --- the exact result ----------------------------------------------------------------------------

def test_exact_thresholds(content):
    result = R.verify_threshold_content(content)
    assert (result.lower, result.upper) == (Fraction(9, 320), Fraction(19, 48)) == (SIGMA_LOWER, SIGMA_UPPER)
    assert result.paper == Fraction(29, 1024) == PAPER_SIGMA
    assert SIGMA_LOWER < PAPER_SIGMA < SIGMA_UPPER                    # the paper's value is sufficient ...
    assert PAPER_SIGMA - SIGMA_LOWER == Fraction(1, 5120)             # ... not sharp: 9/320 = 28.8/2^10
    assert SIGMA_LOWER * 2 ** 10 == Fraction(144, 5) and SIGMA_UPPER * 2 ** 10 == Fraction(1216, 3)


def test_thresholds_by_hand():
    """The two ends come from c = 1: q(1) = (1 + c)(1920 sigma - 2(c + 26))/512 along the line, and
    q(-1) > 0 iff sigma < (c^2 - 45c + 804)/(960 (1 + c)), decreasing in c, 19/48 at c = 1."""
    cC = conditions_cC()
    ctx = fmpq_mpoly_ctx.get(("c", "y"), "lex")
    c, s = ctx.gens()
    a4 = cC["a4"].compose(c, fmpq(25, 64) - s * (1 + c))
    assert a4 == (1 + c) * (1920 * s - 2 * (c + 26)) / 512
    assert (1920 * SIGMA_LOWER - 2 * 27) == 0
    a0 = cC["a0"].compose(c, fmpq(25, 64) - s * (1 + c))
    assert a0.subs({"c": 1}).subs({"y": fmpq(19, 48)}) == 0


def _max_modulus(sigma, cs):
    """approx_: the largest |lambda_3..6| over the c samples for the line of sigma (numpy roots)."""
    return max(np.abs(approx_quartic_roots(c, 25 / 64 - sigma * (1 + c))).max() for c in cs)


CS = np.linspace(-1.0, 1.0, 801)[1:]          # c in (-1, 1], the smallest 1 + c is 2.5e-3


@pytest.mark.parametrize("threshold, inside", [(SIGMA_LOWER, +1), (SIGMA_UPPER, -1)])
def test_float_sweep_agrees_with_exact_threshold(threshold, inside):
    t = float(threshold)
    for delta in (1e-4, 1e-6, 1e-8):
        assert _max_modulus(t + inside * delta, CS) < 0.25
        assert _max_modulus(t - inside * delta, CS) > 0.25
    lo, hi = t - 1e-3, t + 1e-3                # bisection of the float predicate
    for _ in range(60):
        mid = (lo + hi) / 2
        ok = _max_modulus(mid, CS[-3:]) < 0.25  # the binding c is c = 1 at both ends
        lo, hi = ((lo, mid) if ok else (mid, hi)) if inside > 0 else ((mid, hi) if ok else (lo, mid))
    assert abs((lo + hi) / 2 - t) < 1e-9
    assert _max_modulus(t, [1.0]) == pytest.approx(0.25, abs=1e-9)   # at the threshold: |lambda| = 1/4


def test_fig3_sigmas():
    """Fig. 3's sigma_i = (13 + 4i)/2^10: i = 0..3 fail (below 28.8/2^10), i = 4..8 hold; the float
    sweep says the same; and from 19/48 on every sigma fails at c = 1 (a root <= -1/4)."""
    for i in range(9):
        sigma = Fraction(13 + 4 * i, 2 ** 10)
        exact = SIGMA_LOWER < sigma < SIGMA_UPPER
        assert exact == (i >= 4)
        assert (_max_modulus(float(sigma), CS) < 0.25) == exact
    assert _max_modulus(0.4, [1.0]) > 0.25 and _max_modulus(0.39, CS) < 0.25


def test_c_minus_one(content):
    """At c = -1 (C = 25/64) lambda = 1/4 is a root, the others are smaller (float cross-check)."""
    roots = np.sort(np.abs(approx_quartic_roots(-1.0, 25 / 64)))
    assert roots[-1] == pytest.approx(0.25, abs=1e-12) and roots[-2] < 0.24
    assert content["c_minus_one"]["C"] == "25/64"


def test_hurwitz_conditions_match_float_roots():
    """On a grid of (c, C), 'all six conditions > 0' equals 'all numpy roots below 1/4' (away from
    the boundary)."""
    rng = np.random.default_rng(5)
    cC = {k: v for k, v in R.hurwitz_cC().items()}
    agree = 0
    for _ in range(400):
        c, C = Fraction(int(rng.integers(-1000, 1001)), 1000), Fraction(int(rng.integers(-700, 1200)), 1000)
        vals = [sum(v * c ** i * C ** j for (i, j), v in P.items()) for P in cC.values()]
        modulus = np.abs(approx_quartic_roots(float(c), float(C))).max()
        if abs(modulus - 0.25) > 1e-9:
            assert all(v > 0 for v in vals) == (modulus < 0.25), (c, C)
            agree += 1
        assert admissible(c, C) == all(v > 0 for v in vals)
    assert agree > 300


# --- forgeries -----------------------------------------------------------------------------------

def _forge(content, edit):
    forged = copy.deepcopy(content)
    edit(forged)
    return forged


def _rejects(forged, match=None):
    with pytest.raises(CheckFailure, match=match):
        R.verify_threshold_content(forged)


def _inner_point(content, rule="resultant"):
    """The index of a point inside the admissible interval decided by the resultant rule."""
    claim = content["claim"]
    return next(k for k in range(claim["lower_point"] + 1, claim["upper_point"])
                if rule in content["point_rules"][k].values())


def test_forged_interval_moved(content):
    k = _inner_point(content)

    def edit(f):
        lo, hi = (Fraction(x) for x in f["points"][k]["interval"])
        f["points"][k]["interval"] = [str(hi + (hi - lo) / 1000), str(hi + (hi - lo) / 100)]
    _rejects(_forge(content, edit), "does not isolate|not above|not below")


def test_forged_interval_overlaps_neighbour(content):
    def edit(f):
        f["points"][3]["interval"][1] = f["points"][4]["interval"][1]
    _rejects(_forge(content, edit))


def test_forged_point_dropped(content):
    def edit(f):
        k = _inner_point(f)
        del f["points"][k], f["point_rules"][k], f["cells"][k]
        f["claim"]["upper_point"] -= 1
    _rejects(_forge(content, edit), "real roots")


def test_forged_rational_value(content):
    def edit(f):
        f["points"][f["claim"]["lower_point"]]["value"] = "29/1024"
    _rejects(_forge(content, edit))


@pytest.mark.parametrize("field", ["sign_at_1", "holds", "roots"])
def test_forged_sign(content, field):
    def edit(f):
        cell = f["cells"][f["claim"]["lower_point"]]["truth"]["a4"]    # the cell just below 9/320
        cell[field] = {"sign_at_1": -cell["sign_at_1"], "holds": not cell["holds"], "roots": cell["roots"] + 1}[field]
    _rejects(_forge(content, edit), "recorded")


def test_forged_polynomials(content):
    def poly_cC(f):
        term = f["conditions"][5]["poly_cC"][0]
        term[2] = str(Fraction(term[2]) + Fraction(1, 2 ** 20))
    _rejects(_forge(content, poly_cC), "not the one of")

    def line(f):
        f["conditions"][4]["poly_c_sigma"].append([3, 0, "1/1000"])
    _rejects(_forge(content, line), "along C")

    def critical(f):
        f["conditions"][5]["critical"]["resultant"][0] = "0"
    _rejects(_forge(content, critical), "critical polynomial")


def test_forged_claim(content):
    _rejects(_forge(content, lambda f: f["claim"].update(sigma_lower="29/1024")))
    _rejects(_forge(content, lambda f: f["claim"].update(paper_sigma="1/64")), "paper")
    _rejects(_forge(content, lambda f: f["claim"].update(lower_point=f["claim"]["lower_point"] - 1)), "claim")
    _rejects(_forge(content, lambda f: f["claim"].update(upper_point=f["claim"]["upper_point"] + 1)), "claim")


def test_forged_rules(content):
    k = _inner_point(content)
    name = next(n for n, r in content["point_rules"][k].items() if r == "resultant")
    _rejects(_forge(content, lambda f: f["point_rules"][k].update({name: "undecided"})), "undecided")
    _rejects(_forge(content, lambda f: f["point_rules"][k].update({name: "sign_at_1"})), "sign_at_1")
    lo = content["claim"]["lower_point"]
    _rejects(_forge(content, lambda f: f["point_rules"][lo].update(a4="resultant")), "c=1")
    _rejects(_forge(content, lambda f: f["point_rules"][lo].update(a0="resultant")), "cell")


def test_forged_c_minus_one(content):
    _rejects(_forge(content, lambda f: f["c_minus_one"].update(C="99/256")), "25/64")
    _rejects(_forge(content, lambda f: f["c_minus_one"]["cubic_hurwitz"].__setitem__(0, "1")), "cubic")


def test_malformed_data_fail_closed(content):
    """Every kind of malformed datum is a CheckFailure, never another exception."""
    edits = [lambda f: f["points"][0].update(interval=["1/0", "1"]),
             lambda f: f["points"][0].update(interval="x"),
             lambda f: f["cells"][0].update(sample=0.5),
             lambda f: f["cells"][0]["truth"]["a0"].update(roots=True),
             lambda f: f["conditions"][0].update(poly_cC=[[0, 0]]),
             lambda f: f["conditions"][0].update(poly_cC=[[10 ** 6, 0, "1"]]),
             lambda f: f["conditions"][0]["critical"].update({"c=1": ["1"] * 1000}),
             lambda f: f.pop("claim"),
             lambda f: f.update(tool={"name": "other", "version": "1"}),
             lambda f: f.update(points=[{}] * 1000)]
    for edit in edits:
        _rejects(_forge(content, edit))


def test_random_leaf_corruptions_fail_closed(content):
    """A deterministic sample of leaves, each replaced by a wrong value: CheckFailure every time."""
    leaves = []

    def walk(node, path):
        items = node.items() if isinstance(node, dict) else enumerate(node)
        for k, v in items:
            if isinstance(v, (dict, list)):
                walk(v, path + [k])
            elif path[:1] != ["quartic"] and not (path and path[-1] == "meaning") and k not in ("meaning", "statement"):
                leaves.append(path + [k])
    walk(content, [])
    rng = np.random.default_rng(11)
    for i in rng.choice(len(leaves), size=25, replace=False):
        path = leaves[int(i)]
        forged = copy.deepcopy(content)
        node = forged
        for k in path[:-1]:
            node = node[k]
        old = node[path[-1]]
        node[path[-1]] = {str: "7/3", int: 5, bool: (not old) if isinstance(old, bool) else 0}.get(type(old), "x")
        if node[path[-1]] == old:
            node[path[-1]] = "13/7"
        if path[:2] == ["tool", "version"]:
            continue
        _rejects(forged)


# --- the certificate file ------------------------------------------------------------------------

def test_byte_reproducible_and_archived(content):
    text = threshold_text(content)
    assert threshold_text(build_threshold_certificate()) == text
    assert ARCHIVED.read_text() == text
    assert R.verify_threshold_file(ARCHIVED).upper == SIGMA_UPPER


def test_file_hash_and_cli(tmp_path, capsys):
    out = tmp_path / "t.json"
    assert threshold_main(["-o", str(out)]) == 0
    assert out.read_text() == ARCHIVED.read_text()
    assert threshold_main(["--verify", str(out)]) == 0
    assert "sigma in (9/320, 19/48)" in capsys.readouterr().out
    doc = json.loads(out.read_text())
    doc["certificate"]["claim"]["sigma_upper"] = "1/2"
    out.write_text(json.dumps(doc))
    assert threshold_main(["--verify", str(out)]) == 1
    assert "content_sha256" in capsys.readouterr().out
    out.write_text("{")
    assert threshold_main(["--verify", str(out)]) == 1
    assert threshold_main(["--verify", str(tmp_path / "missing.json")]) == 1
    assert threshold_main(["-o", str(out / "below-a-file.json")]) == 2


# --- per valence ---------------------------------------------------------------------------------

@pytest.mark.parametrize("name", ["li-ma-bao", "deng-ma", "novara-romani"])
@pytest.mark.parametrize("N", [3, 5, 6, 7, 8, 12, 49, 50])
def test_shipped_schemes_inside_their_intervals(name, N):
    w = load_scheme(name).weights(N)
    intervals = admissible_C_intervals(N)
    F = w.field
    for entry in intervals:
        nu = entry["nu"]
        C = fourier_sum(w, "gamma", nu)
        c = F.cos_turns(Fraction(nu, N))
        if 2 * nu == N and name != "novara-romani":           # C = 25/64: lambda = 1/4 exactly (K3 at N/2)
            assert C == Fraction(25, 64) and not admissible(c, C)
            continue
        assert admissible(c, C)
        for side, sign in (("lower", 1), ("upper", -1)):
            piece, end = entry[side]
            ball = end if piece == "D3" else end.to_acb(128).real
            gap = (C.to_acb(128).real - ball) * sign
            assert gap > 0
        if 2 * nu == N:                                        # c = -1: the upper end is 25/64 exactly
            assert entry["upper"][0] == "a4" and entry["upper"][1] == Fraction(25, 64)
            assert not admissible(c, F(Fraction(25, 64)))       # lambda = 1/4 exactly
            if name == "novara-romani":
                assert C == Fraction(99, 256)


def test_mutated_C_leaves_its_interval():
    N = 6
    for entry in admissible_C_intervals(N):
        c = entry["c"]
        for side, step in (("lower", Fraction(-1, 1000)), ("upper", Fraction(1, 1000))):
            piece, end = entry[side]
            if piece != "D3":
                assert not admissible(c, end) and not admissible(c, end + step)
                assert admissible(c, end - step)


def test_interval_pieces():
    """Upper end: lambda = 1/4 (a4) at every c; lower end: lambda = -1/4 (a0) for c near 1, the complex
    pair (D3) for c near -1."""
    entries = admissible_C_intervals(12)
    assert all(e["upper"][0] == "a4" for e in entries)
    pieces = {e["nu"]: e["lower"][0] for e in entries}
    assert pieces[0] == pieces[1] == "a0" and pieces[6] == pieces[4] == "D3"


# --- checker primitives --------------------------------------------------------------------------

def _P(*coeffs):
    return tuple(Fraction(x) for x in coeffs)


def test_sturm_counts():
    p = R._mul(R._mul(_P(-1, 1), _P(-2, 1)), _P(3, 1))            # (x - 1)(x - 2)(x + 3)
    assert R.real_root_count(p) == 3
    assert R.roots_in(p, Fraction(1), Fraction(2)) == 1           # (1, 2]: the root 2
    assert R.roots_in(p, Fraction(0), Fraction(1)) == 1
    assert R.roots_in(p, Fraction(-3), Fraction(1, 2)) == 0
    q = R._mul(R._mul(_P(0, 1), _P(0, 1)), _P(-1, 1))             # x^2 (x - 1): a double root at an end
    assert R.roots_in(q, Fraction(-1), Fraction(0)) == 1 and R.roots_in(q, Fraction(0), Fraction(1)) == 1
    assert R.roots_in(q, Fraction(0), Fraction(1, 2)) == 0
    assert R.real_root_count(_P(1, 0, 1)) == 0 and R.real_root_count(R._mul(_P(1, 0, 1), _P(1, 0, 1))) == 0


def test_resultants_and_critical_polynomials_match_flint():
    ctx = fmpq_mpoly_ctx.get(("c", "y"), "lex")
    rng = np.random.default_rng(3)
    for _ in range(5):
        terms = {(int(i), int(j)): Fraction(int(rng.integers(-9, 10)), int(rng.integers(1, 5)))
                 for i, j in rng.integers(0, 4, size=(6, 2))}
        terms[(3, 0)] = Fraction(1)
        P = {k: v for k, v in terms.items() if v}
        fP = ctx.from_dict({k: fmpq(v.numerator, v.denominator) for k, v in P.items()})
        mine = R.critical_polynomials(P)["resultant"]
        theirs = fP.resultant(fP.derivative("c"), "c")
        coeffs = {e[1]: v for e, v in theirs.to_dict().items()}
        ref = fmpq_poly([coeffs.get(k, 0) for k in range(max(coeffs) + 1)])
        ref = ref / ref[ref.degree()]
        assert [Fraction(int(ref[k].p), int(ref[k].q)) for k in range(ref.degree() + 1)] == list(mine)


def test_checker_recomputes_the_producer_polynomials(content):
    for entry, (name, P) in zip(content["conditions"], R.hurwitz_cC().items()):
        assert R._bipoly(entry["poly_cC"], name) == P


# --- the region in (c, C) ------------------------------------------------------------------------

C_X = (225 - 9 * 601 ** 0.5) / 16          # a0 = a1 = 0 at C = L0(c): a double root lambda = -1/4


def test_region_switch_point(content):
    sw = content["region"]["switch"]
    assert [Fraction(x) for x in sw["poly"]] == [Fraction(243, 32), Fraction(-900, 32), Fraction(1)]
    lo, hi = (Fraction(x) for x in sw["interval"])
    assert lo < C_X < hi and hi - lo <= Fraction(1, 2 ** 15)
    L0 = -(C_X ** 2 - 45 * C_X + 429) / 960
    roots = approx_quartic_roots(C_X, L0)
    assert np.sort(np.abs(roots + 0.25))[:2] == pytest.approx([0, 0], abs=1e-6)   # double root -1/4


def test_region_pieces_per_valence_agree_with_switch():
    for N in (5, 7, 12, 20):
        for e in admissible_C_intervals(N):
            c = float(e["c"].to_acb(64).real.mid())
            assert e["lower"][0] == ("a0" if c > C_X else "D3")


def test_region_float_boundary():
    """Just inside the claimed ends all roots are < 1/4 in modulus, just outside one is not."""
    for c in np.linspace(-1, 1, 41):
        U4 = (349 - 27 * c - c * c) / 960
        if c > C_X + 1e-3:
            lower = -(c * c - 45 * c + 429) / 960
        else:
            D3 = R.hurwitz_cC()["D3"]
            coeffs = [sum(float(v) * c ** i for (i, j), v in D3.items() if j == k) for k in range(3)]
            lower = min(np.roots(coeffs[::-1]).real)
        for C, inside in ((U4 - 1e-7, True), (U4 + 1e-7, False), (lower + 1e-7, True), (lower - 1e-7, False)):
            assert (np.abs(approx_quartic_roots(c, C)).max() < 0.25) == inside, (c, C)


def test_forged_region(content):
    def sign(f):
        f["region"]["signs"][0]["left"] = -f["region"]["signs"][0]["left"]
    _rejects(_forge(content, sign), "does not have the signs")

    def switch(f):
        f["region"]["switch"]["interval"] = ["1/2", "3/4"]
    _rejects(_forge(content, switch), "switch")

    def end(f):
        f["region"]["ends"]["U4"][0] = "1/3"
    _rejects(_forge(content, end), "end U4")

    def dropped(f):
        f["region"]["signs"].pop()
    _rejects(_forge(content, dropped), "entries")


def test_figure_reproducible(content, tmp_path):
    pytest.importorskip("matplotlib")
    from certify.condition4 import approx_draw_region
    a = approx_draw_region(content, tmp_path / "a.png")
    assert approx_draw_region(content, tmp_path / "b.png") == a and a[:8] == b"\x89PNG\r\n\x1a\n"
    assert (ROOT / "docs" / "figures" / "condition4.png").read_bytes() == a


def test_novara_romani_sigma_outside_the_uniform_interval_yet_admissible():
    """Novara-Romani's sigma_nu = 9/128 + 1/(256 (1 + c)) grows as c -> -1: at N = 49, nu = 24 it is
    far above 19/48 (no single line works for every c), yet C_nu is admissible at its own c (the
    per-c bound (25/64 - lower(c))/(1 + c) is larger still)."""
    from certify.conditions import sigma
    N, nu = 49, 24
    w = load_scheme("novara-romani").weights(N)
    s = sigma(w, nu)
    assert (s - SIGMA_UPPER).sign() > 0 and (s - 1).sign() > 0
    assert admissible(w.field.cos_turns(Fraction(nu, N)), fourier_sum(w, "gamma", nu))


@pytest.mark.parametrize("name, N", [("novara-romani", 5), ("novara-romani", 6), ("deng-ma", 7), ("li-ma-bao", 3)])
def test_quartic_is_the_charpoly_of_the_K3_piece(name, N):
    """(4.5) as transcribed is the characteristic polynomial of a 4x4 piece of every block S-hat_nu
    (exactly, in Q(zeta_M)): the theorem is about the model's eigenvalues, not only the paper's formula."""
    from helpers import charpoly
    from certify.model.blocks import dependency_pieces, fourier_blocks
    w = load_scheme(name).weights(N)
    F, blocks = w.field, fourier_blocks(w)
    for nu in range(N):
        block = blocks[nu]
        c, C = F.cos_turns(Fraction(nu, N)), fourier_sum(w, "gamma", nu)
        quartic = [F(Fraction(1, 2 ** 16)), (128 * C - 80 + 18 * c - 2 * c * c) / 2 ** 15,
                   -Fraction(3, 2 ** 10) * (3 * c - 11), -C, F.one]
        polys = [charpoly(block.submatrix(p), F) for p in dependency_pieces(block) if len(p) == 4]
        assert any(all((a - b).is_zero() for a, b in zip(p, quartic)) for p in polys), nu


def test_sigma_form_per_nu():
    """On the line, the exact per-c interval: sigma > (c + 26)/960 (from a4, exactly), and the upper
    end (c^2 - 45c + 804)/(960 (1 + c)) where the lower C-end is L0; the uniform ends are the c = 1 values."""
    for e in admissible_C_intervals(12):
        c = e["c"]
        if e["sigma"] is None:
            assert e["nu"] == 6
            continue
        lo, hi = e["sigma"]
        assert lo == (c + 26) / 960
        if e["lower"][0] == "a0":
            assert hi == (c * c - 45 * c + 804) / (960 * (1 + c))
        if e["nu"] == 0:
            assert (lo, hi) == (SIGMA_LOWER, SIGMA_UPPER)
        a, b, g = e["D3_quadratic"][::-1]
        assert len(e["D3_quadratic"]) == 3 and a == Fraction(-289, 4)


def test_certify_verify_replays_the_threshold_certificate_in_a_folder_run(tmp_path):
    """`certify verify DIR` replays threshold.json beside the valence certificates (one OK line naming the exact
    interval); a forged one in a folder is one FAIL line and the other files are still verified."""
    import shutil
    from certify.cli import main as cli_main
    root = Path(__file__).resolve().parent.parent / "certificates"
    folder = tmp_path / "archive"
    shutil.copytree(root / "condition4", folder / "condition4")
    shutil.copytree(root / "deng-ma", folder / "deng-ma", ignore=lambda d, names: [n for n in names if n != "N005.json"])
    r = subprocess.run([sys.executable, "-m", "certify.cli", "verify", str(folder)], capture_output=True, text=True)
    assert r.returncode == 0 and "2 of 2 certificates verified" in r.stdout, r.stdout + r.stderr
    assert "OK   condition4 threshold" in r.stdout and "sigma in (9/320, 19/48)" in r.stdout
    doc = json.loads((folder / "condition4" / "threshold.json").read_text())
    text = json.dumps(doc).replace('"9/320"', '"9/330"', 1)
    assert text != json.dumps(doc)
    (folder / "condition4" / "threshold.json").write_text(text)
    r = subprocess.run([sys.executable, "-m", "certify.cli", "verify", str(folder)], capture_output=True, text=True)
    assert r.returncode == 1 and "1 of 2 certificates verified" in r.stdout and "Traceback" not in r.stderr
    assert "FAIL condition4 threshold" in r.stdout and "OK   deng-ma N=5" in r.stdout
    assert cli_main(["threshold", "--verify", str(root / "condition4" / "threshold.json")]) == 0
