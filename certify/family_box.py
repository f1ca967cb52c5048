"""Two-parameter affine families on a box (issue 11 item 2): S_{t,u} = S + t Delta_t + u Delta_u for
(t, u) in [a, b] x [c, d], the answer a partition of the box into certified, failing and undecided sub-boxes.

Per valence N, exactly (the one-parameter theorem of :mod:`certify.family`, for both directions at once):
S is certified; S + Delta_t and S + Delta_u are real, reflection-symmetric, in S's field, with S's A_nu and
B_0 + C_0 (so Conditions 1-3 hold for every (t, u): they are affine); every block is classified with the
joint graph of the three (:func:`certify.family.classify` with a list): fixed, couplings only, or also its
K3's C_nu, which then moves to C_nu + s_t t + s_u u.  Every eigenvalue of S_{t,u} is then one of S except
the roots of the moving K3, so S_{t,u} is certified iff (c_nu, C_nu + s_t t + s_u u) is admissible for every
moving K3 (strictly inside; the a4 boundary is left undecided here).  For one nu that set of (t, u) is a strip
between two parallel lines (C in an open interval, C affine in (t, u)); the admissible set is an
intersection of strips, convex.  Hence, for a sub-box (decided exactly at its four corners):

- **certified** if every moving K3 is admissible at the four corners (convexity: the whole sub-box);
- **fails** if for one moving K3 the four corners are not admissible, C - C_nu has one strict sign at them
  (the same side of the interval: C_nu itself is admissible, and C is affine, so C stays beyond that end on
  the whole sub-box) and a4 has one strict sign at them (no root exactly 1/4): a root of modulus >= 1/4 that
  is not 1/4 on the whole sub-box, so bounded_curvature_spectrum fails there;
- **undecided** otherwise, at the depth cap of the quadtree (the box halved in both directions per level).

Where block 1 (and N - 1) moves too (a nu = +-1 part of Delta_t or Delta_u: the characteristic map moves),
the eigenvector of 1/2 is P(t, u) / P_37(t, u) (:func:`certify.model.charmap_t.box_half_eigenvector`), and a
sub-box is certified only if, besides its corners, Condition 5.a holds for every (t, u) of it: the 24
quadtrees close on nets polynomial in (tau, sigma) in [0, 1]^2 (:func:`certify.regularity_t.box_trees`).
Where they do not close, the sub-box is halved again; at the depth cap it is **unproven** ('n': the
spectral conditions hold there, Condition 5.a is not proven; no claim).

The certificate (schema ``certify-family/1``, kind ``affine-box``) records the quadtree in preorder ('1' split
in the order (t low, u low), (t high, u low), (t low, u high), (t high, u high); 'c', 'f', 'u', 'n' leaves) and the
moving K3 that fails on each 'f' leaf, and where block 1 moves, for each 'c' leaf in preorder its
Condition 5.a (``charmap``: scale and trees); :mod:`certify.check.replay_family` replays it.
"""

from dataclasses import dataclass, field as dc_field
from fractions import Fraction

from .condition4 import admissible, conditions_cC
from .family import CHARMAP_DEPTH, FamilyError, base_certificate, check_direction, classify, show_number
from .model.blocks import fourier_sums
from .model.family import AFFINE_BOX, PARAMETERS, ModeError, deltas_definition
from .model.scheme import SchemeError, scheme_from_data

__all__ = ["BoxResult", "analyse_box", "box_certificate", "DEFAULT_DEPTH", "MAX_DEPTH", "approx_draw_box"]

DEFAULT_DEPTH = 6        # levels of the quadtree (the box halved in both directions per level)
MAX_DEPTH = 10
VERDICTS = "cfun"        # certified, fails, undecided, unproven (Condition 5.a not proven; block 1 moves)


@dataclass
class BoxResult:
    """One valence of a box family: the quadtree (``tree``, ``fails``) and its leaves (t0, t1, u0, u1, verdict)."""

    N: int
    name: str
    box: dict
    depth: int
    why: str = ""
    deltas: dict = dc_field(default=None, repr=False)
    base: dict = dc_field(default=None, repr=False)
    moved: dict = None
    tree: str = ""
    fails: list = None
    leaves: list = dc_field(default=None, repr=False)
    source: dict = dc_field(default=None, repr=False)   # the [parameters] file S and the Deltas come from
    charmap: dict = dc_field(default=None, repr=False)  # block 1 moves: the exact P(t, u) (model.charmap_t)
    records: list = dc_field(default=None, repr=False)  # then per 'c' leaf in preorder: {"scale", "trees"}

    def area(self, verdict):
        """The fraction of the box's area with that verdict (exact)."""
        (a, b), (c, d) = self.box["t"], self.box["u"]
        total = (b - a) * (d - c)
        part = sum((t1 - t0) * (u1 - u0) for t0, t1, u0, u1, v in self.leaves if v == verdict)
        return part / total if total else Fraction(int(any(v == verdict for *_, v in self.leaves)))

    def line(self):
        head = f"N={self.N} {self.name}"
        if self.why:
            return f"{head}: not analysed ({self.why})"
        box = "x".join(f"[{show_number(lo)}, {show_number(hi)}]" for lo, hi in (self.box["t"], self.box["u"]))
        counts = {v: sum(1 for *_, w in self.leaves if w == v) for v in VERDICTS}
        moving = [m["nu"] for m in self.moved["k3"]]
        unproven = (f", Condition 5.a unproven on {float(self.area('n')):.1%} ({counts['n']})"
                    if self.charmap is not None else "")
        charmap = "; the characteristic map moves (block 1)" if self.charmap is not None else ""
        return (f"{head}: on the box (t, u) in {box}, certified on {float(self.area('c')):.1%} of its area "
                f"({counts['c']} sub-boxes), failing on {float(self.area('f')):.1%} ({counts['f']}), undecided on "
                f"{float(self.area('u')):.1%} ({counts['u']}, depth {self.depth}){unproven}; K3 moves in blocks "
                f"{moving}{charmap}")


