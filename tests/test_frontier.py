"""certify frontier: depth escalation agrees with certificates made at that depth, failing leaves are read
from the recorded quadtrees, and the float64 diagnosis (NOT A PROOF) computes what it says."""

import json
import random
from fractions import Fraction

import numpy as np
import pytest

from certify.certificate import build_certificate
from certify.cli import main
from certify.frontier import (approx_below, approx_derivatives, approx_diagnosis, approx_first_failure,
                              approx_inequalities, approx_leaf, approx_nets, approx_refine, frontier_valence,
                              parse_depths, subtree_at, summarise)
from certify.model.blocks import fourier_block
from certify.model.scheme import load_scheme
from certify.regularity import (INEQUALITIES, P_DEFAULT, check_regularity, exact_inequalities, initial_nets,
                                tree_levels)

NR = load_scheme("novara-romani")


@pytest.fixture(scope="module")
def nr10():
    """Novara-Romani at N = 10 with caps 1, 2, 3: not certified (certify certifies it at depth 4)."""
    return frontier_valence(NR, 10, [1, 2, 3])


# ------------------------------------------------------------------------ options and quadtree strings


def test_parse_depths():
    assert parse_depths("16,10,12,10") == [10, 12, 16]
    assert parse_depths("3..5,9") == [3, 4, 5, 9]
    for bad in ("x", "5..3", "-1", "41", "1..41", ""):
        with pytest.raises(ValueError):
            parse_depths(bad)


def _random_tree(rng, depth):
    if depth == 0 or rng.random() < 0.4:
        return rng.choice("0x")
    return "1" + "".join(_random_tree(rng, depth - 1) for _ in range(4))


def _nodes(tree):
    """{path: subtree string} of every node, by an independent recursive parse."""
    out = {}

    def parse(pos, path):
        start = pos
        if tree[pos] == "1":
            pos += 1
            for child in range(4):
                pos = parse(pos, path + str(child))
        else:
            pos += 1
        out[path] = tree[start:pos]
        return pos
    assert parse(0, "") == len(tree)
    return out


def test_subtree_at_finds_every_node_and_stops_at_leaves():
    rng = random.Random(5)
    for _ in range(200):
        tree = _random_tree(rng, 4)
        tree_levels(tree)                       # a valid preorder string
        nodes = _nodes(tree)
        for path, sub in nodes.items():
            assert subtree_at(tree, path) == (len(path), sub)
            if sub in "0x":                     # a path continuing below a leaf ends at that leaf
                assert subtree_at(tree, path + "21") == (len(path), sub)


# ------------------------------------------------------------------------ float64 primitives (NOT A PROOF)


def _exact_children(z):
    """The 4 children of an exact net by the 4-point rule, computed independently (Fractions)."""
    def refine_rows(rows):     # 6 rows -> fine rows 2..8 (old 1, new, old 2, new, old 3, new, old 4)
        out = []
        for i in range(1, 5):
            out.append(rows[i])
            if i < 4:
                out.append([(-rows[i - 1][j] + 9 * rows[i][j] + 9 * rows[i + 1][j] - rows[i + 2][j]) / 16
                            for j in range(len(rows[0]))])
        return out
    fine = refine_rows(z)
    fine = [list(col) for col in zip(*refine_rows([list(c) for c in zip(*fine)]))]
    return [[row[s:s + 6] for row in fine[r:r + 6]] for r in (0, 1) for s in (0, 1)]


def test_approx_refine_is_the_4_point_rule_translated_and_scaled():
    rng = random.Random(1)
    z = [[Fraction(rng.randint(-50, 50)) for _ in range(6)] for _ in range(6)]
    got = approx_refine(np.array(z, dtype=float)[None])
    for child, exact in zip(got, _exact_children(z)):
        ref = [[float(2 * (x - exact[2][2])) for x in row] for row in exact]
        assert np.allclose(child, ref, rtol=0, atol=1e-12)


def test_approx_inequalities_agree_with_the_exact_semantics():
    rng = random.Random(2)
    nets, expected = [], []
    for _ in range(400):
        slope = rng.randint(0, 40)        # rows increasing (like a u-monotone coordinate), plus noise
        z = [[slope * m + rng.randint(-12, 12) + rng.randint(-3, 3) * n for n in range(6)] for m in range(6)]
        nets.append(z)
        expected.append(exact_inequalities(z))
    ok = approx_inequalities(np.array(nets, dtype=float))
    assert ok.tolist() == expected
    assert any(all(e) for e in expected) and any(not all(e) for e in expected)   # both outcomes occur
    codes = approx_first_failure(np.array(nets, dtype=float))
    assert [c for c in codes.tolist()] == [next((k for k, t in enumerate(e) if not t), -1) for e in expected]


