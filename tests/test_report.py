"""certify report: one row per certificate in md / tex / csv / json; the figures round-trip exactly."""

import csv
import io
import json
import re
import shutil
import subprocess
from pathlib import Path

import pytest

from certify.cli import main
from certify.report import FIELDS, InputError, render, report_main, report_rows, tex_escape
from helpers import write_variant

ARCHIVE = Path(__file__).resolve().parent.parent / "certificates"
TEX_ENGINES = [e for e in ("pdflatex", "lualatex", "xelatex") if shutil.which(e)]


@pytest.fixture(scope="module")
def archive(tmp_path_factory):
    """A folder with dm (Deng-Ma with gamma_6 doubled: N = 3 certified, N = 5, 6 not) and regular N = 4."""
    root = tmp_path_factory.mktemp("report")
    scheme = write_variant(root, "deng-ma", [(r'"3" = "1/512"', '"3" = "1/256"')], name="dm")
    out = root / "out"
    main(["--scheme", str(scheme), "--N", "5,3,6", "--out", str(out)])
    main(["--scheme", "regular", "--N", "4", "--out", str(out)])
    return out


def summaries(folder):
    """(scheme, N) -> summary, read with the json module alone."""
    out = {}
    for path in Path(folder).rglob("N*.json"):
        s = json.loads(path.read_text())["certificate"]["summary"]
        out[(s["scheme"], s["N"])] = s
    return out


def expected_row(s):
    return {"scheme": s["scheme"], "N": s["N"], "subdominant": s["subdominant"],
            "max_other_modulus": s["max_other_modulus"], "eta_multiplicity": s["eta_multiplicity"],
            "condition_5a_depth": s["regularity"]["max_depth"], "condition_5a_leaves": s["regularity"]["leaves"],
            "certified": s["certified"], "reason": s["reason"],
            "status": "certified" if s["certified"] else "not certified: " + s["reason"]}


def test_rows_sorted_and_equal_to_the_summaries(archive):
    rows = report_rows(archive)
    assert [(r["scheme"], r["N"]) for r in rows] == [("dm", 3), ("dm", 5), ("dm", 6), ("regular", 4)]
    s = summaries(archive)
    assert rows == [expected_row(s[(r["scheme"], r["N"])]) for r in rows]
    assert [r["status"] for r in rows] == ["certified", "not certified: 1.a: B_0+C_0 != 13/16",
                                           "not certified: 1.a: B_0+C_0 != 13/16", "certified"]
    assert report_rows([archive / "dm" / "N005.json", archive / "regular"]) == [rows[1], rows[3]]


def test_csv_round_trips_exactly(archive):
    text = render(report_rows(archive), "csv")
    parsed = list(csv.DictReader(io.StringIO(text)))
    assert text.splitlines()[0] == ",".join(FIELDS)
    s = summaries(archive)
    assert len(parsed) == len(s) == 4
    for row in parsed:
        ints = {k: int(row[k]) for k in ("N", "eta_multiplicity", "condition_5a_depth", "condition_5a_leaves")}
        back = {**row, **ints, "certified": {"true": True, "false": False}[row["certified"]]}
        assert back == expected_row(s[(row["scheme"], ints["N"])])


def test_json_round_trips_exactly(archive):
    parsed = json.loads(render(report_rows(archive), "json"))
    s = summaries(archive)
    assert parsed == [expected_row(s[(r["scheme"], r["N"])]) for r in parsed] and len(parsed) == 4
    assert all(list(r) == list(FIELDS) for r in parsed)


def table_lines(text):
    return [line for line in text.splitlines() if line.startswith("|")]


def test_markdown_is_the_index_table(archive):
    assert table_lines(render(report_rows(archive), "md")) == table_lines((archive / "INDEX.md").read_text())
    # the archive's published table, row for row (47 certificates of Deng-Ma)
    published = table_lines((ARCHIVE / "deng-ma" / "INDEX.md").read_text())
    assert table_lines(render(report_rows(ARCHIVE / "deng-ma"), "md")) == published and len(published) == 49
    row = {**report_rows(archive)[0], "status": "not certified: a | b"}
    assert render([row], "md").splitlines()[-1].endswith("| not certified: a \\| b |")


UNESCAPED_AMP = re.compile(r"(?<!\\)&")


def cells(line):
    r"""The cells of a table line, split at the unescaped &; a \multicolumn{k} counts k columns."""
    parts = UNESCAPED_AMP.split(line)
    return parts, sum(int(m.group(1)) if (m := re.match(r"\s*\\multicolumn\{(\d+)\}", p)) else 1 for p in parts)


def check_tex_structure(text, rows):
    """Per scheme one tabular: the scheme named, the three booktabs rules, 7 columns in every line."""
    schemes = list(dict.fromkeys(r["scheme"] for r in rows))
    blocks = text.strip().split("\n\n")
    assert len(blocks) == len(schemes) == text.count(r"\begin{tabular}{rllrrrl}") == text.count(r"\end{tabular}")
    for name, block in zip(schemes, blocks):
        lines = block.splitlines()
        assert lines[:6] == [f"% certify report: scheme {tex_escape(name)}",
                             r"\noindent{\footnotesize\setlength{\tabcolsep}{4pt}%", r"\begin{tabular}{rllrrrl}",
                             r"\toprule", rf"\multicolumn{{7}}{{l}}{{scheme {tex_escape(name)}}} \\", r"\midrule"]
        assert lines[7] == r"\cmidrule(lr){5-6}" and lines[9] == r"\midrule"
        assert lines[-2:] == [r"\bottomrule", r"\end{tabular}}"]
        mine = [r for r in rows if r["scheme"] == name]
        body = lines[10:-2]
        assert len(body) == len(mine)
        for line in [lines[4], lines[6], lines[8]] + body:
            assert line.endswith(r" \\") and cells(line)[1] == 7, line
        for line, row in zip(body, mine):
            status = tex_escape(row["status"])
            if len(row["status"]) > 30:
                status = r"\parbox[t]{0.22\linewidth}{\raggedright " + status + "}"
            assert cells(line)[0][0].strip() == str(row["N"]) and cells(line)[0][-1].strip() == status + r" \\"


