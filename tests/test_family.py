"""Scheme families (certify.family): one symmetric Fourier mode of the gammas or the betas.

The theorems of certify/family.py are tested against ordinary certification: points inside the
certified t-interval, taken as ordinary schemes, certify; points outside fail bounded_curvature_spectrum;
at an a4 end (a root lambda = 1/4) the scheme still certifies; random t (hypothesis) agree; beta modes
certify at far-off t; the command line and family files give one-line errors for bad input.
"""

import json
from fractions import Fraction as Fr

import pytest
from hypothesis import given, settings, strategies as st

from certify.api import certify_valence
from certify.condition4 import admissible
from certify.check.replay_family import verify_family_content
from certify.family import FamilyError, _ball, analyse, family_certificate, mode_scheme, quartic
from certify.model.blocks import fourier_sums
from certify.model.scheme import load_scheme
from helpers import write_variant

NR = load_scheme("novara-romani")


def test_mode_scheme_adds_the_mode_to_every_gamma():
    """gamma_j(t) - gamma_j = t cos(2 pi k (j - 1) / N) exactly, alpha and beta unchanged."""
    N, k, t = 7, 2, Fr(1, 64)
    w0, w1 = NR.weights(N), mode_scheme(NR, k, t).weights(N)
    F = w0.field
    for j in range(1, N + 1):
        assert w1.values["gamma"][j - 1] - w0.values["gamma"][j - 1] == t * F.cos_turns(Fr(k * (j - 1), N))
    assert w1.values["alpha"] == w0.values["alpha"] and w1.values["beta"] == w0.values["beta"]


def test_quartic_is_the_threshold_module_s():
    """quartic(F, c, C) is (4.5): at c = 1/2, C = 1/3 its coefficients are the exact ones."""
    F = NR.weights(6).field
    c, C = Fr(1, 2), Fr(1, 3)
    got = quartic(F, F(c), F(C))
    g, h = -Fr(3, 1024) * (3 * c - 11), (128 * C - 80 + 18 * c - 2 * c * c) / 2 ** 15
    assert got == [F(Fr(1, 2 ** 16)), F(h), F(g), F(-C), F.one]


def _inside(r):
    """float approximations of the certified interval's ends (to place test points; they decide nothing)."""
    return tuple(float(_ball(x).mid()) for x in r.certified[:2])


@pytest.mark.parametrize("name,N,k", [("novara-romani", 7, 2), ("novara-romani", 12, 5), ("li-ma-bao", 7, 3),
                                      ("deng-ma", 9, 2)])
def test_inside_certifies_and_outside_fails_bounded_curvature(name, N, k):
    """Rationals just inside both ends certify as ordinary schemes; just outside, bounded_curvature_spectrum
    fails (a root of the quartic of modulus > 1/4), every other gating claim still holds."""
    scheme = load_scheme(name)
    r = analyse(scheme, k, (Fr(-1), Fr(1)), N)
    lo, hi = _inside(r)
    eps = Fr(1, 10 ** 6)
    for t, ok in ((Fr(lo) + eps, True), (Fr(hi) - eps, True), (Fr(lo) - eps, False), (Fr(hi) + eps, False),
                  (Fr(0), True)):
        t = t.limit_denominator(10 ** 9)
        res = certify_valence(mode_scheme(scheme, k, t), N)
        assert res.certified is ok, (t, res.reason)
        c = res.content["claims"]
        results = {x["name"]: x["result"] for x in c}
        assert results["c1_spectrum"] is True and results["regularity"] is True
        assert results["bounded_curvature_spectrum"] is ok
        C = fourier_sums(mode_scheme(scheme, k, t).weights(N), "gamma")[k]
        assert admissible(C.field.cos_turns(Fr(k, N)), C) is ok


def test_the_a4_end_is_certified_and_exact():
    """Novara-Romani, N = 9, k = 3: c_3 = -1/2, the upper end is the rational 11/1920 (a4: a simple root
    lambda = 1/4, counted with eta); at it the ordinary scheme certifies, just above it does not."""
    r = analyse(NR, 3, (Fr(-1), Fr(1)), 9)
    lo, hi, lo_closed, hi_closed = r.certified
    assert r.ends["upper"][0] == "a4" and hi.to_fraction() == Fr(11, 1920) and hi_closed and not lo_closed
    assert r.ends["lower"][0] == "D3"
    assert certify_valence(mode_scheme(NR, 3, Fr(11, 1920)), 9).certified is True
    above = certify_valence(mode_scheme(NR, 3, Fr(11, 1920) + Fr(1, 10 ** 9)), 9)
    assert above.certified is False and "bounded_curvature_spectrum" in above.reason


