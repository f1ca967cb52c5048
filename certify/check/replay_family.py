"""Replay of a family certificate (schema ``certify-family/1``, :mod:`certify.family`): the family S_t of a
scheme S whose gammas (kind ``gamma-mode``) or betas (``beta-mode``) move along one symmetric Fourier mode k
(:func:`certify.model.family.mode_definition`), at one valence N, on a box [a, b] of t.

What is replayed, and why it proves the recorded verdicts (docs/families.md), for a gamma mode (a beta
mode: steps 1-3, where the classification must find only couplings of blocks k and N - k, and then the
box as one certified segment):

1. the embedded valence certificate of S at N replays (:func:`certify.check.verify.verify_content`) and
   says certified;
2. S_1 is real and reflection-symmetric, in the field of S (so is every S_t: its weights are affine in t);
   Conditions 1-3 of S_t are those of S by the mode's form (it leaves alpha alone and has no nu = 0 part,
   2 <= k < N/2), and the embedded certificate proves them for S;
3. every Fourier block of S_1 is classified against S's, entry by entry (:func:`_classify`): only blocks k
   and N - k move, in the recorded diagonal entry (i, i) only, by the recorded rational s > 0
   (:func:`_mode_blocks`; blocks are linear in the weights, so block_nu(S_t) = block_nu(S) +
   t (block_nu(S_1) - block_nu(S)) for every t);
4. the recorded piece (4 indices, i among them) is a strongly connected piece of both blocks, and its
   characteristic polynomial is the quartic of (4.5) at c = cos(2 pi k / N) and C = C0 (the entry of S)
   and C0 + s; both are affine in t, so at every t the piece's eigenvalues are the quartic's roots at
   C0 + t s, and no other eigenvalue of any block depends on t; a4(c, C0) != 0 (K3 of S has no root 1/4,
   so S's eigenvalues 1/4 all lie outside the piece);
5. at fixed c the six Routh-Hurwitz conditions of the threshold theorem (a0..a4 linear in C, D3 quadratic
   with a negative C^2 coefficient at c) are positive on an interval of C: "admissible" (every root of
   modulus < 1/4) is an interval of t;
6. each recorded segment of the box, consecutive from a to b: "certified" is admissible at both ends (so
   on the segment: S_t is S with four eigenvalues replaced by roots of modulus < 1/4, certified by the same
   claims); "fails" has a recorded admissible witness outside it, is not admissible at its end nearest the
   witness (so nowhere on it) and has a4 of one strict sign on it (no root is exactly 1/4), so a root of
   modulus >= 1/4 that is not 1/4 exists and bounded_curvature_spectrum fails; "undecided" is at most the
   recorded resolution wide and claims nothing.

An ``affine`` family (S + t Delta, Delta recorded as t-free expressions of beta and gamma,
:func:`certify.model.family.delta_definition`): steps 1-2, and A_nu (every nu) and B_0 + C_0 of S_1 are S's
(Conditions 1-3 read nothing else); step 3 is :func:`_classify` for every block (neither 1 nor N - 1 moves;
block 0 may, if the rows of S_1's sum to 1 like S's, so that for every t the constant vector is the
eigenvector of 1 (convergence; its eigenvalues 1 and 1/4 lie outside K3 and stay); the moving entries keep the
pieces; inside pieces only the diagonal entry of a K3, which is the quartic at C0 and C0 + s), compared with
the recorded ``moved`` (``k3``: nu, entry, piece, s; ``couplings``: nu); steps 5-6 with every moving K3 at
once (:func:`_admissible` is the conjunction: an intersection of intervals, one interval, so a failing
segment's witness and near end decide it as for one piece; a4 of one strict sign on a failing segment for
every moving K3). With no moving K3: one certified segment, the box. An affine family may record its
``source``, the [parameters] file it was translated from: translated again (:func:`_source`), it must give the
recorded Delta and box and, at t = 0, the base certificate's scheme.

An ``affine-box`` family (S + t Delta_t + u Delta_u on a box, :mod:`certify.family_box`): the same steps with
the joint classification, then the recorded quadtree, each leaf decided at its four corners (:func:`_box`);
where block 1 moves, each certified leaf also replays Condition 5.a for every (t, u) of its sub-box
(:func:`_box_charmap`), and a leaf at the depth cap may be unproven.
"""

from fractions import Fraction

from ..model.blocks import dependency_pieces, fourier_block, fourier_sums
from ..model.canonical import content_hash
from ..model.charmap_t import affine_half_eigenvector, box_half_eigenvector, box_nets, tau_nets
from ..model.nets import CHECKS, net_layout
from ..model.family import AFFINE, AFFINE_BOX, KINDS, PARAMETERS, ModeError, delta_definition, deltas_definition, mode_definition
from ..model.parametric import ParameterError, base_name, parametric_box, parametric_family
from ..model.scheme import NAME_PATTERN, SchemeError, scheme_from_data
from .decode import array, integer, mapping, rational, string
from .envelope import read_document
from .errors import CheckFailure, expect
from .intervals import sign
from .poly_nets import poly_net_passes, poly_refine_children
from .replay_regularity import MAX_TREE_CHARS, MAX_TREES_CHARS, grid_interval, replay_tree
from .replay_spectrum import charpoly_exact
from .replay_threshold import hurwitz_cC