def _scheme_at(scheme, deltas, point, what):
    try:
        return scheme_from_data(deltas_definition(scheme.data, deltas, point), what)
    except (ModeError, SchemeError) as exc:
        raise FamilyError(f"{scheme.name}: {exc}") from None


def analyse_box(scheme, deltas, box, N, max_depth=10, name="family", depth=DEFAULT_DEPTH, source=None):
    """The :class:`BoxResult` at valence N of S + t Delta_t + u Delta_u on ``box`` = {"t": (a, b), "u": (c, d)}
    (module docstring).  ``source``: the two-parameter [parameters] file S and the Deltas were translated
    from (:func:`certify.model.parametric.parametric_box`), recorded in the certificate."""
    box = {p: (Fraction(box[p][0]), Fraction(box[p][1])) for p in PARAMETERS}
    out = BoxResult(N, name, box, depth, deltas=deltas, source=source)
    if not 0 <= depth <= MAX_DEPTH:
        raise FamilyError(f"depth {depth}: use 0..{MAX_DEPTH}")
    base, out.why = base_certificate(scheme, N, max_depth)
    if out.why:
        return out
    w0 = scheme.weights(N)
    w1s = [_scheme_at(scheme, deltas, {q: int(q == p) for q in PARAMETERS}, f"{scheme.name} + Delta_{p}").weights(N)
           for p in PARAMETERS]
    for p, w1 in zip(PARAMETERS, w1s):
        check_direction(scheme, w0, w1, f"Delta_{p}")
    out.base = base
    moving = classify(w0, w1s, N, charmap=True)
    if 1 in moving:
        from .model.blocks import fourier_block
        from .model.charmap_t import box_half_eigenvector
        try:
            out.charmap = box_half_eigenvector(*(fourier_block(w, 1) for w in (w0, *w1s)))
        except ValueError as exc:
            raise FamilyError(f"block 1 moves, but {exc}") from None
    F, C = w0.field, fourier_sums(w0, "gamma")
    k3 = [(nu, m[0], m[1], m[2], F.cos_turns(Fraction(nu, N)), C[nu]) for nu, m in sorted(moving.items()) if m]
    out.moved = {"k3": [{"nu": nu, "entry": i, "piece": piece, "s": list(s)} for nu, i, piece, s, _, _ in k3],
                 "couplings": sorted(nu for nu, m in moving.items() if m is None)}
    for nu, _, _, _, c, C0 in k3:
        if not admissible(c, C0):
            out.why = f"C_{nu} of {scheme.name} itself is on the boundary of the admissible region"
            return out
    charmap = None if out.charmap is None else _CharmapTrees(out.charmap, N)
    out.tree, out.fails, out.leaves, out.records = _quadtree([(c, C0, s) for _, _, _, s, c, C0 in k3], box, depth,
                                                             charmap)
    from .check.replay_family import MAX_BOX_CHARMAP
    if out.records is not None and len(out.records) > MAX_BOX_CHARMAP:
        raise FamilyError(f"N = {N}: {len(out.records)} certified sub-boxes with Condition 5.a records exceed the "
                          f"checker's bound {MAX_BOX_CHARMAP}; use a smaller depth or box")
    return out


class _CharmapTrees:
    """sub-box -> (scale, trees or None) of :func:`certify.regularity_t.box_trees`, at most MAX_ATTEMPTS times
    (then a FamilyError: the time of a box is bounded, each attempt costing up to a valence's 5.a)."""

    MAX_ATTEMPTS = 4096

    def __init__(self, P, N):
        self.P, self.N, self.attempts = P, N, 0

    def __call__(self, sub):
        from .regularity_t import box_trees
        self.attempts += 1
        if self.attempts > self.MAX_ATTEMPTS:
            raise FamilyError(f"N = {self.N}: Condition 5.a tried on more than {self.MAX_ATTEMPTS} sub-boxes; "
                              "use a smaller depth or box")
        return box_trees(self.P, self.N, sub, CHARMAP_DEPTH)


