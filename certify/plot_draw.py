"""The four figures of ``certify plot``, drawn with matplotlib from :mod:`certify.plot_data`.

Each ``draw_*`` function takes the decoded data and a :class:`matplotlib.figure.Figure` and fills
it; it draws exactly the recorded data, and tags the collections a test counts with a ``gid``
(which the SVG backend also writes as the element's id):

- ``spectrum``: ``eigen-exact`` and ``eigen-enclosed`` (modulus panel) and ``plane-exact``,
  ``plane-enclosed`` (complex plane) hold one point per eigenvalue counted with multiplicity: the
  m copies of an eigenvalue of multiplicity m in block nu are set side by side in a short row
  centred on nu (so the multiplicity is the number of markers; a label "xm" is added for m >= 3
  when N <= 12), and coincide in the complex plane (where a label "xm" marks m >= 2);
- ``charmap``: ``patches`` holds the 12 N patches of the ring (``patch-depth`` their depths);
- ``quadtree``: ``leaves-x`` and ``leaves-y`` hold one rectangle per recorded leaf
  (``failing-x``, ``failing-y`` the failing ones again, hatched);
- ``trends``: one line per scheme and panel, labelled with the scheme's name.

Floats appear only as drawing coordinates (``approx_*`` of :mod:`certify.plot_data`).
"""

from fractions import Fraction

import numpy as np

from .model.nets import PATCHES as PATCHES_OF_SECTOR
from .plot_data import approx_float, approx_mesh_lines, approx_omega, approx_patch_grid

__all__ = ["draw_charmap", "draw_spectrum", "draw_quadtree", "draw_trends", "depth_colours",
           "CHARMAP_LEVELS", "SCHEME_COLOURS"]

CHARMAP_LEVELS = 4          # 4-point refinement levels per patch: 17 x 17 points each
ISO_LINES = 4               # parameter lines per patch side in the charmap (N <= 12 or zoomed)
SCHEME_COLOURS = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#7f7f7f")
_SCHEME_MARKERS = ("o", "s", "^", "D", "v", "P", "X", "*")
_EXACT, _ENCLOSED = "#1f4e9c", "#e07b00"


def depth_colours(cap):
    """(cmap, norm) of the depths 0..cap: one discrete colour per depth, pale (0) to dark (cap)."""
    from matplotlib import colormaps
    from matplotlib.colors import BoundaryNorm, ListedColormap
    cap = max(cap, 1)
    base = colormaps["YlGnBu"]
    cmap = ListedColormap([base(0.08 + 0.92 * k / cap) for k in range(cap + 1)])
    return cmap, BoundaryNorm(np.arange(-0.5, cap + 1.5), cap + 1)


def _depth_bar(fig, ax, cmap, norm, cap, label):
    from matplotlib.cm import ScalarMappable
    bar = fig.colorbar(ScalarMappable(norm=norm, cmap=cmap), ax=ax, ticks=range(0, cap + 1), fraction=0.046,
                       pad=0.03)
    bar.set_label(label)
    return bar


# ------------------------------------------------------------------------ charmap