__all__ = ["SCHEMA", "FamilyCheck", "verify_family_content", "verify_family_file"]

SCHEMA = "certify-family/1"
KEYS = ("schema", "tool", "family", "N", "base", "moved", "segments")
BOX_KEYS = ("schema", "tool", "family", "N", "base", "moved", "tree", "fails")     # kind affine-box (+ charmap)
MAX_BOX_DEPTH = 10            # levels of an affine-box quadtree (certify.family_box.MAX_DEPTH)
VERDICTS = ("certified", "fails", "undecided")
UNPROVEN = "unproven"            # a segment where Condition 5.a is not proven (the characteristic map moves)
MAX_SEGMENTS = 64
MAX_RATIONAL = 200            # characters of a recorded rational t


class FamilyCheck:
    """A family certificate that replays: scheme, weights moved, mode, N and the verified segments."""

    def __init__(self, name, family, k, N, segments, folder=None, delta=None, from_source=False, charmap=False):
        self.name, self.family, self.k, self.N, self.segments = name, family, k, N, segments
        self.charmap = charmap               # block 1 moves: each certified segment's Condition 5.a replayed
        self.folder = folder or (f"{name}-mode{k}" if family == "gamma" else f"{name}-{family}-mode{k}")
        self.delta_sha256 = None if delta is None else content_hash(delta)   # what an affine family's name stands for
        self.from_source = from_source

    def _source(self):
        pieces = "sub-boxes" if self.family == AFFINE_BOX else "t-pieces"
        moved = (f", the characteristic map moves: Condition 5.a replayed on "
                 f"{sum(s[-1] == 'certified' for s in self.segments)} {pieces}") if self.charmap else ""
        return moved + (", translated from its [parameters] file" if self.from_source else "")

    def line(self):
        if self.family == AFFINE_BOX:
            counts = {v: sum(1 for *_, w in self.segments if w == v) for v in ("certified", "fails", "undecided", UNPROVEN)}
            unproven = f", {counts[UNPROVEN]} unproven (Condition 5.a)" if self.charmap else ""
            return (f"OK family {self.folder} ({self.name} + t Delta_t + u Delta_u, Delta sha256 "
                    f"{self.delta_sha256[:16]}{self._source()}) N={self.N}: {counts['certified']} certified, "
                    f"{counts['fails']} failing, {counts['undecided']} undecided{unproven} sub-boxes")
        parts = ", ".join(f"{v} [{p}, {q}]" for p, q, v in self.segments)
        if self.family == AFFINE:
            return (f"OK family {self.folder} ({self.name} + t Delta, Delta sha256 {self.delta_sha256[:16]}"
                    f"{self._source()}) N={self.N}: {parts}")
        return f"OK family {self.name} {self.family} mode k={self.k} N={self.N}: {parts}"


def _keys(obj, keys, what):
    mapping(obj, what, keys)
    extra = sorted(set(obj) - set(keys))
    expect(not extra, f"{what}: unknown field(s) {[str(x)[:30] for x in extra[:4]]}")


def _t(x, what):
    string(x, what, max_len=MAX_RATIONAL)
    return rational(x, what)


def _header(content):
    """Step 0: the record's shape; returns (weights moved, k, (a, b), resolution, N); for an affine family
    (weights moved "affine") k is the family's name."""
    boxed = isinstance(content.get("family"), dict) and content["family"].get("kind") == AFFINE_BOX
    _keys(content, (BOX_KEYS + (("charmap",) if "charmap" in content else ())) if boxed else KEYS, "content")
    expect(content["schema"] == SCHEMA, f"unknown schema {str(content['schema'])[:60]!r} (expected {SCHEMA})")
    from .verify import MAX_N, TOOL_VERSIONS
    tool = mapping(content["tool"], "tool", ("name", "version"))
    expect(tool["name"] == "certify" and isinstance(tool["version"], str)
           and TOOL_VERSIONS.fullmatch(tool["version"]) is not None, "tool: not a certify version this checker reads")
    family = mapping(content["family"], "family", ("kind",))
    N = integer(content["N"], "N", 5, MAX_N)
    if boxed:
        return _box_header(family, N)
    if family["kind"] == AFFINE:
        _keys(family, ("kind", "name", "delta", "box", "resolution") + (("source",) if "source" in family else ()),
              "family")
        name = string(family["name"], "family: name", max_len=64)
        expect(NAME_PATTERN.fullmatch(name) is not None, f"family: name {name!r} is not a safe name")
        moved, k = AFFINE, name
    else:
        _keys(family, ("kind", "mode", "box", "resolution"), "family")
        moved = next((f for f, kind in KINDS.items() if kind == family["kind"]), None)
        expect(moved is not None,
               f"family: kind {str(family['kind'])[:30]!r} is not one of {sorted(KINDS.values()) + [AFFINE]}")
        k = integer(family["mode"], "family: mode", 2, N)
        expect(2 * k < N, f"family: mode k = {k} is not below N/2 = {Fraction(N, 2)}")
    box = array(family["box"], "family: box", length=2)
    a, b = _t(box[0], "family: box (lower)"), _t(box[1], "family: box (upper)")
    expect(a <= b, f"family: box [{a}, {b}] is empty")
    resolution = _t(family["resolution"], "family: resolution")
    expect(resolution > 0, "family: resolution must be > 0")
    return moved, k, (a, b), resolution, N


