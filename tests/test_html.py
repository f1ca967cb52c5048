"""The HTML report of an archive: self-contained, one table row and one section per certificate,
the claims escaped, figures embedded; checked in a headless browser when Chromium is installed."""

import base64
import json
import re
import shutil
import struct
import subprocess
import sys
from pathlib import Path

import pytest

from certify.html import figure_valences, html_main, html_page, render_html
from certify.model.canonical import content_hash
from certify.report import InputError

ROOT = Path(__file__).resolve().parent.parent
CERTS = ROOT / "certificates"
PICKS = (("li-ma-bao", 3), ("li-ma-bao", 7), ("deng-ma", 5), ("novara-romani", 6))


@pytest.fixture(scope="module")
def archive(tmp_path_factory):
    root = tmp_path_factory.mktemp("archive")
    for scheme, N in PICKS:
        (root / scheme).mkdir(exist_ok=True)
        shutil.copy(CERTS / scheme / f"N{N:03d}.json", root / scheme)
    return root


@pytest.fixture(scope="module")
def page(archive, tmp_path_factory):
    out = tmp_path_factory.mktemp("page") / "archive.html"
    stats = render_html(archive, out, figures="3,6", jobs=1)
    return out, out.read_text(), stats


def images(text):
    return re.findall(r'<img alt="([a-z]+) figure" src="data:image/png;base64,([A-Za-z0-9+/=]+)">', text)


def test_page_is_self_contained(page):
    _, text, _ = page
    assert text.startswith("<!DOCTYPE html>") and text.rstrip().endswith("</html>")
    assert not re.search(r"""(src|href)\s*=\s*["'](?!data:|#)""", text)         # nothing outside the page
    assert "<script" not in text and "<link" not in text and "@import" not in text and "url(" not in text
    for _, data in images(text):
        png = base64.b64decode(data)
        assert png[:8] == b"\x89PNG\r\n\x1a\n" and struct.unpack(">II", png[16:24])[0] >= 500


def test_one_row_and_one_section_per_certificate(page):
    _, text, stats = page
    assert stats["certificates"] == len(PICKS)
    for scheme, N in PICKS:
        anchor = f"v-{scheme}-{N}"
        assert text.count(f'href="#{anchor}"') == 1 and text.count(f'id="{anchor}"') == 1
        claims = json.loads((CERTS / scheme / f"N{N:03d}.json").read_text())["certificate"]["claims"]
        section = text[text.index(f'id="{anchor}"'):]
        section = section[:section.index("</details>")]
        assert section.count("<tr><td title=") == len(claims)
        for claim in claims:
            assert f">{claim['name']}</td>" in section


def test_figures_for_the_chosen_valences_only(page):
    _, text, stats = page
    kinds = [kind for kind, _ in images(text)]
    assert kinds == ["trends"] + ["charmap", "spectrum", "quadtree"] * 2      # N = 3 and N = 6
    assert stats["figures"] == 2
    for scheme, N in PICKS:
        opened = f'id="v-{scheme}-{N}" open>' in text
        assert opened == (N in (3, 6))


def test_figure_valences():
    rows = [{"scheme": s, "N": n, "certified": n != 9} for s in ("a", "b") for n in (3, 4, 5, 7, 9, 12)]
    rows.append({"scheme": "c", "N": 4, "certified": True})
    assert figure_valences("default", rows) == {(s, n) for s in "ab" for n in (3, 9, 12)} | {("c", 4)}
    assert figure_valences("none", rows) == set()
    assert figure_valences("all", rows) == {(r["scheme"], r["N"]) for r in rows}
    assert figure_valences("4, 7", rows) == {("a", 4), ("a", 7), ("b", 4), ("b", 7), ("c", 4)}
    with pytest.raises(InputError):
        figure_valences("three", rows)


def rehashed(path, edit):
    doc = json.loads(path.read_text())
    edit(doc["certificate"])
    doc["content_sha256"] = content_hash(doc["certificate"])
    path.write_text(json.dumps(doc))


def test_recorded_text_is_escaped(tmp_path):
    (tmp_path / "deng-ma").mkdir()
    target = tmp_path / "deng-ma" / "N005.json"
    shutil.copy(CERTS / "deng-ma" / "N005.json", target)
    rehashed(target, lambda c: c["claims"][0].update(reason="<script>alert(1)</script> & <b>"))
    text = html_page(tmp_path, figures="none", jobs=1)
    assert "<script>" not in text and "&lt;script&gt;alert(1)&lt;/script&gt; &amp; &lt;b&gt;" in text


def test_bad_input(tmp_path, capsys):
    with pytest.raises(InputError):
        html_page(tmp_path / "none", jobs=1)
    bad = tmp_path / "li-ma-bao"
    bad.mkdir()
    (bad / "N003.json").write_text((CERTS / "li-ma-bao" / "N003.json").read_text()[:-200])
    assert html_main([str(tmp_path), "-o", str(tmp_path / "a.html")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("certify report: error: ") and err.count("\n") == 1 and "N003.json" in err
    assert not (tmp_path / "a.html").exists()
    assert html_main([str(CERTS / "regular"), "-o", str(tmp_path / "b.html"), "--figures", "x"]) == 2


def test_without_matplotlib_the_page_has_no_figures(archive, monkeypatch):
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    text = html_page(archive, jobs=1)
    assert images(text) == [] and "matplotlib is not installed" in text
    assert text.count("<tr><td><a href=") == len(PICKS)


def test_two_processes_give_the_same_page(archive):
    pytest.importorskip("matplotlib")
    assert html_page(archive, figures="5", jobs=2) == html_page(archive, figures="5", jobs=1)


@pytest.mark.skipif(shutil.which("chromium") is None, reason="chromium is not installed")
def test_headless_browser_shows_table_and_figures(page, tmp_path):
    """What a reader sees: the page rendered by Chromium is not blank, has the table (dark text
    rows) at the top and the figures (large coloured areas) below."""
    from matplotlib.image import imread
    out, _, _ = page
    shot = tmp_path / "shot.png"
    subprocess.run(["chromium", "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
                    f"--screenshot={shot}", "--window-size=1200,3000", out.as_uri()],
                   check=True, capture_output=True, timeout=120)
    pixels = imread(shot)
    assert pixels.shape[:2] == (3000, 1200)
    rgb = pixels[..., :3]
    dark = rgb.max(axis=2) < 0.35                                       # text
    colour = (rgb.max(axis=2) - rgb.min(axis=2)) > 0.25                 # figures, status colours
    assert dark[:400].mean() > 0.005                                    # the header and the table
    assert colour[400:].mean() > 0.005                                  # the trends and valence figures
