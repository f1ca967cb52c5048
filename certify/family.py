"""Scheme families: one symmetric Fourier mode of the face weights (issue 11; docs/families.md).

The family of a scheme S, a mode k and a parameter t is S_t (:func:`certify.model.family.mode_definition`):
every gamma_j of S's general rule plus t cos(2 pi k (j - 1) / N) (the symmetry axis of gamma is j = 1), or
every beta_j plus t (cos(2 pi k (j - 1) / N) + cos(2 pi k (j - 2) / N)) (axis j = 3/2).  For one valence N,
with 2 <= k < N/2, :func:`analyse` proves, by exact computation in Q(zeta_M):

1. S is certified at N (the main job's proof, :func:`certify.api.certify_valence`);
2. (gamma) every Fourier block of S_1 other than k, N - k equals S's entry by entry; blocks k and N - k
   differ from S's in one diagonal entry (i, i), by s, where the entry of S is C_k; the entries of a block
   are linear in the weights and the weights of S_t are affine in t, so the same holds for every t, with
   the difference t s (eq. (3.1)-(3.2));
3. (gamma) that entry lies in a piece (strongly connected component) of four indices whose characteristic
   polynomial, at t = 0 and at t = 1, is the quartic of (4.5) at c = cos(2 pi k/N) and C = C_k,
   C_k + s; both sides are affine in t, so for every t the piece's eigenvalues are the quartic's
   roots at C = C_k + t s; the other pieces, hence their eigenvalues, do not depend on t (a diagonal
   entry does not change the pieces); (C_k, c) is admissible, so S's K3 has no root 1/4.

So every eigenvalue of every block of S_t is one of S, except the four roots of the quartic at
(c_k, C_k + t s) in blocks k and N - k; S's certificate proves that every eigenvalue other than 1, 1/2 and
1/4 has modulus < 1/4 (bounded_curvature_spectrum), and the eigenvalues 1/4 of blocks k, N - k lie
outside K3, so they stay; the blocks 0, 1, N - 1 that carry 1, 1/2, the eigenvector and with it the
characteristic map, Condition 5.a and the Jacobian route are S's.  Hence (Section 5.1, and the decision
rules of :mod:`certify.check.decisions`): **S_t is certified iff every root of the quartic at
(c_k, C_k + t s) has modulus < 1/4, or it is the a4 end (a simple root 1/4, counted with eta)**, i.e. iff
lower < C_k + t s < upper (<= upper at an a4 end) for the admissible open C-interval at c_k of the
Condition 4 threshold theorem (:func:`certify.condition4.c_interval`; certificate
``certificates/condition4/threshold.json``).  Outside it a root of modulus >= 1/4 other than 1/4 exists
and bounded_curvature_spectrum fails (C1 is not affected while the roots stay below 1/2; not examined
here).  Conditions 1-3 and the symmetry are unchanged: the mode has no nu = 0 part and is symmetric;
Condition 4 (which "certified" does not need) moves at nu = k, N - k.

(beta) :func:`classify` finds only entries between pieces moving, so no eigenvalue depends on t and S_t is
certified for every t.  (affine) :func:`analyse_affine`: S_t = S + t Delta for a declared Delta of beta
and gamma; every block is classified (:func:`classify`: unchanged, couplings only, or also its K3's C_nu by
s_nu != 0), blocks 1, N - 1 must not move (1/2, its eigenvector, the characteristic map), block 0 may if
every row of S_1's block 0 still sums to 1 (then so does every S_t's: the constant vector stays the
eigenvector of 1, whose piece, like the pieces of 1/4, lies outside K3; K3 of block 0 is the quartic at
c = 1), and A_nu, B_0 + C_0 (Conditions 1-3) must not change; S_t is certified exactly on the intersection
of the gamma theorem's intervals of the moving K3 (at c = cos(2 pi nu/N), nu = 0 included).  The family
certificate (:func:`family_certificate`, schema ``certify-family/1``) is replayed by
:mod:`certify.check.replay_family`; two parameters on a box: :mod:`certify.family_box`.  A Delta with a
nu = +-1 part moves block 1 and the characteristic map: then Condition 5.a is proven for every t of each
t-piece on nets polynomial in t (:func:`_charmap_segments`, :mod:`certify.regularity_t`, with the exact
eigenvector of :mod:`certify.model.charmap_t`; on a box of two parameters, for every (t, u) of each certified
sub-box, :mod:`certify.family_box`); not yet the Jacobian route over t, nor more than two parameters (alpha
cannot move: Conditions 1-3 fix every A_nu).
"""

from dataclasses import dataclass, field as dc_field
from fractions import Fraction

import flint

from .condition4 import admissible, c_interval
from .conditions import reality_claim, symmetry_claim
from .model.blocks import dependency_pieces, fourier_block, fourier_sums
from .model.family import AFFINE, ModeError, delta_definition, kind_of, mode_definition
from .model.scheme import SchemeError, scheme_from_data
from .spectrum import charpoly