def _box_header(family, N):
    """Step 0 of an affine-box family: (AFFINE_BOX, name, {"t": (a, b), "u": (c, d)}, depth, N)."""
    _keys(family, ("kind", "name", "delta", "box", "depth") + (("source",) if "source" in family else ()), "family")
    name = string(family["name"], "family: name", max_len=64)
    expect(NAME_PATTERN.fullmatch(name) is not None, f"family: name {name!r} is not a safe name")
    _keys(family["box"], PARAMETERS, "family: box")
    box = {}
    for p in PARAMETERS:
        ends = array(family["box"][p], f"family: box {p}", length=2)
        a, b = _t(ends[0], f"family: box {p} (lower)"), _t(ends[1], f"family: box {p} (upper)")
        expect(a <= b, f"family: box {p} [{a}, {b}] is empty")
        box[p] = (a, b)
    return AFFINE_BOX, name, box, integer(family["depth"], "family: depth", 0, MAX_BOX_DEPTH), N


def _schemes(content, N, k, family, box):
    """Steps 1-2: the base certificate replays and is certified; S and S_1 (their weights at N); ``box``: the
    header's (for a recorded source)."""
    from .verify import real, symmetric, verify_content
    base = content["base"]
    expect(isinstance(base, dict) and base.get("N") == N, "base: not a valence certificate of N")
    try:
        scheme, summary = verify_content(base)
    except CheckFailure as exc:
        raise CheckFailure(f"base certificate: {exc}") from None
    expect(summary.get("certified") is True, f"base: {scheme.name} is not certified at N = {N}")
    w0 = scheme.weights(N)
    w1s = [_moved_weights(scheme, content["family"], family, k, N, p) for p in
           (PARAMETERS if family == AFFINE_BOX else [None])]
    if family in (AFFINE, AFFINE_BOX) and "source" in content["family"]:
        _source(content["family"], scheme, family, box)
    for w1 in w1s:                              # (every kind: Conditions 1-3 read A_nu and B_0 + C_0 only)
        expect(w0.field.M == w1.field.M, "family: S_1 leaves the field of the scheme")
        expect(real(w1) and symmetric(w1, N), "family: S_1 is not real and reflection-symmetric")
        expect(fourier_sums(w0, "alpha") == fourier_sums(w1, "alpha"), "family: Delta changes A_nu (Conditions 1-3)")
        expect(fourier_sums(w0, "beta", [0])[0] + fourier_sums(w0, "gamma", [0])[0]
               == fourier_sums(w1, "beta", [0])[0] + fourier_sums(w1, "gamma", [0])[0],
               "family: Delta changes B_0 + C_0 (Condition 1)")
    return scheme, w0, (w1s if family == AFFINE_BOX else w1s[0])


def _moved_weights(scheme, record, family, k, N, p):
    """The weights at N of S_1: S plus the mode, or Delta (at t = 1), or Delta_p (at p = 1, the other 0)."""
    try:
        if family == AFFINE_BOX:
            definition = deltas_definition(scheme.data, record["delta"], {q: int(q == p) for q in PARAMETERS})
        elif family == AFFINE:
            definition = delta_definition(scheme.data, record["delta"], 1)
        else:
            definition = mode_definition(scheme.data, k, 1, family)
        return scheme_from_data(definition, "the family at t = 1").weights(N)
    except (ModeError, SchemeError) as exc:
        raise CheckFailure(f"family: {exc}") from None


def _source(family, scheme, kind, box):
    """An affine (or affine-box) family translated from a [parameters] file (``source``,
    :mod:`certify.model.parametric`): the file, translated again, gives exactly the recorded Delta (Delta_t and
    Delta_u) and box (and depth, where the file gives one), and S, the embedded base certificate's scheme, is
    the file at t = 0 (u = 0), named ``<name>-at-t0``; so the certificate is about the file itself."""
    source = mapping(family["source"], "family: source", ("name", "parameters"))
    expect(source["name"] == family["name"], "family: the source file's name is not the family's")
    try:
        if kind == AFFINE_BOX:
            base, delta, ends, depth = parametric_box(source)
        else:
            (base, delta, t, _), depth = parametric_family(source), None
            ends = {"t": t}
    except ParameterError as exc:
        raise CheckFailure(f"family: source: {exc}") from None
    expect(delta == family["delta"], "family: Delta is not the translation of the source file")
    box = box if kind == AFFINE_BOX else {"t": box}
    for p, pair in ends.items():              # (two strings: checked by the translation)
        expect(tuple(_t(x, f"family: source box {p}") for x in pair) == tuple(box[p]),
               "family: the box is not the source file's")
    expect(depth is None or (type(depth) is int and depth == family["depth"]),
           "family: the depth is not the source file's")
    expect(scheme.data == {**base, "name": base_name(family["name"])},
           "family: the base scheme is not the source file at t = 0")