def test_latex_structure_and_escaping(archive):
    rows = report_rows(archive)
    text = render(rows, "tex")
    check_tex_structure(text, rows)
    assert "\n5 & 1/2 & " in text and r"{\raggedright not certified: 1.a: B\_0+C\_0 != 13/16} \\" in text
    nasty = {**rows[0], "scheme": "x_y", "status": r"not certified: 50% & #1 $a$ {b} ~c ^d \e < f > g | h"}
    text = render([nasty], "tex")
    check_tex_structure(text, [nasty])
    assert (r"not certified: 50\% \& \#1 \$a\$ \{b\} \textasciitilde{}c \textasciicircum{}d "
            r"\textbackslash{}e \textless{} f \textgreater{} g \textbar{} h} \\") in text
    assert r"\multicolumn{7}{l}{scheme x\_y} \\" in text


@pytest.mark.skipif(not TEX_ENGINES, reason="no LaTeX engine (pdflatex, lualatex, xelatex) on PATH")
def test_latex_compiles(archive, tmp_path):
    rows = report_rows(archive)
    nasty = {**rows[1], "scheme": "x_y", "status": r"not certified: 50% & #1 $a$ {b} ~c ^d \e < f > g | h"}
    (tmp_path / "table.tex").write_text(render(rows + [nasty], "tex"))
    (tmp_path / "doc.tex").write_text("\\documentclass{article}\n\\usepackage{booktabs}\n\\begin{document}\n"
                                      "\\input{table}\n\\end{document}\n")
    r = subprocess.run([TEX_ENGINES[0], "-interaction=nonstopmode", "-halt-on-error", "doc.tex"],
                       cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stdout[-2000:]
    assert (tmp_path / "doc.pdf").stat().st_size > 1000
    log = (tmp_path / "doc.log").read_text(errors="replace")
    assert "Missing character" not in log and "Undefined control sequence" not in log
    assert "Overfull" not in log                     # fits the page of the article class


def run(capsys, *args):
    code = report_main([str(a) for a in args])
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def test_output_file_is_written_atomically(archive, capsys, tmp_path):
    target = tmp_path / "table.csv"
    code, out, err = run(capsys, archive, "--format", "csv", "-o", target)
    assert (code, out, err) == (0, "", "")
    assert target.read_text() == render(report_rows(archive), "csv")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["table.csv"]   # no temporary file left
    # bad input after a good run: the previous table is left as it was, nothing half-written
    broken = tmp_path / "broken"
    shutil.copytree(archive, broken)
    path = broken / "dm" / "N005.json"
    path.write_text(path.read_text()[:1000])
    before = target.read_text()
    code, _, err = run(capsys, broken, "--format", "csv", "-o", target)
    assert code == 2 and target.read_text() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["broken", "table.csv"]
    code, out, _ = run(capsys, archive)
    assert code == 0 and table_lines(out) == table_lines(render(report_rows(archive), "md"))


def one_line_error(code, out, err, *needles):
    assert code == 2 and out == "" and "Traceback" not in err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("certify report: error: "), err
    for needle in needles:
        assert needle in lines[0], (needle, lines[0])


def test_bad_input_exit_2(archive, capsys, tmp_path):
    one_line_error(*run(capsys, tmp_path / "missing"), "no such file or folder")
    one_line_error(*run(capsys, tmp_path), "no certificate files")
    one_line_error(*run(capsys, archive, "--format", "pdf"), "invalid choice")
    one_line_error(*run(capsys, archive, "--format", "html"), "--format html needs -o FILE")
    one_line_error(*run(capsys), "required")
    blocker = tmp_path / "file"
    blocker.write_text("x")
    one_line_error(*run(capsys, archive, "-o", blocker / "sub" / "table.md"), str(blocker))
    corrupt = tmp_path / "corrupt"
    shutil.copytree(archive, corrupt)
    path = corrupt / "regular" / "N004.json"
    path.write_text(path.read_text().replace('"certified":true', '"certified":false', 1))
    one_line_error(*run(capsys, corrupt), str(path), "content_sha256 does not match")
    with pytest.raises(InputError):
        report_rows([])
    with pytest.raises(ValueError, match="unknown format"):
        render([], "html")


def test_html_format_through_the_report_command(tmp_path, capsys):
    from pathlib import Path

    from certify.report import report_main
    cert = Path(__file__).resolve().parent.parent / "certificates" / "novara-romani" / "N005.json"
    assert report_main([str(cert), "--format", "html"]) == 2
    assert "needs -o FILE" in capsys.readouterr().err
    out = tmp_path / "a.html"
    assert report_main([str(cert), "--format", "html", "-o", str(out), "--figures", "none"]) == 0
    page = out.read_text()
    assert "<table" in page and "novara-romani" in page and "http://" not in page.replace("http://www.w3.org", "")