__all__ = ["FamilyError", "FamilyResult", "mode_scheme", "analyse", "format_results", "quartic", "segments",
           "family_certificate", "show_number", "approx_draw_family", "common_interval", "SCHEMA", "DEFAULT_RESOLUTION"]


class FamilyError(ValueError):
    """A family that this module cannot analyse (one line, for the command line)."""


def mode_scheme(scheme, k, t, family="gamma"):
    """S_t (:func:`certify.model.family.mode_definition`) as a scheme."""
    try:
        return scheme_from_data(mode_definition(scheme.data, k, t, family),
                                f"{scheme.name} with the {family} mode k = {k}")
    except (ModeError, SchemeError) as exc:
        raise FamilyError(f"{scheme.name}: {exc}") from None


def quartic(F, c, C):
    """The quartic of (4.5), det(lambda I - K3) = lambda^4 - C lambda^3 + g lambda^2 + h lambda + 2^-16 with
    g = -(3/2^10)(3c - 11), h = (128 C - 80 + 18 c - 2 c^2)/2^15: coefficients in F, lowest first."""
    g = -Fraction(3, 2 ** 10) * (3 * c - 11)
    h = (128 * C - 80 + 18 * c - 2 * c * c) * Fraction(1, 2 ** 15)
    return [F(Fraction(1, 2 ** 16)), F.zero + h, F.zero + g, F.zero - C, F.one]


@dataclass
class FamilyResult:
    """One valence: ``certified`` is (lo, hi, lo_closed, hi_closed), the t of the box on which S_t is
    certified, or None if there are none; ``why`` says why not, when the theorem does not apply."""

    N: int
    k: int
    box: tuple
    family: str = "gamma"            # the weights moved: "gamma" (K3 moves) or "beta" (only couplings move)
    why: str = ""
    C: object = None                 # C_k of S (exact)
    s: Fraction = None               # the change of C_k per unit of t
    ends: dict = dc_field(default_factory=dict)    # side -> (condition, t value exact or Arb ball)
    certified: tuple = None          # (lo, hi, lo_closed, hi_closed) within the box, or None
    base: dict = dc_field(default=None, repr=False)     # the base scheme's valence certificate content
    moved: dict = dc_field(default=None, repr=False)    # {"blocks", "entry", "piece", "s"}
    c: object = dc_field(default=None, repr=False)      # cos(2 pi k / N), exact
    name: str = ""                   # affine: the family's name (its folder)
    delta: dict = dc_field(default=None, repr=False)    # affine: Delta, {family: {index: expression}}
    k3: list = dc_field(default=None, repr=False)       # affine: the moving K3 (Moving), by nu
    binding: dict = None             # affine: side -> the nu whose end bounds the certified t
    charmap: tuple = dc_field(default=None, repr=False)  # affine, block 1 moving: the exact P(t) (model.charmap_t)
    pieces: dict = dc_field(default_factory=dict, repr=False)   # step -> segments with Condition 5.a's pieces
    source: dict = dc_field(default=None, repr=False)   # affine: the [parameters] file S and Delta come from

    def line(self):
        head = f"N={self.N} {self.name}" if self.family == "affine" else \
            f"N={self.N} k={self.k}" + (f" ({self.family})" if self.family != "gamma" else "")
        if self.why:
            return f"{head}: not analysed ({self.why})"
        box = f"box [{self.box[0]}, {self.box[1]}]"
        if self.family == "affine":
            return self._affine_line(head, box)
        if self.family == "beta":
            return (f"{head}: certified for every t of the {box} (only entries between pieces of blocks {self.k} "
                    f"and {self.N - self.k} move: no eigenvalue depends on t)")
        ends = "; ".join(f"{side} end {show_number(v)}: {cond}, {_MEANING[cond]}"
                         for side, (cond, v) in self.ends.items())
        return self._interval_line(head, box, ends)

    def _interval_line(self, head, box, detail):
        """The line of a family whose certified t is one interval (or none), with ``detail`` in parentheses."""
        if self.certified is None:
            return f"{head}: certified for no t of the {box} ({detail})"
        lo, hi, lo_closed, hi_closed = self.certified
        return (f"{head}: certified for t in {'[' if lo_closed else '('}{_short(lo)}, {_short(hi)}"
                f"{']' if hi_closed else ')'} of the {box}, not certified for the other t of the box ({detail})")

    def _affine_line(self, head, box):
        couplings = self.moved["couplings"]
        moved = (f"K3 moves in blocks {[m.nu for m in self.k3]}" if self.k3 else "no K3 moves") + \
            (f", only couplings between pieces in blocks {couplings}" if couplings else "")
        if self.charmap is not None:
            segs = segments(self)
            unproven = ", ".join(f"[{g['from']}, {g['to']}]" for g in segs if g["verdict"] == "unproven")
            moved += (f"; block 1 moves, and with it the characteristic map: Condition 5.a proven for every t on "
                      f"{sum(g['verdict'] == 'certified' for g in segs)} pieces" +
                      (f", not proven on {unproven}" if unproven else ""))
        if not self.k3 and self.charmap is None:
            return f"{head}: certified for every t of the {box} ({moved}: no eigenvalue depends on t)"
        if not self.k3:
            return self._interval_line(head, box, moved)
        ends = "; ".join(f"{side} end {show_number(v)} (block {self.binding[side]}): {cond}, {_MEANING[cond]}"
                         for side, (cond, v) in self.ends.items())
        return self._interval_line(head, box, f"{moved}; {ends}")


