"""certify.bench: the float64 reference computes the same checks as the rigorous tool (same blocks, the
same Condition 5.a subdivision), and the benchmark runs end to end in its quick mode."""

import io
import json
from pathlib import Path

import numpy as np
import pytest

from certify import bench
from certify.model.blocks import fourier_block
from certify.model.scheme import load_scheme

ARCHIVE = Path(__file__).resolve().parent.parent / "certificates"


@pytest.mark.parametrize("name,N", [("li-ma-bao", 5), ("deng-ma", 7), ("novara-romani", 6)])
def test_approx_blocks_are_the_exact_blocks_in_float64(name, N):
    S, _ = bench.approx_blocks(load_scheme(name), N)
    w = load_scheme(name).weights(N)
    for nu in (0, 1, N - 1):
        exact = np.array([[complex(e.to_acb(64).mid()) for e in row] for row in fourier_block(w, nu).rows])
        assert np.abs(S[nu] - exact).max() < 1e-13


@pytest.mark.parametrize("name,N", [("li-ma-bao", 12), ("deng-ma", 12), ("novara-romani", 12), ("deng-ma", 3)])
def test_approx_valence_reproduces_the_certificates_quadtrees(name, N):
    """The float reference subdivides the same nets the same way: its depth and leaf count are the
    certificate's (at these valences no float is close to a boundary), and its verdict is certified."""
    summary = json.loads((ARCHIVE / name / f"N{N:03d}.json").read_text())["certificate"]["summary"]
    got = bench.approx_valence((name, N, 10))
    assert got[:5] == (name, N, True, summary["regularity"]["max_depth"], summary["regularity"]["leaves"])


def test_approx_condition_5a_on_known_nets():
    linear = np.array([[[1000.0 * m + 37 * n for n in range(6)] for m in range(6)]])
    assert bench.approx_condition_5a(linear).tolist() == [True]
    assert bench.approx_condition_5a(-linear).tolist() == [False]            # decreasing rows: delta < 0
    assert bench.approx_refine(linear).shape == (4, 6, 6)
    assert np.allclose(bench.approx_refine(linear)[0][0], [1000 + 37 * (1 + n / 2) for n in range(6)])


def test_parse_n():
    assert bench.parse_n("3..7") == [3, 5, 6, 7] and bench.parse_n("3,5..6,9") == [3, 5, 6, 9]


def test_quick_benchmark_without_baseline():
    """The quick mode prints the medians, the float reference marked NOT RIGOROUS and the ratios."""
    out = io.StringIO()
    times = bench.run_benchmark("5", 1, 1, out=out, baseline=False)
    text = out.getvalue()
    assert len(times["now main job"][0]) == len(times["now verify"][0]) == 1 and not times["0.2.0 main job"][0]
    assert "NOT RIGOROUS" in text and "verification / main job (now)" in text
    assert "main job (rigorous) / float64 reference" in text and "warning" not in text


@pytest.mark.slow
def test_quick_benchmark_with_the_baseline():
    """--quick with the 0.2.0 tree (git archive of the commit into a temporary folder)."""
    out = io.StringIO()
    times = bench.run_benchmark("5", 1, 2, out=out)
    text = out.getvalue()
    assert times["0.2.0 main job"][0] and times["0.2.0 verify"][0], text
    assert "main job: now / 0.2.0" in text and "verification: now / 0.2.0" in text and "warning" not in text
