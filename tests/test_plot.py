"""certify plot: figures drawn from a certificate alone, checked against the certificate's numbers.

The counts are taken from the drawn artists (found by their gid in the figure) and, for SVG, from
the file itself; the expected values are read from the certificate's JSON directly (not through
certify.plot_data), so a decoding or drawing slip shows as a mismatch.
"""

import functools
import io
import json
import shutil
import struct
import sys
import xml.etree.ElementTree as ET
from fractions import Fraction
from pathlib import Path

import pytest

matplotlib = pytest.importorskip("matplotlib")

from certify.check.errors import CheckFailure  # noqa: E402
from certify.model.canonical import content_hash  # noqa: E402
from certify.model.nets import PATCHES  # noqa: E402
from certify.model.topology import INDEX, normalize  # noqa: E402
from certify.plot import INSTALL, STYLE, make_figure, matplotlib_module, plot_main, render_bytes  # noqa: E402
from certify.plot_data import (approx_omega, approx_patch_grid, approx_refine, charmap_data,  # noqa: E402
                               tree_leaves)

ROOT = Path(__file__).resolve().parent.parent
CERTS = ROOT / "certificates"
SAMPLES = {3: CERTS / "li-ma-bao" / "N003.json", 5: CERTS / "novara-romani" / "N005.json",
           6: CERTS / "deng-ma" / "N006.json", 45: CERTS / "deng-ma" / "N045.json"}
SMALL = (640, 400)
SVG = "{http://www.w3.org/2000/svg}"


@functools.lru_cache(maxsize=None)
def _content_text(N):
    return SAMPLES[N].read_text()


def content(N):
    return json.loads(_content_text(N))["certificate"]


def drawn(kind, source, **kw):
    """(figure, drawn artists) in the fixed style."""
    with matplotlib_module().rc_context(STYLE):
        return make_figure(kind, source, size=SMALL, dpi=50, **kw)


@functools.lru_cache(maxsize=None)
def figure(kind, N):
    """The figure of a sample certificate, drawn once for the module (read only)."""
    return drawn(kind, content(N))[0]


@functools.lru_cache(maxsize=None)
def rendered(kind, N, fmt):
    """The file bytes of a sample certificate's figure, rendered once for the module."""
    return render_bytes(kind, SAMPLES[N], fmt, size=SMALL, dpi=50)


def by_gid(fig, gid):
    found = fig.findobj(lambda a: a.get_gid() == gid)
    assert len(found) == 1, gid
    return found[0]


def png_size(data):
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    return struct.unpack(">II", data[16:24])


def png_pixels(data):
    from matplotlib.image import imread
    return imread(io.BytesIO(data), format="png")


def svg_marks(data, gid):
    """The marks drawn in the SVG group of the given id (markers as <use>, else <path>)."""
    root = ET.fromstring(data)
    group = next(g for g in root.iter(f"{SVG}g") if g.get("id") == gid)
    uses = sum(1 for _ in group.iter(f"{SVG}use"))
    return uses or sum(1 for _ in group.iter(f"{SVG}path"))


# ------------------------------------------------------------------------ every kind, PNG and SVG

@pytest.mark.parametrize("N", sorted(SAMPLES))
@pytest.mark.parametrize("kind", ["charmap", "spectrum", "quadtree"])
def test_png_is_drawn_at_the_requested_size(kind, N):
    data = rendered(kind, N, "png")
    assert png_size(data) == SMALL
    pixels = png_pixels(data)
    assert pixels.shape[:2] == (SMALL[1], SMALL[0])
    ink = (pixels[..., :3].min(axis=2) < 0.9).mean()        # fraction of pixels that are not near-white
    assert 0.03 < ink < 0.9, ink
    assert len({tuple(p) for p in pixels.reshape(-1, pixels.shape[2])[::97].round(2).tolist()}) > 10


@pytest.mark.parametrize("N", [3, 45])
@pytest.mark.parametrize("kind", ["charmap", "spectrum", "quadtree"])
def test_svg_has_the_requested_size_and_the_title(kind, N):
    data = rendered(kind, N, "svg")
    root = ET.fromstring(data)
    assert (root.get("width"), root.get("height")) == (f"{SMALL[0] * 72 / 50:g}pt", f"{SMALL[1] * 72 / 50:g}pt")
    assert b"<dc:date>" not in data
    title = figure(kind, N).get_suptitle()
    assert title.startswith(f"{content(N)['scheme']['name']}, N = {N}:")


