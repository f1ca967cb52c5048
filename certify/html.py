"""``certify report DIR --format html -o FILE``: one self-contained HTML page for an archive.

The page (:func:`render_html`) holds, with no reference to anything outside it (no network, no
external CSS or JavaScript; figures are embedded as base64 PNG ``data:`` URIs, the style sheet is
inline):

1. a header naming the folders read, the number of certificates and how many are certified;
2. the table of every certificate (the rows of :func:`certify.report.report_rows`: scheme, N,
   subdominant eigenvalue, bound on the rest, multiplicity of 1/4, Condition 5.a depth and
   leaves, status), each row linked to its valence's section;
3. the archive trends (:mod:`certify.plot`, ``--kind trends``);
4. per scheme, per valence a collapsible ``<details>`` section: the summary, the claims (name, the
   paper's condition, result, reason) and, for the valences chosen by ``figures``, the charmap,
   spectrum and quadtree figures (those sections are open, the others closed).

Which valences get figures (``figures``): ``"default"`` = N = 3, 6 and the largest N of each
scheme, and every certificate that is not certified (about a dozen valences for the shipped
archive: the page is then written in well under a minute and is a few MB); ``"all"`` = every
certificate (2-3 s of drawing each, several minutes and tens of MB for the shipped archive);
``"none"``; or valences such as ``"3,5,50"`` (every scheme).  The figures are small (about
1000 px wide at 72 dpi).  Without matplotlib the page is written without figures, and says so.

Everything is read from the hash-checked certificate files (envelope and content hash; the claims
are not replayed: the page says so and points to ``certify verify``).  Bad input (a missing path,
a corrupt certificate, a bad ``figures`` value) raises :class:`certify.report.InputError` naming
the file.  The file is written atomically (:func:`certify.certificate.write_atomic_text`).
"""

import base64
import contextlib
import html
import os
import sys
from pathlib import Path

from .certificate import write_atomic_text
from .check.pool import process_pool
from .plot_data import PlotError, read_certificate
from .report import InputError, OneLineParser, certificate_files, row_of

__all__ = ["FIGURE_KINDS", "DEFAULT_VALENCES", "FIGURE_DPI", "FIGURE_SIZES", "figure_valences", "render_html",
           "html_page", "html_main"]

FIGURE_KINDS = ("charmap", "spectrum", "quadtree")
DEFAULT_VALENCES = (3, 6)
FIGURE_DPI = 72
FIGURE_LEVELS = 3            # charmap refinement levels in the page (9 x 9 points per patch)
FIGURE_SIZES = {"charmap": (1000, 500), "spectrum": (1000, 480), "quadtree": (1000, 530), "trends": (1100, 720)}
_COLUMNS = (("scheme", "scheme"), ("N", "N"), ("subdominant eigenvalue", "subdominant"),
            ("bound on the rest", "max_other_modulus"), ("multiplicity of 1/4", "eta_multiplicity"),
            ("Condition 5.a depth", "condition_5a_depth"), ("leaves", "condition_5a_leaves"), ("status", "status"))
_CSS = """
body { font-family: "DejaVu Sans", Verdana, sans-serif; margin: 1.5em 2em; color: #1a1a1a; max-width: 1150px; }
h1 { font-size: 1.5em; margin-bottom: 0.2em; } h2 { font-size: 1.2em; margin-top: 1.6em; border-bottom: 1px solid #ccc; }
p.note { color: #555; font-size: 0.9em; margin-top: 0.2em; }
div.table { max-height: 430px; overflow: auto; border: 1px solid #ccc; }
table { border-collapse: collapse; font-size: 0.85em; width: 100%; }
th, td { padding: 2px 8px; border-bottom: 1px solid #e4e4e4; text-align: left; vertical-align: top; }
th { background: #f0f0f0; position: sticky; top: 0; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
.ok { color: #17702a; font-weight: bold; } .bad { color: #b01c1c; font-weight: bold; } .other { color: #a05a00; font-weight: bold; }
details { margin: 0.3em 0; border: 1px solid #ddd; border-radius: 4px; padding: 0.2em 0.6em; }
details[open] { background: #fcfcfc; } summary { cursor: pointer; }
img { max-width: 100%; height: auto; display: block; margin: 0.5em 0; border: 1px solid #eee; }
"""


def figure_valences(spec, rows):
    """The set of (scheme, N) that get figures for ``figures`` = spec (see the module docstring)."""
    spec = str(spec).strip()
    if spec == "all":
        return {(r["scheme"], r["N"]) for r in rows}
    if spec == "none":
        return set()
    if spec == "default":
        largest = {}
        for r in rows:
            largest[r["scheme"]] = max(largest.get(r["scheme"], 0), r["N"])
        return {(r["scheme"], r["N"]) for r in rows
                if r["N"] in DEFAULT_VALENCES or r["N"] == largest[r["scheme"]] or not r["certified"]}
    try:
        wanted = {int(part) for part in spec.split(",")}
    except ValueError:
        raise InputError(f"--figures: cannot read {spec!r} (default, all, none or valences such as 3,5,50)") from None
    return {(r["scheme"], r["N"]) for r in rows if r["N"] in wanted}