_MEANING = {"a4": "a root lambda = 1/4 (still certified at the end)",
            "a0": "a root lambda = -1/4 (not certified at the end)",
            "D3": "a complex pair on |lambda| = 1/4 (not certified at the end)"}


def _short(v):
    """12 significant digits of an irrational end, exactly a rational one."""
    if isinstance(v, Fraction) or (hasattr(v, "is_rational") and v.is_rational()):
        return show_number(v)
    return _ball(v).mid().str(12, radius=False)


def show_number(v):
    """A Fraction or rational field element exactly; an irrational exact end as its value to 12 digits
    with the field it is exact in; an Arb ball with its radius."""
    if isinstance(v, Fraction):
        return str(v)
    if hasattr(v, "is_rational") and v.is_rational():
        return str(v.to_fraction())
    if hasattr(v, "to_acb"):
        return f"{v.to_acb(128).real.mid().str(12, radius=False)} (exact, in Q(zeta_{v.field.M}))"
    return f"{v.mid().str(12, radius=False)} (+- {v.rad().str(2, radius=False)})"


class _Support:
    """The dependency graph of blocks together (an entry is an edge if it is nonzero in any): the graph of
    block(t) for every t but finitely many, and a supergraph of every block(t)'s."""

    def __init__(self, b0, *others):
        self.support = [sorted(set(b0.support[i]).union(*(b.support[i] for b in others))) for i in range(b0.size())]

    def size(self):
        return len(self.support)


def _check_piece(F, nu, N, i, b0, b1, C0):
    """Step 3: the piece of index i has four indices and its characteristic polynomial is the quartic at
    (c_nu, C0) in b0 and at (c_nu, C0 + s) in b1; returns (s, c_nu, the piece)."""
    piece = next(p for p in dependency_pieces(b0) if i in p)
    if len(piece) != 4 or piece != next(p for p in dependency_pieces(b1) if i in p):
        raise FamilyError(f"block {nu}: the moving entry ({i}, {i}) lies in a piece of {len(piece)} indices, not K3")
    s = b1.entry(i, i) - b0.entry(i, i)
    if b0.entry(i, i) != C0 or not s.is_rational() or s.is_zero():
        raise FamilyError(f"block {nu}: the moving entry is not C_{nu} or moves by {s}")
    c = F.cos_turns(Fraction(nu, N))
    for b, C in ((b0, C0), (b1, C0 + s)):
        sub = [[b.entry(r, q) for q in piece] for r in piece]
        if charpoly(sub, F) != quartic(F, c, C):
            raise FamilyError(f"block {nu}: the piece {piece} is not the quartic of (4.5) in C_{nu}")
    return s.to_fraction(), c, piece


def _t_end(end, C0, s):
    """(condition, t) of an end of the admissible C-interval: t = (C_end - C0) / s, exact, or an Arb ball
    when the end is a root of D3."""
    cond, value = end
    if cond == "D3":
        return cond, (value - C0.to_acb(128).real) / flint.arb(flint.fmpq(s.numerator, s.denominator))
    return cond, (value - C0) * (1 / s)


def _sign(x, y):
    """The sign of x - y for exact numbers (Fractions, cyclotomic) or Arb balls; FamilyError if a ball does
    not decide it."""
    if isinstance(x, flint.arb) or isinstance(y, flint.arb):
        d = _ball(x) - _ball(y)
        if d > 0:
            return 1
        if d < 0:
            return -1
        raise FamilyError(f"an end of the t-interval is not separated from {show_number(y)} at 128 bits")
    if hasattr(x, "field") and hasattr(y, "field") and x.field is not y.field:
        return _cross_sign(x, y)
    d = x - y
    return d.sign() if hasattr(d, "sign") else (d > 0) - (d < 0)


def _ball(x):
    if isinstance(x, flint.arb):
        return x
    if isinstance(x, Fraction):
        return flint.arb(flint.fmpq(x.numerator, x.denominator))
    return x.to_acb(128).real


