"""``certify report DIR``: the table of an archive, one row per certificate, in Markdown, LaTeX,
CSV or JSON.

Each row is read from a certificate file's ``summary`` (the file's envelope and content hash are
checked by :func:`certify.check.envelope.read_envelope`; the claims are **not** replayed here,
``certify verify`` does that).  Rows are sorted by (scheme, N, file).  The fields of a row
(:func:`report_rows`), each copied unchanged from the summary key named:

- ``scheme`` (str) and ``N`` (int): ``scheme``, ``N``;
- ``subdominant`` (str, exact, e.g. "1/2"): ``subdominant``;
- ``max_other_modulus`` (str, a decimal rounded up: the bound on the rest): ``max_other_modulus``;
- ``eta_multiplicity`` (int, the multiplicity of 1/4): ``eta_multiplicity``;
- ``condition_5a_depth``, ``condition_5a_leaves`` (int): ``regularity.max_depth``, ``regularity.leaves``;
- ``certified`` (bool), ``reason`` (str, "" when certified): ``certified``, ``reason``;
- ``status`` (str): "certified" or "not certified: " + reason.

Formats (:func:`render`):

- ``md``: the Markdown table of ``certificates/INDEX.md`` (the columns of
  :func:`certify.archive.index_markdown`: scheme, N, subdominant eigenvalue, bound on the rest,
  multiplicity of 1/4, Condition 5.a depth, leaves, status), ``|`` in a cell escaped as ``\\|``;
- ``tex``: one booktabs ``tabular`` per scheme, separated by blank lines, ready to ``\\input``
  in a document that loads ``booktabs`` (nothing else).  Each names its scheme in its first row
  (and in a ``%`` comment) and has the other seven columns (N, subdominant eigenvalue, bound on
  the rest, multiplicity of 1/4, Condition 5.a depth and leaves, status), set ``\\footnotesize`` with
  ``\\tabcolsep`` 4pt inside a group: a scheme of the archive (47 rows) fits one page of the
  ``article`` class, and only booktabs is needed (a ``longtable`` would need its package); a
  status longer than 30 characters is wrapped in a ragged-right ``\\parbox`` of 0.22 the line width.
  The characters
  ``_ % & # $ { } ~ ^ \\`` (and ``< > |``, which the default OT1 font encoding does not print)
  are escaped;
- ``csv``: the :mod:`csv` module's default dialect, a header row of the field names above, then
  one line per row; ``certified`` is written ``true`` / ``false``;
- ``json``: a list of row objects (the fields above), indented.

CSV and JSON hold every field exactly as recorded: parsing them back (``int`` for the integer
fields in CSV) gives the summaries' values.  Bad input (a missing path, an unreadable or corrupt
certificate, a summary field of the wrong type, no certificate found) is an :class:`InputError`
naming the file; ``certify report`` prints it on one line and exits 2.  ``-o FILE`` renders
the whole table first and then writes it with :func:`certify.certificate.write_atomic_text`: FILE
is either left as it was or replaced by the complete table, never half-written.
"""

import argparse
import csv
import io
import json
import re
import sys
from pathlib import Path

from .certificate import write_atomic_text
from .check.decode import boolean, integer, mapping, string
from .check.envelope import read_envelope
from .check.errors import CheckFailure

__all__ = ["InputError", "FORMATS", "FIELDS", "certificate_files", "read_document", "read_content",
           "OneLineParser", "status_text", "tex_escape", "report_rows", "render", "report_main"]

FORMATS = ("md", "tex", "csv", "json", "html")   # html: certify.html (figures need certify[plot])
FIELDS = ("scheme", "N", "subdominant", "max_other_modulus", "eta_multiplicity",
          "condition_5a_depth", "condition_5a_leaves", "certified", "reason", "status")
_INT_FIELDS = ("N", "eta_multiplicity", "condition_5a_depth", "condition_5a_leaves")
_CERTIFICATE_NAME = re.compile(r"N[0-9]{3,}\.json")
# The printed columns of the md and tex tables: (heading, row field).
_COLUMNS = (("scheme", "scheme"), ("N", "N"), ("subdominant eigenvalue", "subdominant"),
            ("bound on the rest", "max_other_modulus"), ("multiplicity of 1/4", "eta_multiplicity"),
            ("Condition 5.a depth", "condition_5a_depth"), ("leaves", "condition_5a_leaves"),
            ("status", "status"))


class InputError(ValueError):
    """Bad input for ``certify report`` or ``certify diff``: one line, naming the path."""