def _esc(value):
    return html.escape(str(value), quote=True)


def _anchor(scheme, N):
    return "v-" + "".join(ch if ch.isalnum() or ch in "-_" else "_" for ch in scheme) + f"-{N}"


def _result_class(result):
    return "ok" if result is True else "bad" if result is False else "other"


def _result_text(result):
    return "true" if result is True else "false" if result is False else str(result)


def _img(data, alt):
    return f'<img alt="{_esc(alt)}" src="data:image/png;base64,{base64.b64encode(data).decode("ascii")}">'


def _table(rows):
    head = "".join(f"<th>{_esc(h)}</th>" for h, _ in _COLUMNS)
    body = []
    for r in rows:
        cells = []
        for _, key in _COLUMNS:
            value = r[key]
            if key == "scheme":
                cells.append(f'<td><a href="#{_anchor(r["scheme"], r["N"])}">{_esc(value)}</a></td>')
            elif key == "status":
                cells.append(f'<td class="{_result_class(r["certified"])}">{_esc(value)}</td>')
            else:
                cells.append(f'<td class="num">{_esc(value)}</td>' if key != "subdominant" else f"<td>{_esc(value)}</td>")
        body.append("<tr>" + "".join(cells) + "</tr>")
    return f'<div class="table"><table><thead><tr>{head}</tr></thead><tbody>\n' + "\n".join(body) + \
        "\n</tbody></table></div>"


def _claims(content):
    """The claims table of one certificate (name, condition, result, reason), every field escaped."""
    claims = content.get("claims")
    if not isinstance(claims, list):
        return '<p class="note">no claims recorded</p>'
    lines = ["<table><thead><tr><th>claim</th><th>checks</th><th>result</th><th>reason</th></tr></thead><tbody>"]
    for c in claims:
        if not isinstance(c, dict):
            continue
        result = c.get("result")
        lines.append(f'<tr><td title="{_esc(c.get("method", ""))}">{_esc(c.get("name", "?"))}</td>'
                     f'<td>{_esc(c.get("checks", ""))}</td>'
                     f'<td class="{_result_class(result)}">{_esc(_result_text(result))}</td>'
                     f'<td>{_esc(c.get("reason", ""))}</td></tr>')
    lines.append("</tbody></table>")
    return "\n".join(lines)


def _details(content):
    """The parts of a valence's section that come from its content: a note (field, tool, scheme
    hash) and the claims table."""
    scheme = content.get("scheme") if isinstance(content.get("scheme"), dict) else {}
    tool = content.get("tool") if isinstance(content.get("tool"), dict) else {}
    field = content.get("field") if isinstance(content.get("field"), dict) else {}
    meta = f'<p class="note">field Q(zeta_{_esc(field.get("M", "?"))}), tool {_esc(tool.get("name", "?"))} ' \
           f'{_esc(tool.get("version", "?"))}, scheme definition sha256 {_esc(str(scheme.get("sha256", ""))[:16])}...</p>'
    return meta + "\n" + _claims(content)


def _section(row, details, figures):
    """The <details> section of one valence: summary line, details, figures (a list of PNG bytes)."""
    summary = f'{_esc(row["scheme"])}, N = {row["N"]}: <span class="{_result_class(row["certified"])}">' \
              f'{_esc(row["status"])}</span>; subdominant {_esc(row["subdominant"])}, bound on the rest ' \
              f'{_esc(row["max_other_modulus"])}, Condition 5.a depth {row["condition_5a_depth"]} ' \
              f'({row["condition_5a_leaves"]} leaves)' + (" &mdash; with figures" if figures else "")
    images = "\n".join(_img(data, f"{kind} figure") for kind, data in zip(FIGURE_KINDS, figures or ()))
    opened = " open" if figures else ""
    return (f'<details id="{_anchor(row["scheme"], row["N"])}"{opened}><summary>{summary}</summary>\n{details}\n'
            f'{images}\n</details>')


def _draw(kind, source):
    """PNG bytes of one figure in the page's size and dpi (matplotlib present)."""
    from .plot import render_bytes
    return render_bytes(kind, source, "png", size=FIGURE_SIZES[kind], dpi=FIGURE_DPI,
                        levels=FIGURE_LEVELS if kind == "charmap" else None)


def _read_task(file):
    """(report row, section details) of one certificate file (a worker's task)."""
    return row_of(file), _details(read_certificate(file))


def _figures_task(file):
    """[charmap, spectrum, quadtree] PNG bytes of one certificate file (a worker's task)."""
    content = read_certificate(file)
    return [_draw(kind, content) for kind in FIGURE_KINDS]


def _have_matplotlib():
    from .plot import MissingMatplotlib, matplotlib_module
    try:
        matplotlib_module()
    except MissingMatplotlib:
        return False
    return True