def _corner_state(moving, t, u):
    """Per moving K3 (c, C0, (s_t, s_u)) at (t, u): (admissible, sign of C - C0, sign of a4), exactly."""
    out = []
    for c, C0, (st, su) in moving:
        move = st * t + su * u                   # rational
        C = C0 + move
        a4 = conditions_cC(c, C)["a4"]
        out.append((admissible(c, C), (move > 0) - (move < 0), a4.sign() if hasattr(a4, "sign") else (a4 > 0) - (a4 < 0)))
    return out


def _verdict(states):
    """'c', ('f', index of the failing K3) or None for a sub-box from the states of its four corners."""
    if all(adm for corner in states for adm, _, _ in corner):
        return "c"
    for n in range(len(states[0])):
        column = [corner[n] for corner in states]
        if not any(adm for adm, _, _ in column) and len({side for _, side, _ in column}) == 1 and column[0][1] != 0 \
                and len({a4 for _, _, a4 in column}) == 1 and column[0][2] != 0:
            return "f", n
    return None


def _quadtree(moving, box, depth, charmap=None):
    """(preorder string, the failing K3 index of each 'f' leaf, leaves (t0, t1, u0, u1, verdict), and with
    ``charmap`` (sub-box -> (scale, trees or None)) the Condition 5.a record of each 'c' leaf)."""
    memo = {}

    def state(t, u):
        if (t, u) not in memo:
            memo[(t, u)] = _corner_state(moving, t, u)
        return memo[(t, u)]
    tree, fails, leaves, records = [], [], [], []
    stack = [(box["t"][0], box["t"][1], box["u"][0], box["u"][1], 0)]
    while stack:
        t0, t1, u0, u1, d = stack.pop()
        v = "c" if not moving else _verdict([state(t, u) for t, u in ((t0, u0), (t1, u0), (t0, u1), (t1, u1))])
        if v == "c" and charmap is not None:
            scale, trees = charmap((t0, t1, u0, u1))
            v = "c" if trees is not None else None if d < depth else "n"
        if v is None and d < depth:
            tree.append("1")
            tm, um = (t0 + t1) / 2, (u0 + u1) / 2
            children = [(t0, tm, u0, um), (tm, t1, u0, um), (t0, tm, um, u1), (tm, t1, um, u1)]
            stack.extend((*ch, d + 1) for ch in reversed(children))
            continue
        if v is None:
            v = "u"
        elif v == "c" and charmap is not None:
            records.append({"scale": scale, "trees": trees})
        elif v not in ("c", "n"):
            fails.append(v[1])
            v = "f"
        tree.append(v)
        leaves.append((t0, t1, u0, u1, v))
    return "".join(tree), fails, leaves, (records if charmap is not None else None)


def box_certificate(r):
    """The content of the family certificate of an analysed :class:`BoxResult`."""
    from . import __version__
    from .family import SCHEMA
    return {
        "schema": SCHEMA, "tool": {"name": "certify", "version": __version__},
        "family": {"kind": AFFINE_BOX, "name": r.name, "delta": r.deltas,
                   "box": {p: [str(r.box[p][0]), str(r.box[p][1])] for p in PARAMETERS}, "depth": r.depth,
                   **({"source": r.source} if r.source is not None else {})},
        "N": r.N, "base": r.base,
        "moved": {"k3": [{**m, "s": [str(x) for x in m["s"]]} for m in r.moved["k3"]], "couplings": r.moved["couplings"]},
        "tree": r.tree, "fails": r.fails, **({"charmap": r.records} if r.records is not None else {}),
    }


def approx_draw_box(r, out, fmt="png"):
    """approx_: the partition of the box (certified green, failing red, undecided grey) at float positions;
    a figure, not a proof (the proof is the exact quadtree of the certificate)."""
    from .certificate import write_atomic_bytes
    from .plot import STYLE, figure_bytes, matplotlib_module
    mpl = matplotlib_module()
    from matplotlib.figure import Figure
    from matplotlib.patches import Rectangle
    colours = {"c": "tab:green", "f": "tab:red", "u": "0.75", "n": "tab:orange"}
    with mpl.rc_context(STYLE):
        fig = Figure(figsize=(6, 5), dpi=100, layout="constrained")
        ax = fig.subplots()
        for t0, t1, u0, u1, v in r.leaves:
            ax.add_patch(Rectangle((float(t0), float(u0)), float(t1 - t0), float(u1 - u0), facecolor=colours[v],
                                   edgecolor="white", linewidth=0.3))
        ax.set_xlim(float(r.box["t"][0]), float(r.box["t"][1]))
        ax.set_ylim(float(r.box["u"][0]), float(r.box["u"][1]))
        ax.axvline(0, color="0.3", lw=0.6)
        ax.axhline(0, color="0.3", lw=0.6)
        ax.set_xlabel("t")
        ax.set_ylabel("u")
        unproven = ", Condition 5.a unproven (orange)" if r.charmap is not None else ""
        ax.set_title(f"{r.name}, N = {r.N}\ncertified (green), failing (red), undecided (grey){unproven}", fontsize=9)
        data = figure_bytes(fig, fmt)
    write_atomic_bytes(out, data)
    return data
