"""What the figures of ``certify plot`` show, read from a certificate alone (no matplotlib here).

Every number drawn comes from the certificate's hash-checked content
(:func:`certify.check.envelope.read_envelope`), decoded by the validated decoders of
:mod:`certify.check.decode` (``rational``, ``decimal``, ``dyadic`` through ``ball_parts`` / ``cball``,
``exact_coeffs``), so a malformed datum is a one-line :class:`PlotError` naming the file and the
datum.  Nothing is recomputed: no eigenvalue, eigenvector or quadtree is searched for, and no
claim is replayed (``certify verify`` does that).  The only floats are the drawing coordinates,
made by the functions named ``approx_*`` from exact recorded values (ball midpoints, exact
rationals, exact cyclotomic numbers); they decide nothing.

- :func:`spectrum_data`: one :class:`Eigen` per recorded eigenvalue of every block (exact roots
  with their multiplicities; one per Smith disc of every factor, with the factor's multiplicity);
  derived blocks (nu > N/2, recorded by conjugation) are read the same way.
- :func:`charmap_data`: the 43 complex points of sector 0 of the normalised characteristic mesh
  (index 0 = the centre 0, then v_1..v_42 in :data:`certify.model.topology.POINTS` order, the ball
  midpoints of ``regularity.eigenvector.balls``) and the depth of each of the 24 checks;
  :func:`approx_mesh_lines` and :func:`approx_patch_grid` turn them into drawing coordinates
  (the 4-point rule (-1, 9, 9, -1)/16 in floats: a picture, not a proof).
- :func:`quadtree_data`: the leaves of every recorded quadtree (:func:`tree_leaves`: a preorder
  string, '1' = split into the four children of :data:`certify.regularity.CHILD_ORDER`, child
  2r + s = rows half r (net row m = grid y, the u direction), columns half s (net column n =
  grid x); '0' a passing leaf, 'x' a failing one) as exact integer cells.
- :func:`trend_rows`: per certificate of a folder, scheme, N, the bound on the other eigenvalues
  (exact, from the decimal recorded rounded up), the Condition 5.a depth and leaves
  (:func:`certify.report.report_rows`).
"""

import cmath
import math
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path

from .check.decode import array, ball_parts, boolean, cball, decimal, exact_coeffs, integer, mapping, string
from .check.envelope import read_envelope
from .check.errors import CheckFailure
from .model.nets import CHECKS, net_layout
from .model.topology import INDEX, POINTS, normalize
from .regularity import CHILD_ORDER

__all__ = ["PlotError", "BLOCK", "MAX_DRAW_DEPTH", "read_certificate", "content_of", "Eigen", "SpectrumData",
           "spectrum_data", "CharmapData", "charmap_data", "Leaf", "Check", "QuadtreeData", "tree_leaves", "quadtree_data",
           "trend_rows", "approx_float", "approx_exact", "approx_cball_mid", "approx_omega",
           "approx_mesh_lines", "approx_patch_grid", "approx_refine"]

BLOCK = 43                  # size of a Fourier block (42 grid points of a sector and the centre)
MAX_DRAW_DEPTH = 40         # deepest quadtree drawn (genuine ones: at most 12)


class PlotError(ValueError):
    """Bad input for ``certify plot`` (or the HTML report): one line, naming the file and the datum."""


def read_certificate(path):
    """The hash-checked content of a certificate file (envelope only; claims are not replayed)."""
    path = Path(path)
    if path.is_dir():
        raise PlotError(f"{path}: a folder; this figure needs one certificate file (NXXX.json)")
    try:
        return read_envelope(path)["certificate"]
    except CheckFailure as exc:
        raise PlotError(f"{path}: {exc}") from None


def content_of(source):
    """source: a path (read with :func:`read_certificate`) or an already read content dict."""
    return source if isinstance(source, dict) else read_certificate(source)