def test_approx_nets_lie_in_the_rigorous_initial_nets():
    weights = NR.weights(7)
    content, _ = build_certificate(NR, 7, 2)
    nets = approx_nets(content["regularity"]["eigenvector"]["balls"], 7)
    reg = check_regularity(weights, fourier_block(weights, 1), max_depth=0)
    lo, hi = initial_nets(reg.eigenvector, P_DEFAULT)
    scale = 2.0 ** -P_DEFAULT
    assert np.all(nets >= lo * scale - 1e-15) and np.all(nets <= hi * scale + 1e-15)
    assert np.abs(nets).max() > 0.5                                      # not all zero: v_37 = 1


def test_approx_derivatives_of_linear_and_folded_maps():
    m, n = np.meshgrid(np.arange(6.0), np.arange(6.0), indexing="ij")      # m = row = u, n = column = v
    flat = approx_derivatives(n, m)                                        # x = v, y = u
    assert np.allclose(flat["jacobian"], [1, 1]) and np.allclose(flat["x_u"], [0, 0])
    assert np.allclose(flat["y_u"], [1, 1])
    mirrored = approx_derivatives(n, -m)                                   # orientation reversed
    assert np.allclose(mirrored["jacobian"], [-1, -1])
    folded = approx_derivatives(n, (m - 2.5) ** 2)                         # y_u = 2 (u - 2.5): a fold in the face
    assert folded["jacobian"][0] < -0.1 and folded["jacobian"][1] > 0.1
    # rotated by 30 degrees: the sine of the angle from d_v to d_u stays 1, x_u = -sin 30
    c, s = np.cos(np.pi / 6), np.sin(np.pi / 6)
    rotated = approx_derivatives(c * n - s * m, s * n + c * m)
    assert np.allclose(rotated["jacobian"], [1, 1]) and np.allclose(rotated["x_u"], [-s, -s])


def test_approx_below_and_leaf():
    m, n = np.meshgrid(np.arange(6.0), np.arange(6.0), indexing="ij")
    # the 4-point rule reproduces this quadratic: at level L (scaled by 2^L) delta = Delta = 1, c = 3 / 2^L;
    # (i) 2c < 4 needs L >= 1, (ii) K (4 - 2c) >= 4 + 2c needs c <= 2 (K - 1) / (K + 1) = 1.41..: L >= 2
    bent = m + 1.5 * (n - 2.5) ** 2
    assert approx_first_failure(bent[None])[0] == 0
    assert set(approx_first_failure(approx_refine(bent[None])).tolist()) == {INEQUALITIES.index(
        "(ii) 1/K <= (4 delta[1] - c[2] - c[1]) / (4 Delta[0] + c[1] + c[0])")}
    below = approx_below(bent)
    assert below["passes_after"] == 2 and below["failing"] == [1, 4, 0]
    leaf = approx_leaf(bent, "30")
    assert np.allclose(leaf, approx_refine(approx_refine(bent[None])[3:4])[0:1][0])


# ------------------------------------------------------------------------ one valence


def test_certified_at_depth_d_means_certify_at_d_certifies():
    rec = frontier_valence(NR, 8, [0, 1, 2, 3])
    assert rec["certified_at"] == 1 and rec["condition_5a_at"] == 3 and rec["jacobian_at"] == 1
    assert [d["certified"] for d in rec["depths"]] == [False, True, True, True]
    for d in rec["depths"]:
        content, _ = build_certificate(NR, 8, d["max_depth"])
        claims = {c["name"]: c["result"] for c in content["claims"]}
        assert content["summary"]["certified"] is d["certified"]
        assert claims["condition_5a"] == d["condition_5a"] and claims["jacobian"] == d["jacobian"]["result"]
        assert content["summary"]["regularity"]["route"] == d["route"]


def test_not_certified_valence_names_claim_patch_inequality():
    rec = frontier_valence(NR, 10, [0])
    content, _ = build_certificate(NR, 10, 0)
    assert rec["certified_at"] is None and not content["summary"]["certified"]
    assert rec["first_unproven"] == "regularity" and rec["reason"] == content["summary"]["reason"]
    (last,) = rec["depths"]
    assert last["failing"] == [{"patch": c["patch"], "coordinate": c["coordinate"], "failed_leaves": c["failed_leaves"],
                                "failures": c["failures"], "depth": c["depth"], "leaves": c["leaves"]}
                               for c in content["regularity"]["checks"] if not c["passed"]]
    assert last["limit"] == "max_depth 0" and all(f["inequality"] in INEQUALITIES
                                                 for c in last["failing"] for f in c["failures"])
    assert last["jacobian"]["result"] == "inconclusive" and last["jacobian"]["undecided"]


def test_condition_5a_frontier_of_a_certified_valence(nr10):
    assert nr10["certified_at"] == 1 and nr10["condition_5a_at"] is None      # certified by the Jacobian route
    assert nr10["condition_5a_reason"].startswith("patch (2,0) x fails")


