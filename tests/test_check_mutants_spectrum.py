"""Tests written to kill the mutants of certify/check/replay_spectrum.py that survived mutmut 3.8.1
(runs 4 and 6, commits 8387985 and 503a3a4; docs/mutation-testing.md lists the runs and the mutants shown
equivalent).

Each test pins the documented behaviour of one function of the checker's spectral replay, mostly on
inputs that genuine certificates never produce (a subdominant candidate in a disc, a negative exact
candidate, an absent partner), with exact expected values; its docstring names the mutants it kills
(mutmut's numbers of the run named in the section heading; run 4 where none is named).
"""

import copy
import itertools
from fractions import Fraction
from types import SimpleNamespace

import pytest

from certify.check import replay_spectrum as rs
from certify.check.errors import CheckFailure
from certify.check.intervals import enclose_grid
from certify.check.replay import Replay
from certify.model.blocks import fourier_block
from certify.model.field import field
from certify.model.scheme import load_scheme

from helpers import charpoly
from test_replay_spectrum import _tampered, block, genuine, replay

F5, F8 = field(5), field(8)


def _root(F, value, mult=1):
    return rs._Root(F(value) if not hasattr(value, "conj") else value, mult, {0: mult})


# ------------------------------------------------------------------ _in_disc, _size_guide


@pytest.mark.parametrize("disc,x,y,inside", [
    ((Fraction(0), Fraction(0), Fraction(1)), Fraction(1), Fraction(0), True),         # on the circle
    ((Fraction(0), Fraction(0), Fraction(1, 2)), Fraction(-1), Fraction(0), False),    # left of it
    ((Fraction(1), Fraction(1), Fraction(1, 2)), Fraction(1), Fraction(3, 2), True),   # on it, above
    ((Fraction(1), Fraction(1), Fraction(1, 2)), Fraction(3, 2), Fraction(3, 2), False),
])
def test_in_disc_is_the_closed_disc(disc, x, y, inside):
    """(x - cx)^2 + (y - cy)^2 <= rho^2 exactly (kills _in_disc 2, 5)."""
    assert rs._in_disc(disc, x, y) is inside


def test_size_guide_exact_and_disc():
    """An exact candidate: an upper bound of |v|^2 on the grid 2^-128, within 2^-127 of it; a disc: |centre|^2;
    a factor without discs: 0 (kills _size_guide 1-22, not reached by genuine certificates, which name
    their candidate)."""
    c = F5.cos_turns(Fraction(1, 5))                                  # cos(2 pi / 5) = (sqrt 5 - 1) / 4
    g = rs._size_guide("exact", _root(F5, c))
    lo, hi = enclose_grid(c * c, 256)[:2]
    assert isinstance(g, Fraction) and g.denominator <= 1 << 128
    assert Fraction(hi, 1 << 256) <= g <= Fraction(lo, 1 << 256) + Fraction(1, 1 << 127)
    assert rs._size_guide("exact", _root(F5, Fraction(3, 4))) == Fraction(9, 16)
    f = rs._Factor([F5.one, F5.one], 1, [(Fraction(1, 2), Fraction(1, 4), Fraction(1, 8))], True)
    assert rs._size_guide("disc", (f, 0)) == Fraction(5, 16)
    empty = rs._Factor([F5.one, F5.one], 1, [], True)
    assert rs._size_guide("disc", (empty, 0)) == 0


def test_pick_lambda_without_a_name_takes_the_largest():
    """No candidate named (neither exact nor a centre): the largest by _size_guide is taken."""
    small, large = _root(F5, Fraction(1, 4)), _root(F5, Fraction(1, 2))
    blocks = [None] + [SimpleNamespace(derived_from=None, roots=[small, large], nu=k) for k in (1, 2, 3, 4)]
    items = [(1, ("e", 0), "exact", small, 1), (1, ("e", 1), "exact", large, 1)]
    lam = rs._pick_lambda(blocks, items, {"exact": False, "centre": None, "value": "?"}, 5)
    assert lam.key == ("e", 1) and lam.value == Fraction(1, 2)


# ------------------------------------------------------------------ _lambda_exact


def _lam(N=5, partner="K", value=None):
    lam = rs._Lambda(N)
    lam.key, lam.partner, lam.value = "K", (lam.nu2, partner), value
    return lam


def _blocks(N, partner_roots, derived_from=None):
    blocks = [SimpleNamespace(derived_from=None, roots=[]) for _ in range(N)]
    blocks[N - 1] = SimpleNamespace(derived_from=derived_from, roots=partner_roots)
    return blocks


def test_lambda_exact_partner_found_in_a_recomputed_block_N_minus_1():
    """Block N-1 recomputed (not derived): the partner is the root equal to conj(lambda) there, by its
    index; none there: None (kills _lambda_exact 3, 4, 10)."""
    half = _root(F5, Fraction(1, 2))
    lam = _lam()
    rs._lambda_exact(lam, _blocks(5, [_root(F5, Fraction(1, 3)), half]), half, 1)
    assert lam.partner == (4, ("e", 1))
    assert lam.info == {"value": "1/2", "exact": True, "multiplicity_block_N-1": 1} and lam.problems == []
    assert lam.value == Fraction(1, 2)
    lam = _lam()
    rs._lambda_exact(lam, _blocks(5, [_root(F5, Fraction(1, 3))]), half, 1)
    assert lam.partner == (4, None) and lam.problems == ["partner multiplicity"]
    assert lam.info["multiplicity_block_N-1"] == 0


def test_lambda_exact_partner_of_a_derived_block_is_kept():
    """Block N-1 derived from block 1: the partner set by _pick_lambda (the same key) is kept, even when
    block N-1 lists roots (kills _lambda_exact 2)."""
    half = _root(F5, Fraction(1, 2))
    lam = _lam()
    rs._lambda_exact(lam, _blocks(5, [half], derived_from=1), half, 1)
    assert lam.partner == (4, "K")


def test_lambda_exact_must_be_real_and_positive():
    """A negative candidate, zero, or a non-real one: the problem "not real positive" and no value (kills
    _lambda_exact 21, 29, 31-33)."""
    for v in (Fraction(-1, 2), Fraction(0)):
        lam = _lam()
        rs._lambda_exact(lam, _blocks(5, [_root(F5, v)]), _root(F5, v), 1)
        assert lam.problems == ["not real positive"] and lam.value is None
    z = F5.zeta(1) / 2
    lam = _lam()
    rs._lambda_exact(lam, _blocks(5, [_root(F5, z.conj())]), _root(F5, z), 1)
    assert lam.problems == ["not real positive", "partner multiplicity"] and lam.value is None
    assert lam.info["multiplicity_block_N-1"] == 0


def test_lambda_exact_irrational_value_is_an_enclosure():
    """An irrational real positive candidate: value = an interval (lo, hi) on the grid 2^-512 that contains
    it (kills _lambda_exact 36, 38)."""
    c = F5.cos_turns(Fraction(1, 5))                       # (sqrt 5 - 1) / 4, about 0.309
    lam = _lam()
    rs._lambda_exact(lam, _blocks(5, [_root(F5, c)]), _root(F5, c), 1)
    lo, hi = lam.value
    assert lo.denominator <= 1 << 512 and hi.denominator <= 1 << 512 and 0 < hi - lo <= Fraction(2, 1 << 512)
    # lo <= c <= hi exactly: 4c + 1 = sqrt 5
    assert (4 * lo + 1) ** 2 <= 5 <= (4 * hi + 1) ** 2 and lo > 0


def test_lambda_exact_sign_undecided_names_c1_spectrum(monkeypatch):
    """The sign of the candidate is decided by _sign under the claim's name (kills _lambda_exact 24, 27, 28)."""
    seen = []
    monkeypatch.setattr(rs, "_sign", lambda v, name: seen.append(name) or 1)
    c = F5.cos_turns(Fraction(1, 5))
    rs._lambda_exact(_lam(), _blocks(5, [_root(F5, c)]), _root(F5, c), 1)
    assert seen == ["c1_spectrum"]


# ------------------------------------------------------------------ _lambda_disc


class _F:
    """A factor stub: ok, discs, is_real_root (fixed answer)."""

    def __init__(self, discs, real):
        self.ok, self.discs, self._real = bool(discs), discs, real

    def is_real_root(self, i):
        return self._real


def _disc_lam(f, derived_from=1, N=5, display=None):
    lam = rs._Lambda(N)
    blocks = _blocks(N, [], derived_from=derived_from)
    rs._lambda_disc(lam, blocks, (f, 0), 1, {"display": display or {"value": "~3/4"}})
    return lam


def test_lambda_disc_real_positive_gives_the_interval():
    """A real disc (x, 0, r) in x > 0: value (x - r, x + r), the display copied, exact false (kills
    _lambda_disc 26, 29, 30)."""
    lam = _disc_lam(_F([(Fraction(3, 4), Fraction(0), Fraction(1, 8))], True))
    assert lam.value == (Fraction(5, 8), Fraction(7, 8)) and lam.problems == [] and lam.undecided == []
    assert lam.info == {"exact": False, "value": "~3/4", "multiplicity_block_N-1": 1}


def test_lambda_disc_undecided_and_disproved_cases():
    """Not real: "not real"; reality undecided, or the disc reaching x <= 0 (also touching 0):
    "real positive" undecided and no value; a factor without discs: undecided, its discs never read
    (kills _lambda_disc 8, 12-15, 17, 20, 22-24)."""
    lam = _disc_lam(_F([(Fraction(3, 4), Fraction(1, 2), Fraction(1, 8))], False))
    assert lam.problems == ["not real"] and lam.undecided == [] and lam.value is None
    for disc, real in (((Fraction(3, 4), Fraction(0), Fraction(1, 8)), None),       # undecided reality
                       ((Fraction(1, 8), Fraction(0), Fraction(1, 4)), True),       # reaches x < 0
                       ((Fraction(1, 8), Fraction(0), Fraction(1, 8)), True)):      # touches x = 0
        lam = _disc_lam(_F([disc], real))
        assert lam.undecided == ["real positive"] and lam.problems == [] and lam.value is None
    lam = _disc_lam(_F([], True))
    assert lam.undecided == ["real positive"] and lam.value is None


