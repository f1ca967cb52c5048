"""``certify plot CERTIFICATE_OR_DIR --kind KIND -o FILE``: the figures of a certificate or an archive.

Kinds (drawn by :mod:`certify.plot_draw` from the data of :mod:`certify.plot_data`, which reads
the hash-checked certificate alone: recorded exact values, ball midpoints and quadtrees; nothing
is recomputed and no claim is replayed, ``certify verify`` does that):

- ``charmap`` (one certificate): the normalised characteristic mesh of all N sectors (as the
  paper's Fig. 5) and the characteristic map's ring of 12 N patches, each coloured by the
  Condition 5.a depth its x / y check needed (the larger); ``--zoom R`` shows |z| <= R;
- ``spectrum`` (one certificate): every eigenvalue of every block, modulus against nu (as Fig.
  4), exact roots apart from enclosed ones, with the lines 1/2 and 1/4; and the complex plane
  with the circle |z| = 1/4;
- ``quadtree`` (one certificate): the leaves of the 24 recorded quadtrees coloured by depth,
  failing leaves hatched; ``--patch a,b`` draws one patch (x and y side by side);
- ``trends`` (folders or files, several allowed): per scheme against N, the bound on the other eigenvalues and
  its distance to 1/4 (log), the Condition 5.a depth and leaves (log).

The output format is the file's extension: ``.png``, ``.pdf`` or ``.svg``; ``--size WxH`` in
pixels (default 1200x800) at ``--dpi`` (default 100).  Same input, same bytes: the style is fixed
(:data:`STYLE`: the Agg backend, DejaVu Sans, a fixed SVG hash salt) and the files carry no date
(:func:`figure_bytes`).  The file is written atomically.

Bad input (a missing file, a corrupt certificate, an unknown kind or format, a folder where one
certificate is needed, a bad size) prints one line ``certify plot: error: ...`` and returns 2;
without matplotlib (the optional extra ``certify[plot]``) it prints how to install it and returns 2.
"""

import argparse
import io
import sys
from pathlib import Path

from .certificate import write_atomic_bytes
from .plot_data import PlotError, charmap_data, quadtree_data, read_certificate, spectrum_data, trend_rows

__all__ = ["KINDS", "FORMATS", "STYLE", "DEFAULT_SIZE", "DEFAULT_DPI", "MissingMatplotlib", "matplotlib_module", "drawn",
           "make_figure", "figure_bytes", "render", "render_bytes", "parse_size", "plot_main"]

KINDS = ("charmap", "spectrum", "quadtree", "trends")
FORMATS = ("png", "pdf", "svg")
DEFAULT_SIZE = (1200, 800)
SIZES = {"charmap": (1300, 640), "spectrum": (1300, 620), "quadtree": (1200, 640),
         "quadtree-patch": (1200, 1100), "trends": DEFAULT_SIZE}
DEFAULT_DPI = 100
MAX_PIXELS = 10_000           # per side
INSTALL = "certify plot: matplotlib is not installed; pip install 'certify[plot]'"
STYLE = {"font.family": "DejaVu Sans", "font.size": 10, "svg.hashsalt": "certify-figures", "svg.fonttype": "path",
         "path.simplify": False, "axes.titlesize": "medium", "figure.titlesize": "large", "hatch.linewidth": 0.8,
         "image.interpolation": "nearest"}
_METADATA = {"png": {"Software": "certify"},
             "svg": {"Date": None, "Creator": "certify"},
             "pdf": {"CreationDate": None, "ModDate": None, "Creator": "certify", "Producer": "certify"}}


class MissingMatplotlib(ImportError):
    """matplotlib (the optional extra certify[plot]) is not installed."""


def matplotlib_module():
    """matplotlib with the Agg backend selected; MissingMatplotlib when it is not installed."""
    try:
        import matplotlib
        import matplotlib.figure  # noqa: F401
    except ImportError:
        raise MissingMatplotlib(INSTALL) from None
    matplotlib.use("Agg")
    return matplotlib


def _format_of(out):
    fmt = Path(out).suffix.lower().lstrip(".")
    if fmt not in FORMATS:
        raise PlotError(f"{out}: unknown output format {Path(out).suffix or '(none)'!r} (use .png, .pdf or .svg)")
    return fmt