def certificate_files(path):
    """The certificate files at path: the file itself, or every NXXX.json below a folder (sorted), but
    not the family certificates (``families/<name>/NXXX.json``, :mod:`certify.family`).

    Raises InputError for a missing path or a folder without certificates.
    """
    path = Path(path)
    if path.is_dir():
        files = sorted(p for p in path.rglob("N*.json") if _CERTIFICATE_NAME.fullmatch(p.name) and p.is_file()
                       and p.parent.parent.name != "families")          # family certificates: certify verify
        if not files:
            raise InputError(f"{path}: no certificate files (NXXX.json) in this folder")
        return files
    if path.is_file():
        return [path]
    raise InputError(f"{path}: no such file or folder")


def read_document(path):
    """The parsed certificate file with its envelope checked (size, JSON, schema, content hash; the
    claims are not replayed); InputError naming the file."""
    try:
        return read_envelope(path)
    except CheckFailure as exc:
        raise InputError(f"{path}: {exc}") from None


def read_content(path):
    """The hash-checked content of a certificate file (not replayed); InputError naming the file."""
    return read_document(path)["certificate"]


def status_text(summary):
    """'certified' or 'not certified: <reason>' (summary already validated)."""
    return "certified" if summary["certified"] is True else "not certified: " + summary["reason"]


def _row(content, path):
    """The report row of one certificate's content, every field type-checked."""
    try:
        s = mapping(content.get("summary"), "summary",
                    ("scheme", "N", "subdominant", "max_other_modulus", "eta_multiplicity",
                     "regularity", "certified", "reason"))
        reg = mapping(s["regularity"], "summary.regularity", ("max_depth", "leaves"))
        row = {"scheme": string(s["scheme"], "summary.scheme"),
               "N": integer(s["N"], "summary.N", 1),
               "subdominant": string(s["subdominant"], "summary.subdominant"),
               "max_other_modulus": string(s["max_other_modulus"], "summary.max_other_modulus"),
               "eta_multiplicity": integer(s["eta_multiplicity"], "summary.eta_multiplicity", 0),
               "condition_5a_depth": integer(reg["max_depth"], "summary.regularity.max_depth", 0),
               "condition_5a_leaves": integer(reg["leaves"], "summary.regularity.leaves", 0),
               "certified": boolean(s["certified"], "summary.certified"),
               "reason": string(s["reason"], "summary.reason")}
    except CheckFailure as exc:
        raise InputError(f"{path}: {exc}") from None
    row["status"] = status_text(row)
    return row


def row_of(path):
    """The report row of one certificate file (hash-checked, not replayed); InputError naming the file."""
    return _row(read_content(path), path)


def report_rows(paths_or_dir):
    """One row dict per certificate (fields :data:`FIELDS`), sorted by (scheme, N, file).

    paths_or_dir: a folder (searched recursively for NXXX.json), a certificate file, or a list of
    either.  Raises InputError naming the path on bad input.
    """
    paths = [paths_or_dir] if isinstance(paths_or_dir, (str, Path)) else list(paths_or_dir)
    if not paths:
        raise InputError("no path given")
    keyed = []
    for path in paths:
        for file in certificate_files(path):
            keyed.append((str(file), row_of(file)))
    keyed.sort(key=lambda fr: (fr[1]["scheme"], fr[1]["N"], fr[0]))
    return [row for _, row in keyed]


def _md_cell(value):
    return str(value).replace("\\", "\\\\").replace("|", "\\|").replace("\n", " ")


def _markdown(rows):
    lines = ["| " + " | ".join(head for head, _ in _COLUMNS) + " |",
             "|" + "---|" * len(_COLUMNS)]
    lines += ["| " + " | ".join(_md_cell(row[key]) for _, key in _COLUMNS) + " |" for row in rows]
    return "\n".join(lines) + "\n"


_TEX_SPECIAL = {"\\": r"\textbackslash{}", "_": r"\_", "%": r"\%", "&": r"\&", "#": r"\#", "$": r"\$",
                "{": r"\{", "}": r"\}", "~": r"\textasciitilde{}", "^": r"\textasciicircum{}",
                "<": r"\textless{}", ">": r"\textgreater{}", "|": r"\textbar{}", "\n": " "}


def tex_escape(text):
    r"""Text with LaTeX's special characters escaped (one pass, so nothing is escaped twice).

    >>> print(tex_escape("sigma_1 < 29/2^10 & 50% {a} #1 $x$ ~ \\"))
    sigma\_1 \textless{} 29/2\textasciicircum{}10 \& 50\% \{a\} \#1 \$x\$ \textasciitilde{} \textbackslash{}
    """
    return "".join(_TEX_SPECIAL.get(ch, ch) for ch in str(text))