def test_lambda_disc_partner_must_be_derived():
    """Block N-1 not derived from block 1 (and N-1 != 1): "partner not derived" undecided (kills
    _lambda_disc 37-40)."""
    lam = _disc_lam(_F([(Fraction(3, 4), Fraction(0), Fraction(1, 8))], True), derived_from=None)
    assert lam.undecided == ["partner not derived"] and lam.value == (Fraction(5, 8), Fraction(7, 8))
    lam = _disc_lam(_F([(Fraction(3, 4), Fraction(0), Fraction(1, 8))], True), derived_from=2)
    assert lam.undecided == ["partner not derived"]


# ------------------------------------------------------------------ _Decoder cache, cauchy bound, _attains


def test_decoder_a_float_M_never_hits_the_cache():
    """A value decoded with M = 5 is cached under (5, coefficients); the same coefficients with M = 5.0
    are refused, not read from the cache (kills _Decoder._key 1)."""
    dec = rs._Decoder(F5)
    assert dec({"M": 5, "coeffs": ["1/2", "1"]}) == F5(Fraction(1, 2)) + F5.zeta(1)
    assert (5, ("1/2", "1")) in dec.cache
    with pytest.raises(CheckFailure):
        dec({"M": 5.0, "coeffs": ["1/2", "1"]})


def test_decoder_caches_object_forms_by_M_and_coefficients():
    """The object form {"M": int, "coeffs": list} is cached by (M, tuple of coefficients) (kills
    _Decoder._key 2-12; the cache only saves work, so these mutants change no verdict)."""
    assert rs._Decoder._key({"M": 5, "coeffs": ["1", "2"]}) == (5, ("1", "2"))
    assert rs._Decoder._key({"M": 5.0, "coeffs": ["1"]}) is None
    assert rs._Decoder._key({"M": 5, "coeffs": "1"}) is None
    assert rs._Decoder._key(["M", 5]) is None


def test_cauchy_bound_of_an_irrational_coefficient():
    """1 + sum |a_k|, each |a_k| bounded by isqrt(|corner|^2) + 1 units of 2^-256 (the integer square root
    rounds down, the unit rounds it up): for a_0 = zeta_8 (|a_0| = 1, corner (ceil 2^255 sqrt 2, the same))
    the bound is 2 + 2^-256 exactly (kills _Factor.cauchy_bound 38, which adds 2 units)."""
    f = rs._Factor([F8.zeta(1), F8.one], 1, [], True)
    assert f.cauchy_bound() == 2 + Fraction(1, 1 << 256)


# ------------------------------------------------------------------ _difference (messages)


def test_difference_names_the_first_differing_key():
    """The path of the first key (in the order of str) whose values differ, or the top level (kills
    _difference 3, 5, 7, 8, 12)."""
    assert rs._difference({"a": 1, "b": 2}, {"a": 1, "b": 3}) == "values.b: recorded 2, replay gives 3"
    assert rs._difference({"a": 1}, {"a": 1, "b": 2}) == "values.b: recorded None, replay gives 2"
    assert rs._difference({"a": 1, "b": 2}, {"a": 1}) == "values.b: recorded 2, replay gives None"
    assert rs._difference({"a": 1}, None) == "values: recorded {'a': 1}, replay gives None"
    assert rs._difference({1: 0, "b": 1}, {1: 1, "b": 2}) == "values.1: recorded 0, replay gives 1"
    assert rs._difference({"x": {"y": [1]}}, {"x": {"y": [2]}}) == "values.x.y: recorded [1], replay gives [2]"


# ------------------------------------------------------------------ check_spectrum_summary


def _summary_case(**summary):
    content = {
        "summary": {"convergence": True, "c1_spectrum": True, "bounded_curvature_spectrum": True,
                    "subdominant": "1/2", "subdominant_multiplicity": 2, "eta_multiplicity": 8,
                    "max_other_modulus": "0.25"},
        "claims": [{"name": "c1_spectrum", "values": {"lambda": {"value": "1/2"}, "algebraic_multiplicity": 2}},
                   {"name": "eta_multiplicity", "values": {"multiplicity": 8}}],
        "spectrum": {"blocks": [{"max_other_modulus": "0.125"}, {"max_other_modulus": "0.25"}]}}
    content["summary"].update(summary)
    results = {"convergence": True, "c1_spectrum": True, "bounded_curvature_spectrum": True, "eta_multiplicity": True}
    return content, results


def _summary_failure(content, results):
    with pytest.raises(CheckFailure) as info:
        rs.check_spectrum_summary(content, results)
    return str(info.value)


def test_summary_consistent_passes():
    content, results = _summary_case()
    assert rs.check_spectrum_summary(content, results) is None


def test_summary_missing_key_and_missing_result():
    """A summary without a spectral key, and a claim missing from the results, each by name (kills
    check_spectrum_summary 18, 21, 22, 26, 27, 37, 38, 43, 44)."""
    content, results = _summary_case()
    del content["summary"]["eta_multiplicity"]
    assert _summary_failure(content, results) == "summary: missing 'eta_multiplicity'"
    content, results = _summary_case()
    del results["bounded_curvature_spectrum"]
    assert _summary_failure(content, results) == "claim bounded_curvature_spectrum: is missing"


def test_summary_without_blocks_has_bound_zero():
    """No blocks: the largest bound is 0 (kills check_spectrum_summary 54, 56, 72)."""
    content, results = _summary_case(max_other_modulus="0")
    content["spectrum"]["blocks"] = []
    assert rs.check_spectrum_summary(content, results) is None
    content["summary"]["max_other_modulus"] = "1"
    assert _summary_failure(content, results) == ("summary: max_other_modulus 1 is not the largest of the "
                                                  "blocks' replayed bounds (0)")


def test_summary_negative_bounds_are_refused_by_name():
    """A negative block bound or summary bound is refused as negative (kills check_spectrum_summary 59, 62,
    65, 125, 128, 133)."""
    content, results = _summary_case()
    content["spectrum"]["blocks"][0]["max_other_modulus"] = "-0.5"
    assert _summary_failure(content, results) == "summary: block 0 max_other_modulus: -0.5 is negative"
    content, results = _summary_case(max_other_modulus="-0.25")
    assert _summary_failure(content, results) == "summary: max_other_modulus: -0.25 is negative"


def test_summary_subdominant_and_message():
    """A candidate without a value gives the subdominant "" ; a wrong key is named with both values (kills
    check_spectrum_summary 95, 97, 104, 120-122)."""
    content, results = _summary_case(subdominant="")
    content["claims"][0]["values"]["lambda"] = {}
    assert rs.check_spectrum_summary(content, results) is None
    content, results = _summary_case(subdominant="x" * 100)
    assert _summary_failure(content, results) == f"summary: subdominant is {'x' * 80!r}, the replayed claims give '1/2'"


# ------------------------------------------------------------------ the claim's name reaches the sign test


def _named_sign(monkeypatch):
    """_sign replaced by one that fails with the name it was given (the precision-cap failure of an
    undecided sign is the only place the name is used)."""
    def sign(v, name):
        raise CheckFailure(f"claim {name}: sign")
    monkeypatch.setattr(rs, "_sign", sign)


IRR = F5.cos_turns(Fraction(1, 5))                           # (sqrt 5 - 1) / 4: cmp_modulus calls _sign


@pytest.mark.parametrize("call,name", [
    (lambda r: rs._lt("exact", r, Fraction(1, 4), "c"), "c"),
    (lambda r: rs._lt_lambda("exact", r, Fraction(1, 4), "c"), "c"),
    (lambda r: rs._lt_lambda("exact", r, (Fraction(1, 4), Fraction(1, 3)), "c"), "c"),
    (lambda r: rs._covered("exact", r, Fraction(1, 4), "c"), "c"),
    (lambda r: rs._attains("exact", r, Fraction(1, 4), "c"), "c"),
])
def test_modulus_decisions_pass_the_claim_name(monkeypatch, call, name):
    """The claim's name reaches the exact sign test (kills _lt_lambda 4, 16, 31, _covered 5, _attains 5)."""
    _named_sign(monkeypatch)
    with pytest.raises(CheckFailure, match=f"^claim {name}: sign$"):
        call(_root(F5, IRR))


def test_lt_lambda_upper_end_for_an_exact_root(monkeypatch):
    """lambda an interval: |root| < lo proves True, |root| >= hi proves False, else None; the upper end's
    test names the claim (kills _lt_lambda 28, 31)."""
    lam = (Fraction(1, 4), Fraction(1, 2))
    assert rs._lt_lambda("exact", _root(F5, Fraction(3, 4)), lam, "c") is False
    assert rs._lt_lambda("exact", _root(F5, Fraction(1, 8)), lam, "c") is True
    assert rs._lt_lambda("exact", _root(F5, Fraction(1, 3)), lam, "c") is None
    calls = []
    monkeypatch.setattr(rs, "_lt", lambda kind, obj, t, name: calls.append((kind, t, name)))        # None: undecided
    assert rs._lt_lambda("exact", "obj", lam, "c") is None
    assert calls == [("exact", Fraction(1, 4), "c"), ("exact", Fraction(1, 2), "c")]


def test_lt_lambda_lower_end_zero_never_proves():
    """|x| < t is never proven for t <= 0, so the guard lam[0] > 0 only saves work (_lt_lambda 10, 11 are
    equivalent): _lt at t = 0 is never True, for exact roots and discs."""
    assert rs._lt("exact", _root(F5, Fraction(0)), Fraction(0), "c") is False
    assert rs._lt("exact", _root(F5, IRR), Fraction(0), "c") is False
    f = rs._Factor([F5.one, F5.one], 1, [(Fraction(0), Fraction(0), Fraction(0))], True)
    assert rs._lt("disc", (f, 0), Fraction(0), "c") is not True


@pytest.mark.parametrize("fn", [rs._dominance, rs._below_quarter, rs._check_bounds])
def test_spectral_steps_pass_their_claim_names(monkeypatch, fn):
    """_dominance decides under c1_spectrum, _below_quarter and _check_bounds under
    bounded_curvature_spectrum (kills _dominance 13, 18, 19, _below_quarter 43, 48, 49, _check_bounds 1-3,
    10, 19, 32, 43)."""
    _named_sign(monkeypatch)
    r = _root(F5, IRR)
    lam = _lam(value=Fraction(1, 2))
    name = "c1_spectrum" if fn is rs._dominance else "bounded_curvature_spectrum"
    with pytest.raises(CheckFailure, match=f"^claim {name}: sign$"):
        if fn is rs._check_bounds:
            fn([SimpleNamespace(nu=2, bound=Fraction(1, 2))], {2: [("exact", r)]})
        else:
            fn([(2, ("e", 0), "exact", r, 1)], lam)