def test_same_input_same_bytes():
    for kind, N, fmt in (("spectrum", 5, "png"), ("spectrum", 3, "svg"), ("quadtree", 45, "svg"), ("spectrum", 5, "pdf")):
        assert rendered(kind, N, fmt) == render_bytes(kind, SAMPLES[N], fmt, size=SMALL, dpi=50), (kind, fmt)


# ------------------------------------------------------------------------ spectrum

def recorded_multiplicity(c):
    """Eigenvalues counted with multiplicity, straight from the JSON (exact roots, factor roots)."""
    exact = sum(r["multiplicity"] for b in c["spectrum"]["blocks"] for r in b["exact_roots"])
    enclosed = sum(f["degree"] * f["multiplicity"] for b in c["spectrum"]["blocks"] for f in b["factors"])
    return exact, enclosed


@pytest.mark.parametrize("N", sorted(SAMPLES))
def test_spectrum_draws_every_eigenvalue_with_multiplicity(N):
    c = content(N)
    exact, enclosed = recorded_multiplicity(c)
    assert exact + enclosed == 43 * N
    fig = figure("spectrum", N)
    for panel in ("eigen", "plane"):
        assert len(by_gid(fig, f"{panel}-exact").get_offsets()) == exact
        assert len(by_gid(fig, f"{panel}-enclosed").get_offsets()) == enclosed
    # the moduli drawn are the recorded ones: 1 once (block 0), 1/2 twice (blocks 1 and N-1)
    ys = sorted(y for _, y in by_gid(fig, "eigen-exact").get_offsets())
    assert ys.count(1.0) == 1 and ys.count(0.5) == 2
    # every copy of block nu's eigenvalues is drawn within 0.45 of nu
    xs = [x for gid in ("eigen-exact", "eigen-enclosed") for x, _ in by_gid(fig, gid).get_offsets()]
    assert all(abs(x - round(x)) <= 0.45 and 0 <= round(x) < N for x in xs)
    assert sum(1 for x in xs if round(x) == 0) == 43


def test_spectrum_svg_holds_one_mark_per_eigenvalue():
    c = content(3)
    exact, enclosed = recorded_multiplicity(c)
    data = rendered("spectrum", 3, "svg")
    assert svg_marks(data, "eigen-exact") == exact and svg_marks(data, "eigen-enclosed") == enclosed


def test_spectrum_disc_centres_are_the_recorded_midpoints():
    c = content(6)
    fig = figure("spectrum", 6)
    got = sorted((float(x), float(y)) for x, y in by_gid(fig, "plane-enclosed").get_offsets())
    want = []
    for b in c["spectrum"]["blocks"]:
        for f in b["factors"]:
            for d in f["discs"]:
                re, im = (m * 2.0 ** e for m, e in (d["centre"]["re"]["mid"], d["centre"]["im"]["mid"]))
                want += [(re, im)] * f["multiplicity"]
    assert len(got) == len(want) > 0
    assert max(abs(complex(*a) - complex(*b)) for a, b in zip(got, sorted(want))) < 1e-12


# ------------------------------------------------------------------------ quadtrees

def test_tree_leaves_follow_the_child_order():
    leaves = tree_leaves("10000")
    assert [(lf.depth, lf.row, lf.col) for lf in leaves] == [(1, 0, 0), (1, 0, 1), (1, 1, 0), (1, 1, 1)]
    deep = tree_leaves("1" + "0" * 3 + "1x000")        # child 3 (rows high, columns high) split again
    assert [(lf.depth, lf.row, lf.col, lf.fails) for lf in deep][3:] == \
        [(2, 2, 2, True), (2, 2, 3, False), (2, 3, 2, False), (2, 3, 3, False)]
    assert sum((b[1] - b[0]) * (b[3] - b[2]) for b in (lf.box() for lf in deep)) == 1
    for bad in ("1000", "00", "102000", "", "1" * 50):
        with pytest.raises(CheckFailure):
            tree_leaves(bad, "t")


@pytest.mark.parametrize("N", sorted(SAMPLES))
def test_quadtree_draws_the_recorded_leaves(N):
    c = content(N)
    fig = figure("quadtree", N)
    for coord in ("x", "y"):
        checks = [q for q in c["regularity"]["checks"] if q["coordinate"] == coord]
        recorded = sum(q["leaves"] for q in checks)
        assert recorded == sum(q["tree"].count("0") + q["tree"].count("x") for q in checks)
        coll = by_gid(fig, f"leaves-{coord}")
        assert len(coll.get_paths()) == recorded
        assert len(by_gid(fig, f"failing-{coord}").get_paths()) == 0
        # the leaves tile the 12 faces: total area 12 (to float rounding), depths as recorded
        area = sum(abs((p.vertices[2] - p.vertices[0]).prod()) for p in coll.get_paths())
        assert abs(area - 12) < 1e-9
        assert int(max(coll.get_array())) == max(q["depth"] for q in checks)