def _clip(ends, box):
    """(lo, hi, lo_closed, hi_closed): the t of the box [a, b] between the ends: open at an end where a root
    of modulus 1/4 is -1/4 or a complex pair (bounded_curvature_spectrum fails there), closed at an a4 end
    (the root lambda = 1/4 is counted with eta, and the other roots are < 1/4: still certified); None if
    empty."""
    a, b = box
    lo, hi = ends["lower"][1], ends["upper"][1]
    at_hi = ends["upper"][0] == "a4"          # a simple root lambda = 1/4 there: it joins eta, still certified
    at_lo = ends["lower"][0] == "a4"          # (the lower end of t when C decreases with t)
    lo_v, lo_closed = (lo, at_lo) if _sign(lo, a) > 0 else (a, _sign(lo, a) < 0 or at_lo)
    hi_v, hi_closed = (hi, at_hi) if _sign(hi, b) < 0 else (b, _sign(hi, b) > 0 or at_hi)
    order = _sign(lo_v, hi_v)
    if order > 0 or (order == 0 and not (lo_closed and hi_closed)):
        return None
    return lo_v, hi_v, lo_closed, hi_closed


def analyse(scheme, k, box, N, max_depth=10, family="gamma"):
    """The :class:`FamilyResult` at valence N of the family S_t, t in the closed rational box (a, b), moving
    ``family`` ("gamma": module docstring; "beta": only couplings move, :func:`classify`)."""
    box = (Fraction(box[0]), Fraction(box[1]))
    out = FamilyResult(N, k, box, family)
    if not 2 <= k or 2 * k >= N:
        out.why = f"the theorem needs 2 <= k < N/2 (k = {k}, N = {N})"
        return out
    base, out.why = base_certificate(scheme, N, max_depth)
    if out.why:
        return out
    moved_scheme = mode_scheme(scheme, k, 1, family)
    w0, w1 = scheme.weights(N), moved_scheme.weights(N)
    if w0.field.M != w1.field.M:
        raise FamilyError(f"the mode needs Q(zeta_{w1.field.M}), the scheme Q(zeta_{w0.field.M})")
    if not symmetry_claim(w1).result:
        raise FamilyError(f"the mode breaks the reflection symmetry of {scheme.name}'s rules")
    out.base = base
    moving = classify(w0, w1, N)
    if family == "beta":
        if moving != {k: None, N - k: None}:
            raise FamilyError(f"the mode moves {_moves(moving)}, not only couplings of blocks {k}, {N - k}")
        out.moved, out.certified = {"blocks": [k, N - k]}, (box[0], box[1], True, True)
        return out
    if set(moving) != {k, N - k} or moving[k] is None or moving[k] != moving[N - k]:
        raise FamilyError(f"the mode moves {_moves(moving)}, not only K3 of blocks {k}, {N - k}")
    (i, piece, s), C, c = moving[k], fourier_sums(w0, "gamma"), w0.field.cos_turns(Fraction(k, N))
    out.c = c
    out.moved = {"blocks": [k, N - k], "entry": i, "piece": piece, "s": s}
    if not admissible(c, C[k]):
        out.why = f"C_{k} of {scheme.name} itself is on the boundary of the admissible region"
        return out
    out.C, out.s = C[k], s
    interval = c_interval(c)
    out.ends = {side: _t_end(interval[side], C[k], s) for side in ("lower", "upper")}
    if {out.ends["lower"][0], out.ends["upper"][0]} & {"a1", "a3"}:
        raise FamilyError(f"an end of the C-interval at c_{k} is the root of a1 or a3, "
                          "which this module does not handle")
    out.certified = _clip(out.ends, box)
    return out


# ------------------------------------------------------------------ affine families S + t Delta (kind "affine")


@dataclass
class Moving:
    """A block nu whose piece K3 moves: its diagonal entry ``entry`` (C_nu of S) moves by s per unit of t;
    ``ends``: the t-ends of the admissible C-interval at c = cos(2 pi nu / N)."""

    nu: int
    entry: int
    piece: list
    s: Fraction
    c: object
    C: object
    ends: dict = None


def delta_scheme(scheme, delta, t):
    """S + t Delta (:func:`certify.model.family.delta_definition`) as a scheme."""
    try:
        return scheme_from_data(delta_definition(scheme.data, delta, t), f"{scheme.name} + t Delta")
    except (ModeError, SchemeError) as exc:
        raise FamilyError(f"{scheme.name}: {exc}") from None


def base_certificate(scheme, N, max_depth):
    """(the content of S's valence certificate at N, "") when S has a general rule at N and is certified there
    (the main job's proof, :func:`certify.api.certify_valence`); else (None, why)."""
    from .api import certify_valence
    if N in scheme.explicit_valences() or not scheme.defines(N):
        return None, f"{scheme.name} has no general rule at N = {N}"
    base = certify_valence(scheme, N, max_depth)
    if not base.certified:
        return None, f"{scheme.name} itself is not certified at N = {N}: {base.reason}"
    return base.content, ""