def _read_mode_record(content, N, k, family):
    """The recorded ``moved`` of a mode: blocks [k, N - k], and for a gamma mode the entry, piece and s > 0;
    returns (entry, piece, s) or None (beta)."""
    moved = content["moved"]
    _keys(moved, ("blocks",) if family == "beta" else ("blocks", "entry", "piece", "s"), "moved")
    expect(moved["blocks"] == [k, N - k], f"moved: blocks must be [{k}, {N - k}]")
    if family == "beta":
        return None
    i = integer(moved["entry"], "moved: entry", 0, 42)
    piece = array(moved["piece"], "moved: piece", length=4)
    for n, x in enumerate(piece):
        integer(x, f"moved: piece index {n}", 0, 42)
    s = _t(moved["s"], "moved: s")
    expect(s > 0, "moved: s must be > 0")
    return i, piece, s


def _mode_blocks(content, w0, w1, N, k, family):
    """Step 3 of a mode, by the classification of every block (:func:`_classify`): a gamma mode moves the K3
    of blocks k and N - k only, in the recorded entry and piece, by the recorded s, and nothing else; a beta
    mode moves only couplings between the pieces of blocks k and N - k.  Returns the moving K3 as (c, C0, s)
    once (blocks k and N - k agree), none for a beta mode."""
    record = _read_mode_record(content, N, k, family)
    k3, couplings = _classify(w0, w1, N)
    found = [(nu, i, piece, s) for nu, i, piece, s, _, _ in k3]
    moves = "; ".join([f"block {nu}: K3 entry ({i}, {i}) of {piece} by {s}" for nu, i, piece, s in found[:3]]
                      + [f"block {nu}: couplings" for nu in couplings[:3]]) or "nothing"
    if record is None:
        expect(not k3 and couplings == [k, N - k],
               f"moved: the blocks move {moves}, not only couplings of blocks {k}, {N - k}")
        return []
    i, piece, s = record
    expect(not couplings and found == [(k, i, piece, s), (N - k, i, piece, s)],
           f"moved: the blocks move {moves}, not the recorded entry ({i}, {i}) of {piece} of blocks {k}, {N - k} by {s}")
    return [(c, C0, s) for _, _, _, s, c, C0 in k3[:1]]


def _quartic(F, c, C):
    """(4.5): lambda^4 - C lambda^3 + g lambda^2 + h lambda + 2^-16, g = -(3/2^10)(3c - 11),
    h = (128 C - 80 + 18 c - 2 c^2)/2^15; lowest degree first."""
    g = (3 * c - 11) * Fraction(-3, 2 ** 10)
    h = (128 * C - 80 + 18 * c - 2 * c * c) * Fraction(1, 2 ** 15)
    return [F.one * Fraction(1, 2 ** 16), h, g, -C, F.one]


def _piece(w0, w1, N, k, i, piece):
    """Step 4: the piece is K3, the quartic of (4.5) at C0 and C0 + s; returns (c, C0)."""
    F = w0.field
    c = F.cos_turns(Fraction(k, N))
    b0, b1 = fourier_block(w0, k), fourier_block(w1, k)
    C0 = b0.entry(i, i)
    expect(C0 == C0.conj(), "moved: the entry is not real")
    expect(i in piece, "moved: the piece does not hold the moving entry")
    for b, C in ((b0, C0), (b1, b1.entry(i, i))):
        expect(sorted(piece) in dependency_pieces(b), f"moved: {piece} is not a piece of block {k}")
        sub = [[b.entry(r, q) for q in sorted(piece)] for r in sorted(piece)]
        expect(charpoly_exact(sub, F) == _quartic(F, c, C), f"moved: the piece of block {k} is not the quartic (4.5)")
    return c, C0


def _value(P, c, C):
    """A bivariate rational polynomial {(i, j): v} at (c, C), exactly."""
    total = c * 0
    for (i, j), v in P.items():
        total = total + c ** i * C ** j * v
    return total


def _sign(x, what):
    """:func:`certify.check.intervals.sign`, failing when it is undecided."""
    s = sign(x)
    expect(s is not None, f"{what}: sign undecided by intervals")
    return s


def _convex(conds, c):
    """Step 5: a0..a4 are at most linear in C and D3's C^2 coefficient at c is negative."""
    for name, P in conds.items():
        degree = max((j for _, j in P), default=0)
        expect(degree <= (2 if name == "D3" else 1), f"condition {name} has degree {degree} in C")
    lead = {(i, 0): v for (i, j), v in conds["D3"].items() if j == 2}
    expect(_sign(_value(lead, c, c * 0), "D3's C^2 coefficient") < 0, "D3's C^2 coefficient is not negative")


def _admissible(conds, moving, t):
    """Every moving piece (c, C0, s) admissible at t: every Routh-Hurwitz condition > 0 at (c, C0 + s t)."""
    return all(_ok(conds, c, C0 + s * t, f"t = {t}") for c, C0, s in moving)


def _ok(conds, c, C, where):
    """(c, C) admissible: every Routh-Hurwitz condition > 0 there (each sign decided, else CheckFailure)."""
    return all(_sign(_value(P, c, C), f"condition {name} at {where}") > 0 for name, P in conds.items())


