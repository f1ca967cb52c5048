"""Tests written to kill the mutants of certify/check/replay_regularity.py that survived a mutmut 3.8.1 run
(issue 8 item 8; run at commit 8387985, 1299 mutants, 183 survivors; docs/mutation-testing.md lists the
mutants shown equivalent).

Each docstring names the mutants it kills (mutmut's numbers, per function).  The replays are called directly
on a genuine certificate of the archive (deng-ma N = 6: 24 checks, one refined to depth 1, P = 44) with one
datum changed; a rejection is asserted by its whole one-line message.  Where the archive has no example (no
eigenvector, entries with huge coefficients, a recorded net that encloses the exact value only just), the
replays are fed a made-up exact eigenvector in r.cache (the checker's own solve is trusted to the model, but
the checker re-verifies it: M-hat_1 v = v/2, v_37 = 1) or the primitives are called on exact field elements.
"""

import copy
import hashlib
import struct
from fractions import Fraction
from math import ceil, floor
from types import SimpleNamespace

import pytest

from certify.check import replay_jacobian as rj
from certify.check import replay_regularity as rr
from certify.check.errors import CheckFailure
from certify.check.intervals import enclose_grid, enclose_ints, zeta_grid
from certify.check.replay import Replay
from certify.model.canonical import canonical_json
from certify.model.field import field
from certify.model.nets import CHECKS, net_layout
from certify.model.scheme import load_scheme

import forgery as fg

Q = rr.Q_BITS
C5 = "claim condition_5a"
_DOC = fg.load("deng-ma", 6)                  # parsed JSON only (data, never a result of the checker)
_WEIGHTS = load_scheme("deng-ma").weights(6)


def genuine():
    return copy.deepcopy(_DOC["certificate"])


def replay(content=None):
    content = genuine() if content is None else content
    return Replay(content, _WEIGHTS), content


def run(name, edit=None, eig=None):
    """The replay of claim ``name`` ('eigenvector' or 'condition_5a') on the edited genuine content
    (``eig(r)``, if given, replaces the exact eigenvector in r.cache)."""
    r, content = replay()
    if edit is not None:
        edit(content)
    if eig is not None:
        r.cache["eigenvector"] = eig(rr._eigenvector(r))
    fn = rr.replay_eigenvector if name == "eigenvector" else rr.replay_condition_5a
    return fn(r, fg.claim(content, name))


def rejection(name, edit=None, eig=None):
    with pytest.raises(CheckFailure) as info:
        run(name, edit, eig)
    return str(info.value)


def nets_sha256(fp):
    """SHA-256 of the recorded initial nets, int64 little-endian, lo then hi (written here, as a forger would)."""
    nets = fp["initial_nets"]
    flat = [x for side in ("lo", "hi") for net in nets[side] for row in net for x in row]
    return hashlib.sha256(struct.pack(f"<{len(flat)}q", *flat)).hexdigest()


def with_values(values):
    def make(eig):
        out = copy.copy(eig)
        out.values = values(eig.values)
        return out
    return make


# ------------------------------------------------------------------ unsound survivors first

def test_ball_contains_decides_point_parts_exactly():
    """A ball whose real (or imaginary) part is a point must hold that coordinate exactly: a wrong point
    part is refused even where the other part is right.  Kills _ball_contains 20 (the point parts skipped,
    the others tested twice: a wrong point ball of the eigenvector accepted), 21 (True for a failed point
    part) and 27 (``_enclosure(None, ...)``: the documented call without ``ints``)."""
    F = field(5)
    z = F.zeta(1)
    x = F(Fraction(3, 8)) + (z - F.zeta(4)) * F(Fraction(1, 5))     # Re x = 3/8 exactly, Im x = 2 sin(72 deg) / 5
    im = (Fraction(38, 100), Fraction(39, 100))                       # 0.3804... inside
    assert rr._ball_contains(x, ((Fraction(3, 8), Fraction(3, 8)), im))
    assert not rr._ball_contains(x, ((Fraction(3, 8) + Fraction(1, 1 << 60),) * 2, im))
    assert not rr._ball_contains(x, ((Fraction(1, 3), Fraction(1, 3)), im))
    assert not rr._ball_contains(x, ((Fraction(3, 8), Fraction(3, 8)), (Fraction(39, 100), Fraction(39, 100))))
    assert not rr._ball_contains(x, ((Fraction(38, 100), Fraction(39, 100)), im))          # 0.375 outside
    y = F(Fraction(3, 8)) + z + F.zeta(4)                            # real: Im y = 0 exactly
    assert rr._ball_contains(y, ((Fraction(99, 100), Fraction(1)), (Fraction(0), Fraction(0))))     # 0.9930...
    assert not rr._ball_contains(y, ((Fraction(99, 100), Fraction(1)), (Fraction(1, 1 << 70),) * 2))