def classify(w0, w1, N, charmap=False):
    """Every block of S_1 = S + Delta against S's (exact): {nu: None (it moves only entries between pieces)
    or (i, piece, s) (also, or only, the diagonal entry (i, i) = C_nu of its piece K3, by s)} for the blocks
    that move; FamilyError for a block outside the two classes (module docstring): blocks 1, N - 1
    moving, block 0 moving with a row of S_1's not summing to 1, moving entries that join pieces, several
    entries inside pieces, or another entry inside one.
    ``w1`` may be a list (S + Delta_p for each parameter p of a box): then the classes are those of all the
    blocks together (their joint graph) and s is the tuple of the moves, 0 for a parameter that leaves C_nu.
    With ``charmap`` blocks 1 and N - 1 may move in the same classes (the characteristic map then moves:
    Condition 5.a is proven for every t by :mod:`certify.regularity_t`)."""
    many = isinstance(w1, (list, tuple))
    w1s = list(w1) if many else [w1]
    F, C = w0.field, fourier_sums(w0, "gamma")
    out = {}
    for nu in range(N):
        b0, b1s = fourier_block(w0, nu), [fourier_block(w, nu) for w in w1s]
        diff = sorted({(i, j) for b1 in b1s for i in range(b0.size()) for j in range(b0.size())
                       if b0.entry(i, j) != b1.entry(i, j)})
        if not diff:
            continue
        if nu in (1, N - 1) and not charmap:
            raise FamilyError(f"block {nu} moves with t (it carries 1/2 and the characteristic map), which a mode "
                              "family (2 <= k < N/2) never does; write the direction in a family file")
        if nu == 0 and any(b1.rows_not_summing_to_one() for b1 in b1s):
            raise FamilyError("block 0 moves so that a row does not sum to 1 (the constant eigenvector of 1)")
        pieces = dependency_pieces(b0)
        if sorted(dependency_pieces(_Support(b0, *b1s))) != sorted(pieces):
            raise FamilyError(f"block {nu}: the moving entries join pieces")
        where = {i: n for n, p in enumerate(pieces) for i in p}
        inside = [(i, j) for i, j in diff if where[i] == where[j]]
        if not inside:
            out[nu] = None
            continue
        if len(inside) != 1 or inside[0][0] != inside[0][1]:
            raise FamilyError(f"block {nu}: entries {inside[:4]} inside its pieces move, not one diagonal entry")
        i, moves, piece = inside[0][0], [], None
        for b1 in b1s:
            if b1.entry(i, i) == b0.entry(i, i):
                moves.append(Fraction(0))
                continue
            s, _, piece = _check_piece(F, nu, N, i, b0, b1, C[nu])
            moves.append(s)
        out[nu] = (i, piece, tuple(moves) if many else moves[0])
    return out


def _moves(moving):
    """The blocks that move (:func:`classify`), for a message."""
    return "; ".join(f"block {nu}: " + ("couplings" if m is None else f"K3 entry ({m[0]}, {m[0]}) by {m[2]}")
                     for nu, m in sorted(moving.items())) or "nothing"


def _t_ends(interval, C0, s):
    """The t-ends {"lower", "upper"} of the admissible C-interval for C = C0 + t s (s != 0: a decreasing C
    swaps the ends)."""
    lower, upper = ("upper", "lower") if s < 0 else ("lower", "upper")
    return {"lower": _t_end(interval[lower], C0, s), "upper": _t_end(interval[upper], C0, s)}


def _intersect(parts):
    """The intersection of (lo, hi, lo_closed, hi_closed) intervals (ends exact or balls), or None."""
    if not parts or any(p is None for p in parts):
        return None
    lo = max(parts, key=lambda p: _Key(p[0], not p[2]))
    hi = min(parts, key=lambda p: _Key(p[1], p[3]))
    a, b, a_closed, b_closed = lo[0], hi[1], lo[2], hi[3]
    order = _cross_sign(a, b)
    if order > 0 or (order == 0 and not (a_closed and b_closed)):
        return None
    return a, b, a_closed, b_closed


def check_direction(scheme, w0, w1, label):
    """S_1 = S + ``label`` (weights w1 against S's w0) is in S's field, real, reflection-symmetric and has S's
    Conditions 1-3 (:func:`_table3_unchanged`); FamilyError naming ``label`` otherwise."""
    if w0.field.M != w1.field.M:
        raise FamilyError(f"{label} needs Q(zeta_{w1.field.M}), the scheme Q(zeta_{w0.field.M})")
    if not (symmetry_claim(w1).result and reality_claim(w1).result):
        raise FamilyError(f"S + {label} is not real and reflection-symmetric like {scheme.name}'s rules")
    _table3_unchanged(w0, w1)


def _table3_unchanged(w0, w1):
    """Conditions 1-3 of Table 3 read A_nu (every nu) and B_0 + C_0 only (certify.conditions.table3): the
    same for S and S_1, hence (affine in t) for every S_t."""
    if fourier_sums(w0, "alpha") != fourier_sums(w1, "alpha"):
        raise FamilyError("Delta changes the Fourier sums A_nu of Conditions 1-3")
    b0, b1 = fourier_sums(w0, "beta", [0])[0] + fourier_sums(w0, "gamma", [0])[0], \
        fourier_sums(w1, "beta", [0])[0] + fourier_sums(w1, "gamma", [0])[0]
    if b0 != b1:
        raise FamilyError("Delta changes B_0 + C_0 (Condition 1)")