def _segments(content, box, resolution, conds, moving, charmap=None):
    """Step 6: the recorded segments, consecutive from a to b, each verdict proven; returns them.  With
    ``charmap`` (block 1 moves, :func:`_charmap`) a certified segment also records its Condition 5.a
    (``scale``, ``trees``), replayed for every t of it, and a segment may be "unproven" (no claim)."""
    a, b = box
    recs = array(content["segments"], "segments", max_len=MAX_SEGMENTS)
    expect(len(recs) > 0, "segments: none recorded")
    out, at = [], a
    for n, seg in enumerate(recs):
        what = f"segment {n}"
        verdict = string(mapping(seg, what, ("from", "to", "verdict"))["verdict"], f"{what} verdict",
                         VERDICTS + ((UNPROVEN,) if charmap else ()))
        extra = ("witness",) if verdict == "fails" else ("scale", "trees") if verdict == "certified" and charmap else ()
        _keys(seg, ("from", "to", "verdict") + extra, what)
        p, q = _t(seg["from"], f"{what} from"), _t(seg["to"], f"{what} to")
        expect(p == at and p <= q, f"{what}: [{p}, {q}] does not continue the segments at {at}")
        if verdict == "certified":
            expect(_admissible(conds, moving, p) and _admissible(conds, moving, q),
                   f"{what}: not admissible at an end")
            if charmap:
                charmap(p, q, seg["scale"], seg["trees"], what)
        elif verdict == UNPROVEN:
            pass                                         # Condition 5.a not proven there: it claims nothing
        elif verdict == "fails":
            w = _t(seg["witness"], f"{what} witness")
            expect(not p <= w <= q and _admissible(conds, moving, w),
                   f"{what}: the witness is not an admissible t outside")
            near = q if w > q else p
            expect(not _admissible(conds, moving, near), f"{what}: admissible at its end {near}")
            for c, C0, s in moving:
                signs = {_sign(_value(conds["a4"], c, C0 + s * x), f"{what}: a4") for x in (p, q)}
                expect(signs in ({1}, {-1}), f"{what}: a4 vanishes on the segment (a root lambda = 1/4)")
        else:
            expect(q - p <= resolution, f"{what}: undecided over more than the resolution {resolution}")
        out.append((p, q, verdict))
        at = q
    expect(at == b, f"segments: they end at {at}, not at the box's end {b}")
    return out


class _Support:
    """The dependency graph of blocks together: an edge where any has an exactly nonzero entry."""

    def __init__(self, b0, *others):
        self.support = [sorted(set(b0.support[i]).union(*(b.support[i] for b in others))) for i in range(b0.size())]

    def size(self):
        return len(self.support)


def _classify(w0, w1, N, charmap_ok=False):
    """Step 3 of an affine family: every block of S_1 against S's, exactly. A block that moves is not 1 or N - 1
    (they carry 1/2 and the characteristic map), nor 0 unless every row of S_1's block 0 sums to 1 (so does
    every block_0(t), affine in t: the constant eigenvector of 1); its moving entries leave the pieces of S's
    block those of both blocks' graph together (so every block(t) has S's pieces); inside the pieces at most
    the diagonal entry (i, i) of a piece of four indices moves, by a rational s, and that piece is the quartic
    of (4.5) at C0 and C0 + s (:func:`_piece`). Returns (k3 = [(nu, i, piece, s, c, C0)], couplings = [nu]) in
    the order of nu. ``w1`` may be a list (an affine-box family: S + Delta_p per parameter): the joint graph
    of all the blocks, and s the tuple of the moves of the entry (0 for a parameter that leaves it)."""
    many = isinstance(w1, list)
    w1s = w1 if many else [w1]
    k3, couplings = [], []
    for nu in range(N):
        b0, b1s = fourier_block(w0, nu), [fourier_block(w, nu) for w in w1s]
        moving = sorted({(r, q) for b1 in b1s for r in range(43) for q in range(43) if b1.entry(r, q) != b0.entry(r, q)})
        if not moving:
            continue
        expect(charmap_ok or nu not in (1, N - 1), f"block {nu} moves with t")
        expect(nu != 0 or not any(b1.rows_not_summing_to_one() for b1 in b1s),
               "block 0: a row of S_1's does not sum to 1")
        pieces = dependency_pieces(b0)
        expect(sorted(dependency_pieces(_Support(b0, *b1s))) == sorted(pieces), f"block {nu}: the moving entries join pieces")
        where = {i: n for n, p in enumerate(pieces) for i in p}
        inside = [(r, q) for r, q in moving if where[r] == where[q]]
        if not inside:
            couplings.append(nu)
            continue
        expect(len(inside) == 1 and inside[0][0] == inside[0][1], f"block {nu}: entries inside its pieces move")
        i = inside[0][0]
        piece = sorted(pieces[where[i]])
        expect(len(piece) == 4, f"block {nu}: the moving entry ({i}, {i}) lies in a piece of {len(piece)} indices")
        moves = []
        for w, b1 in zip(w1s, b1s):
            s = b1.entry(i, i) - b0.entry(i, i)
            expect(s.is_rational(), f"block {nu}: the entry ({i}, {i}) moves by an irrational amount")
            if not s.is_zero():
                c, C0 = _piece(w0, w, N, nu, i, piece)
            moves.append(s.to_fraction())
        k3.append((nu, i, piece, tuple(moves) if many else moves[0], c, C0))
    return k3, couplings