def parse_size(text):
    """'1200x800' -> (1200, 800); PlotError for anything else or a side outside 50..MAX_PIXELS.

    >>> parse_size("1200x800")
    (1200, 800)
    """
    w, sep, h = str(text).lower().partition("x")
    if not sep or not w.isdigit() or not h.isdigit():
        raise PlotError(f"--size: cannot read {text!r} (use WxH in pixels, e.g. 1200x800)")
    size = int(w), int(h)
    if not all(50 <= s <= MAX_PIXELS for s in size):
        raise PlotError(f"--size: {text} is outside 50..{MAX_PIXELS} pixels per side")
    return size


def _data(kind, source):
    """The decoded data of a figure kind from a path (or a content dict for the per-valence kinds)."""
    if kind == "trends":
        return trend_rows(source)
    if not isinstance(source, dict) and Path(source).is_dir():
        raise PlotError(f"{source}: a folder; --kind {kind} needs one certificate file (--kind trends reads folders)")
    content = source if isinstance(source, dict) else read_certificate(source)
    return {"charmap": charmap_data, "spectrum": spectrum_data, "quadtree": quadtree_data}[kind](content)


def _trends_title(rows):
    Ns = sorted({r["N"] for r in rows})
    schemes = ", ".join(sorted({r["scheme"] for r in rows}))
    return f"{len(rows)} certificates ({schemes}), N = {Ns[0]}..{Ns[-1]}"


def make_figure(kind, source, size=None, dpi=DEFAULT_DPI, zoom=None, patch=None, levels=None):
    """(figure, drawn) of one kind: a matplotlib Figure (not attached to pyplot) and the dict of
    drawn artists that :mod:`certify.plot_draw` returns (``levels``: the charmap's refinement
    levels per patch, default :data:`certify.plot_draw.CHARMAP_LEVELS`).  Call inside ``matplotlib.rc_context(STYLE)``
    (as :func:`render_bytes` does) for the fixed style."""
    from matplotlib.figure import Figure

    from . import plot_draw
    if kind not in KINDS:
        raise PlotError(f"unknown kind {kind!r} (one of {', '.join(KINDS)})")
    data = _data(kind, source)
    size = size or SIZES["quadtree-patch" if kind == "quadtree" and patch is not None else kind]
    fig = Figure(figsize=(size[0] / dpi, size[1] / dpi), dpi=dpi, layout="constrained")
    if kind == "charmap":
        drawn = plot_draw.draw_charmap(fig, data, zoom=zoom, levels=levels or plot_draw.CHARMAP_LEVELS)
    elif kind == "spectrum":
        drawn = plot_draw.draw_spectrum(fig, data)
    elif kind == "quadtree":
        if patch is not None and patch not in {c.patch for c in data.checks}:
            raise PlotError(f"--patch {patch[0]},{patch[1]}: not one of the 12 patches (a, b <= 3, max(a, b) >= 2)")
        drawn = plot_draw.draw_quadtree(fig, data, patch=patch)
    else:
        if not data:
            raise PlotError(f"{source}: no certificates")
        drawn = plot_draw.draw_trends(fig, data, _trends_title(data))
    return fig, drawn


def figure_bytes(fig, fmt, dpi=None):
    """The bytes of a figure in fmt ('png', 'pdf', 'svg'), with fixed metadata and no date."""
    buf = io.BytesIO()
    fig.savefig(buf, format=fmt, dpi=dpi or fig.dpi, metadata=dict(_METADATA[fmt]))
    return buf.getvalue()


def render_bytes(kind, source, fmt="png", size=None, dpi=DEFAULT_DPI, zoom=None, patch=None, levels=None):
    """The bytes of one figure, drawn and saved in the fixed style (arguments of :func:`make_figure`)."""
    mpl = matplotlib_module()
    with mpl.rc_context(STYLE):
        fig, _ = make_figure(kind, source, size=size, dpi=dpi, zoom=zoom, patch=patch, levels=levels)
        return figure_bytes(fig, fmt)


def render(kind, source, out, size=None, dpi=DEFAULT_DPI, zoom=None, patch=None):
    """Draw one figure of ``source`` (a certificate file, a folder for 'trends') to the file ``out``
    (format by its extension).  Raises PlotError or MissingMatplotlib."""
    fmt = _format_of(out)
    write_atomic_bytes(out, render_bytes(kind, source, fmt, size=size, dpi=dpi, zoom=zoom, patch=patch))


# ------------------------------------------------------------------------ command line

class _Parser(argparse.ArgumentParser):
    def error(self, message):
        raise PlotError(message)