def test_quadtree_of_one_patch_and_a_failing_leaf():
    c = content(45)
    q = next(q for q in c["regularity"]["checks"] if q["patch"] == [2, 0] and q["coordinate"] == "x")
    fig, _ = drawn("quadtree", c, patch=(2, 0))
    assert len(by_gid(fig, "leaves-x").get_paths()) == q["leaves"] and q["depth"] == 9
    assert len(by_gid(fig, "edge-x").get_paths()) == q["leaves"]          # the log-scale view, same leaves
    forged = json.loads(json.dumps(c))
    y = next(q for q in forged["regularity"]["checks"] if q["patch"] == [2, 0] and q["coordinate"] == "y")
    y["tree"], y["passed"] = "1x0x0", False
    fig, _ = drawn("quadtree", forged)
    assert len(by_gid(fig, "failing-y").get_paths()) == 2
    assert "2 failing" in fig.axes[1].get_title()


# ------------------------------------------------------------------------ charmap

@pytest.mark.parametrize("N", sorted(SAMPLES))
def test_charmap_draws_12_N_patches_coloured_by_depth(N):
    c = content(N)
    fig = figure("charmap", N)
    coll = by_gid(fig, "patches")
    assert len(coll.get_paths()) == 12 * N
    depth = {(tuple(q["patch"]), q["coordinate"]): q["depth"] for q in c["regularity"]["checks"]}
    want = [max(depth[(p, "x")], depth[(p, "y")]) for _ in range(N) for p in PATCHES]
    assert list(coll.get_array()) == want


def test_patches_interpolate_the_mesh():
    """The 4-point rule is interpolatory: each patch's corners are the mesh points of its face."""
    data = charmap_data(content(5))
    for (a, b) in PATCHES:
        grid = approx_patch_grid(data.points, data.N, (a, b), 1, 3)
        assert len(grid) == len(grid[0]) == 9
        for (m, n), (x, y) in (((0, 0), (a, b)), ((-1, -1), (a + 1, b + 1)), ((0, -1), (a + 1, b)),
                               ((-1, 0), (a, b + 1))):
            k, p = normalize(x, y)
            want = 0j if p == (0, 0) else approx_omega(data.N, 1 + k) * data.points[INDEX[p]]
            assert abs(grid[m][n] - want) < 1e-12


def test_four_point_rule_reproduces_cubics():
    f = lambda t: 2 * t ** 3 - t ** 2 + 3 * t - 5       # noqa: E731
    fine = approx_refine([Fraction(f(t)) for t in range(6)])
    assert fine == [Fraction(f(Fraction(t, 2))) for t in range(2, 9)]


# ------------------------------------------------------------------------ trends

def test_trends_draw_each_scheme_against_N(tmp_path):
    for scheme, N in (("li-ma-bao", 3), ("li-ma-bao", 7), ("deng-ma", 5), ("deng-ma", 8), ("novara-romani", 6)):
        (tmp_path / scheme).mkdir(exist_ok=True)
        shutil.copy(CERTS / scheme / f"N{N:03d}.json", tmp_path / scheme)
    fig, lines = drawn("trends", tmp_path)
    assert lines == {"deng-ma": [5, 8], "li-ma-bao": [3, 7], "novara-romani": [6]}
    bound_axes = fig.axes[0]
    lmb = next(ln for ln in bound_axes.get_lines() if ln.get_label() == "li-ma-bao")
    want = [float(json.loads((tmp_path / "li-ma-bao" / f"N{N:03d}.json").read_text())["certificate"]["summary"]
                  ["max_other_modulus"]) for N in (3, 7)]
    assert list(lmb.get_ydata()) == want
    assert plot_main([str(tmp_path), "--kind", "trends", "-o", str(tmp_path / "t.png"), "--size", "500x300"]) == 0
    assert png_size((tmp_path / "t.png").read_bytes()) == (500, 300)


# ------------------------------------------------------------------------ command line and bad input

def run(args, capsys):
    rc = plot_main([str(a) for a in args])
    err = capsys.readouterr().err
    return rc, err


