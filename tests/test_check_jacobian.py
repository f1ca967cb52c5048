"""The checker's replay of the claim 'jacobian' (certify/check/replay_jacobian.py): genuine records replay, and
every tampered datum (trees, counts, constants, ray, cone, values, types) is rejected with one CheckFailure that
names the claim and the datum."""

import copy
import json
import subprocess
import sys
from fractions import Fraction
from types import SimpleNamespace

import pytest

from certify.charmap import subdominant_eigenvector
from certify.check.errors import CheckFailure
from certify.check.replay import Replay
from certify.check.replay_jacobian import (EDGES, MAX_TREE_DEPTH, cone_condition, difference_norms,
                                           enclosure_constants, halves, replay_jacobian, value_box)
from certify.jacobian import check_jacobian
from certify.model.blocks import fourier_block
from certify.model.scheme import load_scheme
from test_jacobian import asymmetric, mutant


def _encode(values):
    """The claim's values as the certificate writes them (Fractions as "p/q")."""
    return {k: (str(v) if isinstance(v, Fraction) else v) for k, v in values.items()}


def _record(scheme, N):
    w = (load_scheme(scheme) if isinstance(scheme, str) else scheme).weights(N)
    claim, data = check_jacobian(w, subdominant_eigenvector(fourier_block(w, 1)))
    content = json.loads(json.dumps({"jacobian": data}))
    return w, {"name": "jacobian", "result": claim.result, "values": _encode(claim.values)}, content


@pytest.fixture(scope="module")
def genuine():
    return _record("deng-ma", 8)                       # 18 leaves: two patches split


@pytest.fixture(scope="module")
def refused(tmp_path_factory):
    return _record(mutant(tmp_path_factory.mktemp("mutant")), 3)


def _replay(record, edit=None, claim_edit=None):
    w, claim, content = record
    content, claim = copy.deepcopy(content), copy.deepcopy(claim)
    if edit:
        edit(content["jacobian"])
    if claim_edit:
        claim_edit(claim)
    return replay_jacobian(Replay(content, w), claim)


def _rejected(record, edit=None, claim_edit=None, match=""):
    with pytest.raises(CheckFailure) as exc:
        _replay(record, edit, claim_edit)
    message = str(exc.value)
    assert message.startswith("claim jacobian") and "\n" not in message, message
    assert match in message, message
    return message


# ---------------------------------------------------------------- genuine records

def test_genuine_records_replay(genuine, refused):
    assert _replay(genuine) is True
    assert _replay(refused) is False                   # a verified 'n' leaf: Theorem 3
    assert "n" in "".join(p["tree"] for p in refused[2]["jacobian"]["patches"])


def test_shipped_and_mutant_valences_replay(tmp_path):
    for scheme, N, expected in (("li-ma-bao", 3, True), ("novara-romani", 50, True), (asymmetric(tmp_path), 5, True),
                                (mutant(tmp_path), 5, False), (mutant(tmp_path), 12, True)):
        record = _record(scheme, N)
        assert record[1]["result"] is expected and _replay(record) is expected


def test_constants_are_recomputed():
    assert difference_norms(10)[10] == Fraction(11, 1024) and difference_norms(3) == [1, 1, Fraction(3, 4),
                                                                                    Fraction(1, 2)]
    assert enclosure_constants(10)["K1"] == Fraction(1018, 1013)
    with pytest.raises(CheckFailure, match="sigma_L = 1 is not < 1"):
        enclosure_constants(1)


def test_primitives_by_hand():
    """halves = one 4-point step (windows 2..7 and 3..8); value_box of linear data is the hull (no second
    differences); the cone test of a symmetric pair."""
    lo = [0, 16, 32, 48, 64, 80]
    (a_lo, a_hi), (b_lo, b_hi) = halves(lo, lo)
    assert a_lo == a_hi == [16, 24, 32, 40, 48, 56] and b_lo == [24, 32, 40, 48, 56, 64]
    K0 = Fraction(46603, 209713)
    assert value_box(lo, lo, K0) == (32 * 209713, 48 * 209713)
    cube = [n ** 3 for n in range(6)]                              # Delta2 = 6 m: bound K0 * 24
    assert value_box(cube, cube, K0) == (8 * 209713 - 46603 * 24, 27 * 209713 + 46603 * 24)
    from certify.model.field import field
    F = field(10)
    z0, z1 = F.zeta(9), F.zeta(1)                                  # angles -36 and +36 degrees (N = 5)
    inside = [(1, 0), (4, -1), (4, 1), (2, 1)]            # 0, -14, +14, +27 degrees
    outside = [(-1, 0), (0, -1), (1, -1), (1, 1), (-3, 5)]         # -90, -45, +45 degrees, ...
    assert [cone_condition(z0, z1, e) for e in inside] == [False] * 4
    assert [cone_condition(z0, z1, e) for e in outside] == [True] * 5