def analyse_affine(scheme, delta, box, N, max_depth=10, name="family", source=None):
    """The :class:`FamilyResult` (family "affine") at valence N of S_t = S + t Delta, t in the closed
    rational box: S certified at N; S_1 real, symmetric, in S's field, with S's Conditions 1-3
    (:func:`_table3_unchanged`); every block in one of the two classes (:func:`classify`); then S_t is
    certified exactly for the t at which every moving K3 is admissible: the intersection of the intervals
    of the gamma theorem, one per moving block (module docstring).  ``source``: the [parameters] file that S
    and Delta were translated from (:mod:`certify.model.parametric`), recorded in the certificate."""
    box = (Fraction(box[0]), Fraction(box[1]))
    out = FamilyResult(N, 0, box, "affine")
    out.name, out.delta, out.source = name, delta, source
    base, out.why = base_certificate(scheme, N, max_depth)
    if out.why:
        return out
    w0, w1 = scheme.weights(N), delta_scheme(scheme, delta, 1).weights(N)
    check_direction(scheme, w0, w1, "Delta")
    out.base = base
    moving = classify(w0, w1, N, charmap=True)
    if 1 in moving:
        from .model.charmap_t import affine_half_eigenvector
        try:
            out.charmap = affine_half_eigenvector(fourier_block(w0, 1), fourier_block(w1, 1))
        except ValueError as exc:
            raise FamilyError(f"block 1 moves, but {exc}") from None
    F, C = w0.field, fourier_sums(w0, "gamma")
    out.k3 = [Moving(nu, i, piece, s, F.cos_turns(Fraction(nu, N)), C[nu])
              for nu, m in sorted(moving.items()) if m is not None for i, piece, s in [m]]
    out.moved = {"k3": [{"nu": m.nu, "entry": m.entry, "piece": m.piece, "s": m.s} for m in out.k3],
                 "couplings": sorted(nu for nu, m in moving.items() if m is None)}
    for m in out.k3:
        if not admissible(m.c, m.C):
            out.why = f"C_{m.nu} of {scheme.name} itself is on the boundary of the admissible region"
            return out
        m.ends = _t_ends(c_interval(m.c), m.C, m.s)
    if not out.k3:
        out.certified = (box[0], box[1], True, True)
        return _charmap_certified(out)
    distinct = list({(m.c, m.C, m.s): m for m in reversed(out.k3)}.values())[::-1]   # blocks nu, N - nu agree
    out.certified = _intersect([_clip(m.ends, box) for m in distinct])
    lower = max(distinct, key=lambda m: _Key(m.ends["lower"][1], m.ends["lower"][0] != "a4"))
    upper = min(distinct, key=lambda m: _Key(m.ends["upper"][1], m.ends["upper"][0] == "a4"))
    out.ends = {"lower": lower.ends["lower"], "upper": upper.ends["upper"]}
    out.binding = {"lower": lower.nu, "upper": upper.nu}
    return _charmap_certified(out)


CHARMAP_DEPTH = 14                      # quadtree levels of Condition 5.a on a t-piece
CHARMAP_MIN_WIDTH = Fraction(1, 4096)   # the narrowest t-piece tried


def _charmap_certified(r):
    """For a family whose characteristic map moves: ``certified`` becomes the hull of the t-pieces on which
    Condition 5.a is proven (:func:`segments`), when they are consecutive (else the first run of them)."""
    if r.charmap is None or r.certified is None:
        return r
    runs = []
    for seg in segments(r):
        if seg["verdict"] == "certified" and runs and runs[-1][1] == seg["from"]:
            runs[-1][1] = seg["to"]
        elif seg["verdict"] == "certified":
            runs.append([seg["from"], seg["to"]])
    r.certified = (runs[0][0], runs[0][1], True, True) if runs else None
    return r


def _charmap_segments(r, segs):
    """Each certified segment split into t-pieces of Condition 5.a (:func:`certify.regularity_t.charmap_pieces`):
    a piece where every check's quadtree closes stays certified and records its ``scale`` and ``trees``; the
    others are "unproven" (5.a not proven there; no claim); consecutive unproven pieces merge."""
    from .regularity_t import charmap_pieces
    out = []
    for seg in segs:
        if seg["verdict"] != "certified":
            out.append(seg)
            continue
        for a, b, e, trees in charmap_pieces(r.charmap, r.N, seg["from"], seg["to"], CHARMAP_DEPTH, CHARMAP_MIN_WIDTH):
            if trees is not None:
                out.append({"from": a, "to": b, "verdict": "certified", "scale": e, "trees": trees})
            elif out and out[-1]["verdict"] == "unproven":
                out[-1]["to"] = b
            else:
                out.append({"from": a, "to": b, "verdict": "unproven"})
    return out


def format_results(results):
    return "\n".join(r.line() for r in results)