def test_box_clipping():
    """The certified part of a box: clipped at the box's ends (closed) or the theorem's (open at D3, closed
    at a4); empty when the box lies outside."""
    r = analyse(NR, 3, (Fr(-1, 8), Fr(1, 8)), 9)
    assert r.certified[0] == Fr(-1, 8) and r.certified[2] is True
    assert r.certified[1].to_fraction() == Fr(11, 1920) and r.certified[3] is True
    r = analyse(NR, 3, (Fr(-1, 100), Fr(1, 1000)), 9)
    assert r.certified == (Fr(-1, 100), Fr(1, 1000), True, True)
    assert analyse(NR, 3, (Fr(1, 10), Fr(1, 5)), 9).certified is None
    assert "certified for no t" in analyse(NR, 3, (Fr(1, 10), Fr(1, 5)), 9).line()
    assert analyse(NR, 3, (Fr(11, 1920), Fr(1, 5)), 9).certified[:2] == (Fr(11, 1920), Fr(11, 1920))


@pytest.mark.parametrize("k,N,why", [(1, 7, "2 <= k < N/2"), (4, 8, "2 <= k < N/2"), (3, 5, "2 <= k < N/2"),
                                     (2, 3, "2 <= k < N/2")])
def test_where_the_theorem_does_not_apply(k, N, why):
    r = analyse(NR, k, (Fr(0), Fr(1)), N)
    assert r.certified is None and why in r.why and "not analysed" in r.line()


def test_a_base_that_is_not_certified_is_said(tmp_path):
    """A divergent variant (gamma_2 = +1) is not certified itself: the family is not analysed, and says why."""
    path = write_variant(tmp_path, "novara-romani", [(r'"2" = "-9/256", "N" = "-9/256"', '"2" = "1", "N" = "1"')])
    scheme = load_scheme(str(path))
    r = analyse(scheme, 2, (Fr(0), Fr(1)), 7)
    assert r.certified is None and "itself is not certified at N = 7" in r.why


def test_a_scheme_without_a_default_gamma_is_refused():
    regular = load_scheme("regular")
    with pytest.raises(FamilyError, match="general rule whose gamma has a default"):
        mode_scheme(regular, 2, Fr(1))


def _run(*args):
    import subprocess
    import sys
    return subprocess.run([sys.executable, "-m", "certify.cli", "family", *args], capture_output=True, text=True)


def test_family_command_line():
    """One line per valence, exit 0 when every valence is analysed, 1 when one is not (its reason printed),
    2 with a one-line error for bad input."""
    r = _run("--scheme", "novara-romani", "--mode", "3", "--t=-1/100..1/1000", "--N", "9")
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == ("N=9 k=3: certified for t in [-1/100, 1/1000] of the box [-1/100, 1/1000], not "
                                "certified for the other t of the box (lower end -0.151563855692 (+- 6.2e-17): D3, "
                                "a complex pair on |lambda| = 1/4 (not certified at the end); upper end 11/1920: a4, "
                                "a root lambda = 1/4 (still certified at the end))")
    r = _run("--scheme", "novara-romani", "--mode", "3", "--t=0..1", "--N", "6,9", "--json")
    lines = [json.loads(x) for x in r.stdout.splitlines()]
    assert r.returncode == 1 and lines[0]["why"].startswith("the theorem needs 2 <= k < N/2")
    assert lines[1]["certified"] == {"lo": "0", "hi": "11/1920", "lo_closed": True, "hi_closed": True}
    for bad in (["--t=x"], ["--t=1..0"], ["--t=0..1/0"], ["--t=1e5..2"], ["--t=0.5..1"], ["--t=0..1.." ]):
        r = _run("--scheme", "novara-romani", "--mode", "2", "--N", "7", *bad)
        assert r.returncode == 2 and r.stderr.count("\n") == 1 and r.stderr.startswith("certify: error: --t:")
    r = _run("--scheme", "novara-romani", "--mode", "1", "--N", "7", "--t=0..1")
    assert r.returncode == 2 and r.stderr.startswith("certify: error: --mode: 1 (use an integer k >= 2")
    r = _run("--scheme", "regular", "--mode", "2", "--N", "7", "--t=0..1")
    assert r.returncode == 1 and "no general rule" in r.stdout