def _decoded(what_file, fn, *args):
    """fn(*args), a CheckFailure of the decoders turned into a PlotError naming what_file."""
    try:
        return fn(*args)
    except CheckFailure as exc:
        raise PlotError(f"{what_file}: {exc}") from None


# ------------------------------------------------------------------------ floats for drawing only

def approx_float(q):
    """A float near the exact Fraction q (for drawing)."""
    return float(q)


def approx_omega(N, k=1):
    """A float approximation of omega^k, omega = exp(2 pi i / N)."""
    return cmath.exp(2j * math.pi * (k % N) / N)


def approx_exact(obj, what):
    """A complex float near the recorded exact number (a rational, or sum c_k zeta_M^k)."""
    M, coeffs = exact_coeffs(obj, what)
    return complex(sum(approx_float(c) * cmath.exp(2j * math.pi * k / M) for k, c in enumerate(coeffs)))


def approx_cball_mid(obj, what):
    """The complex float at the midpoint of a recorded complex ball."""
    (re_lo, re_hi), (im_lo, im_hi) = cball(obj, what)
    return complex(approx_float((re_lo + re_hi) / 2), approx_float((im_lo + im_hi) / 2))


def _radius_upper(obj, what):
    """The exact upper end of a recorded real ball that holds a radius (mid and rad >= 0)."""
    mid, rad = ball_parts(obj, what, nonnegative=True)
    return mid + rad


def _names(content, what_file):
    scheme = content.get("scheme")
    name = scheme.get("name") if isinstance(scheme, dict) else None
    name = _decoded(what_file, string, name, "scheme.name", None, 200)
    N = _decoded(what_file, integer, content.get("N"), "N", 1, 10_000)
    return name, N


# ------------------------------------------------------------------------ spectrum

@dataclass
class Eigen:
    """One recorded eigenvalue of block nu, counted ``multiplicity`` times.

    exact: an exact root (``label`` its recorded value_str); else the centre of a Smith disc of
    radius ``radius`` (the recorded radius, rounded up) around the true root.
    """

    nu: int
    value: complex
    multiplicity: int
    exact: bool
    label: str = ""
    radius: float = 0.0


@dataclass
class SpectrumData:
    scheme: str
    N: int
    eigen: list                       # [Eigen]
    derived: list                     # nu of the blocks recorded by conjugation
    bound: Fraction                   # summary.max_other_modulus (exact, as recorded)
    missing: dict = field(default_factory=dict)   # nu -> eigenvalues recorded without an enclosure

    def count(self):
        """The number of eigenvalues counted with multiplicity (43 N for a complete record)."""
        return sum(e.multiplicity for e in self.eigen)


def _block_eigen(blk, nu, what):
    """(eigenvalues, count not enclosed) of one recorded block, every datum validated."""
    mapping(blk, what, ("nu", "derived", "exact_roots", "factors", "multiplicity_total"))
    if integer(blk["nu"], f"{what} nu") != nu:
        raise CheckFailure(f"{what}: blocks must be listed as nu = 0..N-1")
    out = []
    for j, r in enumerate(array(blk["exact_roots"], f"{what} exact_roots", max_len=BLOCK)):
        w = f"{what}: exact root {j}"
        mapping(r, w, ("value", "multiplicity"))
        label = r.get("value_str") if isinstance(r.get("value_str"), str) else ""
        out.append(Eigen(nu, approx_exact(r["value"], f"{w} value"),
                         integer(r["multiplicity"], f"{w} multiplicity", 1, BLOCK), True, label[:40]))
    missing = 0
    for n, fd in enumerate(array(blk["factors"], f"{what} factors", max_len=BLOCK)):
        w = f"{what}: factor {n}"
        mapping(fd, w, ("degree", "multiplicity", "discs"))
        degree = integer(fd["degree"], f"{w} degree", 1, BLOCK)
        mult = integer(fd["multiplicity"], f"{w} multiplicity", 1, BLOCK)
        discs = array(fd["discs"], f"{w} discs", max_len=BLOCK)
        if discs and len(discs) != degree:
            raise CheckFailure(f"{w}: {len(discs)} discs recorded for a factor of degree {degree}")
        missing += 0 if discs else degree * mult
        for i, dd in enumerate(discs):
            mapping(dd, f"{w}: disc {i}", ("centre", "radius"))
            out.append(Eigen(nu, approx_cball_mid(dd["centre"], f"{w}: disc {i} centre"), mult, False,
                             radius=approx_float(_radius_upper(dd["radius"], f"{w}: disc {i} radius"))))
    total = integer(blk["multiplicity_total"], f"{what} multiplicity_total", 0, BLOCK)
    if sum(e.multiplicity for e in out) + missing != total:
        raise CheckFailure(f"{what}: the recorded multiplicities do not add up to multiplicity_total {total}")
    return out, missing