def _read_k3(x, what):
    """A recorded moving K3 {"nu", "entry", "piece", "s"}: (nu, entry, piece, s), validated."""
    _keys(x, ("nu", "entry", "piece", "s"), what)
    piece = [integer(v, f"{what} piece index {n}", 0, 42) for n, v in enumerate(array(x["piece"], f"{what} piece", length=4))]
    return (integer(x["nu"], f"{what} nu", 0, 1 << 20), integer(x["entry"], f"{what} entry", 0, 42), piece,
            _t(x["s"], f"{what} s"))


def _affine(content, scheme, w0, w1, N, name, box, resolution):
    """Steps 3-6 of an affine family S + t Delta: the recorded moving blocks are exactly the classified ones
    (:func:`_classify`); S_t is then S except for the moving K3, so the segments are replayed with every
    moving K3 at once (the admissible t are an intersection of intervals, one interval: a failing segment's
    witness and end decide it as for one piece); without a moving K3, one certified segment, the box."""
    moving = _recorded_moves(content, w0, w1, N, _read_k3, charmap_ok=True)
    moved = content["moved"]                     # (now the classification of every block, exactly)
    charmap = _charmap(w0, w1, N) if 1 in moved["couplings"] or any(x["nu"] == 1 for x in moved["k3"]) else None
    return FamilyCheck(scheme.name, AFFINE, name, N, _moving_segments(content, box, resolution, moving, charmap),
                       folder=name, delta=content["family"]["delta"], from_source="source" in content["family"],
                       charmap=charmap is not None)


def _charmap(w0, w1, N):
    """Block 1 moves (blocks 1 and N - 1 in the classes of :func:`_classify`): the eigenvector of 1/2 along the
    family is P(t) / P_37(t), P of degree 2 with (B0 + t D) P(t) = P(t) / 2 checked exactly
    (:func:`certify.model.charmap_t.affine_half_eigenvector`).  Returns the replay of a certified segment
    [p, q]: every recorded tree of the 24 checks, all of its leaves passing, is followed on the exact nets of
    2^-scale omega^k P_idx(t) conj(P_37(t)), t = p + (q - p) tau, as polynomials in tau
    (:mod:`certify.check.poly_nets`): Condition 5.a for every t of [p, q].  A zero P_37(t) would make every
    net 0 at t, which no leaf passes (delta_m > 0), so P(t) != 0 is an eigenvector of 1/2 (simple where every
    moving K3 is admissible, its roots below 1/4) and P(t) / P_37(t) the normalised one."""
    try:
        P = affine_half_eigenvector(fourier_block(w0, 1), fourier_block(w1, 1))
    except ValueError as exc:
        raise CheckFailure(f"block 1 moves, but {exc}") from None
    replay = _trees_replay(lambda seg, e: tau_nets(P, N, seg[0], seg[1] - seg[0], e))
    return lambda p, q, scale, trees, what: replay((p, q), scale, trees, what)


def _box_charmap(w0, w1s, N):
    """:func:`_charmap` for an affine-box family: P(t, u) of total degree 2 with (B0 + t Dt + u Du) P(t, u) =
    P(t, u) / 2 checked exactly (:func:`certify.model.charmap_t.box_half_eigenvector`); returns the replay
    of a certified sub-box (t0, t1, u0, u1): the recorded trees followed on the exact nets of
    2^-scale omega^k P_idx(t, u) conj(P_37(t, u)) at t = t0 + (t1 - t0) tau, u = u0 + (u1 - u0) sigma, as
    polynomials in (tau, sigma) in [0, 1]^2 (each monomial in [0, 1]: the bounds of poly_net_passes hold
    with the constant term first), so Condition 5.a for every (t, u) of the sub-box."""
    try:
        P = box_half_eigenvector(*(fourier_block(w, 1) for w in (w0, *w1s)))
    except ValueError as exc:
        raise CheckFailure(f"block 1 moves, but {exc}") from None
    return _trees_replay(lambda sub, e: box_nets(P, N, {"t": sub[:2], "u": sub[2:]}, e)[1])


def _trees_replay(nets):
    """replay(where, scale, trees, what): the 24 recorded trees (read, and their work bounded together over
    the certificate, before any is followed) followed on the polynomial nets of ``nets(where, scale)``
    ({net key: exact coefficients}, the constant one first), every leaf passing."""
    budget = [MAX_TREES_CHARS]                     # characters of all the trees of the certificate together

    def replay(where, scale, trees, what):
        e = integer(scale, f"{what} scale", -64, 64)
        recs = array(trees, f"{what} trees", length=len(CHECKS))
        for n, tree in enumerate(recs):
            budget[0] -= len(string(tree, f"{what} trees[{n}]", max_len=MAX_TREE_CHARS, alphabet="01"))
            expect(budget[0] >= 0, f"{what} trees[{n}]: the trees exceed {MAX_TREES_CHARS} characters together")
        coeffs = nets(where, e)
        K = len(next(iter(coeffs.values())))
        grid = {}
        for n, ((a, b), coord) in enumerate(CHECKS):
            cells = []                                   # cells[m][col][j]: the interval of coefficient j
            for row in net_layout(a, b):
                for key in row:
                    if (key, coord) not in grid:
                        grid[(key, coord)] = [grid_interval(c, coord) for c in coeffs[key]]
                cells.append([grid[(key, coord)] for key in row])
            lo = [[[cell[j][0] for cell in row] for row in cells] for j in range(K)]
            hi = [[[cell[j][1] for cell in row] for row in cells] for j in range(K)]
            replay_tree(recs[n], lo, hi, poly_net_passes, poly_refine_children, f"{what}: Condition 5.a, check {n}")
    return replay