# ---------------------------------------------------------------- tampered trees

def _set_tree(p, tree):
    def edit(data):
        data["patches"][p]["tree"] = tree
    return edit


def test_leaf_over_a_failing_net_is_rejected(genuine, refused):
    """A '0' where the net does not have det > 0 (the mutant's 'n' leaves; a split node closed early), an 'n'
    where det > 0, and an 'x' turned into '0' are all rejected."""
    tree = refused[2]["jacobian"]["patches"][0]["tree"]
    _rejected(refused, _set_tree(0, tree.replace("n", "0", 1)), match="does not have det(f_x, f_y) > 0")
    split = next(p for p, e in enumerate(genuine[2]["jacobian"]["patches"]) if e["tree"].startswith("1"))
    _rejected(genuine, _set_tree(split, "0"), match="does not have det(f_x, f_y) > 0")
    _rejected(genuine, _set_tree(0, "n"), match="does not have det(f_x, f_y) < 0")
    p = next(p for p, e in enumerate(refused[2]["jacobian"]["patches"]) if "x" in e["tree"])
    t = refused[2]["jacobian"]["patches"][p]["tree"]
    _rejected(refused, _set_tree(p, t.replace("x", "0", 1)), match="does not have det(f_x, f_y) > 0")


def _leaf_patch(record):
    return next(p for p, e in enumerate(record[2]["jacobian"]["patches"]) if e["tree"] == "0")


def test_malformed_trees_are_rejected(genuine):
    p = _leaf_patch(genuine)
    _rejected(genuine, _set_tree(p, "1000"), match="ends early")
    _rejected(genuine, _set_tree(p, "00"), match="continues after its root")
    _rejected(genuine, _set_tree(p, "1002"), match="the symbol '2'")
    _rejected(genuine, _set_tree(p, ["0"]), match="expected a string")
    _rejected(genuine, _set_tree(p, "1" * (MAX_TREE_DEPTH + 1)), match=f"deeper than {MAX_TREE_DEPTH}")
    _rejected(genuine, _set_tree(p, "1xxxx"), match="recorded (depth, leaves, negative, undecided)")


def test_counts_and_order_are_rejected(genuine):
    p = _leaf_patch(genuine)

    def leaves(data):
        data["patches"][p]["leaves"] += 1
    _rejected(genuine, leaves, match="recorded (depth, leaves, negative, undecided) = (0, 2, 0, 0)")

    def swap(data):
        data["patches"][0], data["patches"][1] = data["patches"][1], data["patches"][0]
    _rejected(genuine, swap, match="is missing or out of order")

    def drop(data):
        data["patches"].pop()
    _rejected(genuine, drop, match="patches: 11 entries, 12 required")

    def boolean_depth(data):
        data["patches"][0]["depth"] = False
    _rejected(genuine, boolean_depth, match="expected an integer, found bool")

    def shallow(data):
        data["max_depth_option"] = 0
    split = any(e["tree"].startswith("1") for e in genuine[2]["jacobian"]["patches"])
    assert split
    _rejected(genuine, shallow, match="exceeds max_depth_option 0")


# ---------------------------------------------------------------- constants, winding, values

def test_constants_tampered(genuine):
    def K1(data):
        data["constants"]["K1"] = "1/2"
    _rejected(genuine, K1, match="constants K1 = 1/2 is not the exact value 1018/1013")

    def L(data):
        data["constants"]["L"] = 13
    _rejected(genuine, L, match="constants L: 13 is outside 2..12")

    def L1(data):
        data["constants"]["L"] = 1
    _rejected(genuine, L1, match="outside 2..12")

    def bad_rational(data):
        data["constants"]["K0"] = "1/0"
    _rejected(genuine, bad_rational, match="zero denominator")