def test_family_certificates_written_replayed_and_reproducible(tmp_path):
    """--out writes families/<scheme>-mode<k>/NXXX.json after the checker replays each; the same command
    gives the same bytes, equal to the archived showcase; certify verify replays them again."""
    from pathlib import Path
    archive = Path(__file__).resolve().parent.parent / "certificates" / "families" / "novara-romani-mode2"
    r = _run("--scheme", "novara-romani", "--mode", "2", "--t=-1/4..1/32", "--N", "5,7", "--out", str(tmp_path))
    assert r.returncode == 0, r.stderr
    written = tmp_path / "families" / "novara-romani-mode2"
    assert sorted(p.name for p in written.iterdir()) == ["N005.json", "N007.json"]
    assert "OK family novara-romani gamma mode k=2 N=7: fails [-1/4, -52461/262144]" in r.stdout
    for name in ("N005.json", "N007.json"):
        assert (written / name).read_bytes() == (archive / name).read_bytes()
    import subprocess
    import sys
    v = subprocess.run([sys.executable, "-m", "certify.cli", "verify", str(tmp_path)], capture_output=True, text=True)
    assert v.returncode == 0 and "2 of 2 certificates verified" in v.stdout


@pytest.mark.parametrize("N,k", [(5, 2), (7, 3), (9, 2), (12, 5)])
def test_beta_modes_move_no_eigenvalue(N, k):
    """A symmetric beta mode k >= 2 moves only entries between pieces of blocks k and N - k: every t of the
    box is certified, and far-off t (-10, 1000) taken as ordinary schemes certify."""
    r = analyse(NR, k, (Fr(-10), Fr(1000)), N, family="beta")
    assert r.why == "" and r.certified == (Fr(-10), Fr(1000), True, True)
    assert "no eigenvalue depends on t" in r.line()
    for t in (Fr(-10), Fr(1000)):
        res = certify_valence(mode_scheme(NR, k, t, "beta"), N)
        assert res.certified is True, (t, res.reason)


def test_beta_mode_weights_are_symmetric_about_three_halves():
    """beta_j(t) - beta_j = t (cos(2 pi k (j-1)/N) + cos(2 pi k (j-2)/N)), equal for j and 3 - j (mod N)."""
    N, k, t = 7, 2, Fr(1, 8)
    w0, w1 = NR.weights(N), mode_scheme(NR, k, t, "beta").weights(N)
    F = w0.field
    d = [w1.values["beta"][j - 1] - w0.values["beta"][j - 1] for j in range(1, N + 1)]
    assert d == [t * (F.cos_turns(Fr(k * (j - 1), N)) + F.cos_turns(Fr(k * (j - 2), N))) for j in range(1, N + 1)]
    assert all(d[j - 1] == d[(3 - j - 1) % N] for j in range(1, N + 1))
    assert w1.values["gamma"] == w0.values["gamma"]


def _main(*args):
    import subprocess
    import sys
    return subprocess.run([sys.executable, "-m", "certify.cli", *args], capture_output=True, text=True)


def test_a_family_file_as_scheme(tmp_path):
    """certify --scheme FAMILY.toml --N ... analyses the family and writes its certificates (the archived
    showcase's bytes); malformed family files are one-line errors with exit 2 and nothing written."""
    from pathlib import Path
    root = Path(__file__).resolve().parent.parent
    r = _main("--scheme", str(root / "schemes" / "families" / "novara-romani-gamma-mode2.toml"), "--N", "5",
              "--out", str(tmp_path / "out"))
    assert r.returncode == 0, r.stderr
    written = tmp_path / "out" / "families" / "novara-romani-mode2" / "N005.json"
    assert written.read_bytes() == (root / "certificates" / "families" / "novara-romani-mode2" / "N005.json").read_bytes()
    r = _main("--scheme", str(root / "schemes" / "families" / "novara-romani-beta-mode2.toml"), "--N", "7",
              "--out", str(tmp_path / "out"))
    assert r.returncode == 0 and "certified for every t of the box [-10, 10]" in r.stdout
    good = (root / "schemes" / "families" / "novara-romani-gamma-mode2.toml").read_text()
    for edit, message in [(("weights = \"gamma\"", "weights = \"alpha\""), "[family] weights must be"),
                          (("mode = 2", "mode = 1"), "[family] mode must be an integer >= 2"),
                          (('t = ["-1/4", "1/32"]', 't = ["-1/4"]'), "[family] t must be two rationals"),
                          (('t = ["-1/4", "1/32"]', 't = ["x", "1"]'), "bad.toml: [family] t: cannot read"),
                          (("format = 1", "format = 2"), "a family file has format = 1"),
                          (("mode = 2", "mode = 2\nextra = 1"), "(unknown: ['extra'])"),
                          (('base = "novara-romani"', 'base = "nope"'), "nope.toml: cannot read scheme file")]:
        bad = tmp_path / "bad.toml"
        bad.write_text(good.replace(*edit))
        out = tmp_path / f"out-{len(message)}"
        r = _main("--scheme", str(bad), "--N", "5", "--out", str(out))
        assert r.returncode == 2 and r.stderr.count("\n") == 1 and message in r.stderr, (edit, r.stderr)
        assert not out.exists()