def _patch(text):
    parts = text.split(",")
    if len(parts) != 2 or not all(p.strip().isdigit() for p in parts):
        raise PlotError(f"--patch: cannot read {text!r} (use a,b, e.g. 2,0)")
    return int(parts[0]), int(parts[1])


def _zoom(text):
    try:
        value = float(text)
    except ValueError:
        raise PlotError(f"--zoom: cannot read {text!r} (a radius R > 0)") from None
    if not 0 < value < 1e6:
        raise PlotError(f"--zoom: {text} is not a radius R > 0")
    return value


def _parser():
    p = _Parser(prog="certify plot", description=(
        "Figures of a certificate (charmap, spectrum, quadtree) or of a folder of certificates (trends), "
        "drawn from the recorded data alone (hash-checked; `certify verify` replays the claims)."))
    p.add_argument("paths", nargs="+", metavar="CERTIFICATE_OR_DIR",
                   help="one certificate (charmap, spectrum, quadtree); folders or files (trends)")
    p.add_argument("--kind", required=True, help="charmap, spectrum, quadtree or trends")
    p.add_argument("-o", "--output", required=True, metavar="FILE", help="the figure: .png, .pdf or .svg")
    p.add_argument("--size", default=None, help="WxH in pixels (default: charmap 1300x640, spectrum 1300x620, "
                   "quadtree 1200x640 (1200x1100 with --patch), trends 1200x800)")
    p.add_argument("--dpi", type=int, default=DEFAULT_DPI, help="dots per inch (default 100)")
    p.add_argument("--zoom", default=None, help="charmap: show |z| <= R around the extraordinary point")
    p.add_argument("--patch", default=None, help="quadtree: one patch a,b (x and y side by side)")
    return p


def _run(argv):
    args = _parser().parse_args(argv)
    if args.kind not in KINDS:
        raise PlotError(f"unknown kind {args.kind!r} (one of {', '.join(KINDS)})")
    if not 10 <= args.dpi <= 1000:
        raise PlotError(f"--dpi: {args.dpi} is outside 10..1000")
    for option, kinds in (("zoom", ("charmap",)), ("patch", ("quadtree",))):
        if getattr(args, option) is not None and args.kind not in kinds:
            raise PlotError(f"--{option} applies to --kind {kinds[0]} only")
    size, fmt = parse_size(args.size) if args.size else None, _format_of(args.output)
    for path in args.paths:
        if not Path(path).exists():
            raise PlotError(f"{path}: no such file or folder")
    if args.kind != "trends" and len(args.paths) != 1:
        raise PlotError(f"--kind {args.kind} draws one certificate; {len(args.paths)} paths given")
    matplotlib_module()
    source = args.paths if args.kind == "trends" else args.paths[0]
    data = render_bytes(args.kind, source, fmt, size=size, dpi=args.dpi,
                        zoom=_zoom(args.zoom) if args.zoom is not None else None,
                        patch=_patch(args.patch) if args.patch is not None else None)
    write_atomic_bytes(args.output, data)
    return 0


def drawn(draw, path, prog="certify"):
    """Run ``draw()``, which writes a figure to ``path``: 0, or 2 after one line on standard error when
    matplotlib is missing or the file cannot be written (the figure options of the subcommands)."""
    try:
        draw()
    except MissingMatplotlib as exc:
        print(f"{prog}: error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"{prog}: error: {path}: {exc.strerror or exc}", file=sys.stderr)
        return 2
    return 0


def plot_main(argv):
    """``certify plot CERTIFICATE_OR_DIR --kind KIND -o FILE [--size WxH] [--dpi D] [--zoom R]
    [--patch a,b]``; returns the exit status (0, or 2 with one line on standard error)."""
    try:
        return _run(argv)
    except SystemExit as exc:          # --help
        return 0 if exc.code in (0, None) else 2
    except MissingMatplotlib:
        print(INSTALL, file=sys.stderr)
        return 2
    except PlotError as exc:
        print(f"certify plot: error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"certify plot: error: {exc.filename or _args_output(argv)}: {exc.strerror or exc}", file=sys.stderr)
        return 2


def _args_output(argv):
    """The -o value of argv, for a message (or 'output')."""
    for flag in ("-o", "--output"):
        if flag in argv[:-1]:
            return argv[argv.index(flag) + 1]
    return "output"


if __name__ == "__main__":
    sys.exit(plot_main(sys.argv[1:]))