def common_interval(results):
    """The t certified at every valence of ``results`` (all analysed, all gamma or all beta): the
    intersection of their sets, (lo, hi, lo_closed, hi_closed, N of lo, N of hi), or None if it is empty;
    the ends of different valences lie in different fields, so they are compared by 128-bit enclosures
    (FamilyError if two of them are too close to order)."""
    if not results or any(r.why for r in results) or any(r.certified is None for r in results):
        return None
    lo = max(results, key=lambda r: _Key(r.certified[0], not r.certified[2]))
    hi = min(results, key=lambda r: _Key(r.certified[1], r.certified[3]))
    (a, a_closed), (b, b_closed) = (lo.certified[0], lo.certified[2]), (hi.certified[1], hi.certified[3])
    order = _sign(a, b)
    if order > 0 or (order == 0 and not (a_closed and b_closed)):
        return None
    return a, b, a_closed, b_closed, lo.N, hi.N


class _Key:
    """An end (exact or a ball) with a tie-break flag, ordered by :func:`_sign` (exact where both ends are
    in one field or rational, else by enclosures)."""

    def __init__(self, v, flag):
        self.v, self.flag = v, flag

    def __lt__(self, other):
        d = _cross_sign(self.v, other.v)
        return d < 0 or (d == 0 and self.flag < other.flag)


def _cross_sign(x, y):
    """The sign of x - y for ends that may lie in different cyclotomic fields: exact when comparable
    (Fractions, or elements of one field), else by 128-bit enclosures."""
    same = not (hasattr(x, "field") and hasattr(y, "field")) or x.field is y.field
    if same and not (isinstance(x, flint.arb) or isinstance(y, flint.arb)):
        return _sign(x, y)
    d = _ball(x) - _ball(y)
    if d > 0:
        return 1
    if d < 0:
        return -1
    raise FamilyError("two ends (of different valences or blocks) are too close to order at 128 bits")


# ------------------------------------------------------------------ the family certificate (certify-family/1)

SCHEMA = "certify-family/1"
DEFAULT_RESOLUTION = Fraction(1, 2 ** 20)
MIN_RESOLUTION = Fraction(1, 2 ** 96)    # the finest --resolution (bisections of at most about 100 steps)