def test_persistence_counts_the_failing_leaves_of_the_deeper_tree(nr10):
    rec = nr10
    trees = {}
    for depth in (1, 2, 3):
        content, _ = build_certificate(NR, 10, depth)
        trees[depth] = {(tuple(c["patch"]), c["coordinate"]): c for c in content["regularity"]["checks"]}
    assert rec["persistence"]
    for p in rec["persistence"]:
        key = next(k for k in trees[1] if f"patch ({k[0][0]},{k[0][1]}) {k[1]}" == p["check"])
        for later in p["later"]:
            check = trees[later["max_depth"]][key]
            assert later["check_passes"] is check["passed"]
            # independent count: leaves marked 'x' at paths below p["path"], from an independent parse
            below = [path for path, sub in _nodes(check["tree"]).items()
                     if sub == "x" and path.startswith(p["path"])]
            prefix_leaf = [path for path, sub in _nodes(check["tree"]).items()
                           if sub == "x" and p["path"].startswith(path) and path != p["path"]]
            assert later["failing_below"] == len(below) + len(prefix_leaf)


def test_diagnosis_is_labelled_and_consistent_with_a_deeper_proof(nr10):
    diag = nr10["diagnosis"]
    assert diag["note"].startswith("NOT A PROOF")
    assert {tuple(c["patch"]) for c in diag["checks"]} <= {(2, 0), (3, 0)}
    for c in diag["checks"]:
        assert c["patch_samples"]["jacobian"][0] > 0                     # the map looks regular
        for leaf in c["leaves"]:
            assert leaf["same"] and leaf["below"]["passes_after"] == 1
        assert c["verdict_kind"] == "more depth or nets"
    # and indeed one level more proves it (rigorously)
    content, _ = build_certificate(NR, 10, 4)
    assert content["summary"]["certified"]


def test_diagnosis_of_a_root_net_that_fails():
    balls = build_certificate(NR, 7, 0)[0]["regularity"]["eigenvector"]["balls"]
    # the root of patch (2,0) x fails Condition 5.a at N = 7 (certify needs depth 2 there)
    diag = approx_diagnosis(balls, 7, [{"patch": [2, 0], "coordinate": "x",
                                        "failures": [{"depth": 0, "path": "", "inequality": INEQUALITIES[0]}]}])
    (check,) = diag["checks"]
    (leaf,) = check["leaves"]
    assert leaf["same"] and 1 <= leaf["below"]["passes_after"] <= 2
    assert check["verdict_kind"] == "more depth or nets"


def test_verdicts_from_samples():
    from certify.frontier import _verdict
    m, n = np.meshgrid(np.arange(6.0), np.arange(6.0), indexing="ij")
    c, s = np.cos(np.pi / 6), np.sin(np.pi / 6)
    passing = [{"depth": 3, "below": {"passes_after": 1}}]
    stuck = [{"depth": 3, "below": {"passes_after": None}}]

    def entry(x, y, leaves):
        d = approx_derivatives(x, y)
        return {"patch_samples": d, "leaf_samples": d, "leaves": leaves}
    assert _verdict(entry(n, (m - 2.5) ** 2, passing), "y")[0] == "not regular"
    assert _verdict(entry(c * n - s * m, s * n + c * m, passing), "x")[0] == "test too weak"   # x_u < 0
    assert _verdict(entry(n + 0.1 * m, m, passing), "x")[0] == "more depth or nets"
    assert _verdict(entry(n + 0.1 * m, m, stuck), "x")[0] == "undecided"
    assert _verdict(entry(n + 0.1 * m, m, [{"depth": 3, "below": {"passes_after": 0}}]), "x")[0] == "interval width"


def test_condition_5a_only_mode():
    rec = frontier_valence(NR, 10, [2, 3, 4], diagnose=False, only_5a=True)
    assert rec["certified_at"] == 4 and [d["condition_5a"] for d in rec["depths"]] == ["inconclusive"] * 2 + [True]
    rec = frontier_valence(NR, 10, [2, 3], only_5a=True)
    assert rec["certified_at"] is None and rec["first_unproven"] == "condition_5a" and rec["diagnosis"]


def test_summarise_ranges():
    recs = [{"N": N, "certified_at": 10, "depths": []} for N in (3, 5, 6, 7)] + [{"N": 8, "certified_at": 12}]
    recs += [{"N": N, "certified_at": None, "first_unproven": "c1_spectrum", "reason": "c1_spectrum: x",
              "depths": []} for N in (10, 9)] + [{"N": 11, "certified_at": 10}]
    s = summarise(recs, [10, 12])["certification"]
    assert s["at"] == {"10": "3, 5..7, 11", "12": "8"} and s["not"] == "9..10"
    assert s["stops_at"] == 9 and s["above_stop"] == "11"
    assert s["reasons"] == [{"N": "9..10", "why": "c1_spectrum: x"}]