def _fake_eigenvector():
    """42 exact entries of Q(zeta_12) with zeros (v_5, v_20) before nonzero entries, small entries and entries
    whose coefficients are 2^60 .. 2^62 (their 128-bit product boxes are 1 to 6 units of 2^-64 wide)."""
    F = field(12)
    z = [F.zeta(k) for k in range(4)]
    vals = []
    for i in range(1, 43):
        if i in (5, 20):
            vals.append(F.zero)
        elif i % 3 == 0:
            vals.append(F(Fraction(i, 7)) + z[1] * F(Fraction(1, i)))
        else:
            A = (1 << 61) + i * 0x9E3779B97F4A7C15 % (1 << 61)
            B = (1 << 60) + i * 0x7F4A7C159E3779B9 % (1 << 61)
            vals.append(z[1] * F(A) - z[2] * F(B) + z[3] * F(A - B) * F(1 - 2 * (i % 2)) + F(Fraction(1, 3)))
    return F, vals


def test_point_intervals_of_made_up_entries_are_the_documented_boxes():
    """For every key (k, idx), k = 0..N-1, of a made-up eigenvector in Q(zeta_12), N = 4 (omega = i): the
    centre and zero entries give exactly (0, 0); otherwise the 128-bit product box of the two enclosures
    where both parts are at most 2 units wide, else _grid_interval of the exact product omega^k v_idx;
    every result contains the exact point and is at most 2 units wide.  The data reach each boundary
    (product widths 2 and 3 in each part, one part narrow and the other wide, negative and positive ends).
    Kills _point_intervals 1 (129 bits), 7 (the zero test on v_{idx-1}: (0, 0) for a nonzero point), 11, 15
    ((0, 1) for a zero), 40-50 (the width test), 55-58, 60, 61 (the exact product: None, a quotient, zeta of
    None or of a float quotient, v_{idx+1}, v_{idx-2}) and 62-77 (the fallback's keys and coordinates)."""
    F, vals = _fake_eigenvector()
    N = 4
    eig = SimpleNamespace(values=vals)
    r = SimpleNamespace(F=F, N=N, cache={"eigenvector": eig})
    unit = Fraction(1, 1 << Q)
    seen = {"w2": 0, "w3": 0, "mixed": 0, "fallback": 0, "product": 0, "zero": 0}
    for k in range(N):
        for idx in range(43):
            got = rr._point_intervals(r, eig, (k, idx))
            assert set(got) == {"x", "y"}
            if idx == 0 or vals[idx - 1].is_zero():
                assert got == {"x": (0, 0), "y": (0, 0)}
                seen["zero"] += 1
                continue
            exact = F.zeta(F.M // N * k) * vals[idx - 1]
            re, im = rr._point_grid(rr._int_box(enclose_ints(vals[idx - 1], 128)), zeta_grid(3 * k % 12, 12, 128), 128)
            widths = (re[1] - re[0], im[1] - im[0])
            seen["w2"] += 2 in widths
            seen["w3"] += 3 in widths
            seen["mixed"] += (widths[0] <= 2) != (widths[1] <= 2)
            if max(widths) <= 2:
                assert got == {"x": re, "y": im}
                seen["product"] += 1
            else:
                assert got == {"x": rr._grid_interval(exact, "x"), "y": rr._grid_interval(exact, "y")}
                seen["fallback"] += 1
            for part, coord in (("re", "x"), ("im", "y")):
                lo, hi = got[coord]
                assert hi - lo <= 2 and rr._coordinate_in(exact, part, lo * unit, hi * unit)
    assert all(v >= 4 for v in seen.values()), seen


def test_a_recorded_net_that_misses_the_exact_entry_is_refused():
    """The recorded initial net (units 2^-P) must contain the exact entry, decided by the fast integer
    comparison or exactly.  Each case: the exact entry t of (2,3), the recorded [a, b] (P = 44) and the
    checker's box [lo, hi] (units 2^-64).  Kills _check_recorded_net 2 (shift Q + P), 9 (test inverted),
    10 ('or'), 11 (a >> shift), 14 (b >> shift), 29, 31 (lower end a, not a/2^P), 33 (a/2^(P+1)), 35, 37
    (upper end b), 39 (b/2^(P+1)) and 40 (message)."""
    F, P, U = field(5), 44, 1 << Q
    cases = [  # t, a, b: none encloses t
        (Fraction(1, 2), -1, 1),                       # 2, 9
        (Fraction(1, 2), 0, 1 << 42),                  # 10, 35, 37
        (Fraction(1, 4), 1 << 43, 1 << 44),            # 11
        (Fraction(-1, 2), -(1 << 45), -(1 << 44)),     # 14
        (Fraction(-1, 2), -(1 << 42), 1 << 44),        # 29, 31
        (Fraction(3, 10), 1 << 43, 1 << 44),           # 33
        (Fraction(-2, 5), -(1 << 44), -(1 << 43)),     # 39
    ]
    for t, a, b in cases:
        rec_lo, rec_hi = [[0] * 6 for _ in range(6)], [[0] * 6 for _ in range(6)]
        lo, hi = [[0] * 6 for _ in range(6)], [[0] * 6 for _ in range(6)]
        rec_lo[2][3], rec_hi[2][3] = a, b
        lo[2][3], hi[2][3] = floor(t * U), ceil(t * U)
        value = lambda m, n: F(t) if (m, n) == (2, 3) else F.zero
        with pytest.raises(CheckFailure) as info:
            rr._check_recorded_net(P, rec_lo, rec_hi, value, "re", lo, hi, "patch (0,2) x")
        assert str(info.value) == f"{C5}: patch (0,2) x: the recorded initial net does not enclose entry (2,3)", (t, a, b)
        # the same t inside a recorded interval that contains it passes
        rec_lo[2][3], rec_hi[2][3] = floor(t * (1 << P)) - 1, ceil(t * (1 << P)) + 1
        rr._check_recorded_net(P, rec_lo, rec_hi, value, "re", lo, hi, "patch (0,2) x")


def _forge_entry(q, m, n, ends):
    def edit(content):
        fp = content["regularity"]["fixed_point"]
        fp["initial_nets"]["lo"][q][m][n], fp["initial_nets"]["hi"][q][m][n] = ends
        fp["initial_nets_sha256"] = nets_sha256(fp)
    return edit


def test_forged_initial_net_entries_are_refused_by_name():
    """A forged recorded initial net of a 'y' check (re-hashed): an entry replaced by [-1, 1] 2^-44 (it holds 0,
    not the exact entry), and the centre entry (0, 0 at grid position (0,2)) replaced by the 2^-44 enclosure of
    Im v_42 (the recorded net holds v_42, not 0).  Kills _check_net 34 (every exact entry 0), 35 (the centre
    read as v_42), replay_condition_5a 79, 80 (part 'im' misspelt), 88 (label None) and _check_recorded_net 40."""
    r, content = replay()
    eig = rr._eigenvector(r)
    q = 1                                                      # patch (0,2) y; its centre is (m, n) = (0, 2)
    assert CHECKS[q] == ((0, 2), "y") and net_layout(0, 2)[0][2] == (0, 0)
    fp = content["regularity"]["fixed_point"]
    big = max(((m, n) for m in range(6) for n in range(6)), key=lambda p: abs(fp["initial_nets"]["lo"][q][p[0]][p[1]]))
    assert abs(fp["initial_nets"]["lo"][q][big[0]][big[1]]) > 1 << 30
    msg = rejection("condition_5a", _forge_entry(q, *big, (-1, 1)))
    assert msg == f"{C5}: patch (0,2) y: the recorded initial net does not enclose entry ({big[0]},{big[1]})"
    _, _, im_lo, im_hi = enclose_grid(eig.values[41], 44)
    assert im_lo > 0 or im_hi < 0
    msg = rejection("condition_5a", _forge_entry(q, 0, 2, (im_lo, im_hi)))
    assert msg == f"{C5}: patch (0,2) y: the recorded initial net does not enclose entry (0,2)"


# ------------------------------------------------------------------ the shared eigenvector and enclosures

def test_the_exact_eigenvector_is_solved_once_per_certificate():
    """Condition 5.a and the Jacobian route read the same eigenvector from r.cache['eigenvector'].
    Kills _eigenvector 1, 2 (another cache key: a second solve)."""
    r, _ = replay()
    e = rr._eigenvector(r)
    assert r.cache["eigenvector"] is e and rj._eigenvector(r) is e and rr._eigenvector(r) is e


def test_eigenvector_enclosures_are_formed_once_and_shared_with_the_nets():
    """The balls of the eigenvector are decided with the 128-bit integer enclosures of the exact entries kept
    in r.cache['eigenvector_enclosures'] (enclose_ints of v_i; 256 bits for some balls), and the 24 nets of Condition 5.a use those same
    ones (128 bits; formed only for the two entries whose balls are points).  Kills _eigen_ints 2, 6, 7 (cache key), replay_eigenvector 125, 128,
    _ball_contains 29, 32, _enclosure 3 (the kept enclosures not used) and _point_intervals 1 (129 bits)."""
    r, content = replay()
    assert rr.replay_eigenvector(r, fg.claim(content, "eigenvector")) is True
    eig = rr._eigenvector(r)
    kept = r.cache["eigenvector_enclosures"]
    assert sum(prec == 128 for _, prec in kept) >= 30             # v_10, v_37: point balls, decided exactly
    assert all(kept[(i, prec)] == enclose_ints(eig.values[i - 1], prec) and prec in rr._PRECS for i, prec in kept)
    before = dict(kept)
    assert rr.replay_condition_5a(r, fg.claim(content, "condition_5a")) is True
    after = r.cache["eigenvector_enclosures"]
    assert all(after[key] is before[key] for key in before)
    assert {key[1] for key in set(after) - set(before)} == {128}                     # v_10, v_37 (point balls)
    assert all(after[(i, prec)] == enclose_ints(eig.values[i - 1], prec) for i, prec in after)


# ------------------------------------------------------------------ replay_eigenvector

def test_the_checker_verifies_the_eigenvector_it_is_given():
    """The checker re-verifies the solve: 2 v (still M-hat_1 v = v/2) fails v_37 = 1; v + e_1 fails row 1 first.
    Kills replay_eigenvector 37 (no row checked), 38 (rows from 2), 54 (message), 57-59 (v_37 message)."""
    assert rejection("eigenvector", eig=with_values(lambda v: [x * 2 for x in v])) == "claim eigenvector: v_37 != 1"
    one = lambda v: [v[0] + 1] + list(v[1:])
    assert rejection("eigenvector", eig=with_values(one)) == "claim eigenvector: (M-hat_1 v)_1 != v_1/2"


def test_without_an_eigenvector_the_claims_are_false_and_not_proven():
    """No eigenvector (values None): claim eigenvector is False, condition_5a "not proven" and refused if it
    records values.  Kills replay_eigenvector 27, replay_condition_5a 15, 16, 17."""
    def none(content):
        fg.claim(content, "eigenvector")["values"] = {}
        fg.claim(content, "condition_5a")["values"] = {}
    gone = with_values(lambda v: None)
    assert run("eigenvector", none, gone) is False
    assert run("condition_5a", none, gone) == "not proven"
    msg = rejection("condition_5a", lambda c: fg.claim(c, "condition_5a")["values"].update(P=44), gone)
    assert msg == f"{C5}: values recorded although there is no eigenvector"


def _expected_eigenvector_values():
    return fg.claim(genuine(), "eigenvector")["values"]


@pytest.mark.parametrize("edit,message", [
    # replay_eigenvector 5, 14, 15
    (lambda c: fg.claim(c, "eigenvector").update(values=[]), "claim eigenvector: values: expected an object, found list"),
    # 62, 70, 71
    (lambda c: c.pop("regularity"), "claim eigenvector: regularity: expected an object, found NoneType"),
    # 65, 66
    (lambda c: c["regularity"].pop("eigenvector"), "claim eigenvector: regularity: missing 'eigenvector'"),
    # 76, 83, 84
    (lambda c: c["regularity"].update(eigenvector=[]),
     "claim eigenvector: regularity.eigenvector: expected an object, found list"),
    # 79, 80
    (lambda c: c["regularity"]["eigenvector"].pop("M"), "claim eigenvector: regularity.eigenvector: missing 'M'"),
    # 90, 95, 96, 97
    (lambda c: c["regularity"]["eigenvector"].update(M="6"),
     "claim eigenvector: regularity.eigenvector M: expected an integer, found str"),
    # 102, 107, 108
    (lambda c: c["regularity"]["eigenvector"].update(balls={}),
     "claim eigenvector: regularity.eigenvector balls: expected a list, found dict"),
])
def test_eigenvector_record_rejections(edit, message):
    """Each malformed datum of the eigenvector claim and record, refused with its whole message."""
    assert rejection("eigenvector", edit) == message


def test_eigenvector_values_compared_with_the_replayed_ones():
    """The recorded values must be the replayed ones; both shown, cut at 160 characters (the replayed ones are
    177).  Kills replay_eigenvector 9, 11 (no values: None, not {}), 21, 22 (recorded shown), 23, 25 (replayed)."""
    expected = canonical_json(_expected_eigenvector_values())
    assert len(expected) > 161
    msg = rejection("eigenvector", lambda c: fg.claim(c, "eigenvector").pop("values"))
    assert msg == f"claim eigenvector: recorded values {{}} are not the replayed ones {expected[:160]}"
    forged = dict(_expected_eigenvector_values(), eigenvalue="1/3")
    msg = rejection("eigenvector", lambda c: fg.claim(c, "eigenvector").update(values=forged))
    assert msg == (f"claim eigenvector: recorded values {canonical_json(forged)[:160]} are not the replayed ones "
                   f"{expected[:160]}")


# ------------------------------------------------------------------ replay_condition_5a and its reading

CHECK0 = f"{C5}: check patch (0,2) x"


def _check0(**changes):
    def edit(content):
        entry = content["regularity"]["checks"][0]
        for k, v in changes.items():
            if v is None:
                entry.pop(k)
            else:
                entry[k] = v
    return edit


def _fixed_point(edit_fp):
    def edit(content):
        edit_fp(content["regularity"]["fixed_point"])
    return edit


def _lo_23(fp):
    fp["initial_nets"]["lo"].pop()
    fp["initial_nets_sha256"] = nets_sha256({"initial_nets": {"lo": fp["initial_nets"]["lo"] + [[[0] * 6] * 6],
                                                              "hi": fp["initial_nets"]["hi"]}})


@pytest.mark.parametrize("edit,message", [
    # replay_condition_5a 5
    (lambda c: fg.claim(c, "condition_5a").update(values=[]), f"{C5}: values: expected an object, found list"),
    # 9, 11, 137
    (lambda c: fg.claim(c, "condition_5a").pop("values"),
     f'{C5}: recorded values {{}} are not the replayed ones {{"P":44,"leaves":27,"max_depth":1}}'),
    # 20, 23
    (lambda c: c.pop("regularity"), f"{C5}: regularity: expected an object, found NoneType"),
    # 24
    (lambda c: c["regularity"].pop("checks"), f"{C5}: regularity: missing 'checks'"),
    # 34
    (lambda c: c["regularity"].update(checks={}), f"{C5}: checks: expected a list, found dict"),
    # 111, 112
    (lambda c: c["regularity"]["checks"][8].update(depth=2),
     f"{C5}: patch (2,0) x: recorded (passed, depth, leaves) = (True, 2, 4), replay gives (True, 1, 4)"),
    # _read_check 5, 8
    (lambda c: c["regularity"]["checks"].__setitem__(0, []), f"{CHECK0}: expected an object, found list"),
    # _read_check 9
    (_check0(tree=None), f"{CHECK0}: missing 'tree'"),
    # _read_check 25
    (_check0(patch=[-1, 2]), f"{CHECK0} patch: -1 is outside 0..3"),
    # _read_check 26, 30, 32
    (_check0(patch=[4, 2]), f"{CHECK0} patch: 4 is outside 0..3"),
    # _read_check 34
    (_check0(patch="02"), f"{CHECK0} patch: expected a list, found str"),
    # _read_check 35, 38
    (_check0(patch=[0, 2, 0]), f"{CHECK0} patch: 3 entries, 2 required"),
    # _read_check 57
    (_check0(coordinate="y"), f"{CHECK0} is missing or out of order"),
    # _read_check 77
    (_check0(leaves=0), f"{CHECK0} leaves: 0 is outside 1..1048576"),
    # _read_check 78, 82
    (_check0(leaves=(1 << 20) + 1), f"{CHECK0} leaves: 1048577 is outside 1..1048576"),
    # _read_fixed_point 3, 6
    (lambda c: c["regularity"].update(fixed_point=[]), f"{C5}: fixed_point: expected an object, found list"),
    # _read_fixed_point 7
    (_fixed_point(lambda fp: fp.pop("P")), f"{C5}: fixed_point: missing 'P'"),
    # _read_fixed_point 30, 33
    (_fixed_point(lambda fp: fp.update(initial_nets=[])), f"{C5}: initial_nets: expected an object, found list"),
    # _read_fixed_point 34
    (_fixed_point(lambda fp: fp["initial_nets"].pop("hi")), f"{C5}: initial_nets: missing 'hi'"),
    # _read_fixed_point 48, 49, 52
    (_fixed_point(_lo_23), f"{C5}: initial_nets lo: 23 entries, 24 required"),
    # _read_fixed_point 74
    (_fixed_point(lambda fp: fp.update(initial_nets_sha256=5)), f"{C5}: initial_nets_sha256: expected a string, found int"),
    # _read_fixed_point 78, 81
    (_fixed_point(lambda fp: fp.update(initial_nets_sha256=fp["initial_nets_sha256"] + "0")),
     f"{C5}: initial_nets_sha256: a string of 65 characters exceeds the limit 64"),
])
def test_condition_5a_record_rejections(edit, message):
    """Each malformed datum of the condition_5a claim and of regularity.checks / fixed_point, refused with its
    whole message (the mutant numbers are in the comments of the cases)."""
    assert rejection("condition_5a", edit) == message


def test_condition_5a_values_shown_cut_at_160_characters():
    """Kills replay_condition_5a 135, 136 (the recorded values shown: None, cut at 161)."""
    forged = {"P": 44, "leaves": 27, "max_depth": 1, "note": "n" * 300}
    msg = rejection("condition_5a", lambda c: fg.claim(c, "condition_5a").update(values=forged))
    assert msg == (f"{C5}: recorded values {canonical_json(forged)[:160]} are not the replayed ones "
                   '{"P":44,"leaves":27,"max_depth":1}')


def test_quadtrees_of_exactly_the_total_limit_are_read():
    """24 quadtrees of MAX_TREES_CHARS = 2^22 characters together are within the limit: they are followed (the
    first, 2^20 leaves '0', continues after its root).  Kills replay_condition_5a 49 (>= the limit)."""
    def edit(content):
        checks = content["regularity"]["checks"]
        rest = sum(len(c["tree"]) for c in checks[4:])
        for q, size in enumerate([1 << 20] * 3 + [(1 << 20) - rest]):
            checks[q]["tree"] = "0" * size
    msg = rejection("condition_5a", edit)
    assert msg == f"{C5}: patch (0,2) x: the quadtree string continues after its root is complete"


# ------------------------------------------------------------------ primitives: exact outputs and messages

def test_walk_messages():
    """Kills _walk 10, 56 (messages)."""
    net = [[m] * 6 for m in range(6)]
    for tree, message in (("1xxx", "the quadtree string ends early"),
                          ("xx", "the quadtree string continues after its root is complete")):
        with pytest.raises(rr._Failure) as info:
            rr._walk(tree, net, net)
        assert str(info.value) == message


def test_int_net_messages():
    """Kills _int_net 16 (a row's name) and 37 (the bounds shown)."""
    bound = (1 << rr.MAX_NET_BITS) - 1
    net = [[0] * 6 for _ in range(6)]
    bad = [row[:] for row in net]
    bad[3] = bad[3][:5]
    with pytest.raises(CheckFailure) as info:
        rr._int_net(bad, "net")
    assert str(info.value) == "net: 5 entries, 6 required"
    for x in (-bound - 1, bound + 1):
        bad = [row[:] for row in net]
        bad[4][2] = x
        with pytest.raises(CheckFailure) as info:
            rr._int_net(bad, "net")
        assert str(info.value) == f"net entry (4,2): {x} is outside {-bound}..{bound}"


def test_net_passes_with_a_minimal_difference():
    """z[m][n] = m (units 2^-64): c = 0, every difference 1, all ratios 1: Condition 5.a holds with
    delta = 1.  Kills net_passes 83 (delta_lo > 1: a sound weakening)."""
    net = [[m] * 6 for m in range(6)]
    assert net_passes_exact(net) and rr.net_passes(net, net)


def net_passes_exact(z):
    c = [max(abs(2 * z[m][n] - z[m][n - 1] - z[m][n + 1]) for n in range(1, 5)) for m in range(6)]
    d = [min(z[m + 1][n] - z[m][n] for n in (2, 3)) for m in range(5)]
    return all(c[m + 1] + c[m] < 4 * d[m] for m in range(5))


def test_within_includes_its_ends():
    """lo <= ends[0] / scale and ends[1] / scale <= hi, equality included.  Kills _within 3, 8 (strict: a
    sound weakening)."""
    assert rr._within(Fraction(1, 4), Fraction(3, 4), (1, 3), 4)
    assert rr._within(1, 2, (4, 8), 4)
    assert not rr._within(Fraction(1, 4), Fraction(3, 4), (0, 3), 4)
    assert not rr._within(Fraction(1, 4), Fraction(3, 4), (1, 4), 4)


def _cap_number(a, target_low=None, target_high=None):
    """x = a i + c (zeta_8 - zeta_8^3) in Q(zeta_8) (Im x = a exactly; zeta_8 - zeta_8^3 = sqrt 2 is real) with
    the integer c for which the 8192-bit enclosure of Im x ends exactly at ``target_low`` (lower end) or
    ``target_high`` (upper end), in units of its scale: c of about 2^8190, so no lower precision decides."""
    F = field(8)
    u = F.zeta(1) - F.zeta(3)
    x = lambda c: F(a) * F.zeta(2) + F(c) * u
    end = 0 if target_low is not None else 1
    target = target_low if target_low is not None else target_high
    e0, e1 = (rr._enclosure(x(c), rr._PRECS[-1])["im"][end] for c in (0, 1))
    step = e1 - e0
    c, rem = divmod(target - e0, step)
    assert rem == 0
    return x(c)


def test_coordinate_in_point_imaginary_parts_at_the_precision_cap():
    """Im x = q for a point interval: exact square test, then the sign of Im x from an enclosure whose end is
    strictly on the side of q, up to the 8192-bit cap; else False (fail closed).  Kills _coordinate_in 17
    (lo == 1 tested as x != conj x), 38 (low >= 0: accepts an enclosure ending at 0), 39 (low > 1), 42, 43
    (high <= 0, high < 1)."""
    F = field(8)
    assert rr._coordinate_in(F.zeta(2), "im", Fraction(1), Fraction(1))                  # i: Im = 1
    assert rr._coordinate_in(_cap_number(3, target_low=1), "im", Fraction(3), Fraction(3))
    assert not rr._coordinate_in(_cap_number(4, target_low=0), "im", Fraction(4), Fraction(4))
    assert rr._coordinate_in(_cap_number(-3, target_high=-1), "im", Fraction(-3), Fraction(-3))
    assert not rr._coordinate_in(_cap_number(-4, target_high=0), "im", Fraction(-4), Fraction(-4))


def test_grid_interval_sharpens_a_box_three_units_wide():
    """2^62 sqrt 2: its 128-bit box is 3 units of 2^-64 wide, so the 256-bit one is used (at most 2 units).
    Kills _grid_interval 30 (<= 3: a sound weakening, wider)."""
    F = field(8)
    x = (F.zeta(1) + F.zeta(-1)) * F(1 << 62)
    box = rr._enclosure(x, 128)
    lo, hi = box["re"]
    assert -((-hi << Q) // box["scale"]) - (lo << Q) // box["scale"] == 3
    a, b = rr._grid_interval(x, "x")
    assert b - a <= 2 and a * a <= 2 * (1 << (2 * (Q + 62))) <= b * b


def test_grid_interval_message_at_the_cap():
    """Kills _grid_interval 32 (message)."""
    F = field(8)
    with pytest.raises(CheckFailure) as info:
        rr._grid_interval((F.zeta(1) + F.zeta(-1)) * F(1 << 9000), "x")
    assert str(info.value) == f"{C5}: a net entry could not be enclosed at the precision cap"


def test_a_recorded_net_ending_on_the_checkers_box_passes():
    """The fast comparison includes equality: a recorded end a 2^20 = lo (or b 2^20 = hi) with the exact entry
    on that end passes without the exact test (which cannot decide a value exactly on an end when its
    enclosures are not exact: Re(zeta_5 - zeta_5^4) = 0 is enclosed by sums of inexact cosines).  Kills
    _check_recorded_net 12, 13 (strict comparisons: a sound weakening that refuses these nets)."""
    F, P = field(5), 44
    t0 = F.zeta(1) - F.zeta(4)                                   # Re = 0
    for x, (lo, hi) in ((t0, (0, 1)), (t0 + F(Fraction(1, 1 << P)), ((1 << 20) - 1, 1 << 20))):
        rec_lo, rec_hi = [[0] * 6 for _ in range(6)], [[0] * 6 for _ in range(6)]
        box_lo, box_hi = [[0] * 6 for _ in range(6)], [[0] * 6 for _ in range(6)]
        rec_hi[2][3] = 1                                         # recorded [0, 2^-44]
        box_lo[2][3], box_hi[2][3] = lo, hi                      # contains 2^64 Re x (0, then 2^20)
        value = lambda m, n: x if (m, n) == (2, 3) else F.zero
        assert not rr._coordinate_in(x, "re", Fraction(0), Fraction(1, 1 << P))
        rr._check_recorded_net(P, rec_lo, rec_hi, value, "re", box_lo, box_hi, "patch (0,2) x")