def test_hostile_family_files(tmp_path):
    """A family file with a 5000-digit integer, deep nesting, or not UTF-8: one-line errors, exit 2."""
    head = 'format = 1\nname = "x"\n[family]\nbase = "novara-romani"\nweights = "gamma"\nt = ["0", "1"]\n'
    for body, what in ((head + "mode = " + "9" * 5000 + "\n", "digits"), (head + "mode = 2\nx = " + "[" * 3000 + "]" * 3000 + "\n", "nest"),
                       (head.encode() + b"mode = 2\n# \xff\n", "utf8")):
        bad = tmp_path / f"{what}.toml"
        (bad.write_bytes if isinstance(body, bytes) else bad.write_text)(body)
        r = _main("--scheme", str(bad), "--N", "5", "--out", str(tmp_path / "out"))
        assert r.returncode == 2 and "Traceback" not in r.stderr and r.stderr.count("\n") == 1, (what, r.stderr)



@settings(max_examples=12, deadline=None)
@given(N=st.sampled_from([5, 6, 7, 8]), t=st.fractions(min_value=Fr(-3, 10), max_value=Fr(3, 100), max_denominator=4096))
def test_the_theorem_agrees_with_ordinary_certification(N, t):
    """For random rational t, the family's verdict (t in the certified interval, Novara-Romani mode 2) is the
    ordinary certification of S_t (its own spectrum, Condition 5.a and Jacobian, computed from scratch)."""
    r = analyse(NR, 2, (t, t), N)
    assert r.why == ""
    assert certify_valence(mode_scheme(NR, 2, t), N).certified is (r.certified is not None)


@settings(max_examples=8, deadline=None)
@given(N=st.sampled_from([5, 7, 9]), a=st.fractions(min_value=Fr(-1, 2), max_value=Fr(1, 16), max_denominator=256),
       w=st.fractions(min_value=Fr(0), max_value=Fr(1, 2), max_denominator=256))
def test_random_boxes_give_certificates_the_checker_replays(N, a, w):
    """The producer's segments for random boxes replay in the checker, and cover the box."""
    content = json.loads(json.dumps(family_certificate(analyse(NR, 2, (a, a + w), N), Fr(1, 2 ** 12))))
    segs = verify_family_content(content).segments
    assert segs[0][0] == a and segs[-1][1] == a + w


def test_resolution_bounds_and_fine_resolutions(tmp_path):
    """--resolution finer than 2^-96 is refused in one line; 10^-27 is reached by bisection in bounded time
    and the certificate replays (its undecided segments at most 10^-27 wide)."""
    r = _run("--scheme", "novara-romani", "--mode", "2", "--t=-1/4..1/32", "--N", "7", "--resolution", "1/10" + "0" * 30)
    assert r.returncode == 2 and r.stderr.startswith("certify: error: --resolution: use a rational in [1/2^96")
    out = tmp_path / "fine"
    r = _run("--scheme", "novara-romani", "--mode", "2", "--t=-1/4..1/32", "--N", "7", "--out", str(out),
             "--resolution", "1/1" + "0" * 27)
    assert r.returncode == 0, r.stderr
    content = json.loads((out / "families" / "novara-romani-mode2" / "N007.json").read_text())["certificate"]
    segs = verify_family_content(content).segments
    assert [v for _, _, v in segs] == ["fails", "undecided", "certified", "undecided", "fails"]
    assert all(q - p <= Fr(1, 10 ** 27) for p, q, v in segs if v == "undecided")


def test_the_t_certified_at_every_valence():
    """The intersection over N = 5..20 (Novara-Romani, mode 2): its lower end is N = 20's, its upper N = 5's
    (exact ends of different fields, ordered by enclosures); a box certified nowhere at N = 7 gives None;
    the command prints the summary line."""
    from certify.family import common_interval
    rs = [analyse(NR, 2, (Fr(-1, 4), Fr(1, 32)), N) for N in range(5, 21)]
    lo, hi, lo_closed, hi_closed, N_lo, N_hi = common_interval(rs)
    assert (N_lo, N_hi) == (20, 5) and lo is rs[-1].certified[0] and hi is rs[0].certified[1]
    assert not lo_closed and hi_closed
    assert common_interval([analyse(NR, 2, (Fr(1, 50), Fr(1, 10)), N) for N in (5, 7)]) is None
    r = _run("--scheme", "novara-romani", "--mode", "2", "--t=-1/4..1/32", "--N", "5,7,20")
    assert r.stdout.splitlines()[-1] == ("all valences (N = 5, 7, 20): certified at every valence exactly for t in "
                                         "(-0.0669156350656, 0.00492929301276] (the lower end from N=20, the upper "
                                         "from N=5)")