def test_check_bounds_messages_and_a_block_without_other_roots(monkeypatch):
    """A block whose every root is 1, 1/4 or lambda records the bound 0, and only 0; the rejections name the
    block and show the bound (kills _check_bounds 1-3, 6, 8, 10, 24, 38, 51-53)."""
    assert rs._check_bounds([SimpleNamespace(nu=0, bound=Fraction(0))], {}) is None
    with pytest.raises(CheckFailure) as info:
        rs._check_bounds([SimpleNamespace(nu=3, bound=Fraction(1, 2))], {})
    assert str(info.value) == ("claim bounded_curvature_spectrum: block 3: recorded max_other_modulus 1/2 exceeds "
                               "the largest modulus")
    with pytest.raises(CheckFailure) as info:
        rs._check_bounds([SimpleNamespace(nu=1, bound=Fraction(1, 4))], {1: [("exact", _root(F5, Fraction(1, 3)))]})
    assert str(info.value) == ("claim bounded_curvature_spectrum: block 1: recorded max_other_modulus 1/4 is not an "
                               "upper bound of the moduli")
    assert rs._check_bounds([SimpleNamespace(nu=1, bound=Fraction(1, 3))], {1: [("exact", _root(F5, Fraction(1, 3)))]}) is None


# ------------------------------------------------------------------ _dominance, _eigenvalues


def test_dominance_tests_every_other_root():
    """Every eigenvalue other than 1 and lambda is compared with lambda, multiplicity 1 included; a root of
    modulus >= lambda gives False (kills _dominance 1, 34)."""
    items = [(1, "K", "exact", _root(F5, Fraction(1, 2)), 1), (4, "K", "exact", _root(F5, Fraction(1, 2)), 1),
             (0, ("e", 0), "exact", _root(F5, Fraction(1)), 1), (2, ("e", 1), "exact", _root(F5, Fraction(3, 5)), 1),
             (3, ("e", 1), "exact", _root(F5, Fraction(1, 5)), 2), (1, "K", "exact", _root(F5, Fraction(1, 2)), 1)]
    assert rs._dominance(items[:5], _lam(value=Fraction(1, 2))) == [False, True]
    assert rs._dominance(items[:2], _lam(value=None)) == []
    # lambda of multiplicity 2 in block 1: one copy is another eigenvalue of modulus lambda, not below it
    assert rs._dominance([(1, "K", "exact", _root(F5, Fraction(1, 2)), 2)], _lam(value=Fraction(1, 2))) == [False]


def test_dominance_needs_lambda_below_one():
    """An interval candidate whose upper end is not < 1 leaves "lambda < 1" undecided (kills _dominance 5-9)."""
    for hi, undecided in ((Fraction(1), ["lambda < 1"]), (Fraction(3, 2), ["lambda < 1"]), (Fraction(9, 10), [])):
        lam = _lam(value=(Fraction(1, 2), hi))
        rs._dominance([], lam)
        assert lam.undecided == undecided


def _eig_block(nu, items):
    return SimpleNamespace(nu=nu, items=lambda: items)


def test_eigenvalues_remove_one_centre_zero_from_each_block_but_block_0():
    """Block 0 keeps its eigenvalues (the centre is an unknown there); each other block has one exact zero
    removed, and lacking one is refused by name; the total must be 42N + 1 (kills _eigenvalues 4, 19, 20,
    24, 25, 27, 28, 39-43)."""
    zero, half = _root(F5, Fraction(0)), _root(F5, Fraction(1, 2))
    b0 = _eig_block(0, [("a", "exact", half, 43)])
    b1 = _eig_block(1, [("z", "exact", zero, 1), ("a", "exact", half, 42)])
    items = rs._eigenvalues([b0, b1], 2)
    assert items == [(0, "a", "exact", half, 43), (1, "a", "exact", half, 42)]
    with pytest.raises(CheckFailure) as info:
        rs._eigenvalues([b0, _eig_block(1, [("a", "exact", half, 43)])], 2)
    assert str(info.value) == "claim block_spectra: block 1: no exact zero eigenvalue for the centre"
    with pytest.raises(CheckFailure) as info:
        rs._eigenvalues([b0, _eig_block(1, [("z", "exact", zero, 1), ("a", "exact", half, 41)])], 2)
    assert str(info.value) == "claim block_spectra: S^[N] does not have 42N+1 eigenvalues"


# ------------------------------------------------------------------ _sign


def test_sign_of_a_tiny_positive_irrational():
    """v = (4/5) sqrt 2 2^-128, about 1.13 2^-128: its first enclosure has lo = 1 on the grid 2^-128, and
    the sign is +1 (kills _sign 24, which answered -1 for lo = 1)."""
    v = (F8.zeta(1) + F8.zeta(-1)) * Fraction(4, 5 << 128)
    assert enclose_grid(v, 128)[0] == 1
    assert rs._sign(v, "c") == 1 and rs._sign(-v, "c") == -1


def test_sign_decided_at_the_precision_cap():
    """v = (4/5) sqrt 2 2^-4096: every enclosure below MAX_PREC = 4096 bits contains 0, the one at 4096 bits
    has lo = 1, and that decides +1 (kills _sign 17, which needs lo > 1 and fails closed at the cap)."""
    v = (F8.zeta(1) + F8.zeta(-1)) * Fraction(4, 5 << 4096)
    assert enclose_grid(v, 2048)[0] <= 0 and enclose_grid(v, 4096)[0] == 1
    assert rs._sign(v, "c") == 1 and rs._sign(-v, "c") == -1


def test_sign_interval_ends_at_zero_mean_the_same_sign():
    """An irrational v is not 0, so an enclosure [0, hi] already means v > 0 and [lo, 0] means v < 0; the
    checker sharpens instead (same sign: _sign 16, 18, 19, 23 are equivalent).  Checked: values whose first
    enclosure touches 0 get the sign of v."""
    for s in (1, -1):
        v = (F8.zeta(1) + F8.zeta(-1)) * Fraction(s, 3 << 130)           # |v| < 2^-128: encloses 0 at 128 bits
        lo, hi = enclose_grid(v, 128)[:2]
        assert lo <= 0 <= hi and rs._sign(v, "c") == s


# ------------------------------------------------------------------ _replay_factor (steps 3-5 of one factor)

Q = field(1)


def _poly(*coeffs):
    return [Q(Fraction(c)) for c in coeffs]


class _NoModular:
    """A modular certificate that never applies, so coprimality is decided by Euclid over Q."""

    def coprime(self, f, g):
        return False


def _fd(coeffs, discs, degree=None, real=True, mu=None, real_proven=None, prec=64, disjoint=True):
    dds = [SimpleNamespace(disc=d, mu=(mu[i] if mu else abs(d[0]) + abs(d[1]) + d[2]),
                           real_proven=(real_proven[i] if real_proven else d[1] == 0 and real))
           for i, d in enumerate(discs)]
    return SimpleNamespace(coeffs=coeffs, mult=1, degree=len(coeffs) - 1 if degree is None else degree, real=real,
                           sources=[0], discs=dds, disjoint=disjoint, prec=prec)


C = Fraction(1592262918131443, 1 << 50)           # a dyadic approximation of sqrt 2 (error < 2^-50)
SQRT2_DISCS = [(C, Fraction(0), Fraction(1, 1 << 45)), (-C, Fraction(0), Fraction(1, 1 << 45))]
I_DISCS = [(Fraction(0), Fraction(1), Fraction(0)), (Fraction(0), Fraction(-1), Fraction(0))]


def _replay(fd, roots=(), factors=(), rest=None):
    return rs._replay_factor(fd, 0, list(roots), [rest or fd.coeffs], list(factors), _NoModular(), Q, "block 1")


def _replay_failure(*args, **kw):
    with pytest.raises(CheckFailure) as info:
        _replay(*args, **kw)
    return str(info.value)


def test_replay_factor_accepts_a_genuine_factor():
    """x^2 - 2 with discs around +-sqrt 2, x^2 + 1 with point discs at +-i, x - 3 (degree 1) and x^2 - x with
    a point disc at 0 whose modulus_upper is its radius: accepted (kills _replay_factor 15, 16, 116, 120)."""
    f = _replay(_fd(_poly(-2, 0, 1), SQRT2_DISCS))
    assert f.degree == 2 and f.real and f.ok
    _replay(_fd(_poly(1, 0, 1), I_DISCS, mu=[Fraction(1), Fraction(1)]))              # |centre| + 0 = 1 exactly
    _replay(_fd(_poly(-3, 1), [(Fraction(3), Fraction(0), Fraction(0))]))
    _replay(_fd(_poly(0, -1, 1), [(Fraction(0), Fraction(0), Fraction(0)), (Fraction(1), Fraction(0), Fraction(0))],
                mu=[Fraction(0), Fraction(1)]))


@pytest.mark.parametrize("fd,kw,message", [
    (_fd(_poly(-4, 0, 2), SQRT2_DISCS), {}, "not monic of the recorded degree"),
    (_fd(_poly(-2, 0, 1), SQRT2_DISCS, degree=3), {}, "not monic of the recorded degree"),
    (_fd(_poly(-2, 0, 1), SQRT2_DISCS, real=False), {}, "real_coefficients is wrong"),
    (_fd(_poly(1, -Fraction(5, 2), 1), [(Fraction(2), Fraction(0), Fraction(0)), (Fraction(1, 2), Fraction(0), Fraction(0))]),
     {"roots": [_root(Q, Fraction(1, 2))]}, "has the exact root 1/2"),
    (_fd(_poly(4, 0, -4, 0, 1), SQRT2_DISCS * 2), {}, "not squarefree"),
    (_fd(_poly(-2, 0, 1), SQRT2_DISCS), {"factors": [rs._Factor(_poly(-2, 0, 1), 1, SQRT2_DISCS, True)],
                                          "rest": _poly(4, 0, -4, 0, 1)}, "not coprime with factor 0"),
    (_fd(_poly(1, 0, 1), I_DISCS, mu=[Fraction(1, 2), Fraction(1)]), {},
     "disc 0: recorded modulus_upper 1/2 < |centre| + radius"),
    (_fd(_poly(1, 0, 1), I_DISCS, real_proven=[True, False]), {}, "disc 0: recorded real_proven True does not replay"),
])
def test_replay_factor_rejections_by_whole_message(fd, kw, message):
    """Each step of one factor refuses by the claim's name, the factor and the datum (kills _replay_factor 8, 9,
    13, 14, 25, 26, 46, 47, 58, 59, 72, 73, 110, 111, 115, 117, 121, 124, 126)."""
    assert _replay_failure(fd, **kw) == f"claim block_spectra: block 1: factor 0: {message}"