def spectrum_data(source):
    """The recorded eigenvalues of every block of a certificate (path or content)."""
    content = content_of(source)
    where = str(source) if not isinstance(source, dict) else "certificate"
    scheme, N = _names(content, where)

    def read():
        spec = mapping(content.get("spectrum"), "spectrum", ("blocks",))
        blocks = array(spec["blocks"], "spectrum blocks", length=N)
        eigen, derived, missing = [], [], {}
        for nu, blk in enumerate(blocks):
            got, miss = _block_eigen(blk, nu, f"spectrum: block {nu}")
            eigen += got
            if miss:
                missing[nu] = miss
            if boolean(blk["derived"], f"spectrum: block {nu} derived"):
                derived.append(nu)
        summary = mapping(content.get("summary"), "summary", ("max_other_modulus",))
        bound = decimal(summary["max_other_modulus"], "summary.max_other_modulus", nonnegative=True)
        return SpectrumData(scheme, N, eigen, derived, bound, missing)

    return _decoded(where, read)


# ------------------------------------------------------------------------ characteristic map

@dataclass
class CharmapData:
    scheme: str
    N: int
    points: list                    # 43 complex: index 0 = centre 0, then v_1..v_42 (sector 0)
    depth: dict                     # (patch, coordinate) -> recorded depth
    colour_cap: int                 # the colour scale's top depth: the largest recorded depth, at least 2
    subdominant: str

    def patch_depth(self, patch):
        """The Condition 5.a depth a patch needed: the larger of its x and y checks."""
        return max(self.depth[(patch, "x")], self.depth[(patch, "y")])


def _checks(reg, what="regularity checks"):
    """The 24 recorded checks, in the order of :data:`certify.model.nets.CHECKS`, validated."""
    checks = array(reg["checks"], what, length=len(CHECKS))
    out = []
    for q, (entry, (patch, coord)) in enumerate(zip(checks, CHECKS)):
        w = f"regularity check {q}"
        mapping(entry, w, ("patch", "coordinate", "depth", "leaves", "passed", "tree"))
        got = [integer(x, f"{w} patch", 0, 3) for x in array(entry["patch"], f"{w} patch", length=2)]
        if tuple(got) != patch or string(entry["coordinate"], f"{w} coordinate", ("x", "y")) != coord:
            raise CheckFailure(f"{w}: expected patch {patch} {coord} (the order of the 24 checks)")
        out.append(entry)
    return out


def charmap_data(source):
    """The normalised characteristic mesh of sector 0 and the depth of every check."""
    content = content_of(source)
    where = str(source) if not isinstance(source, dict) else "certificate"
    scheme, N = _names(content, where)

    def read():
        reg = mapping(content.get("regularity"), "regularity", ("eigenvector", "checks"))
        ev = mapping(reg["eigenvector"], "regularity eigenvector", ("balls",))
        balls = array(ev["balls"], "regularity eigenvector balls", length=len(POINTS))
        points = [0j] + [approx_cball_mid(b, f"regularity eigenvector: ball of v_{i + 1}") for i, b in enumerate(balls)]
        depth = {(tuple(e["patch"]), e["coordinate"]): integer(e["depth"], f"regularity check {q} depth", 0,
                                                               MAX_DRAW_DEPTH)
                 for q, e in enumerate(_checks(reg))}
        sub = content.get("summary", {}).get("subdominant", "") if isinstance(content.get("summary"), dict) else ""
        return CharmapData(scheme, N, points, depth, max(2, max(depth.values())), sub if isinstance(sub, str) else "")

    return _decoded(where, read)