# ------------------------------------------------------------------------ the command


def test_frontier_command_text_json_markdown(tmp_path, capsys):
    assert main(["frontier", "--scheme", "novara-romani", "--N", "8..10", "--max-depth", "0,2,3"]) == 0
    text = capsys.readouterr().out
    assert "certified at depth 2: N = 8..10" in text
    assert "Condition 5.a proven at depth 3    : N = 8..9" in text and "Condition 5.a stops at N = 10" in text
    assert "Jacobian proven at depth 2: N = 8..10" in text and "NOT A PROOF" in text and "patch (2,0) x" in text
    out = tmp_path / "f.json"
    assert main(["frontier", "--scheme", "novara-romani", "--N", "9,10", "--max-depth", "0", "--json",
                 "-o", str(out)]) == 0
    report = json.loads(out.read_text())
    (s,) = report["schemes"]
    assert s["summary"]["certification"]["stops_at"] == 9 and [r["N"] for r in s["records"]] == [9, 10]
    assert not list(tmp_path.glob("*/N*.json"))                              # no certificate written
    md = tmp_path / "f.md"
    assert main(["frontier", "--render", str(out), "--format", "md", "-o", str(md)]) == 0
    text = md.read_text()
    assert text.startswith("# The proof frontier") and "certify frontier --scheme novara-romani" in text
    assert "Certification stops at **N = 9**" in text and "NOT A PROOF" in text


@pytest.mark.parametrize("argv, message", [
    (["--scheme", "novara-romani", "--N", "5", "--max-depth", "x"], "--max-depth"),
    (["--scheme", "novara-romani", "--N", "2"], "--N"),
    (["--scheme", "no-such-scheme", "--N", "5"], "no-such-scheme"),
    (["--N", "5"], "--scheme and --N are required"),
    (["--scheme", "novara-romani", "--N", "4"], "nothing to do"),
    (["--render", "/nonexistent/report.json"], "--render"),
    (["--scheme", "novara-romani", "--N", "5", "--executor", "dask://"], "--executor")])
def test_frontier_bad_input_is_one_line(argv, message, capsys):
    assert main(["frontier", *argv]) == 2
    err = [line for line in capsys.readouterr().err.strip().splitlines() if not line.startswith("note:")]
    assert len(err) == 1 and err[0].startswith("certify: error:") and message in err[0]


@pytest.mark.parametrize("scheme, N, caps", [("novara-romani", 10, [0, 1, 2, 3, 4]), ("deng-ma", 12, [1, 2, 3, 4])])
def test_caps_read_off_the_largest_run_equal_runs_at_each_cap(scheme, N, caps):
    s = load_scheme(scheme)
    rec = frontier_valence(s, N, caps, diagnose=False)
    weights = s.weights(N)
    block1 = fourier_block(weights, 1)
    assert rec["condition_5a_at"] == caps[-1]       # Condition 5.a passes at the last cap only
    for record in rec["depths"]:
        reg = check_regularity(weights, block1, max_depth=record["max_depth"])
        expected = [{"patch": c["patch"], "coordinate": c["coordinate"], "failed_leaves": c["failed_leaves"],
                     "depth": c["depth"], "leaves": c["leaves"], "failures": c["failures"]}
                    for c in reg.data["checks"] if not c["passed"]]
        assert record["failing"] == expected
        assert record["condition_5a"] == reg.claims[-1].result
        assert (record["reached"], record["leaves"]) == (reg.summary["max_depth"], reg.summary["leaves"])


def test_checkpoint_resumes_and_ignores_other_options(tmp_path, capsys):
    cp = tmp_path / "cp.jsonl"
    argv = ["frontier", "--scheme", "novara-romani", "--N", "5,6", "--max-depth", "0,1", "--json",
            "--checkpoint", str(cp)]
    assert main(argv) == 0
    first = json.loads(capsys.readouterr().out)
    assert len(cp.read_text().splitlines()) == 2
    with cp.open("a") as handle:
        handle.write('{"key": {"N": 5}, "rec')                      # a truncated line of a killed run
    assert main(argv) == 0
    out = capsys.readouterr()
    again = json.loads(out.out)
    assert "2 valences taken from the checkpoint" in out.err
    assert again["schemes"][0]["records"] == first["schemes"][0]["records"]
    assert len(cp.read_text().splitlines()) == 3                    # nothing recomputed, nothing appended
    argv[argv.index("--max-depth") + 1] = "0,2"                       # other caps: recomputed
    assert main(argv) == 0
    assert "taken from the checkpoint" not in capsys.readouterr().err
    lines = cp.read_text().splitlines()
    assert len(lines) == 5 and all(json.loads(line)["record"]["N"] in (5, 6) for line in lines[3:])