def test_replay_factor_smith_test_starts_at_the_recorded_precision():
    """Smith's test is tried from the recorded prec + 64 bits, doubling up to MAX_PREC: a disc that needs more
    than 3000 bits passes when the factor records prec 4000 and fails when it records 2000 (2064, then
    4128 > MAX_PREC), and from 1984 (2048, then MAX_PREC itself); a start at 128 bits would reach 4096 (kills
    _replay_factor 87, _smith_failure 96, 97, 99, 138; with prec 64 the schedule is 128, ..., 4096)."""
    from math import isqrt
    c = Fraction(isqrt(2 << 6000), 1 << 3000)                             # sqrt 2 to 3000 bits
    discs = [(c, Fraction(0), Fraction(1, 1 << 2995)), (-c, Fraction(0), Fraction(1, 1 << 2995))]
    assert _replay(_fd(_poly(-2, 0, 1), discs, prec=4000)).ok
    assert _replay(_fd(_poly(-2, 0, 1), discs, prec=1984)).ok           # 2048, then 4096 = MAX_PREC itself
    assert _replay(_fd(_poly(-2, 0, 1), discs, prec=64)).ok             # 128, 256, ..., 4096
    assert "Smith's radius exceeds the recorded radius" in _replay_failure(_fd(_poly(-2, 0, 1), discs, prec=2000))


def test_check_product_multiplies_every_rest_back():
    """prod_k R_k = prod_f f^mult (a linear R_k too), and the multiplicities sum to 43; the rejection names
    the claim and the block (kills _check_product 10, 23, 24, 29, 30; 4 and 9 multiply by R_k = 1 as well,
    the same product: equivalent)."""
    rec = SimpleNamespace(total=43)
    roots = [_root(Q, Fraction(1, 2), 41)]
    rs._check_product(rec, roots, [_poly(-2, 0, 1), _poly(1)], [rs._Factor(_poly(-2, 0, 1), 1, [], True)], Q, "block 1")
    rs._check_product(rec, [_root(Q, Fraction(1, 2), 42)], [_poly(-3, 1)], [rs._Factor(_poly(-3, 1), 1, [], True)], Q,
                      "block 1")
    with pytest.raises(CheckFailure) as info:
        rs._check_product(rec, roots, [_poly(-2, 0, 1)], [rs._Factor(_poly(-3, 0, 1), 1, [], True)], Q, "block 1")
    assert str(info.value) == ("claim block_spectra: block 1: the recorded factorisation does not multiply back to "
                               "the characteristic polynomial")


def test_check_product_total_message():
    """The multiplicities must sum to 43 (the block's size) and to the recorded total (kills _check_product
    31, 32, 34, 35, 41, 42)."""
    f = rs._Factor(_poly(-2, 0, 1), 1, [], True)
    with pytest.raises(CheckFailure) as info:
        rs._check_product(SimpleNamespace(total=43), [_root(Q, Fraction(1, 2), 40)], [_poly(-2, 0, 1)], [f], Q, "block 2")
    assert str(info.value) == "claim block_spectra: block 2: multiplicities sum to 42 (recorded 43), not 43"
    with pytest.raises(CheckFailure) as info:
        rs._check_product(SimpleNamespace(total=42), [_root(Q, Fraction(1, 2), 41)], [_poly(-2, 0, 1)], [f], Q, "block 2")
    assert str(info.value) == "claim block_spectra: block 2: multiplicities sum to 43 (recorded 42), not 43"


# ------------------------------------------------------------------ _read_disc


def _ball(m, e, r=0, f=0):
    return {"mid": [m, e], "rad": [r, f]}


def test_read_disc_radius_absorbs_every_recorded_radius():
    """The disc the checker tests is centred at the recorded midpoints with radius r + rad(r) + rad(x) +
    rad(y): the uncertainty of the recorded centre and radius widen it (kills _read_disc 77-79)."""
    dd = {"centre": {"re": _ball(3, -2, 1, -10), "im": _ball(-1, -3, 1, -12)}, "radius": _ball(1, -6, 1, -11),
          "modulus_upper": "0.9", "real_proven": False}
    got = rs._read_disc(dd, "d")
    assert got.disc == (Fraction(3, 4), Fraction(-1, 8), Fraction(1, 64) + Fraction(1, 2048) + Fraction(1, 1024)
                        + Fraction(1, 4096))
    assert got.mu == Fraction(9, 10) and got.real_proven is False


@pytest.mark.parametrize("drop,message", [
    ("radius", "d: missing 'radius'"), ("modulus_upper", "d: missing 'modulus_upper'"),
    ("centre.im", "d centre: missing 'im'"), ("centre.re", "d centre: missing 're'")])
def test_read_disc_missing_fields_by_name(drop, message):
    """Each missing field of a disc is named with the disc (kills _read_disc 2, 5, 6, 17, 20, 21)."""
    dd = {"centre": {"re": _ball(3, -2), "im": _ball(0, 0)}, "radius": _ball(1, -6), "modulus_upper": "0.8",
          "real_proven": True}
    if "." in drop:
        del dd["centre"][drop.split(".")[1]]
    else:
        del dd[drop]
    with pytest.raises(CheckFailure) as info:
        rs._read_disc(dd, "d")
    assert str(info.value) == message


def test_check_bounds_attainment_names_the_claim(monkeypatch):
    """After the bound is proven (|v| <= bound), its attainment |v| >= bound / (1 + TIGHT) is decided under
    bounded_curvature_spectrum too (kills _check_bounds 43)."""
    calls = []

    def sign(v, name):
        calls.append(name)
        if len(calls) > 1:
            raise CheckFailure(f"claim {name}: sign")
        return -1                                   # |v|^2 - bound^2 < 0: the bound is proven
    monkeypatch.setattr(rs, "_sign", sign)
    with pytest.raises(CheckFailure, match="^claim bounded_curvature_spectrum: sign$"):
        rs._check_bounds([SimpleNamespace(nu=2, bound=Fraction(1, 2))], {2: [("exact", _root(F5, IRR))]})
    assert calls == ["bounded_curvature_spectrum", "bounded_curvature_spectrum"]


# ------------------------------------------------------------------ _Modular.coprime


def test_modular_coprime_leading_coefficients_and_bad_denominators():
    """In Q(i) -> F_5 (i -> 2): x^2 + 1 and x^2 - 2 are coprime mod 5 (2 is not a square mod 5), decided by
    Euclid mod p although their x-coefficients are 0; a coefficient with denominator 5 has no image, and then
    the certificate does not apply (False, no error) (kills _Modular.coprime 6, 13)."""
    F4 = field(4)
    poly = lambda *cs: [F4(Fraction(c)) for c in cs]
    mod = rs._Modular(5, 2, 4)
    assert mod.valid
    assert mod.coprime(poly(1, 0, 1), poly(-2, 0, 1)) is True
    assert mod.coprime(poly(-2, 0, 1), poly(1, 0, 1)) is True
    assert mod.coprime(poly(Fraction(1, 5), 1), poly(-2, 0, 1)) is False
    assert mod.coprime(poly(-2, 0, 1), poly(Fraction(1, 5), 1)) is False
    assert mod.coprime(poly(-2, 0, 1), poly(-2, 0, 1)) is False              # a common root


# ------------------------------------------------------------------ run 6: derived blocks (step 6)
# Mutant numbers of run 6 (commit 503a3a4+, docs/mutation-testing.md).


def test_factor_conjugate_conjugates_coefficients_and_discs_and_keeps_the_rest():
    """The conjugate factor: conjugated coefficients, discs mirrored in the real axis, the same
    multiplicity and real_coefficients flag (kills _Factor.conjugate 4, 10: real lost or replaced by the
    |centre|^2 list, and 14: discs not mirrored)."""
    z = F8.zeta(1)
    for real in (False, True):
        f = rs._Factor([z, F8.one], 2, [(Fraction(1, 2), Fraction(1, 4), Fraction(1, 8))], real)
        g = f.conjugate()
        assert g.coeffs == [z.conj(), F8.one] and g.mult == 2
        assert g.discs == [(Fraction(1, 2), Fraction(-1, 4), Fraction(1, 8))]
        assert g.real is real and g.cc == [Fraction(5, 16)]


def _view_record(root_value):
    disc = SimpleNamespace(view=(Fraction(1, 3), Fraction(0), Fraction(1, 5), Fraction(0), Fraction(1, 99)))
    factor = SimpleNamespace(degree=2, mult=1, sources=[3], prec=64, real=False, disjoint=True, discs=[disc])
    roots = [SimpleNamespace(value=root_value, mult=1, by_piece={"1": 1}),
             SimpleNamespace(value=F8(Fraction(1, 2)), mult=2, by_piece={"1": 2})]
    return SimpleNamespace(roots=roots, factors=[factor], total=43)


def test_conj_view_conjugates_only_when_asked():
    """conj=True: every exact root conjugated (a rational one is its own conjugate), every disc centre
    mirrored; conj=False: the record as it is (kills _conj_view 7-10, on an irrational exact root, which
    no genuine certificate records)."""
    z = F8.zeta(1)
    rec = _view_record(z)
    plain, mirrored = rs._conj_view(rec, False), rs._conj_view(rec, True)
    assert [v for v, _, _ in plain["roots"]] == [z, F8(Fraction(1, 2))]
    assert [v for v, _, _ in mirrored["roots"]] == [z.conj(), F8(Fraction(1, 2))]
    assert plain["factors"][0][-1] == [(Fraction(1, 3), 0, Fraction(1, 5), 0, Fraction(1, 99))]
    assert mirrored["factors"][0][-1] == [(Fraction(1, 3), 0, Fraction(-1, 5), 0, Fraction(1, 99))]
    assert rs._conj_view(_view_record(z.conj()), False)["roots"] == mirrored["roots"]