def _map(pool, fn, items):
    """fn over items, in the pool when there is one (in order)."""
    return pool.map(fn, items, chunksize=4) if pool is not None else [fn(x) for x in items]


def html_page(paths, figures="default", jobs=None):
    """The HTML text of the archive page of paths (folders or certificate files).

    jobs: processes reading the certificates and drawing the per-valence figures (default: 2 where
    there are 2 or more CPUs, else 1)."""
    paths = [paths] if isinstance(paths, (str, Path)) else list(paths)
    if not paths:
        raise InputError("no path given")
    files = [file for path in paths for file in certificate_files(path)]
    jobs = jobs or min(2, os.cpu_count() or 1)
    drawn = _have_matplotlib()
    try:
        with contextlib.ExitStack() as stack:
            pool = stack.enter_context(process_pool(jobs)) if jobs > 1 and len(files) > 1 else None
            read = dict(zip(files, _map(pool, _read_task, files)))
            keyed = sorted(((read[f][0], f) for f in files), key=lambda rf: (rf[0]["scheme"], rf[0]["N"], str(rf[1])))
            rows = [row for row, _ in keyed]           # the order of certify.report.report_rows
            chosen = figure_valences(figures, rows)
            todo = [file for row, file in keyed if drawn and (row["scheme"], row["N"]) in chosen]
            pending = pool.map_async(_figures_task, todo, chunksize=1) if pool is not None else None
            trends = _img(_draw("trends", rows), "trends figure") if drawn else ""
            done = pending.get() if pending is not None else [_figures_task(file) for file in todo]
    except PlotError as exc:
        raise InputError(str(exc)) from None
    figs = dict(zip(todo, done))
    sections = []
    for scheme in dict.fromkeys(row["scheme"] for row in rows):
        sections.append(f"<h2>{_esc(scheme)}</h2>")
        sections += [_section(row, read[file][1], figs.get(file)) for row, file in keyed if row["scheme"] == scheme]
    return _page(paths, rows, trends, sections, drawn, len(todo))


def _page(paths, rows, trends, sections, drawn, n_figures):
    certified = sum(r["certified"] for r in rows)
    where = ", ".join(str(p) for p in paths)
    fig_note = (f"Figures (characteristic map, spectrum, Condition 5.a quadtrees) are embedded for {n_figures} "
                "valences (their sections are open; the others hold the claims). " if drawn else
                "matplotlib is not installed (pip install 'certify[plot]'): the page has no figures. ")
    return "\n".join([
        "<!DOCTYPE html>", '<html lang="en"><head><meta charset="utf-8">',
        f"<title>certify archive: {_esc(where)}</title>", f"<style>{_CSS}</style></head><body>",
        f"<h1>certify archive: {_esc(where)}</h1>",
        f'<p class="note">{len(rows)} certificates, {certified} certified. Read from the hash-checked certificate '
        "files; the claims are not replayed here (<code>certify verify</code> does that). " + _esc(fig_note) + "</p>",
        "<h2>Every certificate</h2>", _table(rows),
        "<h2>Trends across the archive</h2>" + (trends or '<p class="note">no figures</p>'),
        '<h2>Per valence</h2><p class="note">Each section: the summary, the claims with their results and reasons '
        "(hover over a claim's name for its method), and, where drawn, its figures.</p>",
        *sections, "</body></html>", ""])


def render_html(paths, out, figures="default", jobs=None):
    """Write the HTML page of paths (folders or certificate files) to the file out, atomically.

    Returns {'certificates': rows, 'figures': valences with figures, 'bytes': size of the page}.
    Raises :class:`certify.report.InputError` on bad input.
    """
    text = html_page(paths, figures, jobs)
    write_atomic_text(out, text)
    rows = text.count("<tr><td><a href=")
    return {"certificates": rows, "figures": text.count('alt="charmap figure"'), "bytes": len(text.encode())}


class _Parser(OneLineParser):
    error_class = InputError


def html_main(argv):
    """``python -m certify.html DIR... -o FILE [--figures default|all|none|3,5,50] [--jobs J]``; exit status 0 or 2."""
    p = _Parser(prog="certify report --format html", description="One self-contained HTML page for an archive.")
    p.add_argument("paths", nargs="+", metavar="DIR")
    p.add_argument("-o", "--output", required=True, metavar="FILE")
    p.add_argument("--figures", default="default", help="default, all, none, or valences such as 3,5,50")
    p.add_argument("--jobs", type=int, default=None, help="processes drawing figures (default: 2, or 1 on one CPU)")
    try:
        args = p.parse_args(argv)
        if args.jobs is not None and not 1 <= args.jobs <= 64:
            raise InputError(f"--jobs: {args.jobs} is outside 1..64")
        render_html(args.paths, args.output, args.figures, args.jobs)
    except SystemExit as exc:
        return 0 if exc.code in (0, None) else 2
    except InputError as exc:
        print(f"certify report: error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"certify report: error: {exc.filename or 'output'}: {exc.strerror or exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(html_main(sys.argv[1:]))