def _recorded_moves(content, w0, w1, N, read_k3, charmap_ok=False):
    """Step 3 of an affine family (one S_1, or a list for a box): the recorded ``moved`` (``k3`` read by
    ``read_k3``, ``couplings``) must be exactly the classification of every block (:func:`_classify`);
    returns the moving K3 as (c, C0, s)."""
    moved = content["moved"]
    _keys(moved, ("k3", "couplings"), "moved")
    k3, couplings = _classify(w0, w1, N, charmap_ok)
    recorded = [read_k3(x, f"moved: k3[{n}]") for n, x in enumerate(array(moved["k3"], "moved: k3", max_len=N))]
    expect(recorded == [(nu, i, piece, s) for nu, i, piece, s, _, _ in k3],
           "moved: the recorded moving K3 are not the blocks' (nu, entry, piece, s)")
    recorded = [integer(nu, f"moved: couplings[{n}]", 0, N - 1)
                for n, nu in enumerate(array(moved["couplings"], "moved: couplings", max_len=N))]
    expect(recorded == couplings, f"moved: the blocks whose couplings only move are {couplings}")
    return [(c, C0, s) for _, _, _, s, c, C0 in k3]


def _read_box_k3(x, what):
    """A recorded moving K3 of an affine-box family: (nu, entry, piece, (s_t, s_u)), validated."""
    _keys(x, ("nu", "entry", "piece", "s"), what)
    piece = [integer(v, f"{what} piece index {n}", 0, 42) for n, v in enumerate(array(x["piece"], f"{what} piece", length=4))]
    moves = tuple(_t(v, f"{what} s") for v in array(x["s"], f"{what} s", length=len(PARAMETERS)))
    return integer(x["nu"], f"{what} nu", 0, 1 << 20), integer(x["entry"], f"{what} entry", 0, 42), piece, moves


def _box(content, scheme, w0, w1s, N, name, box, depth):
    """Steps 3-6 of an affine-box family (:mod:`certify.family_box`): the recorded moving blocks are the
    classified ones (joint graph of S, S + Delta_t, S + Delta_u); then the recorded quadtree is followed and
    every leaf's verdict proven at the sub-box's four corners, exactly (:func:`_box_leaf`).  Where block 1
    moves (:func:`_box_charmap`), each certified leaf's Condition 5.a is replayed from ``charmap`` too, and a
    leaf at the depth cap may be unproven ('n': no claim)."""
    moving = _recorded_moves(content, w0, w1s, N, _read_box_k3, charmap_ok=True)
    moved = content["moved"]                     # (now the classification of every block, exactly)
    charmap = _box_charmap(w0, w1s, N) if 1 in moved["couplings"] or any(x["nu"] == 1 for x in moved["k3"]) else None
    expect(("charmap" in content) == (charmap is not None), "charmap: recorded exactly when block 1 moves"
           if charmap is not None else "charmap: recorded, but block 1 does not move")
    conds, moving = _conditions(moving) if moving else (None, [])
    leaves = _box_tree(content, box, depth, conds, moving, charmap)
    return FamilyCheck(scheme.name, AFFINE_BOX, name, N, leaves, folder=name, delta=content["family"]["delta"],
                       from_source="source" in content["family"], charmap=charmap is not None)


MAX_BOX_TREE = 1 << 22        # characters of a recorded quadtree (a full tree of depth 10 has about 1.4e6)
MAX_BOX_CHARMAP = 1024        # Condition 5.a records of a box (each costs the exact nets of its sub-box, ~20 ms)
BOX_VERDICTS = {"c": "certified", "f": "fails", "u": "undecided", "n": UNPROVEN}