def _sector_value(points, N, sector, x, y):
    """The drawing coordinate of grid point (x, y) of the given sector (omega^k times sector 0)."""
    k, p = normalize(x, y)
    if p == (0, 0):
        return 0j
    return approx_omega(N, sector + k) * points[INDEX[p]]


def approx_mesh_lines(points, N, sector):
    """The grid lines of one sector of the mesh: 7 lines y = const and 7 lines x = const over the
    grid 0..6 x 0..6 of its coordinates (x = 0 is the ray of the next sector), as lists of complex."""
    rows = [[_sector_value(points, N, sector, x, y) for x in range(7)] for y in range(7)]
    cols = [[_sector_value(points, N, sector, x, y) for y in range(7)] for x in range(7)]
    return rows + cols


def approx_refine(line):
    """One level of the 4-point rule on a list of n >= 4 values: the 2n - 5 fine values between the
    old points 1 and n - 2 (old i -> fine 2i - 2, new (-a + 9b + 9c - d)/16 between).

    >>> approx_refine([0, 1, 8, 27, 64])            # t^3 at t = 0..4: t^3 at t = 1, 1.5, ..., 3
    [1, 3.375, 8, 15.625, 27]
    """
    n = len(line)
    out = []
    for i in range(1, n - 2):
        out.append(line[i])
        out.append((-line[i - 1] + 9 * line[i] + 9 * line[i + 1] - line[i + 2]) / 16)
    out.append(line[n - 2])
    return out


def approx_patch_grid(points, N, patch, sector, levels):
    """The limit patch of face ``patch`` of the given sector at 2^levels + 1 points per direction:
    its 6x6 net (:func:`certify.model.nets.net_layout`, entry (k, idx) = omega^k v_idx) refined
    ``levels`` times in both directions, keeping the region between the 3rd and 4th original net
    lines (the face).  Returns rows (net row m = grid y) of complex values."""
    a, b = patch
    net = [[(approx_omega(N, sector + k) * points[idx]) if idx else 0j for (k, idx) in row]
           for row in net_layout(a, b)]
    for _ in range(levels):
        net = [approx_refine(row) for row in net]                             # along n (columns)
        net = [list(col) for col in zip(*[approx_refine(list(c)) for c in zip(*net)])]   # along m (rows)
    return [row[2:-2] for row in net[2:-2]]


# ------------------------------------------------------------------------ quadtrees

@dataclass
class Leaf:
    """A leaf of a quadtree: at ``depth``, row cell ``row`` (m, u direction) and column cell ``col``
    (n) of the 2^depth x 2^depth subdivision of the patch's square; ``fails`` for an 'x' leaf."""

    depth: int
    row: int
    col: int
    fails: bool

    def box(self):
        """(col0, col1, row0, row1): the leaf's exact square in [0, 1]^2 (columns, rows)."""
        s = Fraction(1, 1 << self.depth)
        return self.col * s, (self.col + 1) * s, self.row * s, (self.row + 1) * s


@dataclass
class Check:
    patch: tuple
    coordinate: str
    passed: bool
    depth: int
    recorded_leaves: int
    leaves: list                    # [Leaf], in preorder