def test_derived_block_value_str_and_jordan_copy_are_checked_by_name():
    """A derived block whose value_str is not its value, or whose Jordan data is not a copy of its
    source's, is refused under block_spectra with the block named (kills _replay_derived 39, 40, 52, 53)."""

    def value_str(c):
        block(c, 4)["exact_roots"][0]["value_str"] = "0.5"
    assert _tampered(value_str) == "claim block_spectra: block 4: value_str differs from the value"

    def jordan(c):
        block(c, 4)["jordan"]["1/2"]["derived_from"] = 2
    assert _tampered(jordan) == "claim block_spectra: block 4: Jordan data is not a copy of block 1's"


# ------------------------------------------------------------------ run 6: the claims' decision rules


def _unit_row_replay(F, rows):
    from certify.model.blocks import Block
    return SimpleNamespace(F=F, N=5, block=lambda nu: Block(5, nu, F, tuple(tuple(F(q) for q in row) for row in rows)))


def _straddling_one():
    """A disc factor whose only disc meets |x| = 1 on both sides: |root| < 1 undecided."""
    return rs._Factor([F5.one, F5.one], 1, [(Fraction(1), Fraction(0), Fraction(1, 2))], True)


def test_convergence_verdicts():
    """convergence: False if 1 is not a simple eigenvalue of block 0, some other root has |x| >= 1, or a row of
    S-hat_0 does not sum to 1; inconclusive if some |x| < 1 is undecided or a factor has no discs; else true
    (kills _convergence 51: an undecided root with every factor enclosed must not give true)."""
    one = (0, ("e", 0), "exact", _root(F5, 1), 1)
    half = (1, ("e", 1), "exact", _root(F5, Fraction(1, 2)), 1)
    disc = (2, ("f", 0, 0), "disc", (_straddling_one(), 0), 1)
    big = (3, ("e", 2), "exact", _root(F5, 2), 1)
    good = _unit_row_replay(F5, [[Fraction(1, 2), Fraction(1, 2)], [Fraction(1)]])
    assert rs._convergence(good, [one, half], True) == (True, [[0, 1]], [])
    assert rs._convergence(good, [one, half, disc], True)[0] == "inconclusive"
    assert rs._convergence(good, [one, half], False)[0] == "inconclusive"
    assert rs._convergence(good, [one, half, disc, big], True)[0] is False
    assert rs._convergence(good, [half], True) == (False, [], [])
    bad = _unit_row_replay(F5, [[Fraction(1)], [Fraction(1, 2)]])
    assert rs._convergence(bad, [one, half], True) == (False, [[0, 1]], [1])


def test_convergence_names_its_claim_in_the_sign_test(monkeypatch):
    """|x| < 1 of an irrational exact root is decided under the name convergence (kills _convergence 12, 17,
    18)."""
    _named_sign(monkeypatch)
    good = _unit_row_replay(F5, [[Fraction(1)]])
    one = (0, ("e", 0), "exact", _root(F5, 1), 1)
    with pytest.raises(CheckFailure, match="^claim convergence: sign$"):
        rs._convergence(good, [one, (1, ("e", 1), "exact", _root(F5, IRR), 1)], True)


def _c1_lam(value=None, exact=None, problems=(), undecided=()):
    lam = rs._Lambda(5)
    lam.value, lam.problems, lam.undecided = value, list(problems), list(undecided)
    if exact is not None:
        lam.info["exact"] = exact
    return lam


def _c1_blocks(nullity1=1, nullity4=1):
    blocks = [SimpleNamespace(jordan={}) for _ in range(5)]
    blocks[1].jordan["1/2"] = {"nullities": [nullity1]}
    blocks[4].jordan["1/2"] = {"nullities": [nullity4]}
    return blocks


@pytest.mark.parametrize("problems,undecided,dominance,conv,structure", list(itertools.product(
    ([], ["p"]), ([], ["u"]), ([], [True], [True, None], [True, False], [None, False]),
    (True, False, "inconclusive"), (True, False))))
def test_c1_spectrum_verdict_table(problems, undecided, dominance, conv, structure):
    """c1_spectrum is false on any disproof (a problem of lambda, a root not below lambda, convergence
    false), otherwise inconclusive on any step not proven (lambda undecided, a dominance undecided, a factor
    without discs, convergence not true), otherwise true (kills _c1_claims 17, 18, 27-29)."""
    lam = _c1_lam(Fraction(1, 2), True, problems, undecided)
    _, c1, _ = rs._c1_claims(_c1_blocks(), [], lam, dominance, conv, structure)
    disproved = bool(problems) or False in dominance or conv is False
    unproven = bool(undecided) or None in dominance or not structure or conv is not True
    assert c1 == (False if disproved else "inconclusive" if unproven else True)


def test_c1_claims_values_off_one_half():
    """lambda exact but not 1/2: not 'lambda = 1/2 exactly' (kills _c1_claims 36); a disc lambda: algebraic
    multiplicity 2 and geometric 1 per block only when c1 is true, else 0 and {} (54, 56, 60, 66); the
    nullities must all be 1 *and* lambda = 1/2 for geometric_multiplicity_half (85)."""
    items = [(1, ("e", 0), "exact", _root(F5, Fraction(3, 5)), 1), (4, ("e", 0), "exact", _root(F5, Fraction(3, 5)), 1)]
    out, c1, lam_exact = rs._c1_claims(_c1_blocks(), items, _c1_lam(Fraction(3, 5), True), [True], True, True)
    assert (c1, lam_exact) == (True, False)
    assert out["c1_spectrum"][1]["algebraic_multiplicity"] == 2
    assert out["geometric_multiplicity_half"][0] is False
    interval = (Fraction(1, 3), Fraction(2, 5))
    out, c1, _ = rs._c1_claims(_c1_blocks(), [], _c1_lam(interval, False), [True], True, True)
    assert c1 is True and out["c1_spectrum"][1]["algebraic_multiplicity"] == 2
    assert out["c1_spectrum"][1]["geometric_multiplicity"] == {"1": 1, "4": 1}
    out, c1, _ = rs._c1_claims(_c1_blocks(), [], _c1_lam(interval, False, undecided=["u"]), [True], True, True)
    assert c1 == "inconclusive" and out["c1_spectrum"][1]["algebraic_multiplicity"] == 0
    assert out["c1_spectrum"][1]["geometric_multiplicity"] == {}
    out, c1, _ = rs._c1_claims(_c1_blocks(), [], _c1_lam(None, False, problems=["p"]), [], True, True)
    assert c1 is False and out["c1_spectrum"][1]["algebraic_multiplicity"] == 0
    out, _, lam_exact = rs._c1_claims(_c1_blocks(nullity1=2), [], _c1_lam(Fraction(1, 2), True), [True], True, True)
    assert lam_exact is True and out["geometric_multiplicity_half"] == (False, {"nullity": {"1": 2, "4": 1}})
    out, _, _ = rs._c1_claims(_c1_blocks(), [], _c1_lam(Fraction(1, 2), True), [True], True, True)
    assert out["geometric_multiplicity_half"] == (True, {"nullity": {"1": 1, "4": 1}})


def _curv_blocks(N):
    return [SimpleNamespace(nu=nu, jordan={}, multiplicity=lambda mu: 0) for nu in range(N)]


@pytest.mark.parametrize("N,c1,lam_exact,value,eta_mult,eta_nus,lt4", [
    (N, c1, lam_exact, value, eta_mult, eta_nus, lt4)
    for N in (3, 4, 5)
    for c1 in (True, False, "inconclusive")
    for lam_exact, value in ((True, Fraction(1, 2)), (False, None), (False, (Fraction(1, 3), Fraction(2, 5))))
    for eta_mult in (2, 3, 4)
    for eta_nus in ([0], [0, 2 % N, (N - 2) % N])
    for lt4 in ([], [True], [True, None], [False])])
def test_bounded_curvature_verdict_table(N, c1, lam_exact, value, eta_mult, eta_nus, lt4):
    """bounded_curvature_spectrum is false if c1 is false, lambda is known and not exactly 1/2, eta = 1/4 is
    missing from a required Fourier index (0 for N = 3; 0, 2, N-2 otherwise) or, for N >= 4, has
    multiplicity below 3, or a root is not below 1/4; otherwise inconclusive if c1 is undecided, lambda is
    unknown (and not exact), or a bound is undecided; otherwise true (kills _curvature_claims 15, 27-30,
    34, 35, 38-41)."""
    lam = _c1_lam(value, lam_exact)
    out = rs._curvature_claims(_curv_blocks(N), N, c1, lam, lam_exact, eta_mult, eta_nus, lt4)
    need = {0} if N == 3 else {0, 2 % N, (N - 2) % N}
    hard = (c1 is False or (not lam_exact and value is not None) or not need <= set(eta_nus)
            or (N >= 4 and eta_mult < 3) or False in lt4)
    soft = c1 not in (True, False) or (not lam_exact and value is None) or None in lt4
    assert out["bounded_curvature_spectrum"][0] == (False if hard else "inconclusive" if soft else True)


@pytest.mark.parametrize("N,c1,lam_exact,value,eta_mult,lt4,expected", [
    (4, True, True, Fraction(1, 2), 3, [True], True),               # the regular case
    (4, True, True, Fraction(1, 2), 2, [True], False),              # N >= 4 needs eta three times
    (3, True, True, Fraction(1, 2), 2, [True], True),               # N = 3 does not
    (5, True, True, Fraction(1, 2), 4, [True], True),
    (5, True, False, (Fraction(1, 3), Fraction(2, 5)), 4, [True], False),    # lambda known, not 1/2
    (5, True, False, None, 4, [True], "inconclusive"),              # lambda unknown
    (5, "inconclusive", True, Fraction(1, 2), 4, [True], "inconclusive"),
    (5, False, True, Fraction(1, 2), 4, [True], False),
    (5, True, True, Fraction(1, 2), 4, [None, True], "inconclusive"),
    (5, True, True, Fraction(1, 2), 4, [None, False], False),
])
def test_bounded_curvature_verdict_cases(N, c1, lam_exact, value, eta_mult, lt4, expected):
    """Literal cases of the rule of test_bounded_curvature_verdict_table (Table 3's bounded-curvature
    column: lambda = 1/2, eta = 1/4 at nu = 0, 2, N-2, every other root below 1/4)."""
    eta_nus = [0] if N == 3 else sorted({0, 2 % N, (N - 2) % N})
    out = rs._curvature_claims(_curv_blocks(N), N, c1, _c1_lam(value, lam_exact), lam_exact, eta_mult, eta_nus, lt4)
    assert out["bounded_curvature_spectrum"][0] == expected