def test_winding_tampered(genuine):
    def ray(data):
        data["winding"]["ray"] = [1, 0]              # inside the cone; the image crosses it at (4, 4)
    _rejected(genuine, ray, match="is not proven to avoid the ray (1, 0)")

    def zero(data):
        data["winding"]["ray"] = [0, 0]
    _rejected(genuine, zero, match="ray is the zero vector")

    def huge(data):
        data["winding"]["ray"] = [-(1 << 40), 0]
    _rejected(genuine, huge, match="outside")

    def cone(data):
        data["winding"]["cone"] = False
    _rejected(genuine, cone, match="winding cone: recorded False, replay gives True")

    def number(data):
        data["winding"]["winding_number"] = None
    _rejected(genuine, number, match="winding_number: recorded None, replay gives 1")

    def two(data):
        data["winding"]["winding_number"] = 2
    _rejected(genuine, two, match="2 is outside 1..1")

    def edge(data):
        data["winding"]["edges"][0]["tree"] = "1xx"
    _rejected(genuine, edge, match=f"edge {EDGES[0][1]} of patch (3,0): recorded (depth, leaves, undecided)")

    def order(data):
        data["winding"]["edges"][0]["edge"] = "y = 4"
    _rejected(genuine, order, match="is missing or out of order")


def test_values_and_types_tampered(genuine):
    def leaves(claim):
        claim["values"]["leaves"] += 1
    _rejected(genuine, claim_edit=leaves, match="recorded values")

    def winding(claim):
        claim["values"]["winding_number"] = "not proven"
    _rejected(genuine, claim_edit=winding, match="recorded values")

    def P(data):
        data["P"] = 44.0
    _rejected(genuine, P, match="claim jacobian: P: expected an integer, found float")

    def missing(data):
        del data["winding"]
    _rejected(genuine, missing, match="missing 'winding'")

    def not_a_dict(data):
        data["patches"][3] = "0"
    _rejected(genuine, not_a_dict, match="expected an object, found str")


def test_no_eigenvector_not_proven(genuine):
    w, claim, content = genuine
    r = Replay(copy.deepcopy(content), w)
    r.cache["eigenvector"] = SimpleNamespace(values=None)
    assert replay_jacobian(r, {"name": "jacobian", "values": {}}) == "not proven"
    with pytest.raises(CheckFailure, match="values recorded although there is no eigenvector"):
        replay_jacobian(r, claim)