def test_cli_writes_each_format(tmp_path, capsys):
    for ext, options in (("png", ["--kind", "charmap", "--zoom", "0.3", "--size", "500x300"]),
                         ("svg", ["--kind", "quadtree", "--patch", "2,0", "--size", "800x700"]),
                         ("pdf", ["--kind", "spectrum", "--dpi", "80"])):
        out = tmp_path / f"c.{ext}"
        assert run([SAMPLES[5], *options, "-o", out], capsys) == (0, "")
        assert out.stat().st_size > 1000
    assert png_size((tmp_path / "c.png").read_bytes()) == (500, 300)
    assert ET.fromstring((tmp_path / "c.svg").read_bytes()).get("width") == f"{800 * 72 / 100:g}pt"
    assert (tmp_path / "c.pdf").read_bytes().startswith(b"%PDF")


def corrupted(tmp_path):
    bad = tmp_path / "N005.json"
    text = SAMPLES[5].read_text()
    bad.write_text(text.replace('"leaves":24', '"leaves":25', 1))
    return bad


def forged(tmp_path, edit):
    """A re-hashed certificate whose content was edited by edit(content)."""
    doc = json.loads(SAMPLES[5].read_text())
    edit(doc["certificate"])
    doc["content_sha256"] = content_hash(doc["certificate"])
    path = tmp_path / "forged" / "N005.json"
    path.parent.mkdir(exist_ok=True)
    path.write_text(json.dumps(doc))
    return path


@pytest.mark.parametrize("case", ["missing", "corrupted", "kind", "folder", "format", "size", "patch", "zoom",
                                  "two files", "forged disc", "forged tree", "forged ball"])
def test_bad_input_is_one_line_and_exit_2(case, tmp_path, capsys):
    out = tmp_path / "f.png"
    args = {
        "missing": lambda: [tmp_path / "none.json", "--kind", "spectrum", "-o", out],
        "corrupted": lambda: [corrupted(tmp_path), "--kind", "spectrum", "-o", out],
        "kind": lambda: [SAMPLES[5], "--kind", "sigma", "-o", out],
        "folder": lambda: [CERTS / "deng-ma", "--kind", "charmap", "-o", out],
        "format": lambda: [SAMPLES[5], "--kind", "spectrum", "-o", tmp_path / "f.jpg"],
        "size": lambda: [SAMPLES[5], "--kind", "spectrum", "-o", out, "--size", "12x"],
        "patch": lambda: [SAMPLES[5], "--kind", "quadtree", "-o", out, "--patch", "0,0"],
        "zoom": lambda: [SAMPLES[5], "--kind", "spectrum", "-o", out, "--zoom", "0.5"],
        "two files": lambda: [SAMPLES[5], SAMPLES[3], "--kind", "spectrum", "-o", out],
        "forged disc": lambda: [forged(tmp_path, lambda c: c["spectrum"]["blocks"][1]["factors"][0]["discs"][0]["radius"]
                               .update(mid=[-5, -3])), "--kind", "spectrum", "-o", out],
        "forged tree": lambda: [forged(tmp_path, lambda c: c["regularity"]["checks"][3].update(tree="10")),
                        "--kind", "quadtree", "-o", out],
        "forged ball": lambda: [forged(tmp_path, lambda c: c["regularity"]["eigenvector"]["balls"][4]["re"]
                               .update(mid=[1, "2"])), "--kind", "charmap", "-o", out],
    }[case]()
    rc, err = run(args, capsys)
    assert rc == 2
    assert err.count("\n") == 1 and err.startswith("certify plot: error: "), err
    assert not out.exists()


def test_without_matplotlib_one_line_and_exit_2(monkeypatch, capsys, tmp_path):
    monkeypatch.setitem(sys.modules, "matplotlib", None)        # import matplotlib raises ImportError
    rc, err = run([SAMPLES[5], "--kind", "spectrum", "-o", tmp_path / "f.png"], capsys)
    assert (rc, err) == (2, INSTALL + "\n")
    assert INSTALL == "certify plot: matplotlib is not installed; pip install 'certify[plot]'"


def test_drawn_reports_a_missing_matplotlib_and_an_unwritable_file(capsys):
    """certify.plot.drawn, the figure option of certify threshold and certify family: 0 when the figure is
    written; 2 and one line naming the problem otherwise."""
    from certify.plot import MissingMatplotlib, drawn

    def missing():
        raise MissingMatplotlib("matplotlib is not installed")

    def unwritable():
        raise PermissionError(13, "Permission denied")
    assert drawn(lambda: None, "f.png") == 0 and capsys.readouterr().err == ""
    assert drawn(missing, "f.png") == 2
    assert capsys.readouterr().err == "certify: error: matplotlib is not installed\n"
    assert drawn(unwritable, "/x/f.png", prog="certify family") == 2
    assert capsys.readouterr().err == "certify family: error: /x/f.png: Permission denied\n"