def test_condition4_per_nu_verdicts(monkeypatch):
    """Condition 4 per nu from C_nu (monkeypatched Fourier sums, N = 4: 1 + cos(2 pi nu/4) = 2, 1, 0, 1):
    sigma = (25/64 - C) / (1 + cos) compared with 29/2^10 exactly: sigma = 29/2^10 holds (kills _condition4
    65, 66), sigma between 29/2^10 and 30/2^10 holds (54), between 29/2^11 and 29/2^10 fails (57); at
    1 + cos = 0 it holds iff C = 25/64, else it is undefined; a non-real C fails; the verdict strings in
    full (19-21)."""
    F = field(4)
    q = lambda x: F(Fraction(x))                                                  # noqa: E731
    r = SimpleNamespace(F=F, N=4, weights=None)
    cases = [
        ([q(Fraction(25, 64)) - 2 * q(Fraction(29, 1024)), q(Fraction(25, 64)) - q(Fraction(59, 2048)), q(0),
          q(Fraction(25, 64)) - q(Fraction(29, 1536))], {0: "holds", 1: "holds", 2: "undefined", 3: "fails"}),
        ([q(1), q(Fraction(25, 64)), q(Fraction(25, 64)), q(Fraction(25, 64)) - q(Fraction(1, 10))], {0: "fails", 1: "fails", 2: "holds", 3: "holds"}),
        ([q(Fraction(1, 4)) + F.zeta(1), q(0), q(Fraction(25, 64)), q(0)], {0: "fails", 1: "holds", 2: "holds", 3: "holds"}),
    ]
    for Cs, expected in cases:
        monkeypatch.setattr(rs, "fourier_sums", lambda w, family, Cs=Cs: Cs)
        assert rs._condition4(r) == expected


def test_condition4_sign_names_its_claim(monkeypatch):
    """The sign of sigma - 29/2^10 is decided under condition4_vs_spectrum (kills _condition4 38, 58, 59)."""
    _named_sign(monkeypatch)
    F = field(5)
    monkeypatch.setattr(rs, "fourier_sums", lambda w, family: [F(0)] * 5)
    with pytest.raises(CheckFailure, match="^claim condition4_vs_spectrum: sign$"):
        rs._condition4(SimpleNamespace(F=F, N=5, weights=None))


def test_condition4_claim_of_a_block_without_a_K3_piece(monkeypatch):
    """A block none of whose pieces holds index 2 (no K3) has K3_eta_multiplicity 0, not an error
    (kills _condition4_claim 6: next() without its default)."""
    F = field(3)
    monkeypatch.setattr(rs, "_condition4", lambda r: {0: "holds", 1: "holds", 2: "holds"})
    quarter = SimpleNamespace(q=Fraction(1, 4), by_piece={0: 1})
    blocks = [SimpleNamespace(nu=nu, pieces=[[0, 1]], roots=[quarter]) for nu in range(3)]
    result, values = rs._condition4_claim(SimpleNamespace(F=F, N=3), blocks, {})
    assert result is True and values["condition"] == "4.b"
    assert values["per_nu"]["0"] == {"condition": "holds", "spectral_bound": True, "K3_eta_multiplicity": 0}


# ------------------------------------------------------------------ run 6: steps 1-3 and 7 by whole message


def _b1_root(c, value):
    return next(x for x in block(c, 1)["exact_roots"] if x["value"] == value)


def _b1(c):
    return block(c, 1)


def _set(obj, key, value):
    obj[key] = value


STEP_FORGERIES = [
    # step 3: exact roots (_replay_exact_roots 24, 25, 30, 32, 33, 51, 58, 70-79)
    (lambda c: _set(_b1_root(c, "1/2"), "value_str", "0.5"),
     "block_spectra: block 1: exact root 0.5: value_str differs from the value"),
    (lambda c: _b1(c)["exact_roots"].insert(1, dict(_b1_root(c, "1/2"))),
     "block_spectra: block 1: exact root 1/2 is listed twice"),
    (lambda c: (_set(_b1_root(c, "1/2"), "by_piece", {"1": 1, "3": 1}), _set(_b1_root(c, "1/2"), "multiplicity", 2)),
     "block_spectra: block 1: exact root 1/2: recorded multiplicity 1 in piece 3 ({(3,0)}), replay gives 0"),
    (lambda c: _set(_b1_root(c, "1/8"), "by_piece", {}),
     "block_spectra: block 1: exact root 1/8: recorded multiplicity 0 in piece 1 (K1), replay gives 1"),
    # step 1: pieces (_check_pieces 1-3, 9, 13, 18, 19; _replay_source 8)
    (lambda c: _set(_b1(c), "centre_row_zero", False), "block_spectra: block 1: centre_row_zero is wrong"),
    (lambda c: _b1(c)["pieces"].__setitem__(slice(1, 3), _b1(c)["pieces"][2:0:-1]),
     "block_spectra: block 1: entry (2, 1) is nonzero but piece 2 is listed after piece 1: the pieces are not in "
     "dependency order"),
    # step 2: labels (_check_charpolys 4, 5, 11-14)
    (lambda c: _set(_b1(c)["pieces"][1], "label", "K2"),
     "block_spectra: block 1: piece 1: recorded label differs from the block's"),
    # step 5: the product (_replay_source 60)
    (lambda c: _set(_b1(c), "multiplicity_total", 44), "block_spectra: block 1: multiplicities sum to 43 (recorded 44), not 43"),
    # step 7: Jordan data of 1/2 (_replay_jordan 16-18, 30, 31)
    (lambda c: _set(_b1(c)["jordan"]["1/2"], "nullities", [2]),
     "geometric_multiplicity_half: block 1: recorded Jordan data of 1/2 {'subspace': [1, 3], 'nullities': [2], "
     "'jordan_blocks': [1], 'multiplicity': ... does not replay: {'subspace': [1, 3], 'nullities': [1], "
     "'jordan_blocks': [1], 'multiplicity': 1, 'pieces': ['K1']}"),
]


@pytest.mark.parametrize("edit,message", STEP_FORGERIES)
def test_step_forgeries_by_whole_message(edit, message):
    """One forged datum of block 1 (Novara-Romani, N = 5) per step, refused by its whole message: the claim,
    the block, the datum and both the recorded and the replayed value."""
    assert _tampered(edit) == "claim " + message


def test_a_zero_entry_in_by_piece_is_harmless():
    """by_piece {"1": 1, "3": 0}: piece 3 ({(3,0)}, a linear piece with another root) holds 1/2 zero times,
    as recorded (kills _replay_exact_roots 55, 57: a missing replayed count read as None)."""
    content, w = genuine("novara-romani", 5)
    for nu in (1, 4):
        next(x for x in block(content, nu)["exact_roots"] if x["value"] == "1/2")["by_piece"] = {"1": 1, "3": 0}
    assert replay(content, w)["c1_spectrum"] is True


# ------------------------------------------------------------------ run 6: _pick_lambda


def test_pick_lambda_never_takes_the_eigenvalue_one_and_takes_the_largest_other():
    """Block 1 holding the eigenvalue 1 (a divergent scheme): 1 is not a candidate; among 1/2 (key e0) and
    1/4 (key e1) the largest modulus is taken, not the largest key (kills _pick_lambda 8, 10, 14, 62, 64)."""
    one, half, quarter = _root(F5, 1), _root(F5, Fraction(1, 2)), _root(F5, Fraction(1, 4))
    blocks = [None] + [SimpleNamespace(derived_from=None, roots=[one, half, quarter], nu=k) for k in (1, 2, 3, 4)]
    items = [(1, ("e", 2), "exact", one, 1), (1, ("e", 0), "exact", half, 1), (1, ("e", 1), "exact", quarter, 1)]
    lam = rs._pick_lambda(blocks, items, {"exact": None, "centre": None, "value": None}, 5)
    assert lam.key == ("e", 0) and lam.value == Fraction(1, 2) and lam.problems == []


def test_pick_lambda_problems_by_name():
    """No eigenvalue of block 1 other than 1: the problem 'no candidate' (kills _pick_lambda 17-19); a
    candidate of multiplicity 2: the problem 'multiplicity' (94, 96, 97); a named value that is not an
    eigenvalue of block 1: refused under c1_spectrum by its whole message (73, 74, 80, 81, 84, 85)."""
    one, half = _root(F5, 1), _root(F5, Fraction(1, 2), mult=2)
    blocks = [None] + [SimpleNamespace(derived_from=None, roots=[half], nu=k) for k in (1, 2, 3, 4)]
    lam = rs._pick_lambda(blocks, [(1, ("e", 0), "exact", one, 1)], {"exact": None, "centre": None, "value": None}, 5)
    assert lam.problems == ["no candidate"]
    lam = rs._pick_lambda(blocks, [(1, ("e", 0), "exact", half, 2)], {"exact": True, "centre": None, "value": "1/2"}, 5)
    assert lam.problems[0] == "multiplicity" and lam.info["multiplicity_block_1"] == 2
    with pytest.raises(CheckFailure) as info:
        rs._pick_lambda(blocks, [(1, ("e", 0), "exact", half, 2)], {"exact": True, "centre": None, "value": "1/3"}, 5)
    assert str(info.value) == "claim c1_spectrum: the recorded subdominant eigenvalue '1/3' is not one eigenvalue of block 1"


# ------------------------------------------------------------------ run 6: _jordan on made-up Jordan chains


def _jordan_case(sizes, mu, mult=None):
    """A block with one piece holding the direct sum of Jordan blocks J_s(mu), s in sizes (upper shift)."""
    F = field(5)
    n = sum(sizes)
    rows = [[F.zero] * n for _ in range(n)]
    start = 0
    for s in sizes:
        for i in range(start, start + s):
            rows[i][i] = F(mu)
            if i + 1 < start + s:
                rows[i][i + 1] = F.one
        start += s
    root = rs._Root(F(mu), mult or n, {0: mult or n})
    blk = rs._Block(1, [list(range(n))], [set()], [root], [])
    return rows, blk, F


@pytest.mark.parametrize("sizes,nullities", [([4], [1, 2, 3, 4]), ([3, 2], [2, 4, 5]), ([3], [1, 2, 3]),
                                             ([1, 1], [2]), ([2, 1], [2, 3])])