def _box_tree(content, box, depth, conds, moving, charmap=None):
    """Follow the recorded preorder quadtree of the box; returns the leaves (t0, t1, u0, u1, verdict).  With
    ``charmap`` every 'c' leaf takes the next record of ``content["charmap"]`` (its Condition 5.a)."""
    tree = string(content["tree"], "tree", max_len=MAX_BOX_TREE, alphabet="1cfun" if charmap else "1cfu")
    fails = array(content["fails"], "fails", max_len=MAX_BOX_TREE)
    records = array(content["charmap"], "charmap", max_len=MAX_BOX_CHARMAP) if charmap else []
    pos, used, done, leaves = 0, 0, 0, []
    stack = [(box["t"][0], box["t"][1], box["u"][0], box["u"][1], 0)]
    while stack:
        expect(pos < len(tree), "tree: the quadtree string ends early")
        t0, t1, u0, u1, d = stack.pop()
        symbol, pos = tree[pos], pos + 1
        if symbol == "1":
            expect(d < depth, f"tree: deeper than the recorded depth {depth}")
            tm, um = (t0 + t1) / 2, (u0 + u1) / 2
            stack.extend((*ch, d + 1) for ch in reversed([(t0, tm, u0, um), (tm, t1, u0, um), (t0, tm, um, u1), (tm, t1, um, u1)]))
            continue
        failing = None
        if symbol == "f":
            expect(used < len(fails), "fails: fewer entries than failing leaves")
            failing = integer(fails[used], f"fails[{used}]", 0, len(moving) - 1)
            used += 1
        _box_leaf(symbol, failing, (t0, t1, u0, u1), d, depth, conds, moving)
        if symbol == "c" and charmap:
            expect(done < len(records), "charmap: fewer records than certified leaves")
            what = f"charmap[{done}] (sub-box [{t0}, {t1}] x [{u0}, {u1}])"
            _keys(records[done], ("scale", "trees"), what)
            charmap((t0, t1, u0, u1), records[done]["scale"], records[done]["trees"], what)
            done += 1
        leaves.append((t0, t1, u0, u1, BOX_VERDICTS[symbol]))
    expect(pos == len(tree), "tree: the quadtree string continues after its root is complete")
    expect(used == len(fails), "fails: more entries than failing leaves")
    expect(done == len(records), "charmap: more records than certified leaves")
    return leaves


def _box_leaf(symbol, failing, sub, d, depth, conds, moving):
    """A leaf's verdict at the corners of its sub-box: 'c' every moving K3 admissible at the four corners;
    'f' the recorded K3 not admissible at any, C - C0 of one strict sign and a4 of one strict sign at them;
    'u' (and 'n') only at the depth cap."""
    t0, t1, u0, u1 = sub
    corners = ((t0, u0), (t1, u0), (t0, u1), (t1, u1))
    where = f"tree: sub-box [{t0}, {t1}] x [{u0}, {u1}]"
    if symbol == "c":
        expect(all(_ok(conds, c, C0 + st * t + su * u, f"({t}, {u})") for t, u in corners for c, C0, (st, su) in moving),
               f"{where}: not admissible at a corner")
    elif symbol == "f":
        c, C0, (st, su) = moving[failing]
        moves = [st * t + su * u for t, u in corners]
        expect(not any(_ok(conds, c, C0 + m, where) for m in moves), f"{where}: admissible at a corner")
        expect(all(m > 0 for m in moves) or all(m < 0 for m in moves), f"{where}: the corners lie on both sides")
        signs = {_sign(_value(conds["a4"], c, C0 + m), f"{where}: a4") for m in moves}
        expect(signs in ({1}, {-1}), f"{where}: a4 vanishes on the sub-box (a root lambda = 1/4)")
    else:                                              # 'u', or 'n' (Condition 5.a unproven): no claim
        expect(d == depth, f"{where}: {'undecided' if symbol == 'u' else 'unproven'} above the depth cap {depth}")


def verify_family_content(content):
    """Replay a family certificate's content; returns a :class:`FamilyCheck` or raises CheckFailure."""
    family, k, box, resolution, N = _header(content)
    scheme, w0, w1 = _schemes(content, N, k, family, box)
    if family == AFFINE_BOX:
        return _box(content, scheme, w0, w1, N, k, box, resolution)
    if family == AFFINE:
        return _affine(content, scheme, w0, w1, N, k, box, resolution)
    moving = _mode_blocks(content, w0, w1, N, k, family)
    return FamilyCheck(scheme.name, family, k, N, _moving_segments(content, box, resolution, moving))


def _moving_segments(content, box, resolution, moving, charmap=None):
    """Steps 5-6 for the moving K3 (c, C0, s) of a family; without any, the box as one certified segment
    (no eigenvalue depends on t), which the record must say, unless the characteristic map moves
    (``charmap``): then the segments are certified (with their Condition 5.a) or unproven."""
    if moving:
        return _segments(content, box, resolution, *_conditions(moving), charmap)
    if charmap:
        return _segments(content, box, resolution, None, [], charmap)
    segs = array(content["segments"], "segments", length=1)
    _keys(segs[0], ("from", "to", "verdict"), "segment 0")
    expect([segs[0]["from"], segs[0]["to"], segs[0]["verdict"]] == [str(box[0]), str(box[1]), "certified"],
           f"segments: with no moving K3, one certified segment, the box [{box[0]}, {box[1]}]")
    return [(box[0], box[1], "certified")]


def _conditions(moving):
    """Step 5 for every moving piece (c, C0, s): K3 of S has no root 1/4 (a4(c, C0) != 0) and the conditions
    are convex in C at c; returns (conditions, moving)."""
    conds = hurwitz_cC()
    for c, C0, _ in moving:
        expect(_sign(_value(conds["a4"], c, C0), "a4 of the scheme") != 0, "moved: K3 of the scheme has the root 1/4")
        _convex(conds, c)
    return conds, moving


def verify_family_file(path):
    """Read a family certificate (:func:`certify.check.envelope.read_document`) and replay it."""
    return verify_family_content(read_document(path, SCHEMA)["certificate"])