_TEX_STATUS_CHARS = 30
_TEX_HEAD = (r" & subdominant & bound on & multiplicity & \multicolumn{2}{c}{Condition 5.a} &  \\",
             r"\cmidrule(lr){5-6}",
             r"$N$ & eigenvalue & the rest & of $1/4$ & depth & leaves & status \\")


def _tex_status(status):
    """The status cell: a status longer than one short line is set ragged-right in a box of 0.22 the line width."""
    text = tex_escape(status)
    return text if len(status) <= _TEX_STATUS_CHARS else rf"\parbox[t]{{0.22\linewidth}}{{\raggedright {text}}}"


def _latex(rows):
    """One booktabs tabular per scheme (named in its first line), in order of appearance."""
    blocks = []
    for name in dict.fromkeys(row["scheme"] for row in rows):
        lines = [f"% certify report: scheme {tex_escape(name)}", r"\noindent{\footnotesize\setlength{\tabcolsep}{4pt}%",
                 r"\begin{tabular}{rllrrrl}", r"\toprule",
                 rf"\multicolumn{{7}}{{l}}{{scheme {tex_escape(name)}}} \\", r"\midrule", *_TEX_HEAD, r"\midrule"]
        lines += [" & ".join([tex_escape(row[key]) for _, key in _COLUMNS[1:-1]] + [_tex_status(row["status"])])
                  + r" \\" for row in rows if row["scheme"] == name]
        lines += [r"\bottomrule", r"\end{tabular}}"]
        blocks.append("\n".join(lines) + "\n")
    return "\n".join(blocks)


def _csv(rows):
    out = io.StringIO()
    writer = csv.DictWriter(out, fieldnames=FIELDS, lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow({**row, "certified": "true" if row["certified"] else "false"})
    return out.getvalue()


def render(rows, fmt):
    """The table of rows (from :func:`report_rows`) as text in fmt: 'md', 'tex', 'csv' or 'json'."""
    if fmt == "md":
        return _markdown(rows)
    if fmt == "tex":
        return _latex(rows)
    if fmt == "csv":
        return _csv(rows)
    if fmt == "json":
        return json.dumps([{key: row[key] for key in FIELDS} for row in rows], indent=2) + "\n"
    raise ValueError(f"unknown format {fmt!r} (one of {', '.join(FORMATS)})")


class OneLineParser(argparse.ArgumentParser):
    """An argparse parser whose errors raise ``error_class(message)`` instead of printing usage and exiting."""

    error_class = ValueError

    def error(self, message):
        raise self.error_class(message)


class _ReportParser(OneLineParser):
    error_class = InputError


def _parser():
    p = _ReportParser(prog="certify report", description=(
        "The table of an archive: one row per certificate (sorted by scheme, N) with the subdominant "
        "eigenvalue, the bound on the rest, the multiplicity of 1/4, Condition 5.a depth and leaves and "
        "the status. Reads hash-checked files; `certify verify` replays them."))
    p.add_argument("paths", nargs="+", metavar="DIR", help="a folder of certificates (or certificate files)")
    p.add_argument("--format", choices=FORMATS, default="md", help="md (default), tex, csv, json or html (-o FILE)")
    p.add_argument("--figures", default="default",
                   help="html: per-valence figures: default (N = 3, 6, each scheme's largest N, every valence not "
                        "certified), all, none, or valences such as 3,5,50")
    p.add_argument("-o", "--output", metavar="FILE", default=None,
                   help="write to FILE atomically (default: standard output)")
    return p


def report_main(argv):
    """``certify report DIR [--format md|tex|csv|json|html] [-o FILE]``; returns the exit status (0, or 2)."""
    try:
        args = _parser().parse_args(argv)
    except SystemExit as exc:   # only --help exits here (errors raise InputError)
        return 0 if exc.code in (0, None) else 2
    except InputError as exc:
        print(f"certify report: error: {exc}", file=sys.stderr)
        return 2
    try:
        if args.format == "html":
            if args.output is None:
                raise InputError("--format html needs -o FILE")
            from .html import render_html
            render_html(args.paths, args.output, figures=args.figures)
            return 0
        text = render(report_rows(args.paths), args.format)
        if args.output is None:
            sys.stdout.write(text)
        else:
            write_atomic_text(args.output, text)
    except InputError as exc:
        print(f"certify report: error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"certify report: error: {exc.filename or args.output}: {exc.strerror or exc}", file=sys.stderr)
        return 2
    return 0