def test_jordan_nullities_and_block_sizes_of_chains(sizes, nullities):
    """The nullities of (A - mu I)^k rise to the multiplicity and the Jordan block sizes are read off them:
    J_4 needs four powers (kills _jordan 36, 37, 38: stopping early or at once), J_3 + J_2 has sizes [3, 2]
    (90: a wrong difference), a nilpotent power has all-zero rows (47: a sum with no start is an int),
    chains of length >= 2 (39, 40: an index past the list)."""
    mu = Fraction(1, 4)
    rows, blk, F = _jordan_case(sizes, mu)
    out = rs._jordan(rows, blk, mu, F)
    assert out["nullities"] == nullities and out["jordan_blocks"] == sorted(sizes, reverse=True)
    assert out["multiplicity"] == sum(sizes) and out["subspace"] == list(range(sum(sizes)))


@pytest.mark.parametrize("mu,claim", [(Fraction(1, 4), "jordan_eta"), (Fraction(1, 2), "geometric_multiplicity_half")])
def test_jordan_short_of_the_multiplicity_names_the_claim(mu, claim):
    """A multiplicity the nullities never reach (here 3 for J_2): refused under jordan_eta for 1/4 and
    geometric_multiplicity_half for 1/2, by its whole message (kills _jordan 54, 55, 62-68)."""
    rows, blk, F = _jordan_case([2], mu, mult=3)
    with pytest.raises(CheckFailure) as info:
        rs._jordan(rows, blk, mu, F)
    assert str(info.value) == f"claim {claim}: block 1: the nullities of S-hat - {mu} I stop at 2, not at the multiplicity 3"


# ------------------------------------------------------------------ run 6: derivations, Jordan keys, Condition 4 claim


@pytest.mark.parametrize("nu,derived_from", [(4, 2), (4, None), (1, 4)])
def test_derivation_records_by_whole_message(nu, derived_from):
    """A derived block must name block N - nu, and a recomputed one must name none (kills
    _check_derivations 1, 14, 15, 19, 20, 28, 29)."""
    assert _tampered(lambda c: _set(block(c, nu), "derived_from", derived_from)) == (
        f"claim block_spectra: block {nu}: must be derived from the recomputed block N - nu")


def test_unexpected_jordan_data_names_jordan_eta():
    """Jordan data of an eigenvalue other than 1/4 and 1/2 (kills _replay_jordan 34, 42, 43)."""
    assert _tampered(lambda c: _set(_b1(c)["jordan"], "1/8", dict(_b1(c)["jordan"]["1/2"]))) == (
        "claim jordan_eta: block 1: unexpected Jordan data")


@pytest.mark.parametrize("bounds,expected", [
    ({0: True, 1: True, 2: True}, True), ({0: True, 1: False, 2: True}, False),
    ({0: True, 1: "inconclusive", 2: True}, "inconclusive"), ({0: False, 1: "inconclusive", 2: True}, False)])
def test_condition4_claim_verdicts(monkeypatch, bounds, expected):
    """condition4_vs_spectrum: false if Condition 4 holds at some nu where the spectral bound fails, else
    inconclusive if such a bound is undecided, else true; nus where the condition fails do not count (kills
    _condition4_claim 40, 42)."""
    monkeypatch.setattr(rs, "_condition4", lambda r: {0: "holds", 1: "holds", 2: "holds", 3: "fails"})
    blocks = [SimpleNamespace(nu=nu, pieces=[[2]], roots=[]) for nu in range(4)]
    result, values = rs._condition4_claim(SimpleNamespace(F=field(4), N=4), blocks, {**bounds, 3: False})
    assert result == expected and values["condition"] == "4.a" and values["condition_result"] is False


def test_exact_str_and_short():
    """_exact_str: a rational as a Fraction string, else the field's own string (kills _exact_str 4); _short:
    at most 80 characters, longer ones cut to 77 and '...' (kills _short 5, 6)."""
    assert rs._exact_str(F5(Fraction(-3, 4))) == "-3/4"
    assert rs._exact_str(F5.zeta(1)) == str(F5.zeta(1)) == "z5"
    assert rs._short("x" * 80) == "x" * 80
    assert rs._short("x" * 81) == "x" * 77 + "..."
    assert rs._short(["a"]) == "['a']"


def test_charpoly_of_pieces_beyond_the_raw_powers():
    """Pieces of 10 and 13 indices (h = 5, 7 > RAW_POWERS = 4: the powers are reduced mod Phi_M) against an
    independent Faddeev-LeVerrier (kills _charpoly 57-61)."""
    w = load_scheme("li-ma-bao").weights(12)
    rows = fourier_block(w, 5).rows
    assert rs.RAW_POWERS == 4
    for idx in (list(range(1, 11)), list(range(0, 13))):
        A = [[rows[i][j] for j in idx] for i in idx]
        assert rs._charpoly(A, w.field) == charpoly(A, w.field)


# ------------------------------------------------------------------ run 6: _read_lambda


def _c1_claim(**fields):
    return [{"name": "other"}, {"name": "c1_spectrum", **fields}]


NO_LAMBDA = {"exact": None, "value": None, "centre": None, "display": {}}


@pytest.mark.parametrize("claims,expected", [
    ([], NO_LAMBDA), ([{"name": "other"}], NO_LAMBDA), (_c1_claim(), NO_LAMBDA), (_c1_claim(values={}), NO_LAMBDA),
    (_c1_claim(values={"lambda": {}}), NO_LAMBDA),
    (_c1_claim(values={"lambda": {"exact": True, "value": "1/2"}}),
     {"exact": True, "value": "1/2", "centre": None, "display": {"value": "1/2"}}),
    (_c1_claim(values={"lambda": {"value": "x" * 1000}}),
     {"exact": None, "value": "x" * 1000, "centre": None, "display": {"value": "x" * 1000}}),
    (_c1_claim(values={"lambda": {"disc": {"centre": ["1/2", "-1/3"], "radius": "0"}, "value": "~0.5"}}),
     {"exact": None, "value": "~0.5", "centre": (Fraction(1, 2), Fraction(-1, 3)),
      "display": {"disc": {"centre": ["1/2", "-1/3"], "radius": "0"}, "value": "~0.5"}}),
])
def test_read_lambda_accepts(claims, expected):
    """What a certificate may record of its candidate: nothing (no c1_spectrum claim, no values, no lambda),
    an exact value, a value of 1000 characters, a disc of radius 0 (kills _read_lambda 3, 5, 22, 24, 30, 32,
    42, 55, 65, 69, 70, 105, 106, 118)."""
    assert rs._read_lambda(claims) == expected


@pytest.mark.parametrize("values,message", [
    ([], "values: expected an object, found list"),
    ({"lambda": 3}, "values.lambda: expected an object, found int"),
    ({"lambda": {"value": 5}}, "values.lambda.value: expected a string, found int"),
    ({"lambda": {"value": "x" * 1001}}, "values.lambda.value: a string of 1001 characters exceeds the limit 1000"),
    ({"lambda": {"disc": 7}}, "values.lambda.disc: expected an object, found int"),
    ({"lambda": {"disc": {"centre": ["1/2", "0"]}}}, "values.lambda.disc: missing 'radius'"),
    ({"lambda": {"disc": {"centre": ["1/2", "0", "1"], "radius": "0"}}}, "values.lambda.disc.centre: 3 entries, 2 required"),
    ({"lambda": {"disc": {"centre": ["1/2", "0"], "radius": "-1/2"}}}, "values.lambda.disc.radius: negative radius"),
    ({"lambda": {"disc": {"centre": ["1/2", "0"], "radius": "x"}}},
     "values.lambda.disc.radius: 'x' is not a rational 'p' or 'p/q'"),
])
def test_read_lambda_refuses_by_whole_message(values, message):
    """Each malformed datum of the lambda record, named in full (kills _read_lambda 18, 26, 35, 36, 61, 68, 83,
    86, 87, 96, 97, 100, 113, 120-125)."""
    with pytest.raises(CheckFailure) as info:
        rs._read_lambda(_c1_claim(values=values))
    assert str(info.value) == "claim c1_spectrum: " + message


# ------------------------------------------------------------------ run 6: _read_factor


def _factor_record(edit, derived=False):
    content, w = genuine("novara-romani", 5)
    fd = copy.deepcopy(block(content, 1)["factors"][0])
    edit(fd)
    return lambda: rs._read_factor(fd, "F", rs._Decoder(w.field), 36, derived)


@pytest.mark.parametrize("edit", [
    lambda fd: None,
    lambda fd: _set(fd, "coeffs", fd["coeffs"][:1] * 44),        # degree 43: 44 coefficients (kills 42)
    lambda fd: _set(fd, "sources", [35]),                          # the last of 36 pieces (60)
    lambda fd: _set(fd, "sources", [0] * 43),
])
def test_read_factor_accepts(edit):
    """A recorded factor within every bound is read (the reader checks shapes and bounds only)."""
    assert _factor_record(edit)().degree == 4


@pytest.mark.parametrize("edit,message", [
    (lambda fd: fd.pop("coeffs"), "F: missing 'coeffs'"),                                           # 8
    (lambda fd: _set(fd, "coeffs", fd["coeffs"][:1] * 45), "F coeffs: 45 entries exceed the limit 44"),  # 35, 39, 43
    (lambda fd: _set(fd, "sources", [36]), "F source: 36 is outside 0..35"),                      # 59
    (lambda fd: _set(fd, "sources", [0] * 44), "F source: 44 entries exceed the limit 43"),       # 55
    (lambda fd: _set(fd, "discs", fd["discs"][:1] * 44), "F discs: 44 entries exceed the limit 43"),   # 70, 74
    (lambda fd: _set(fd, "discs_disjoint", False), "F: discs recorded although marked not disjoint"),  # 85-90
    (lambda fd: _set(fd, "real_coefficients", 1), "F real_coefficients: expected true or false, found int"),  # 130
])
def test_read_factor_refuses_by_whole_message(edit, message):
    """A recomputed block's factor records its coefficients (a derived one need not); every count is bounded
    (kills _read_factor 8, 35, 39, 43, 55, 59, 70, 74, 85-90, 130)."""
    with pytest.raises(CheckFailure) as info:
        _factor_record(edit)()
    assert str(info.value) == message
    assert _factor_record(lambda fd: fd.pop("coeffs"), derived=True)().coeffs is None