def test_checker_module_imports_no_producer():
    code = ("import sys, certify.check.replay_jacobian; "
            "print(' '.join(m for m in sys.modules if m.split('.')[0] in ('certify', 'numpy')))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split()
    assert "certify.check.replay_jacobian" in out
    assert [m for m in out if m != "certify" and not m.startswith(("certify.check", "certify.model"))] == []


# ---------------------------------------------------------------- primitives against references (mutation-proof)

class _I:
    """A reference integer interval (a different formulation from the checker's tuples)."""

    def __init__(self, lo, hi):
        assert lo <= hi
        self.lo, self.hi = lo, hi

    def __add__(self, o):
        return _I(self.lo + o.lo, self.hi + o.hi)

    def __sub__(self, o):
        return _I(self.lo - o.hi, self.hi - o.lo)

    def times(self, k):
        return _I(k * self.lo, k * self.hi) if k >= 0 else _I(k * self.hi, k * self.lo)

    def mag(self):
        return max(abs(self.lo), abs(self.hi))


def _reference_box(lo, hi, K0, K1):
    """Theorem 1 written out with _I (docs/derivative-enclosure.md section 4), exact Fractions."""
    F = [[_I(lo[m][n], hi[m][n]) for n in range(6)] for m in range(6)]
    G = [[F[m][n + 1] - F[m][n] for n in range(5)] for m in range(6)]
    D = [max((G[m][n + 1] - G[m][n]).mag() for n in range(4)) for m in range(6)]
    terms = []
    for m in range(1, 5):
        Y = [G[m - 1][n] - G[m][n].times(2) + G[m + 1][n] for n in range(5)]
        terms.append(Y[2].mag() + K1 * max((Y[n + 1] - Y[n]).mag() for n in range(4)))
    B = K1 * max(D[2], D[3]) + K0 * max(terms)
    return min(G[2][2].lo, G[3][2].lo) - B, max(G[2][2].hi, G[3][2].hi) + B


def _random_interval_net(rng, width):
    lo = [[rng.randint(-60, 60) for _ in range(6)] for _ in range(6)]
    return lo, [[x + rng.randint(0, width) for x in row] for row in lo]


def test_derivative_box_equals_the_reference():
    """The checker's Theorem 1 equals the reference formula exactly, on point nets and on wide interval nets
    (where every lower / upper end matters), for f_s and (transposed) f_t."""
    import random
    from certify.check.replay_jacobian import derivative_box
    rng = random.Random(17)
    K0, K1 = Fraction(46603, 209713), Fraction(1018, 1013)
    Q = K0.denominator * K1.denominator
    for trial in range(300):
        lo, hi = _random_interval_net(rng, 0 if trial % 3 == 0 else 25)
        for a, b in ((lo, hi), ([list(c) for c in zip(*lo)], [list(c) for c in zip(*hi)])):
            got = derivative_box(a, b, K0, K1)
            ref = _reference_box(a, b, K0, K1)
            assert (Fraction(got[0], Q), Fraction(got[1], Q)) == ref


def test_value_box_equals_the_reference():
    import random
    rng = random.Random(19)
    K0 = Fraction(46603, 209713)
    for trial in range(500):
        lo = [rng.randint(-60, 60) for _ in range(6)]
        hi = [x + (0 if trial % 3 == 0 else rng.randint(0, 25)) for x in lo]
        x = [_I(a, b) for a, b in zip(lo, hi)]
        S = max((x[m - 1] - x[m].times(2) + x[m + 1]).mag() for m in range(1, 5))
        ref = (min(lo[2], lo[3]) - K0 * S, max(hi[2], hi[3]) + K0 * S)
        got = value_box(lo, hi, K0)
        assert (Fraction(got[0], K0.denominator), Fraction(got[1], K0.denominator)) == ref


def test_interval_products_and_differences_by_brute_force():
    import random
    from certify.check import replay_jacobian as R
    rng = random.Random(23)
    for _ in range(500):
        a = sorted(rng.randint(-9, 9) for _ in range(2))
        b = sorted(rng.randint(-9, 9) for _ in range(2))
        corners = [x * y for x in a for y in b]
        assert R._imul(tuple(a), tuple(b)) == (min(corners), max(corners))
        assert R._abs_diff(a, b) == max(abs(y - x) for x in range(a[0], a[1] + 1) for y in range(b[0], b[1] + 1))
        p, q = rng.randint(-5, 5), rng.randint(-5, 5)
        assert R._upper_form(a, b, p, q) == max(p * x + q * y for x in a for y in b)


def test_det_sign_exact_cases():
    """det exactly 0 (a constant y net) is neither sign; a Jacobian that takes both signs on the cell is 0;
    the identity map is +1 and its mirror image -1."""
    from certify.check.replay_jacobian import det_sign
    K = (Fraction(46603, 209713), Fraction(1018, 1013))
    x = [[n << 10 for n in range(6)] for m in range(6)]
    y = [[m << 10 for n in range(6)] for m in range(6)]
    const = [[7] * 6 for _ in range(6)]
    assert det_sign(x, x, const, const, *K) == 0
    assert det_sign(x, x, y, y, *K) == 1 and det_sign(y, y, x, x, *K) == -1
    xs = [[(n + m) << 10 for n in range(6)] for m in range(6)]
    bowl = [[(5 * m - 12) ** 2 + 2 * (5 * n - 12) ** 2 for n in range(6)] for m in range(6)]   # det = 2 (t - s) * ...
    assert det_sign(xs, xs, bowl, bowl, *K) == 0


def test_ray_avoids_is_sound_and_decides_the_plain_cases():
    """Soundness against the exact geometry (does some r >= 0 put r e in the box?) on all small integer boxes
    and rays; and the boundary cases that must pass (a linear form exactly 1 or -1 on a corner)."""
    import itertools
    from certify.check.replay_jacobian import ray_avoids

    def meets(bx, by, e):
        lo, hi = Fraction(0), None
        for (a, b), c in ((bx, e[0]), (by, e[1])):
            if c == 0:
                if not a <= 0 <= b:
                    return False
                continue
            r0, r1 = sorted((Fraction(a, c), Fraction(b, c)))
            lo, hi = max(lo, r0), r1 if hi is None else min(hi, r1)
        return hi is None or lo <= hi
    rays = [(ex, ey) for ex in range(-2, 3) for ey in range(-2, 3) if (ex, ey) != (0, 0)]
    spans = [(a, b) for a in range(-2, 3) for b in range(a, 3)]
    for e, bx, by in itertools.product(rays, spans, spans):
        if ray_avoids(bx, by, e):
            assert not meets(bx, by, e), (e, bx, by)
    assert ray_avoids((0, 1), (1, 1), (1, 0))            # cross = 1 at every corner
    assert ray_avoids((0, 1), (-1, -1), (1, 0))          # cross = -1
    assert ray_avoids((-1, -1), (0, 1), (1, 0))          # e . z = -1
    assert not ray_avoids((-1, 1), (0, 0), (1, 0))


def test_cone_condition_precision_and_undecided():
    """(C) proven only at 256 bits (cross(e, z1) = -2^-200), and a degenerate cone (z1 = z0 on the line of e,
    both cross products exactly 0) that no precision decides: False."""
    from certify.model.field import field
    F = field(8)
    i = F.zeta(2)
    z0, z1 = F(1) - i, F(1) + (1 - Fraction(1, 2 ** 200)) * i
    assert cone_condition(z0, z1, (1, 1)) is True
    z = F.zeta(1)                                        # exp(i pi/4): cross((1, 1), z) = 0 exactly
    assert cone_condition(z, z, (1, 1)) is False
    one, minus_i = F(1), F(0) - i                        # e on a boundary ray of the closed cone: not outside
    assert cone_condition(one, i, (1, 0)) is False       # cross(z0, e) = 0 exactly, cross(e, z1) = 1
    assert cone_condition(minus_i, one, (1, 0)) is False   # cross(z0, e) = 1, cross(e, z1) = 0 exactly


def _box_walk_nets():
    """Boxes [net - c, net] around the identity map (x point and y interval, then x interval and y point) that are
    too wide to certify at any depth (the width does not shrink while the derivatives halve), although each of
    their upper ends alone, refined, would pass."""
    c = 1 << 18
    x = [[n << 20 for n in range(6)] for m in range(6)]
    y = [[m << 20 for n in range(6)] for m in range(6)]
    shifted = [[v - c for v in row] for row in x], [[v - c for v in row] for row in y]
    return [(x, x, shifted[1], y), (shifted[0], x, y, y)]


def test_patch_walk_keeps_the_intervals():
    """A '0' leaf below a split must hold for the whole child box, not for one end of it."""
    from certify.check import replay_jacobian as R
    K = (Fraction(46603, 209713), Fraction(1018, 1013))
    for nets in _box_walk_nets():
        assert R.det_sign(*nets, *K) == 0
        kids = list(zip(R.refine_children(nets[0], nets[1]), R.refine_children(nets[2], nets[3])))
        assert [R.det_sign(cx[1], cx[1], cy[1], cy[1], *K) for cx, cy in kids] == [1] * 4   # the upper ends pass
        with pytest.raises(R._Failure, match="does not have det"):
            R._walk_patch("10000", nets, *K)
        assert R._walk_patch("1xxxx", nets, *K) == (1, 4, 0, 4)


def test_edge_walk_keeps_the_intervals_and_depths():
    """Each half of an edge is checked with its whole box; depths are counted per half; truncated and deep
    edge trees are refused as such."""
    from certify.check import replay_jacobian as R
    K0 = Fraction(46603, 209713)
    far, on = [-(1 << 10)] * 6, [0] * 6
    up = [1 << 10] * 6
    y_box = (far, far, on, up)                # x < 0, y in [0, 2^10]: meets the ray (-1, 0) where y = 0
    x_box = (far, up, on, on)                 # y = 0, x in [-2^10, 2^10]: meets it where x < 0
    for data in (y_box, x_box):
        for tree in ("10x", "1x0"):
            with pytest.raises(R._Failure, match="not proven to avoid the ray"):
                R._walk_edge(tree, data, K0, (-1, 0))
    assert R._walk_edge("11xxx", y_box, K0, (-1, 0)) == (2, 3, 3)
    with pytest.raises(R._Failure, match="ends early"):
        R._walk_edge("1", y_box, K0, (-1, 0))
    with pytest.raises(R._Failure, match=f"deeper than {MAX_TREE_DEPTH}"):
        R._walk_edge("1" * (MAX_TREE_DEPTH + 1), y_box, K0, (-1, 0))


def test_edge_data_are_the_boundary():
    """The edge x = 4 of patch (3, b) is column 3 of its nets, the edge y = 4 of patch (a, 3) row 3."""
    from certify.check import replay_jacobian as R
    from certify.model.nets import PATCHES
    nets = [tuple([[1000 * t + 10 * m + n + p * 100000 for n in range(6)] for m in range(6)] for t in range(4))
            for p in range(len(PATCHES))]
    p = PATCHES.index((3, 1))
    assert R._edge_data(nets, (3, 1), "x = 4")[0] == [p * 100000 + 10 * m + 3 for m in range(6)]
    p = PATCHES.index((0, 3))
    assert R._edge_data(nets, (0, 3), "y = 4")[3] == [p * 100000 + 3000 + 30 + n for n in range(6)]


def test_record_ranges(genuine):
    def patch(data):
        data["patches"][0]["patch"] = [4, 0]
    _rejected(genuine, patch, match="patch: 4 is outside 0..3")

    def edge_patch(data):
        data["winding"]["edges"][0]["patch"] = [4, 0]
    _rejected(genuine, edge_patch, match="patch: 4 is outside 0..3")
    depth = max(e["depth"] for e in genuine[2]["jacobian"]["patches"])

    def exact_cap(data):
        data["max_depth_option"] = depth
    assert depth == 1 and _replay(genuine, exact_cap) is True

    def p_one(data):
        data["P"] = 1

    def p_one_claim(claim):
        claim["values"]["P"] = 1
    assert _replay(genuine, p_one, p_one_claim) is True


@pytest.mark.parametrize("ray", [(1, 0), (643, 766), (766, 643)])
def test_other_rays_replay(monkeypatch, ray):
    """Records made with another ray (inside the cone: (C) fails; at 50 and 40 degrees: (C) holds through
    omega z_0) replay with the cone the checker finds for the true z_0 = v_13 and omega z_0."""
    import certify.jacobian as J
    monkeypatch.setattr(J, "approx_ray_direction", lambda eig: ray)
    record = _record("novara-romani", 5)
    assert record[2]["jacobian"]["winding"]["ray"] == list(ray)
    assert record[2]["jacobian"]["winding"]["cone"] is (ray != (1, 0))
    assert _replay(record) == record[1]["result"]


def test_grid_raises_the_precision():
    """An entry whose exact form has huge coefficients but a tiny value (F_100 (zeta_5 + zeta_5^4) - F_99, about
    0.618^100): the 128-bit enclosure is 2^4 units wide, so the checker's grid raises the precision; the result
    is at most 2 units of 2^-64 wide in both coordinates and contains a 4096-bit enclosure."""
    from certify.check import replay_jacobian as R
    from certify.check.intervals import enclose
    from certify.model.field import field
    F = field(5)
    fib = [0, 1]
    while len(fib) < 101:
        fib.append(fib[-1] + fib[-2])
    x = fib[100] * (F.zeta(1) + F.zeta(4)) - fib[99]
    wide = enclose(x, 128)
    assert (wide.re[1] - wide.re[0]) * 2 ** 64 > 4
    g = R._grid(x)
    fine = enclose(x, 4096)
    assert 0 <= g[1] - g[0] <= 2 and 0 <= g[3] - g[2] <= 2
    assert Fraction(g[0], 1 << 64) <= fine.re[0] and fine.re[1] <= Fraction(g[1], 1 << 64)
    assert Fraction(g[2], 1 << 64) <= fine.im[0] and fine.im[1] <= Fraction(g[3], 1 << 64)
    assert R._grid(F.zero) == (0, 0, 0, 0)