def _outside(x, step, up):
    """A grid point m * step strictly beyond the end x (above it if ``up``, else below): from an exact x
    (a Fraction or a field element, via a 128-bit enclosure) or an Arb ball, one step past its ends."""
    ball = _ball(x)
    man, exp = (ball.upper() if up else ball.lower()).man_exp()
    v = Fraction(int(man)) * Fraction(2) ** int(exp)
    m = v / step
    m = -(-m.numerator // m.denominator) + 1 if up else m.numerator // m.denominator - 1
    return m * step


def _bisect(good, bad, step, ok):
    """(good', bad') on the grid ``step`` with |good' - bad'| = step, ok(good') and not ok(bad'), from grid
    points good (ok) and bad (not ok), by exact decisions: at most log2(|good - bad| / step) + 1 of them."""
    if not ok(good) or ok(bad):
        raise FamilyError("the admissible t do not bracket an end here (a producer bug)")
    while abs(good - bad) > step:
        n = (good + bad) / 2 / step
        mid = (n.numerator // n.denominator) * step
        mid = mid if mid not in (good, bad) else mid + step
        good, bad = (mid, bad) if ok(mid) else (good, mid)
    return good, bad


def _boundary_points(r, step):
    """(y_lo, x_lo, x_hi, y_hi): rationals on the grid ``step`` with x_lo, x_hi admissible and y_lo, y_hi not
    (decided exactly), y_lo < x_lo <= x_hi < y_hi, x_lo - y_lo = y_hi - x_hi = step: bisections from t = 0
    (admissible: S itself) to grid points beyond each end's enclosure (not admissible)."""
    if step < MIN_RESOLUTION:
        raise FamilyError(f"resolution {step} is finer than {MIN_RESOLUTION}")

    moving = r.k3 if r.family == "affine" else [Moving(r.k, r.moved["entry"], r.moved["piece"], r.s, r.c, r.C, r.ends)]

    def ok(t):
        return all(admissible(m.c, m.C + m.s * t) for m in moving)
    # beyond any one block's end, t is not admissible: start from the nearest such grid points
    below = max(_outside(m.ends["lower"][1], step, False) for m in moving)
    above = min(_outside(m.ends["upper"][1], step, True) for m in moving)
    x_lo, y_lo = _bisect(Fraction(0), below, step, ok)
    x_hi, y_hi = _bisect(Fraction(0), above, step, ok)
    return y_lo, x_lo, x_hi, y_hi


def segments(r, step=DEFAULT_RESOLUTION):
    """The box as consecutive closed segments [p, q] with a verdict: "certified" (S_t certified for every t
    of the segment), "fails" (bounded_curvature_spectrum fails for every t), "undecided" (at most ``step``
    wide, around an end of the theorem's interval).  A failing segment names a ``witness``: an admissible t
    on the other side of the gap (the admissible t form an interval, so every t of the segment is not).  When
    block 1 moves (``r.charmap``) each certified segment is a t-piece with its Condition 5.a (``scale``,
    ``trees``), and where 5.a does not close the segment is "unproven" (:func:`_charmap_segments`)."""
    if r.charmap is not None:
        if step not in r.pieces:
            r.pieces[step] = _charmap_segments(r, _spectral_segments(r, step))
        return [dict(seg) for seg in r.pieces[step]]
    return _spectral_segments(r, step)


def _spectral_segments(r, step):
    """:func:`segments` from the spectrum alone (the moving K3)."""
    a, b = r.box
    if r.family == "beta" or (r.family == "affine" and not r.k3):
        return [{"from": a, "to": b, "verdict": "certified"}]
    y_lo, x_lo, x_hi, y_hi = _boundary_points(r, step)
    cuts = sorted({a, b} | {p for p in (y_lo, x_lo, x_hi, y_hi) if a < p < b})

    def verdict(m):
        if m <= y_lo or m >= y_hi:
            return "fails"
        return "certified" if x_lo <= m <= x_hi else "undecided"
    out = []
    for p, q in zip(cuts, cuts[1:]) if len(cuts) > 1 else [(a, a)]:
        v = verdict((p + q) / 2)
        if out and out[-1]["verdict"] == v:
            out[-1]["to"] = q
        else:
            out.append({"from": p, "to": q, "verdict": v})
    for seg in out:
        if seg["verdict"] == "fails":
            seg["witness"] = x_lo if seg["to"] <= y_lo else x_hi
    return out


def family_certificate(r, step=DEFAULT_RESOLUTION):
    """The content of the family certificate of an analysed :class:`FamilyResult` (r.why empty)."""
    from . import __version__
    segs = segments(r, step)
    if r.family == "affine":
        family = {"kind": AFFINE, "name": r.name, "delta": r.delta, "box": [str(r.box[0]), str(r.box[1])],
                  "resolution": str(step), **({"source": r.source} if r.source is not None else {})}
        moved = {"k3": [{**m, "s": str(m["s"])} for m in r.moved["k3"]], "couplings": r.moved["couplings"]}
    else:
        family = {"kind": kind_of(r.family), "mode": r.k, "box": [str(r.box[0]), str(r.box[1])],
                  "resolution": str(step)}
        moved = {"blocks": r.moved["blocks"]} if r.family == "beta" else {
            "blocks": r.moved["blocks"], "entry": r.moved["entry"], "piece": r.moved["piece"], "s": str(r.moved["s"])}
    return {
        "schema": SCHEMA, "tool": {"name": "certify", "version": __version__},
        "family": family,
        "N": r.N, "base": r.base, "moved": moved,
        "segments": [{**{k: (v if k in ("scale", "trees") else str(v)) for k, v in seg.items() if k != "verdict"},
                      "verdict": seg["verdict"]}
                     for seg in segs],
    }


def approx_draw_family(results, out, fmt="png"):
    """approx_: the certified t-interval per valence as horizontal bars (ends drawn at float values; the
    proof is the exact interval of each :class:`FamilyResult`), the box shaded; a figure, not a proof."""
    from .certificate import write_atomic_bytes
    from .plot import STYLE, figure_bytes, matplotlib_module
    mpl = matplotlib_module()
    from matplotlib.figure import Figure
    done = [r for r in results if not r.why]
    with mpl.rc_context(STYLE):
        fig = Figure(figsize=(8, 0.32 * len(done) + 1.6), dpi=100, layout="constrained")
        ax = fig.subplots()
        for r in done:
            ax.plot([float(r.box[0]), float(r.box[1])], [r.N, r.N], color="0.85", lw=7, solid_capstyle="butt")
            if r.certified is not None:
                lo, hi = (float(_ball(x).mid()) for x in r.certified[:2])
                ax.plot([lo, hi], [r.N, r.N], color="tab:green", lw=7, solid_capstyle="butt")
        ax.axvline(0, color="0.3", lw=0.8)
        family = done[0].family if done else "gamma"
        ax.set_xlabel({"gamma": "t  (gamma_j + t cos(2 pi k (j - 1) / N))",
                       "beta": "t  (beta_j + t (cos(2 pi k (j - 1) / N) + cos(2 pi k (j - 2) / N)))",
                       "affine": "t  (S + t Delta)"}[family])
        ax.set_ylabel("valence N")
        ax.set_yticks([r.N for r in done])
        ax.invert_yaxis()
        if family == "affine":
            title = f"{done[0].name}: certified t (green) within the box (grey)"
        else:
            name, k = (done[0].base["scheme"]["name"], done[0].k) if done else ("", "")
            title = f"{name}, {family} mode k = {k}: certified t (green) within the box (grey)"
        ax.set_title(title)
        data = figure_bytes(fig, fmt)
    write_atomic_bytes(out, data)
    return data