def _mesh_panel(ax, data, sectors):
    """The normalised characteristic mesh: grid lines of every sector, sector 0's faces and points."""
    from matplotlib.collections import LineCollection, PolyCollection
    N, pts = data.N, data.points
    others = [line for s in sectors if s for line in approx_mesh_lines(pts, N, s)]
    ax.add_collection(LineCollection([[(z.real, z.imag) for z in line] for line in others], colors="#9a9a9a",
                                     linewidths=0.6, zorder=1))
    own = approx_mesh_lines(pts, N, 0)
    ax.add_collection(LineCollection([[(z.real, z.imag) for z in line] for line in own], colors="#1f4e9c",
                                     linewidths=1.0, zorder=2))
    rows = own[:7]                                       # rows[y][x]
    faces = [[rows[b][a], rows[b][a + 1], rows[b + 1][a + 1], rows[b + 1][a]] for (a, b) in PATCHES_OF_SECTOR]
    ax.add_collection(PolyCollection([[(z.real, z.imag) for z in f] for f in faces], facecolors="#9ecae1",
                                     edgecolors="none", alpha=0.6, zorder=0, label="the 12 faces of the patches"))
    rest = [approx_omega(N, s) * z for s in sectors if s for z in pts[1:]]
    if rest:
        ax.plot([z.real for z in rest], [z.imag for z in rest], ".", color="#9a9a9a", ms=2, zorder=3,
                label="other sectors (omega^k times sector 0)")
    ax.plot([z.real for z in pts[1:]], [z.imag for z in pts[1:]], "*", color="#1f4e9c", ms=6, zorder=4,
            label="V: v_1..v_42 of sector 0")
    ray = [row[0] for row in rows[1:]]
    ax.plot([z.real for z in ray], [z.imag for z in ray], "+", color="#d62728", ms=7, mew=1.4, zorder=4,
            label="first row of V rotated by 2 pi/N")
    ax.plot([0], [0], "o", color="black", ms=4, zorder=5, label="extraordinary point (centre)")
    ax.set_title("normalised characteristic mesh (v_37 = 1)")


def _ring(data, levels):
    """[(sector, patch, grid)] of the 12 N patches: sector 0's grids rotated by omega^s."""
    base = {patch: np.array(approx_patch_grid(data.points, data.N, patch, 0, levels)) for patch in PATCHES_OF_SECTOR}
    return [(s, patch, approx_omega(data.N, s) * base[patch]) for s in range(data.N) for patch in PATCHES_OF_SECTOR]


def _outline(grid):
    """The boundary of a patch grid (rows m, columns n) as a closed polygon of (x, y)."""
    loop = np.concatenate([grid[0, :], grid[1:, -1], grid[-1, -2::-1], grid[-2:0:-1, 0]])
    return np.column_stack([loop.real, loop.imag])


def _iso_lines(grid, step):
    """Parameter lines of a patch grid every ``step`` fine lines (interior only)."""
    n = grid.shape[0] - 1
    lines = [grid[i, :] for i in range(step, n, step)] + [grid[:, j] for j in range(step, n, step)]
    return [np.column_stack([z.real, z.imag]) for z in lines]