def tree_leaves(tree, what="tree", max_depth=MAX_DRAW_DEPTH):
    """The leaves of a preorder quadtree string ('1' split, '0' pass, 'x' fail), each with its cell.

    Child 2r + s of a node (row, col) at depth d is (2 row + r, 2 col + s) at depth d + 1 (the
    child order of :data:`certify.regularity.CHILD_ORDER`).  Raises CheckFailure for a malformed
    string (a bad symbol, one that ends early or continues after its root, too deep).

    >>> [(leaf.depth, leaf.row, leaf.col, leaf.fails) for leaf in tree_leaves("10x00")]
    [(1, 0, 0, False), (1, 0, 1, True), (1, 1, 0, False), (1, 1, 1, False)]
    >>> tree_leaves("100", "check 3 tree")
    Traceback (most recent call last):
    ...
    certify.check.errors.CheckFailure: check 3 tree: the quadtree string ends early
    """
    string(tree, what, alphabet="01x")
    leaves, stack, pos = [], [(0, 0, 0)], 0
    while stack:
        if pos >= len(tree):
            raise CheckFailure(f"{what}: the quadtree string ends early")
        d, row, col = stack.pop()
        ch = tree[pos]
        pos += 1
        if ch == "1":
            if d >= max_depth:
                raise CheckFailure(f"{what}: deeper than {max_depth} levels")
            stack += reversed([(d + 1, 2 * row + r, 2 * col + s) for r in (0, 1) for s in (0, 1)])
        else:
            leaves.append(Leaf(d, row, col, ch == "x"))
    if pos != len(tree):
        raise CheckFailure(f"{what}: the quadtree string continues after its root is complete")
    return leaves


@dataclass
class QuadtreeData:
    scheme: str
    N: int
    checks: list                    # [Check] in the order of certify.model.nets.CHECKS
    colour_cap: int                 # the colour scale's top depth: the largest recorded depth, at least 2


def quadtree_data(source):
    """The recorded quadtrees of a certificate (path or content) as :class:`QuadtreeData`."""
    content = content_of(source)
    where = str(source) if not isinstance(source, dict) else "certificate"
    scheme, N = _names(content, where)

    def read():
        reg = mapping(content.get("regularity"), "regularity", ("checks", "child_order"))
        order = [string(c, "regularity child_order", max_len=200)
                 for c in array(reg["child_order"], "regularity child_order", length=4)]
        if tuple(order) != CHILD_ORDER:
            raise CheckFailure(f"regularity child_order: {order[0][:40]!r}... is not the order {CHILD_ORDER[0]!r}, ...")
        out = []
        for q, e in enumerate(_checks(reg)):
            w = f"regularity check {q}"
            out.append(Check(tuple(e["patch"]), e["coordinate"], boolean(e["passed"], f"{w} passed"),
                             integer(e["depth"], f"{w} depth", 0, MAX_DRAW_DEPTH),
                             integer(e["leaves"], f"{w} leaves", 0), tree_leaves(e["tree"], f"{w} tree")))
        return QuadtreeData(scheme, N, out, max(2, max(c.depth for c in out)))

    return _decoded(where, read)


# ------------------------------------------------------------------------ trends over an archive

def trend_rows(source):
    """Per certificate (sorted by scheme, N): dicts scheme, N, bound (exact Fraction), depth, leaves.

    source: folders or files (read with :func:`certify.report.report_rows`), or a list of such
    report rows already read."""
    from .report import InputError, report_rows
    if isinstance(source, list) and source and all(isinstance(r, dict) for r in source):
        rows = source
    else:
        try:
            rows = report_rows(source)
        except InputError as exc:
            raise PlotError(str(exc)) from None
    out = []
    for row in rows:
        what = f"{row['scheme']} N = {row['N']}: summary.max_other_modulus"
        out.append({"scheme": row["scheme"], "N": row["N"], "depth": row["condition_5a_depth"],
                    "leaves": row["condition_5a_leaves"], "certified": row["certified"],
                    "bound": _decoded(row["scheme"], decimal, row["max_other_modulus"], what, True)})
    return out