# ------------------------------------------------------------------ run 6: reading the spectrum data


READING_FORGERIES = [
    # _read_header (kills 2, 5, 6, 41, 42, 51-55, 58)
    (lambda c: c.__setitem__("spectrum", []), "spectrum: expected an object, found list"),
    (lambda c: c["spectrum"].pop("eta_multiplicity"), "spectrum: missing 'eta_multiplicity'"),
    (lambda c: c["spectrum"].__setitem__("N", 6), "the spectrum header (N, field, sizes) is wrong"),
    (lambda c: c["spectrum"]["blocks"].append(dict(c["spectrum"]["blocks"][0])), "spectrum blocks: 6 entries exceed the limit 5"),
    # _read_block (3, 6, 7, 9, 10, 21-25, 60, 63, 64, 78, 82, 87, 111, 115, 131, 135)
    (lambda c: c["spectrum"]["blocks"].__setitem__(1, []), "block 1: expected an object, found list"),
    (lambda c: _b1(c).pop("jordan"), "block 1: missing 'jordan'"),
    (lambda c: _set(_b1(c), "nu", 2), "blocks must be listed as nu = 0..N-1"),
    (lambda c: _b1(c).pop("pieces"), "block 1: missing 'pieces'"),
    (lambda c: _set(_b1(c), "pieces", _b1(c)["pieces"][:1] * 44), "block 1 pieces: 44 entries exceed the limit 43"),
    (lambda c: _set(_b1(c), "centre_row_zero", 1), "block 1 centre_row_zero: expected true or false, found int"),
    (lambda c: _set(_b1(c), "exact_roots", _b1(c)["exact_roots"][:1] * 44), "block 1 exact_roots: 44 entries exceed the limit 43"),
    (lambda c: _set(_b1(c), "factors", _b1(c)["factors"][:1] * 44), "block 1 factors: 44 entries exceed the limit 43"),
    # _partition (4, 5, 10, 11, 20; _read_block 94)
    (lambda c: _set(_b1(c)["pieces"][3], "indices", _b1(c)["pieces"][3]["indices"] + [0]),
     "block 1: the pieces do not partition 0..42 (index 0)"),
    (lambda c: _set(_b1(c)["pieces"][3], "indices", []), "block 1: the pieces do not cover 0..42"),
    # _read_root (2, 5, 6, 17, 24, 60, 67, 68, 72)
    (lambda c: _b1(c)["exact_roots"].__setitem__(0, []), "block 1: exact root 0: expected an object, found list"),
    (lambda c: _b1_root(c, "1/2").pop("value_str"), "block 1: exact root 0: missing 'value_str'"),
    (lambda c: _set(_b1_root(c, "1/2"), "by_piece", []), "block 1: exact root 0 by_piece: expected an object, found list"),
    (lambda c: _set(_b1_root(c, "1/2"), "by_piece", {"1": True}), "block 1: exact root 0 by_piece[1]: expected an integer, found bool"),
    (lambda c: _set(_b1_root(c, "1/2"), "value_str", 5), "block 1: exact root 0 value_str: expected a string, found int"),
    (lambda c: _set(_b1_root(c, "1/2"), "multiplicity", 0), "block 1: exact root 0 multiplicity: 0 is outside 1..43"),
    (lambda c: _set(_b1_root(c, "1/2"), "multiplicity", 44), "block 1: exact root 0 multiplicity: 44 is outside 1..43"),
    # _read_piece (21, 49, 60, 71, 75, 79)
    (lambda c: _b1(c)["pieces"].__setitem__(1, []), "block 1: piece 1: expected an object, found list"),
    (lambda c: _b1(c)["pieces"][1].pop("label"), "block 1: piece 1: missing 'label'"),
    (lambda c: _set(_b1(c)["pieces"][1], "indices", 5), "block 1: piece 1 index: expected a list, found int"),
    (lambda c: _set(_b1(c)["pieces"][1], "indices", [1] * 44), "block 1: piece 1 index: 44 entries exceed the limit 43"),
    (lambda c: _set(_b1(c)["pieces"][1], "label", "K" * 1001), "block 1: piece 1 label: a string of 1001 characters exceeds the limit 1000"),
    (lambda c: _set(_b1(c)["pieces"][1], "charpoly", ["1"] * 45), "block 1: piece 1 charpoly: 45 entries exceed the limit 44"),
]


@pytest.mark.parametrize("edit,message", READING_FORGERIES)
def test_reading_forgeries_by_whole_message(edit, message):
    """Each malformed datum of the spectrum data is refused when it is read, under block_spectra, named in full."""
    assert _tampered(edit) == "claim block_spectra: " + message


def test_read_piece_cache_never_serves_a_record_of_other_types():
    """A piece read before is served from the decoder's cache only for a record of the same exact types:
    indices [True, 3] (equal to [1, 3] in Python) are refused, not served (kills _piece_key 24); a non-dict
    piece and non-list indices are refused by name (2, 14); a charpoly with an object-form coefficient is
    read, not hashed (27); 44 charpoly coefficients (a piece of 43 indices) are within the bound (78)."""
    content, w = genuine("novara-romani", 5)
    dec = rs._Decoder(w.field)
    p = copy.deepcopy(block(content, 1)["pieces"][1])
    first = rs._read_piece(p, "P", dec)
    again = rs._read_piece(copy.deepcopy(p), "P", dec)
    assert (again.indices, again.label, again.charpoly) == (first.indices, first.label, first.charpoly) == (
        [1, 3], "K1", first.charpoly)
    with pytest.raises(CheckFailure, match=r"^P index: expected an integer, found bool$"):
        rs._read_piece(dict(p, indices=[True, 3]), "P", dec)
    one = {"indices": [1], "label": "L", "charpoly": ["0", "1"]}
    assert rs._read_piece(dict(one), "P", dec).indices == [1]
    with pytest.raises(CheckFailure, match=r"^P index: expected an integer, found bool$"):
        rs._read_piece(dict(one, indices=[True]), "P", dec)            # (True,) == (1,): a cache key must not match
    for bad, message in (([], "P: expected an object, found list"), (dict(p, indices=5), "P index: expected a list, found int")):
        with pytest.raises(CheckFailure) as info:
            rs._read_piece(bad, "P", dec)
        assert str(info.value) == message
    obj = {"M": 5, "coeffs": ["1/2", "0", "0", "0"]}
    assert rs._read_piece(dict(p, charpoly=[obj, "1"]), "P", dec).charpoly == [w.field(Fraction(1, 2)), w.field.one]
    assert rs._read_piece(dict(p, charpoly=[obj, obj]), "P", dec).charpoly == [w.field(Fraction(1, 2))] * 2
    assert len(rs._read_piece(dict(p, charpoly=["1"] * 44), "P", dec).charpoly) == 44


def test_decoder_default_name():
    """A value refused without a name is named 'claim block_spectra: an exact value' (kills _Decoder.__call__
    1, 2)."""
    with pytest.raises(CheckFailure) as info:
        rs._Decoder(F5)("x")
    assert str(info.value) == "claim block_spectra: an exact value: 'x' is not a rational 'p' or 'p/q'"


def _mi(c):
    return c["spectrum"]["modular_image"]


STATE_FORGERIES = [
    # _read_header (kills 62, 66, 67, 72-76, 79, 82, 83, 108, 112, 116, 117)
    (lambda c: c["spectrum"]["blocks"].pop(), "block_spectra: blocks must be listed as nu = 0..N-1"),
    (lambda c: c["spectrum"].__setitem__("modular_image", []), "block_spectra: spectrum modular_image: expected an object, found list"),
    (lambda c: _mi(c).pop("p"), "block_spectra: spectrum modular_image: missing 'p'"),
    (lambda c: _mi(c).__setitem__("zeta_image", _mi(c)["p"] - 1),          # in range, of order 2
     "block_spectra: modular image: p = 4611686018427388081 is not a prime = 1 mod 5, or its zeta image has not order M"),
    (lambda c: _mi(c).__setitem__("zeta_image", _mi(c)["p"]),
     "block_spectra: spectrum modular_image zeta_image: 4611686018427388081 is outside 1..4611686018427388080"),
    # _state (57, 58, 65-68, 84-86)
    (lambda c: c["spectrum"].__setitem__("real_weights", False), "block_spectra: recorded real_weights is wrong"),
    # replay_spectrum_claim (8, 12, 14)
    (lambda c: _set(next(x for x in c["claims"] if x["name"] == "convergence"), "values", []),
     "convergence: values: expected an object, found list"),
    (lambda c: next(x for x in c["claims"] if x["name"] == "convergence").pop("values"),
     "convergence: values.one: recorded None, replay gives [[0, 1]]"),
]


@pytest.mark.parametrize("edit,message", STATE_FORGERIES)
def test_state_forgeries_by_whole_message(edit, message):
    """The header's block list and modular image, the real_weights flag and a claim's values, each forged
    datum named in full."""
    assert _tampered(edit) == "claim " + message


def test_state_reads_the_claims_as_a_list():
    """claims that are not a list are refused by name (kills _state 33, 39, 40)."""
    content, w = genuine("novara-romani", 5)
    r = Replay(content, w)
    content["claims"] = {"a": 1}
    with pytest.raises(CheckFailure) as info:
        rs._state(r)
    assert str(info.value) == "claims: expected a list, found dict"


@pytest.mark.parametrize("charpoly", [["1/16", "2"], ["1/16", "1", "0"], ["1/8", "1"], ["1/16"], ["-1/16", "1"]])
def test_a_single_point_piece_needs_its_exact_charpoly(charpoly):
    """The fast path of _check_charpolys for a piece of one index a: the recorded polynomial is exactly [-a, 1]
    (a wrong leading coefficient, a longer or shorter list, a wrong constant are refused by name; kills
    _check_charpolys 21, 22 of run 9c).  Piece 3 of block 1 (N = 5) is {(3,0)}, a = -1/16."""
    def edit(content):
        piece = block(content, 1)["pieces"][3]
        assert piece["label"] == "{(3,0)}" and piece["charpoly"] == ["1/16", "1"]
        piece["charpoly"] = charpoly
    assert _tampered(edit) == ("claim block_spectra: block 1: piece 3 ({(3,0)}): recorded characteristic "
                               "polynomial differs from the exact one")