def _map_panel(fig, ax, data, levels, zoom):
    """The ring of 12 N patches of the characteristic map, coloured by depth; its scaled copies."""
    from matplotlib.collections import LineCollection, PolyCollection
    ring = _ring(data, levels)
    cmap, norm = depth_colours(data.colour_cap)
    depths = [data.patch_depth(patch) for _, patch, _ in ring]
    polys = [_outline(g) for _, _, g in ring]
    if data.subdominant == "1/2":                        # Phi(t/2) = Phi(t)/2: the inner rings
        outer = max(float(np.hypot(p[:, 0], p[:, 1]).max()) for p in polys)
        view = zoom or outer
        k = 1
        while 0.5 ** k * outer > view / 30 and k <= 20:
            ax.add_collection(PolyCollection([p * 0.5 ** k for p in polys], array=np.array(depths, dtype=float),
                                             cmap=cmap, norm=norm, alpha=0.45, edgecolors="#8c8c8c",
                                             linewidths=0.3, zorder=0))
            k += 1
    coll = PolyCollection(polys, array=np.array(depths, dtype=float), cmap=cmap, norm=norm, edgecolors="#303030",
                          linewidths=0.5 if data.N <= 12 else 0.25, zorder=2)
    coll.set_gid("patches")
    ax.add_collection(coll)
    if data.N <= 12 or zoom:
        step = max(1, (1 << levels) // ISO_LINES)
        ax.add_collection(LineCollection([ln for _, _, g in ring for ln in _iso_lines(g, step)], colors="#303030",
                                         linewidths=0.25, alpha=0.35, zorder=3))
    sector0 = PolyCollection([p for (s, _, _), p in zip(ring, polys) if s == 0], facecolors="none",
                             edgecolors="black", linewidths=1.4, zorder=4)
    ax.add_collection(sector0)
    ax.plot([0], [0], "o", color="black", ms=3, zorder=5)
    _depth_bar(fig, ax, cmap, norm, data.colour_cap, "Condition 5.a depth of the patch (max of x and y)")
    if data.subdominant == "1/2":
        ax.text(0.02, 0.02, "inside, pale: the ring scaled by 1/2^k\n(Phi(t/2) = Phi(t)/2, lambda = 1/2)", transform=ax.transAxes,
                fontsize="x-small", va="bottom", bbox={"facecolor": "white", "alpha": 0.85, "edgecolor": "none"})
    ax.set_title(f"characteristic map: the ring of {12 * data.N} patches (sector 0 outlined)")
    outer = max(float(np.hypot(p[:, 0], p[:, 1]).max()) for p in polys)
    return coll, depths, outer


def draw_charmap(fig, data, zoom=None, levels=CHARMAP_LEVELS):
    """Fig. 5 of the paper and the characteristic map: mesh (left) and the ring of patches (right)."""
    ax_mesh, ax_map = fig.subplots(1, 2)
    _mesh_panel(ax_mesh, data, range(data.N))
    coll, depths, outer = _map_panel(fig, ax_map, data, levels, zoom)
    for ax, reach in ((ax_mesh, zoom or 1.08 * max(abs(z) for z in data.points)), (ax_map, zoom or 1.08 * outer)):
        ax.set_aspect("equal")
        ax.set_xlim(-reach, reach)
        ax.set_ylim(-reach, reach)
        ax.set_xlabel("x = Re")
        ax.set_ylabel("y = Im")
    ax_mesh.legend(loc="lower left", fontsize="x-small", framealpha=0.85)
    where = f", |z| <= {zoom:g}" if zoom else ""
    fig.suptitle(f"{data.scheme}, N = {data.N}: characteristic mesh and map{where}")
    return {"patches": coll, "depths": depths}


# ------------------------------------------------------------------------ spectrum

def _spread(nu, m, width=0.8):
    """x positions of the m copies of one eigenvalue of block nu, side by side around nu."""
    gap = min(width / m, 0.12)
    return [nu + (i - (m - 1) / 2) * gap for i in range(m)]


def _points(eigen):
    """(xs, moduli, values) of a list of Eigen, each repeated by its multiplicity."""
    xs, ys, zs = [], [], []
    for e in eigen:
        xs += _spread(e.nu, e.multiplicity)
        ys += [abs(e.value)] * e.multiplicity
        zs += [e.value] * e.multiplicity
    return xs, ys, zs


_TICKS = ((0, "0"), (1 / 256, "1/256"), (1 / 64, "1/64"), (1 / 16, "1/16"), (0.25, "1/4"), (0.5, "1/2"), (1, "1"))


def _scatter(ax, group, name, where):
    """One scatter of a group of Eigen (exact or enclosed), one point per copy; gid <where>-<name>."""
    xs, ys, zs = _points(group)
    if where == "plane":
        xs, ys = [z.real for z in zs], [z.imag for z in zs]
    colour, marker = (_EXACT, "o") if name == "exact" else (_ENCLOSED, "D")
    label = "exact root" if name == "exact" else "enclosed root (Smith disc centre)"
    sc = ax.scatter(xs, ys, s=14 if name == "exact" else 18, marker=marker, facecolors=colour if name == "exact"
                    else "none", edgecolors=colour, linewidths=0.9, zorder=3, label=f"{label}: {len(xs)}")
    sc.set_gid(f"{where}-{name}")
    return sc


def _modulus_panel(ax, data):
    """|eigenvalue| against nu on a scale linear below 2^-9 and logarithmic above (0 is shown)."""
    for nu in data.derived:
        ax.axvspan(nu - 0.45, nu + 0.45, color="#eeeeee", zorder=0,
                   label="block derived by conjugation" if nu == data.derived[0] else None)
    out = {name: _scatter(ax, [e for e in data.eigen if e.exact == (name == "exact")], name, "eigen")
           for name in ("exact", "enclosed")}
    if data.N <= 12:
        for e in data.eigen:
            if e.multiplicity >= 3:
                ax.annotate(f"x{e.multiplicity}", (e.nu, abs(e.value)), xytext=(0, 4), textcoords="offset points",
                            ha="center", va="bottom", fontsize="x-small", color="#404040")
    for level, style, text in ((0.5, "--", "1/2"), (0.25, ":", "1/4")):
        ax.axhline(level, color="black", ls=style, lw=0.9, zorder=1, label=f"|lambda| = {text}")
    ax.axhline(approx_float(data.bound), color=_ENCLOSED, lw=0.7, alpha=0.8, zorder=1,
               label=f"bound on the rest: {approx_float(data.bound):.6f}")
    ax.set_yscale("symlog", linthresh=2.0 ** -9, linscale=0.35)
    ax.set_yticks([t for t, _ in _TICKS], [label for _, label in _TICKS])
    ax.set_ylim(-2.0 ** -10, 1.6)
    ax.set_xlim(-0.6, data.N - 0.4)
    ax.set_xlabel("Fourier block nu")
    ax.set_ylabel("|eigenvalue| (log scale above 1/512)")
    if data.N <= 16:
        ax.set_xticks(range(data.N))
    ax.legend(loc="upper center", fontsize="x-small", framealpha=0.9, ncols=3)
    ax.set_title(f"modulus against nu: {data.count()} eigenvalues with multiplicity "
                 "(copies of a multiple one side by side)")
    return out


def _exact_counts(eigen, exact=True):
    """'value xm' of the (exact, where ``exact``) eigenvalues, summed over the blocks, largest modulus first."""
    counts = {}
    for e in eigen:
        if e.exact or not exact:
            key = e.label or f"{e.value.real:.3g}{e.value.imag:+.3g}i"
            total, modulus = counts.get(key, (0, abs(e.value)))
            counts[key] = (total + e.multiplicity, modulus)
    return [f"{k} x{m}" for k, (m, _) in sorted(counts.items(), key=lambda kv: -kv[1][1])]


def _plane_panel(ax, data, reach=0.3):
    """The eigenvalues in the complex plane (|Re|, |Im| <= reach) with |z| = 1/4 and |z| = 1/2."""
    from matplotlib.patches import Circle
    out = {name: _scatter(ax, [e for e in data.eigen if e.exact == (name == "exact")], name, "plane")
           for name in ("exact", "enclosed")}
    for r, style in ((0.25, "-"), (0.5, "--")):
        ax.add_patch(Circle((0, 0), r, fill=False, color="black", ls=style, lw=0.8, zorder=1))
    ax.annotate("|z| = 1/4", (0.25 * 0.707, 0.25 * 0.707), xytext=(4, 4), textcoords="offset points", fontsize="x-small")
    visible = [e for e in data.eigen if not e.exact and e.radius > 2 * reach / 1000]
    for e in visible:
        ax.add_patch(Circle((e.value.real, e.value.imag), e.radius, fill=False, color=_ENCLOSED, lw=0.6))
    biggest = max((e.radius for e in data.eigen if not e.exact), default=0.0)
    counts = _exact_counts(data.eigen)
    off = _exact_counts([e for e in data.eigen if max(abs(e.value.real), abs(e.value.imag)) > reach], exact=False)
    lines = [f"largest disc radius {biggest:.2g}" + ("" if visible else " (too small to draw)"),
             "exact roots (all blocks):"] + [", ".join(counts[i:i + 4]) for i in range(0, len(counts), 4)]
    if off:
        lines.append("outside the panel: " + ", ".join(off))
    ax.text(0.02, 0.02, "\n".join(lines), transform=ax.transAxes, fontsize="x-small", va="bottom",
            bbox={"facecolor": "white", "alpha": 0.85, "edgecolor": "none"})
    ax.set_xlim(-reach, reach)
    ax.set_ylim(-reach, reach)
    ax.set_aspect("equal")
    ax.set_xlabel("Re")
    ax.set_ylabel("Im")
    ax.set_title(f"complex plane, |Re|, |Im| <= {reach:g}")
    return out


def draw_spectrum(fig, data):
    """Fig. 4 of the paper for a certificate: |eigenvalue| against nu, and the complex plane."""
    ax_mod, ax_plane = fig.subplots(1, 2, gridspec_kw={"width_ratios": [1.75, 1]})
    mod = _modulus_panel(ax_mod, data)
    plane = _plane_panel(ax_plane, data)
    missing = sum(data.missing.values())
    extra = f" ({missing} eigenvalues recorded without an enclosure, not drawn)" if missing else ""
    fig.suptitle(f"{data.scheme}, N = {data.N}: spectrum of the {data.N} Fourier blocks{extra}")
    return {"modulus": mod, "plane": plane}


# ------------------------------------------------------------------------ quadtrees

def _leaf_rects(check, origin):
    """The leaves of a check as rectangles (x = column direction n, y = row direction m)."""
    ox, oy = origin
    rects = []
    for leaf in check.leaves:
        c0, c1, r0, r1 = (approx_float(t) for t in leaf.box())
        rects.append([(ox + c0, oy + r0), (ox + c1, oy + r0), (ox + c1, oy + r1), (ox + c0, oy + r1)])
    return rects


def _draw_checks(ax, checks, coord, origins, cmap, norm):
    """One PolyCollection of every leaf of the given checks (gid leaves-<coord>), failures hatched."""
    from matplotlib.collections import PolyCollection
    rects, depths, failing = [], [], []
    for check in checks:
        got = _leaf_rects(check, origins[check.patch])
        rects += got
        depths += [leaf.depth for leaf in check.leaves]
        failing += [r for r, leaf in zip(got, check.leaves) if leaf.fails]
    coll = PolyCollection(rects, array=np.array(depths, dtype=float), cmap=cmap, norm=norm, edgecolors="#202020",
                          linewidths=0.25 if len(rects) > 400 else 0.5)
    coll.set_gid(f"leaves-{coord}")
    ax.add_collection(coll)
    bad = PolyCollection(failing, facecolors="none", edgecolors="red", hatch="xxx", linewidths=1.0)
    bad.set_gid(f"failing-{coord}")
    ax.add_collection(bad)
    return coll, bad


def _face_axes(ax, origins, single):
    from matplotlib.patches import Rectangle
    for (a, b), (ox, oy) in origins.items():
        ax.add_patch(Rectangle((ox, oy), 1, 1, fill=False, lw=1.2, color="black", zorder=3))
        if not single:
            ax.text(ox + 0.04, oy + 0.96, f"({a},{b})", fontsize="x-small", va="top", zorder=4,
                    bbox={"facecolor": "white", "alpha": 0.75, "edgecolor": "none", "pad": 0.5})
    if single:
        ax.set_xlim(0, 1)
        ax.set_ylim(0, 1)
        ax.set_xlabel("net column n (grid x)")
        ax.set_ylabel("net row m (grid y): the u direction")
    else:
        ax.set_xlim(0, 4)
        ax.set_ylim(0, 4)
        ax.set_xticks(range(5))
        ax.set_yticks(range(5))
        ax.text(1, 1, "inner faces:\nthe ring\nscaled by 1/2", ha="center", va="center", fontsize="small",
                color="#606060")
        ax.set_xlabel("grid x of sector 0 (face a; net column n within a face)")
        ax.set_ylabel("grid y (face b; net row m = u within a face)")
    ax.set_aspect("equal")


def _thin_edge(check):
    """(axis, side) of the patch edge the deepest leaves of a check lie along, or None.

    The deepest leaves' bounding box is thinner in rows or in columns; if it touches the edge
    row (column) 0 or 1 on that side, that edge is returned: ('row', 0), ('row', 1), ('col', 0) or ('col', 1).
    """
    deepest = [leaf.box() for leaf in check.leaves if leaf.depth == check.depth]
    c0, c1 = min(b[0] for b in deepest), max(b[1] for b in deepest)
    r0, r1 = min(b[2] for b in deepest), max(b[3] for b in deepest)
    axis, lo, hi = ("row", r0, r1) if r1 - r0 <= c1 - c0 else ("col", c0, c1)
    return (axis, 0) if lo == 0 else (axis, 1) if hi == 1 else None


def _edge_rects(check, edge, floor):
    """The leaves as rectangles in (column, distance from the edge) or (distance, row) coordinates,
    distances below ``floor`` raised to it (for a logarithmic axis)."""
    axis, side = edge
    rects = []
    for leaf in check.leaves:
        c0, c1, r0, r1 = leaf.box()
        lo, hi = (r0, r1) if axis == "row" else (c0, c1)
        d0, d1 = (lo, hi) if side == 0 else (1 - hi, 1 - lo)
        d0, d1 = approx_float(max(d0, floor)), approx_float(d1)
        c0, c1, r0, r1 = (approx_float(t) for t in (c0, c1, r0, r1))
        x0, x1, y0, y1 = (c0, c1, d0, d1) if axis == "row" else (d0, d1, r0, r1)
        rects.append([(x0, y0), (x1, y0), (x1, y1), (x0, y1)])
    return rects


def _edge_panel(ax, check, cmap, norm):
    """The leaves of one check again, with the distance from the edge its deepest leaves lie along
    on a logarithmic axis (each depth one band); False if they lie along no edge."""
    from matplotlib.collections import PolyCollection
    edge = _thin_edge(check)
    if edge is None:
        return False
    floor = Fraction(1, 1 << (check.depth + 1))
    coll = PolyCollection(_edge_rects(check, edge, floor), array=np.array([leaf.depth for leaf in check.leaves],
                          dtype=float), cmap=cmap, norm=norm, edgecolors="#202020", linewidths=0.3)
    coll.set_gid(f"edge-{check.coordinate}")
    ax.add_collection(coll)
    axis, side = edge
    name = "row m" if axis == "row" else "column n"
    label = f"distance from the edge {name[-1]} = {side} (log; edge cells from 2^-{check.depth + 1})"
    log = ax.set_yscale if axis == "row" else ax.set_xscale
    log("log", base=2)
    (ax.set_ylim if axis == "row" else ax.set_xlim)(approx_float(floor), 1)
    (ax.set_xlim if axis == "row" else ax.set_ylim)(0, 1)
    ax.set_ylabel(label if axis == "row" else "net row m (grid y): the u direction")
    ax.set_xlabel("net column n (grid x)" if axis == "row" else label)
    ax.set_title(f"{check.coordinate} check, {name} on a log scale: one band per depth")
    return True


def _depth_table(ax, checks):
    """A text panel: the leaves of the given checks per depth (where no log-scale view is drawn)."""
    counts = {}
    for c in checks:
        for leaf in c.leaves:
            counts[(leaf.depth, c.coordinate)] = counts.get((leaf.depth, c.coordinate), 0) + 1
    depths = sorted({d for d, _ in counts})
    lines = [f"patch {checks[0].patch}: leaves per depth", "", "depth" + "".join(f"{c.coordinate + ' check':>10}"
                                                                               for c in checks)]
    lines += [f"{d:>5}" + "".join(f"{counts.get((d, c.coordinate), 0):>10}" for c in checks) for d in depths]
    lines += ["total" + "".join(f"{len(c.leaves):>10}" for c in checks)]
    ax.axis("off")
    ax.text(0.5, 0.5, "\n".join(lines), ha="center", va="center", transform=ax.transAxes, color="#303030",
            family="DejaVu Sans Mono")


def draw_quadtree(fig, data, patch=None):
    """The recorded quadtrees: per coordinate x / y one panel with the 12 faces at their grid place
    (or one patch, x and y side by side, with ``patch``, and below each check of depth >= 3 the
    same leaves with the distance from the edge its deepest leaves lie along on a log scale),
    leaves coloured by depth."""
    scheme, N, checks, cap = data.scheme, data.N, data.checks, data.colour_cap
    if patch is not None:
        checks = [c for c in checks if c.patch == patch]
    origins = {c.patch: ((0, 0) if patch is not None else c.patch) for c in checks}
    cmap, norm = depth_colours(cap)
    out = {}
    grid = fig.subplots(2, 2, gridspec_kw={"height_ratios": [1.25, 1]}) if patch is not None else [fig.subplots(1, 2)]
    for col, coord in enumerate(("x", "y")):
        ax = grid[0][col]
        mine = [c for c in checks if c.coordinate == coord]
        out[coord] = _draw_checks(ax, mine, coord, origins, cmap, norm)
        _face_axes(ax, origins, patch is not None)
        leaves = sum(len(c.leaves) for c in mine)
        fails = sum(leaf.fails for c in mine for leaf in c.leaves)
        depth = max((c.depth for c in mine), default=0)
        noun = "check" if len(mine) == 1 else "checks"
        ax.set_title(f"{coord} {noun}: {leaves} {'leaf' if leaves == 1 else 'leaves'}, depth {depth}" +
                     (f", {fails} failing" if fails else ""))
        if patch is not None and not (mine[0].depth >= 3 and _edge_panel(grid[1][col], mine[0], cmap, norm)):
            _depth_table(grid[1][col], checks)
    _depth_bar(fig, [ax for row in grid for ax in row], cmap, norm, cap, "quadtree depth of the leaf")
    what = f"patch {patch}" if patch is not None else "the 24 checks"
    fig.suptitle(f"{scheme}, N = {N}: Condition 5.a quadtrees, {what}")
    return out


# ------------------------------------------------------------------------ trends

def draw_trends(fig, rows, title):
    """Per scheme against N: the bound on the other eigenvalues, 1/4 minus it (log), the depth and the
    leaves (log)."""
    schemes = sorted({r["scheme"] for r in rows})
    (a, b), (c, d) = fig.subplots(2, 2, sharex=True)
    out = {}
    for k, name in enumerate(schemes):
        mine = sorted((r for r in rows if r["scheme"] == name), key=lambda r: r["N"])
        Ns = [r["N"] for r in mine]
        style = {"color": SCHEME_COLOURS[k % len(SCHEME_COLOURS)], "marker": _SCHEME_MARKERS[k % len(_SCHEME_MARKERS)],
                 "ms": 7 - 1.5 * (k % 3), "mfc": "none" if k % 3 == 0 else SCHEME_COLOURS[k % len(SCHEME_COLOURS)],
                 "lw": 1.0, "label": name}
        a.plot(Ns, [approx_float(r["bound"]) for r in mine], **style)
        gaps = [(r["N"], Fraction(1, 4) - r["bound"]) for r in mine]
        b.plot([n for n, g in gaps if g > 0], [approx_float(g) for n, g in gaps if g > 0], **style)
        c.plot(Ns, [r["depth"] for r in mine], **style)
        d.plot(Ns, [r["leaves"] for r in mine], **style)
        out[name] = Ns
    a.axhline(0.25, color="black", ls=":", lw=0.9, label="1/4")
    a.set_ylabel("bound on |other eigenvalues|")
    a.set_title("bound on the other eigenvalues (max_other_modulus)", fontsize="medium")
    b.set_yscale("log")
    b.set_ylabel("1/4 - bound")
    b.set_title("its approach to 1/4 (log scale; only where bound < 1/4)", fontsize="medium")
    c.set_ylabel("Condition 5.a depth")
    c.set_title("Condition 5.a depth (max over the 24 checks)", fontsize="medium")
    d.set_yscale("log")
    d.set_ylabel("leaves (24 quadtrees)")
    d.set_title("Condition 5.a leaves (log scale)", fontsize="medium")
    for ax in (a, b, c, d):
        ax.grid(True, lw=0.3, alpha=0.6)
    for ax in (c, d):
        ax.set_xlabel("valence N")
    a.legend(fontsize="small", loc="lower right")
    fig.suptitle(title)
    return out
