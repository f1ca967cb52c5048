"""``certify frontier``: where each scheme's proof ends, and why.  A report, not a certificate.

    certify frontier --scheme NAME[,NAME...|all] --N 3..300 [--max-depth 10,12,14,16] [--max-nets M]
                     [--jobs J] [--executor E] [--json | --format text|json|md] [-o FILE]

For every requested valence (computed in memory: nothing is written into any archive):

1. the whole certificate at the largest cap of ``--max-depth``
   (:func:`certify.certificate.build_certificate`), once;
2. the outcome at each cap in increasing order (the caps after the first one that certifies are not
   reported): Condition 5.a at cap D is read off the quadtrees of the run at the largest cap, which
   is exactly the cap-D run continued (see "one valence, every cap from one run" below; the trees are
   the producer's own proof), and the certification verdict is recomputed from the certificate's other
   claims by the decision rules of :mod:`certify.check.decisions` (the rules ``build_certificate``
   applies; at the largest cap both are checked against the certificate itself).  So "certified at
   depth D" means: ``certify --max-depth D`` writes a certified certificate for this valence (run it
   to get the certificate; the frontier keeps none).  One run costs what ``certify --max-depth
   <largest cap>`` costs for that valence: the quadtrees stop where every net passes;
3. for a valence that does not certify: the first claim that is not proven, and for Condition 5.a
   every failing check (patch, coordinate), its failing leaves (depth, path, inequality) at every
   depth tried, and whether each failing leaf still fails at the next depth (read from the recorded
   quadtrees: a descendant marked 'x');
4. where Condition 5.a cannot be proven, a DIAGNOSIS THAT IS NOT A PROOF (the functions ``approx_*``,
   float64 only, deciding nothing): the 24 nets from the midpoints of the certificate's eigenvector
   balls, subdivided in float64 by the same 4-point rule and child order as
   :mod:`certify.regularity`; Condition 5.a evaluated in floats at the failing leaves (does the same
   leaf fail the same inequality?) and below them (from which depth do the float nets pass?); and the
   characteristic map's derivatives sampled on the failing patch (the net refined a few levels,
   finite differences of the limit points): the sign of the Jacobian, and the sign of the
   u-derivative's component that the failing check tests.  Its verdict separates "the sufficient
   test needs more depth or nets here" (float nets pass deeper), "the test is too weak here" (the
   tested component is <= 0 somewhere, the Jacobian keeps its sign: no depth can pass, the map looks
   regular) and "the map is not regular here" (the Jacobian changes sign).

Output: a text summary (ranges of N per depth at which they certify, where certification stops, the
reasons by range, and the first valence that does not certify in detail), JSON (``--json``), or
Markdown (``--format md``, as docs/frontier.md).
"""

import argparse
import contextlib
import json
import math
import sys
import time
from collections import Counter

import numpy as np

from . import __version__
from .executor import Lost, check_available, map_unordered, open_executor, parse_executor
from .model.nets import CHECKS, layout
from .model.scheme import SchemeError, available_schemes, load_scheme, scheme_from_data
from .valences import skip_notes

__all__ = ["frontier_main", "frontier_valence", "parse_depths", "subtree_at", "tree_nodes", "summarise", "format_text",
           "format_markdown", "approx_nets", "approx_refine", "approx_inequalities", "approx_first_failure",
           "approx_leaf", "approx_below", "approx_derivatives", "approx_diagnosis", "DEFAULT_DEPTHS", "NOT_A_PROOF"]

DEFAULT_DEPTHS = (10, 12, 14, 16)
NOT_A_PROOF = "NOT A PROOF: float64 diagnosis"
APPROX_EXTRA_LEVELS = 12          # float64 levels below a failing leaf
APPROX_BUDGET = 4096              # float64 nets per level below a failing leaf
APPROX_SAMPLE_LEVELS = 5          # Jacobian samples: 4^5 sub-faces of the patch, 4^4 of the failing leaf
APPROX_K = 3 + 2 * math.sqrt(2)


class FrontierError(ValueError):
    pass


def parse_depths(text):
    """'10,12,14,16' or '10..16' -> sorted distinct depth caps in 0..MAX_DEPTH_OPTION (the checker's bound).

    >>> parse_depths("14,10,12"), parse_depths("10..12")
    ([10, 12, 14], [10, 11, 12])
    """
    from .check.verify import MAX_DEPTH_OPTION
    out = set()
    for part in str(text).split(","):
        part = part.strip()
        try:
            lo, hi = (int(x) for x in part.split("..")) if ".." in part else (int(part), int(part))
        except ValueError:
            raise FrontierError(f"--max-depth: cannot read {part!r} (use D, D1,D2,... or a..b)") from None
        if not 0 <= lo <= hi <= MAX_DEPTH_OPTION:
            raise FrontierError(f"--max-depth: {part!r} is not a depth range within 0..{MAX_DEPTH_OPTION}")
        out.update(range(lo, hi + 1))
    return sorted(out)


# ------------------------------------------------------------------------ recorded quadtrees


def subtree_at(tree, path):
    """The node of a preorder quadtree string (:mod:`certify.regularity`) at a path of child indices:
    (depth reached, the subtree string there).  If a leaf ends the path early, that leaf is returned
    with its own depth.

    >>> subtree_at("10x00", "1"), subtree_at("10x00", "13"), subtree_at("1010000x00", "1")
    ((1, 'x'), (1, 'x'), (1, '10000'))
    """
    pos = 0
    for depth, child in enumerate(path):
        if tree[pos] != "1":
            return depth, tree[pos]
        pos += 1
        for _ in range(int(child)):
            pos = _skip(tree, pos)
    return len(path), tree[pos:_skip(tree, pos)]


def _skip(tree, pos):
    """The position after the subtree that starts at pos."""
    need = 1
    while need:
        need += 3 if tree[pos] == "1" else -1
        pos += 1
    return pos


# ------------------------------------------------------------------------ float64 diagnosis (NOT A PROOF)


def approx_nets(balls, N):
    """float64 (x, y) nets, arrays (24, 6, 6) in the order of CHECKS, from the midpoints of the recorded
    eigenvector balls (v_1..v_42): entry (k, idx) is omega^k v_idx, omega = exp(2 pi i / N).  NOT A PROOF."""
    def mid(ball):
        m, e = ball["mid"]
        return math.ldexp(float(m), e) if abs(m) < 1 << 1000 else float("nan")
    v = [0j] + [complex(mid(b["re"]), mid(b["im"])) for b in balls]
    nets = np.empty((len(CHECKS), 6, 6))
    for q, ((a, b), coord) in enumerate(CHECKS):
        for m, row in enumerate(layout(a, b)):
            for n, (k, idx) in enumerate(row):
                z = complex(math.cos(2 * math.pi * k / N), math.sin(2 * math.pi * k / N)) * v[idx]
                nets[q, m, n] = z.real if coord == "x" else z.imag
    return nets


def _refine_axis(z, axis):
    """float64 version of :func:`certify.regularity._refine_axis`: 6 -> 7 points (fine 2..8)."""
    if axis == 2:
        z = z.transpose(0, 2, 1)
    new = (9 * (z[:, 1:4] + z[:, 2:5]) - z[:, 0:3] - z[:, 3:6]) / 16
    out = np.empty((z.shape[0], 7, z.shape[2]))
    out[:, 0::2], out[:, 1::2] = z[:, 1:5], new
    return out.transpose(0, 2, 1) if axis == 2 else out


def approx_refine(z, *others):
    """The 4 children of each float64 net, (4 count, 6, 6), child 2 r + s as :func:`certify.regularity.refine`.

    Each child is translated (its entry [2][2] subtracted) and scaled by 2: Condition 5.a is invariant
    under z -> 2 (z - t) and the 4-point rule commutes with it, so float64 keeps its relative precision
    at any depth.  ``others``: nets refined alongside (e.g. the y net with the x net), scaled alike, so
    that derivatives of the pair keep their geometry.  Returns one array, or a tuple with the others.
    """
    out = []
    for w in (z,) + others:
        f = _refine_axis(_refine_axis(np.asarray(w, dtype=float), 1), 2)
        children = np.stack([f[:, r:r + 6, s:s + 6] for r in (0, 1) for s in (0, 1)], axis=1)
        children = children.reshape(4 * w.shape[0], 6, 6)
        out.append(2 * (children - children[:, 2:3, 2:3]))
    return out[0] if not others else tuple(out)


def approx_inequalities(z):
    """ok[b, k]: inequality INEQUALITIES[k] of Condition 5.a holds for the float64 net z[b].  NOT A PROOF."""
    z = np.asarray(z, dtype=float)
    c = np.abs(2 * z[:, :, 1:5] - z[:, :, 0:4] - z[:, :, 2:6]).max(axis=2)
    diff = z[:, 1:, 2:4] - z[:, :-1, 2:4]
    D, d = diff.max(axis=2), diff.min(axis=2)
    ok = np.empty((z.shape[0], 29), dtype=bool)
    ok[:, 0:5] = c[:, 1:6] + c[:, 0:5] < 4 * d
    n2, d2 = 4 * d[:, 1:5] - (c[:, 2:6] + c[:, 1:5]), 4 * D[:, 0:4] + c[:, 1:5] + c[:, 0:4]
    n3, d3 = 4 * D[:, 1:5] + c[:, 2:6] + c[:, 1:5], 4 * d[:, 0:4] - (c[:, 1:5] + c[:, 0:4])
    ok[:, 5::6], ok[:, 8::6] = d2 > 0, d3 > 0
    ok[:, 6::6], ok[:, 7::6] = (d2 > 0) & (d2 <= APPROX_K * n2), (d2 > 0) & (n2 <= APPROX_K * d2)
    ok[:, 9::6], ok[:, 10::6] = (d3 > 0) & (d3 <= APPROX_K * n3), (d3 > 0) & (n3 <= APPROX_K * d3)
    return ok


def approx_first_failure(z):
    """Per float64 net: the first failing inequality's code, -1 if all hold.  NOT A PROOF."""
    ok = approx_inequalities(z)
    return np.where(ok.all(axis=1), -1, np.argmin(ok, axis=1))


def approx_leaf(net, path, *others):
    """The float64 net of the sub-patch at a path of child indices (and the others' alongside)."""
    nets = (np.asarray(net, dtype=float)[None],) + tuple(np.asarray(o, dtype=float)[None] for o in others)
    for child in path:
        nets = approx_refine(*nets) if others else (approx_refine(nets[0]),)
        nets = tuple(w[int(child):int(child) + 1] for w in nets)
    return nets[0][0] if not others else tuple(w[0] for w in nets)


def approx_below(net, extra=APPROX_EXTRA_LEVELS, budget=APPROX_BUDGET):
    """A float64 quadtree below one net: {'passes_after': levels below it at which every float net
    passes (None if not within ``extra`` levels or ``budget`` nets per level), 'failing': failing nets
    per level, 'codes': the failing inequalities at the last level}.  NOT A PROOF."""
    z = np.asarray(net, dtype=float)[None]
    failing = []
    for level in range(extra + 1):
        code = approx_first_failure(z)
        bad = code >= 0
        failing.append(int(bad.sum()))
        if not bad.any():
            return {"passes_after": level, "failing": failing, "codes": {}}
        if level == extra or 4 * failing[-1] > budget:
            break
        z = approx_refine(z[bad])
    return {"passes_after": None, "failing": failing, "codes": dict(Counter(code[bad].tolist()))}


def approx_derivatives(xnet, ynet, levels=APPROX_SAMPLE_LEVELS):
    """Samples of the characteristic map's derivatives on one (sub-)patch, from its x and y nets refined
    ``levels`` levels in float64 (4^levels sub-faces; the 4-point rule interpolates, so the face
    corners are points of the limit map): at each sub-face centre the finite differences along u
    (rows, grid y) and v (columns, grid x).  Returns the normalised Jacobian det / (|d_u| |d_v|) (the
    sine of the angle from d_v to d_u) and the normalised components x_u / |d_u|, y_u / |d_u|, each
    as (min, max).  NOT A PROOF."""
    x, y = np.asarray(xnet, dtype=float)[None], np.asarray(ynet, dtype=float)[None]
    for _ in range(levels):
        x, y = approx_refine(x, y)

    def face(w):
        u = (w[:, 3, 2] + w[:, 3, 3] - w[:, 2, 2] - w[:, 2, 3]) / 2
        v = (w[:, 2, 3] + w[:, 3, 3] - w[:, 2, 2] - w[:, 3, 2]) / 2
        return u, v
    xu, xv = face(x)
    yu, yv = face(y)
    du, dv = np.hypot(xu, yu), np.hypot(xv, yv)
    scale = np.where((du > 0) & (dv > 0), du * dv, np.inf)
    det = (xv * yu - xu * yv) / scale

    def span(a):
        return [float(a.min()), float(a.max())]
    safe = np.where(du > 0, du, np.inf)
    return {"samples": int(det.size), "jacobian": span(det), "x_u": span(xu / safe), "y_u": span(yu / safe)}


def _sign_text(lo_hi, what, tol=1e-9):
    lo, hi = lo_hi
    if lo > tol or hi < -tol:
        return f"{what} {'> 0' if lo > tol else '< 0'} at every sample"
    if lo < -tol and hi > tol:
        return f"{what} changes sign"
    return f"{what} reaches 0"


def approx_diagnosis(balls, N, failing):
    """The float64 diagnosis (NOT A PROOF) of the failing checks of the last depth tried.

    failing: [{patch, coordinate, failures: [{depth, path, inequality}]}] as in the certificate.
    Per check: for each recorded failing leaf, the first inequality the float64 net fails there and
    :func:`approx_below`; the derivative samples on the patch and at the first failing leaf; a verdict.
    """
    from .regularity import INEQUALITIES
    nets = approx_nets(balls, N)
    index = {(tuple(p), c): q for q, (p, c) in enumerate(CHECKS)}
    out = []
    for check in failing:
        patch, coord = tuple(check["patch"]), check["coordinate"]
        q, qx, qy = index[(patch, coord)], index[(patch, "x")], index[(patch, "y")]
        leaves = []
        for f in check["failures"]:
            leaf = approx_leaf(nets[q], f["path"])
            code = int(approx_first_failure(leaf[None])[0])
            float_fails = INEQUALITIES[code] if code >= 0 else None
            leaves.append({"depth": f["depth"], "path": f["path"], "inequality": f["inequality"],
                           "float64_fails": float_fails, "same": float_fails == f["inequality"],
                           "below": approx_below(leaf)})
        first = check["failures"][0]["path"] if check["failures"] else ""
        lx, ly = approx_leaf(nets[qx], first, nets[qy])
        entry = {"patch": list(patch), "coordinate": coord, "leaves": leaves,
                 "patch_samples": approx_derivatives(nets[qx], nets[qy]),
                 "leaf_samples": approx_derivatives(lx, ly, APPROX_SAMPLE_LEVELS - 1)}
        entry["verdict_kind"], entry["verdict"] = _verdict(entry, coord)
        out.append(entry)
    return {"note": NOT_A_PROOF + " (float64 nets from the eigenvector balls' midpoints; decides nothing)",
            "checks": out}


def _verdict(entry, coord):
    """(kind, one sentence) from the float64 samples (NOT A PROOF); kind: 'not regular', 'test too weak',
    'interval width', 'more depth or nets' or 'undecided'."""
    tol = 1e-9
    jac = entry["patch_samples"]["jacobian"]
    comp = min(entry["patch_samples"][f"{coord}_u"][0], entry["leaf_samples"][f"{coord}_u"][0])
    below = [leaf["below"]["passes_after"] for leaf in entry["leaves"]]
    looks = "the Jacobian keeps its sign (the map looks regular)"
    if jac[0] < -tol and jac[1] > tol:
        return "not regular", "the map is not regular here (sampled): the Jacobian changes sign on the patch"
    if comp <= tol:
        return "test too weak", (f"the sufficient test is too weak here: the u-derivative's {coord}-component is "
                                 f"<= 0 at a sample (Condition 5.a fails at every depth there) while {looks}")
    if below and all(b == 0 for b in below):
        return "interval width", (f"the enclosure is too wide here: the float64 nets pass at the failing leaves "
                                  f"themselves (a finer fixed-point scale or one more level would do); {looks}")
    if below and all(b is not None for b in below):
        deepest = max(leaf["depth"] + leaf["below"]["passes_after"] for leaf in entry["leaves"])
        return "more depth or nets", (f"the test needs more depth or nets here: float64 nets pass below the failing "
                                      f"leaves by depth {deepest}, the u-derivative's {coord}-component is > 0 and "
                                      f"{looks}")
    return "undecided", ("undecided by the float64 samples: the map looks regular (Jacobian of one sign, tested "
                         "component > 0), but float64 nets still fail below the failing leaves")


# ------------------------------------------------------------------------ one valence, every cap from one run
#
# A subdivision run with cap D is the run with a larger cap D' truncated at depth D.  Condition 5.a
# (certify.regularity.run_quadtrees) and the interval Jacobian (certify.jacobian.run_patch_trees,
# run_edge_trees) decide level by level, and a node at depth d < D is split or not by the same test on the
# same nets with the same per-level budget (and, for the Jacobian, the same stop after a negative leaf)
# whatever the cap; at depth D the cap-D run marks the nodes still to be split 'x' where the cap-D' run
# splits them ('1').  So one run at the largest cap gives the outcome of every smaller cap exactly: at cap
# D the undecided (failing) leaves are the nodes '1' at depth D and the leaves 'x' at depth <= D.
# (tests/test_frontier.py compares this with check_regularity and build_certificate run at each cap.)


def tree_nodes(tree, arity=4):
    """[(depth, path, symbol)] of every node of a preorder subdivision string ('1' = split into ``arity``
    children), in preorder.

    >>> tree_nodes("10x00")
    [(0, '', '1'), (1, '0', '0'), (1, '1', 'x'), (1, '2', '0'), (1, '3', '0')]
    """
    nodes, stack = [], []                  # stack: [parent path, next child index]
    for ch in tree:
        path = stack[-1][0] + str(stack[-1][1]) if stack else ""
        if stack:
            stack[-1][1] += 1
        nodes.append((len(path), path, ch))
        if ch == "1":
            stack.append([path, 0])
        while stack and stack[-1][1] == arity:
            stack.pop()
    return nodes


def _at_cap(nodes, cap):
    """(undecided nodes (depth, path) in level order, reached depth, leaves) of a run truncated at cap."""
    failing = sorted((d, p) for d, p, sym in nodes if (sym == "x" and d <= cap) or (sym == "1" and d == cap))
    reached = max(d for d, _, _ in nodes if d <= cap)
    leaves = sum(1 for d, _, sym in nodes if d == cap or (d < cap and sym != "1"))
    return failing, reached, leaves


def _codes(lo, hi, paths):
    """{path: index in INEQUALITIES of the first inequality of Condition 5.a the interval net at the path
    fails} for one root net, by the producer's refine and condition_5a (rigorous, as in run_quadtrees)."""
    from .regularity import condition_5a, refine
    nets, out = {"": (np.asarray(lo, dtype=np.int64)[None], np.asarray(hi, dtype=np.int64)[None])}, {}
    for path in paths:
        for k in range(1, len(path) + 1):
            if path[:k] not in nets:
                c_lo, c_hi = refine(*nets[path[:k - 1]])
                child = int(path[k - 1])
                nets[path[:k]] = (c_lo[child:child + 1], c_hi[child:child + 1])
        out[path] = int(condition_5a(*nets[path])[1][0])
    return out


def _limit(cap, depths, what):
    return f"the {what} budget at depth {min(depths)}" if depths else f"max_depth {cap}"


def _condition_5a_at(cap, regularity, nodes_per_check):
    """(result, record part, {check label: undecided nodes}) of Condition 5.a at cap: the failing checks
    with their first 4 failing leaves (depth, path, inequality)."""
    from .regularity import INEQUALITIES
    lo, hi = (np.asarray(regularity["fixed_point"]["initial_nets"][k], dtype=np.int64) for k in ("lo", "hi"))
    failing_checks, reached, leaves, nodes_failing, shallow = [], 0, 0, {}, []
    for q, (check, nodes) in enumerate(zip(regularity["checks"], nodes_per_check)):
        failing, r, n = _at_cap(nodes, cap)
        reached, leaves = max(reached, r), leaves + n
        nodes_failing[_label(check)] = failing
        if failing:
            codes = _codes(lo[q], hi[q], [p for _, p in failing[:4]])
            shallow += [d for d, _ in failing if d < cap]
            failing_checks.append({"patch": check["patch"], "coordinate": check["coordinate"],
                                   "failed_leaves": len(failing), "depth": r, "leaves": n,
                                   "failures": [{"depth": d, "path": p, "inequality": INEQUALITIES[codes[p]]}
                                                for d, p in failing[:4]]})
    result = True if not failing_checks else "inconclusive"
    part = {"condition_5a": result, "reached": reached, "leaves": leaves, "failing": failing_checks,
            "limit": _limit(cap, shallow, "net") if failing_checks else None}
    return result, part, nodes_failing


def _jacobian_at(cap, jac, patch_nodes, edge_nodes):
    """(result, record part) of the claim 'jacobian' at cap (certify.check.replay_jacobian.jacobian_verdict
    on the counts of the truncated trees): negative leaves, undecided sub-patches and edge pieces."""
    from .check.replay_jacobian import jacobian_verdict
    negative, undecided, shallow = [], [], []
    for patch, nodes in zip(jac["patches"], patch_nodes):
        neg = [(d, p) for d, p, sym in nodes if sym == "n" and d <= cap]
        und, _, _ = _at_cap(nodes, cap)
        label = f"patch ({patch['patch'][0]},{patch['patch'][1]})"
        if neg:
            negative.append({"patch": label, "leaves": len(neg), "first": {"depth": neg[0][0], "path": neg[0][1]}})
        if und:
            shallow += [d for d, _ in und if d < cap]
            undecided.append({"patch": label, "leaves": len(und), "first": {"depth": und[0][0], "path": und[0][1]}})
    edges = sum(len(_at_cap(nodes, cap)[0]) for nodes in edge_nodes)
    cone = jac["winding"]["cone"]
    result = jacobian_verdict(sum(x["leaves"] for x in negative), sum(x["leaves"] for x in undecided), edges, cone)
    limit = None if result is True else ("a negative leaf" if negative else
                                         _limit(cap, shallow, "node") if undecided else
                                         f"max_depth {cap} (boundary edges)" if edges else "the cone condition")
    return result, {"result": result, "negative": negative, "undecided": undecided, "edges_undecided": edges,
                    "cone": cone, "limit": limit}


def _cap_record(cap, data, nodes, rule):
    """What cap D gives (derived from the run at the largest cap): both routes' results and the verdict."""
    result5, part, nodes_failing = _condition_5a_at(cap, data["regularity"], nodes["checks"])
    record = {"max_depth": cap}
    record.update(part)
    result_j = None
    if nodes.get("patches") is not None:
        result_j, record["jacobian"] = _jacobian_at(cap, data["jacobian"], nodes["patches"], nodes["edges"])
    verdict = rule(result5, result_j)
    record.update(certified=verdict["certified"], first_unproven=verdict["first"], route=verdict.get("route"))
    return record, nodes_failing


def _same_as_recorded(record, data, claims):
    """At the cap of the run itself, the derived results are the recorded ones (a self-check)."""
    recorded = [(c["patch"], c["coordinate"], c.get("failed_leaves"), c.get("failures"))
                for c in data["regularity"]["checks"] if not c["passed"]]
    derived = [(c["patch"], c["coordinate"], c["failed_leaves"], c["failures"]) for c in record["failing"]]
    same = recorded == derived and record["condition_5a"] == claims.get("condition_5a")
    if "jacobian" in record:
        same = same and record["jacobian"]["result"] == claims.get("jacobian")
    if not same:
        raise AssertionError("the caps derived from the recorded trees disagree with the recorded results")


def _label(check):
    a, b = check["patch"]
    return f"patch ({a},{b}) {check['coordinate']}"


def _verdict_with(results, N, result5, result_j=None):
    """certified / first unproven claim / regularity route when Condition 5.a has result5 (and the claim
    'jacobian' result_j, unless None) and the other claims keep theirs (the decision rules of
    build_certificate: regularity_verdict, properties, first_unproven)."""
    from .check.decisions import first_unproven, properties, regularity_verdict
    results = dict(results, condition_5a=result5)
    if result_j is not None:
        results["jacobian"] = result_j
    results["regularity"], values, _ = regularity_verdict(results, N)
    return {"certified": properties(results)["certified"], "first": first_unproven(results, N),
            "route": values.get("route")}


def _persistence(caps, failing_nodes):
    """For each of the first failing leaves at one cap: how many failing leaves lie below it at each later
    cap (failing_nodes: per cap, {check label: [(depth, path)]})."""
    out = []
    for k, rec in enumerate(caps[:-1]):
        for check in rec["failing"]:
            label = _label(check)
            for f in check["failures"]:
                later = [{"max_depth": deeper["max_depth"], "check_passes": not failing_nodes[j][label],
                          "failing_below": sum(1 for _, p in failing_nodes[j][label] if p.startswith(f["path"]))}
                         for j, deeper in enumerate(caps[k + 1:], start=k + 1)]
                out.append({"check": label, "depth": f["depth"], "path": f["path"], "inequality": f["inequality"],
                            "at_max_depth": rec["max_depth"], "later": later})
    return out


def _run_largest_cap(scheme, N, cap, only_5a):
    """(results, reason, data {"regularity", "jacobian"}, verdict rule) from one run at the largest cap: the
    whole certificate (build_certificate), or with only_5a the claims 'eigenvector' and 'condition_5a'."""
    if only_5a:
        from .model.blocks import fourier_block
        from .regularity import check_regularity
        weights = scheme.weights(N)
        reg = check_regularity(weights, fourier_block(weights, 1), max_depth=cap)
        results = {c.name: c.result for c in reg.claims}
        first = next((c for c in reg.claims if c.result is not True), None)

        def rule(result5, result_j=None):
            proven = results.get("eigenvector") is True and result5 is True
            return {"certified": proven, "route": "condition_5a" if proven else "none", "first": None if proven else
                    ("eigenvector" if results.get("eigenvector") is not True else "condition_5a")}
        return results, f"{first.name}: {first.reason}" if first else "", {"regularity": reg.data}, rule
    from .certificate import build_certificate
    content, _ = build_certificate(scheme, N, cap)
    results = {c["name"]: c["result"] for c in content["claims"]}
    if _verdict_with(results, N, results["condition_5a"])["certified"] != content["summary"]["certified"]:
        raise AssertionError(f"N={N}: the recomputed verdict differs from the certificate's summary")
    data = {"regularity": content["regularity"], "jacobian": content.get("jacobian", {})}
    return results, content["summary"]["reason"], data, lambda r5, rj=None: _verdict_with(results, N, r5, rj)


def _subdivision_nodes(data):
    """The nodes of every recorded tree: Condition 5.a's 24 checks, the Jacobian's 12 patches and 8 edges
    (None where the claim was not computed)."""
    out = {"checks": [tree_nodes(c["tree"]) for c in data["regularity"].get("checks", [])] or None}
    jac = data.get("jacobian") or {}
    if "patches" in jac:
        out["patches"] = [tree_nodes(p["tree"]) for p in jac["patches"]]
        out["edges"] = [tree_nodes(e["tree"], 2) for e in jac["winding"]["edges"]]
    return out


def _first_cap(caps, test):
    return next((c["max_depth"] for c in caps if test(c)), None)


def frontier_valence(scheme, N, depths, diagnose=True, only_5a=False):
    """The frontier record of one valence (module docstring, steps 1-4), a JSON-able dict.

    One run at the largest cap; every cap is read off its trees (the comment above).  'certified_at',
    'condition_5a_at', 'jacobian_at': the smallest cap at which the valence certifies, at which Condition
    5.a, at which the claim 'jacobian' is proven (None: at no cap tried).  only_5a: Condition 5.a alone
    (block 1, the eigenvector, the quadtrees; no Table 3, no spectrum, no Jacobian): 'certified_at' is
    then the cap at which Condition 5.a is proven, not a certification."""
    t0 = time.perf_counter()
    results, reason, data, rule = _run_largest_cap(scheme, N, depths[-1], only_5a)
    seconds = {"run": time.perf_counter() - t0}
    rec = {"scheme": scheme.name, "N": N, "mode": "condition_5a" if only_5a else "certificate", "depths": [],
           "reason": "", "diagnosis": None}
    failing_nodes = []
    nodes = _subdivision_nodes(data)
    if nodes["checks"] is not None:
        for cap in depths:
            record, failing = _cap_record(cap, data, nodes, rule)
            rec["depths"].append(record)
            failing_nodes.append(failing)
        _same_as_recorded(rec["depths"][-1], data, results)
    caps = rec["depths"]
    rec["certified_at"] = _first_cap(caps, lambda c: c["certified"])
    rec["condition_5a_at"] = _first_cap(caps, lambda c: c["condition_5a"] is True)
    rec["jacobian_at"] = _first_cap(caps, lambda c: c.get("jacobian", {}).get("result") is True)
    if rec["certified_at"] is not None:
        rec["route"] = next(c["route"] for c in caps if c["certified"])
    else:
        rec["first_unproven"] = caps[-1]["first_unproven"] if caps else \
            rule(results.get("condition_5a"), results.get("jacobian"))["first"]
        rec["reason"] = reason
    if rec["condition_5a_at"] is None and caps and caps[-1]["failing"]:
        check = caps[-1]["failing"][0]
        rec["condition_5a_reason"] = f"{_label(check)} fails {check['failures'][0]['inequality']} ({caps[-1]['limit']})"
        if diagnose and "eigenvector" in data["regularity"]:
            t0 = time.perf_counter()
            rec["diagnosis"] = approx_diagnosis(data["regularity"]["eigenvector"]["balls"], N, caps[-1]["failing"])
            seconds["diagnosis"] = time.perf_counter() - t0
    rec["persistence"] = _persistence(caps, failing_nodes)
    rec["seconds"] = {k: round(v, 3) for k, v in seconds.items()}
    return rec


def _frontier_task(task):
    """One valence on a worker (local pool or Dask): task = (scheme path, definition, N, depths, diagnose,
    only_5a); the scheme is rebuilt from its definition, so workers need no scheme file."""
    path, data, N, depths, diagnose, only_5a = task
    t0 = time.perf_counter()
    try:
        rec = frontier_valence(scheme_from_data(data, path), N, depths, diagnose, only_5a)
    except SchemeError as exc:
        rec = {"scheme": data.get("name"), "N": N, "error": str(exc)}
    rec["seconds_total"] = round(time.perf_counter() - t0, 3)
    return rec


# ------------------------------------------------------------------------ the summary


def _runs(valences):
    """'3, 5..96, 98' for a sorted list of integers (runs of consecutive integers)."""
    runs, start = [], None
    for i, N in enumerate(valences):
        if start is None:
            start = N
        if i + 1 == len(valences) or valences[i + 1] != N + 1:
            runs.append(str(start) if start == N else f"{start}..{N}")
            start = None
    return ", ".join(runs)


def _why_5a(rec):
    """Why Condition 5.a is not proven at the largest cap: the first failing check, its inequality, the
    limit, how many checks fail, and the float64 diagnosis in short (NOT A PROOF)."""
    last = rec["depths"][-1]
    check = last["failing"][0]
    ineq = check["failures"][0]["inequality"] if check["failures"] else "?"
    more = f", {len(last['failing'])} checks fail" if len(last["failing"]) > 1 else ""
    text = f"{_label(check)} fails {ineq} ({last['limit']}{more})"
    diag = rec.get("diagnosis")
    if diag:
        kinds = sorted({c["verdict_kind"] for c in diag["checks"]})
        same = all(leaf["same"] for c in diag["checks"] for leaf in c["leaves"])
        leaves = "the same leaves fail the same inequalities" if same else "not the same leaf or inequality"
        text += f"; float64 (NOT A PROOF): {leaves}, {' / '.join(kinds)}"
    return text


def _why_jacobian(jac):
    """Why the claim 'jacobian' is not proven at a cap, in short."""
    if jac["negative"]:
        n = jac["negative"][0]
        return (f"det(f_x, f_y) < 0 on {n['patch']} sub-patch '{n['first']['path']}' (depth {n['first']['depth']}): "
                f"not regular and injective")
    if jac["undecided"]:
        u = jac["undecided"][0]
        more = f", {len(jac['undecided'])} patches undecided" if len(jac["undecided"]) > 1 else ""
        return (f"sign of det undecided ({jac['limit']}{more}): {u['patch']} sub-patch '{u['first']['path']}' "
                f"(depth {u['first']['depth']})")
    return f"winding number not proven ({jac['limit']})"


def _why(rec, kind="certification"):
    """A short signature of why a valence is not certified / Condition 5.a / the Jacobian is not proven at
    any cap tried (valences with the same signature form a range)."""
    if "error" in rec:
        return f"error: {rec['error'][:120]}"
    last = rec["depths"][-1] if rec.get("depths") else None
    if kind == "condition_5a":
        return _why_5a(rec) if last and last["failing"] else "not computed"
    if kind == "jacobian":
        return _why_jacobian(last["jacobian"]) if last and "jacobian" in last else "not computed"
    first = rec.get("first_unproven")
    if first in ("regularity", "condition_5a") and last and last["failing"]:
        routes = f"Condition 5.a: {_why_5a(rec)}"
        if "jacobian" in last:
            routes += f"; Jacobian: {_why_jacobian(last['jacobian'])}"
        return f"{first} not proven ({routes})"
    return f"{first}: {rec['reason'].split(': ', 1)[-1][:200]}"


def _block(records, depths, key, kind):
    """Ranges of N by the cap at which 'key' is first reached, where that stops, the reasons by range."""
    ok = [r for r in records if r.get(key) is not None]
    bad = [r for r in records if r.get(key) is None]
    stops = bad[0]["N"] if bad else None
    reasons = []
    for r in bad:
        why = _why(r, kind)
        if reasons and reasons[-1]["why"] == why and r["N"] == reasons[-1]["Ns"][-1] + 1:
            reasons[-1]["Ns"].append(r["N"])
        else:
            reasons.append({"why": why, "Ns": [r["N"]]})
    by_cap = {d: [r["N"] for r in ok if r[key] == d] for d in depths}
    return {"at": {str(d): _runs(Ns) for d, Ns in by_cap.items() if Ns}, "not": _runs([r["N"] for r in bad]),
            "stops_at": stops, "above_stop": _runs([r["N"] for r in ok if stops is not None and r["N"] > stops]),
            "reasons": [{"N": _runs(c["Ns"]), "why": c["why"]} for c in reasons]}


def summarise(records, depths):
    """Per outcome (certification, Condition 5.a, the Jacobian): ranges of N by the cap at which it is
    first reached, where it stops, and the reasons by range."""
    records = sorted(records, key=lambda r: r["N"])
    out = {"certification": _block(records, depths, "certified_at", "certification"),
           "condition_5a": _block(records, depths, "condition_5a_at", "condition_5a")}
    if any("jacobian" in c for r in records for c in r.get("depths", [])):
        out["jacobian"] = _block(records, depths, "jacobian_at", "jacobian")
    return out


# ------------------------------------------------------------------------ text


_TITLES = {"certification": ("certified", "not certified", "certification stops"),
           "condition_5a": ("Condition 5.a proven", "Condition 5.a not proven", "Condition 5.a stops"),
           "jacobian": ("Jacobian proven", "Jacobian not proven", "the Jacobian route stops")}
_ROUTES = {"both": "both routes", "condition_5a": "Condition 5.a route", "jacobian": "Jacobian route",
           "none": "no route"}


def _meaning(report):
    if report.get("mode") == "condition_5a":
        return ("Condition 5.a alone (--condition-5a-only: the eigenvector and the quadtrees, no Table 3, no spectrum, "
                "no Jacobian): 'certified' below means Condition 5.a proven, not a certification")
    return ("'certified at depth D' means `certify --scheme NAME --N n --max-depth D` writes a certified certificate "
            "for it; regularity is proven by Condition 5.a (Remark 5.3) or by the interval Jacobian (claim "
            "'jacobian'), the sections below give each route's own frontier")


def _route_5a_line(d):
    if d["condition_5a"] is True:
        return f"Condition 5.a proven (depth {d['reached']}, {d['leaves']} leaves)"
    parts = [f"{_label(c)}: {c['failed_leaves']} failing leaves, first at depth {c['failures'][0]['depth']} path "
             f"{c['failures'][0]['path'] or '(root)'}: {c['failures'][0]['inequality']}" for c in d["failing"]]
    return f"Condition 5.a {d['condition_5a']} ({d['limit']}): " + "; ".join(parts)


def _depth_lines(rec):
    lines = []
    for d in rec.get("depths", []):
        status = (f"certified ({_ROUTES.get(d.get('route'), d.get('route'))})" if d["certified"]
                  else f"not certified (first unproven: {d['first_unproven']})")
        line = f"cap {d['max_depth']}: {status}; {_route_5a_line(d)}"
        if "jacobian" in d:
            line += "; Jacobian " + ("proven" if d["jacobian"]["result"] is True else
                                     f"{d['jacobian']['result']}: {_why_jacobian(d['jacobian'])}")
        lines.append(line)
    return lines


def _persistence_lines(rec):
    """Per failing check and cap: how many of its recorded failing leaves still fail below at each later cap."""
    groups = {}
    for p in rec.get("persistence", []):
        groups.setdefault((p["check"], p["at_max_depth"]), []).append(p)
    lines = []
    for (check, cap), leaves in groups.items():
        later = []
        for k, x in enumerate(leaves[0]["later"]):
            if x["check_passes"]:
                later.append(f"cap {x['max_depth']}: the check passes")
                break
            still = [leaf["path"] for leaf in leaves if leaf["later"][k]["failing_below"]]
            below = sum(leaf["later"][k]["failing_below"] for leaf in leaves)
            later.append(f"cap {x['max_depth']}: {len(still)} of them still fail below"
                         + (f" ({below} failing leaves under {', '.join(p or '(root)' for p in still)})"
                            if still else ""))
        lines.append(f"{check}, the {len(leaves)} first failing leaves at cap {cap} "
                     f"({', '.join(leaf['path'] or '(root)' for leaf in leaves)}): " + "; ".join(later))
    return lines


def _span(lo_hi):
    return f"{lo_hi[0]:.3g}..{lo_hi[1]:.3g}"


def _leaf_line(label, leaf):
    f64 = ("fails the same inequality" if leaf["same"] else
           f"fails {leaf['float64_fails']}" if leaf["float64_fails"] else "passes (the interval width fails it)")
    b = leaf["below"]
    below = (f"float64 nets pass {b['passes_after']} level(s) below it" if b["passes_after"] is not None
             else f"float64 nets still fail {len(b['failing']) - 1} level(s) below it ({b['failing'][-1]} nets)")
    return f"{label} leaf {leaf['path'] or '(root)'} (depth {leaf['depth']}): float64 {f64}; {below}"


def _diagnosis_lines(diag):
    lines = [diag["note"]]
    for c in diag["checks"]:
        label = f"patch ({c['patch'][0]},{c['patch'][1]}) {c['coordinate']}"
        lines += [_leaf_line(label, leaf) for leaf in c["leaves"]]
        ps, ls, comp = c["patch_samples"], c["leaf_samples"], f"{c['coordinate']}_u"
        lines.append(f"{label} sampled on {ps['samples']} sub-faces of the patch: "
                     f"{_sign_text(ps['jacobian'], 'Jacobian')} (normalised {_span(ps['jacobian'])}), "
                     f"u-derivative {c['coordinate']}-component (normalised) {_span(ps[comp])}; on {ls['samples']} "
                     f"at the first failing leaf: Jacobian {_span(ls['jacobian'])}, {c['coordinate']}-component "
                     f"{_span(ls[comp])}")
        lines.append(f"{label} verdict (NOT A PROOF): {c['verdict']}")
    return lines


def _timing_line(records):
    t = {r["N"]: r.get("seconds_total", 0.0) for r in records}
    marks = [N for N in (50, 100, 150, 200, 250, 300, 400, 500) if N in t]
    worst = max(t, key=t.get) if t else None
    return (f"{sum(t.values()):.0f} s of computation for {len(t)} valences"
            + ("; per valence: " + ", ".join(f"N={N} {t[N]:.1f} s" for N in marks) if marks else "")
            + (f"; slowest N={worst} {t[worst]:.1f} s" if worst is not None else ""))


def _detail_lines(records, N, kind, indent):
    """The valence N in detail: every cap, failing leaves across caps, the diagnosis (Condition 5.a)."""
    rec = next(r for r in records if r["N"] == N)
    what = {"certification": rec.get("reason") or rec.get("error", ""),
            "condition_5a": rec.get("condition_5a_reason", ""), "jacobian": _why(rec, "jacobian")}[kind]
    lines = [f"N = {N}: {what}"] + [indent + x for x in _depth_lines(rec)]
    if kind != "jacobian":
        persist = _persistence_lines(rec)
        if persist:
            lines.append(indent + "Condition 5.a's failing leaves across caps (from the recorded quadtrees):")
            lines += [indent * 2 + x for x in persist]
        if rec.get("diagnosis"):
            lines.append(indent + "diagnosis of Condition 5.a:")
            lines += [indent * 2 + x for x in _diagnosis_lines(rec["diagnosis"])]
    return lines


def _block_lines(block, kind, indent, records):
    ok, not_ok, stops = _TITLES[kind]
    rows = [(f"{ok} at depth {d}", runs) for d, runs in block["at"].items()]
    rows += [(f"{not_ok} at any cap", block["not"])] if block["not"] else []
    width = max(len(name) for name, _ in rows) if rows else 0
    lines = [f"{indent}{name:<{width}}: N = {runs}" for name, runs in rows]
    if block["not"]:
        lines.append(f"{indent}{stops} at N = {block['stops_at']}"
                     + (f" (again above it: N = {block['above_stop']})" if block["above_stop"] else ""))
        lines.append(indent + "why, by range of N:")
        lines += [f"{indent * 2}N = {r['N']}: {r['why']}" for r in block["reasons"]]
        lines.append(indent + "the first such valence in detail:")
        lines += [indent * 2 + x for x in _detail_lines(records, block["stops_at"], kind, indent)]
    return lines


_SECTIONS = (("certification", "certification"), ("condition_5a", "Condition 5.a (the paper's test, Remark 5.3)"),
             ("jacobian", "the interval Jacobian (claim 'jacobian')"))


def format_text(report):
    """The readable summary of a frontier report (the dict of :func:`run_frontier`)."""
    ind = "  "
    out = [f"certify frontier {report['tool']['version']}: depth caps {', '.join(map(str, report['depths']))}; "
           f"computed in memory; {_meaning(report)}"]
    for s in report["schemes"]:
        out += ["", f"{s['scheme']}, N = {s['valences']}:"]
        for kind, title in _SECTIONS:
            if kind in s["summary"] and not (kind == "condition_5a" and report.get("mode") == "condition_5a"):
                out.append(f"{ind}{title}:")
                out += _block_lines(s["summary"][kind], kind, ind * 2, s["records"])
        out.append(ind + "time: " + _timing_line(s["records"]))
    out += [f"\nerror: {e}" for e in report["errors"]]
    return "\n".join(out)


def format_markdown(report):
    """The report as Markdown (docs/frontier.md): commands, ranges per scheme and route, reasons, details."""
    out = ["# The proof frontier", "",
           f"Generated by `certify frontier` (certify {report['tool']['version']}, {report.get('executor', '')}, "
           f"{report.get('wall_seconds', 0):.0f} s wall) with", "", "```", report["command"], "```", "",
           f"Depth caps: {', '.join(map(str, report['depths']))}; for each valence the smallest cap that reaches an "
           "outcome is given (the outcome at every cap is read off one run at the largest cap, which is exactly "
           "what each cap's own run gives; the default net and node budgets). Every valence is computed in memory "
           f"and nothing is written; {_meaning(report)}. The diagnoses are labelled NOT A PROOF: float64 "
           "evaluations that decide nothing (certify/frontier.py, functions `approx_*`).", ""]
    for s in report["schemes"]:
        out += [f"## {s['scheme']}, N = {s['valences']}", ""]
        for kind, title in _SECTIONS:
            if kind not in s["summary"] or (kind == "condition_5a" and report.get("mode") == "condition_5a"):
                continue
            block = s["summary"][kind]
            ok, not_ok, stops = _TITLES[kind]
            out += [f"### {title[0].upper() + title[1:]}", "", "| outcome | valences |", "|---|---|"]
            out += [f"| {ok} at depth {d} | {runs} |" for d, runs in block["at"].items()]
            out += [f"| {not_ok} at any cap | {block['not']} |"] if block["not"] else []
            out.append("")
            if block["not"]:
                out += [f"{stops[0].upper() + stops[1:]} at **N = {block['stops_at']}**"
                        + (f" (again above it: N = {block['above_stop']})." if block["above_stop"] else "."), "",
                        "Why, by range of N:", ""]
                out += [f"- N = {r['N']}: {r['why']}" for r in block["reasons"]]
                out += ["", "The first such valence in detail:", "", "```"]
                out += _detail_lines(s["records"], block["stops_at"], kind, "  ") + ["```", ""]
        out += ["Time: " + _timing_line(s["records"]) + ".", ""]
    out += [f"- error: {e}" for e in report["errors"]]
    return "\n".join(out).rstrip() + "\n"


# ------------------------------------------------------------------------ the command


def _schemes(text):
    names = available_schemes() if text == "all" else [t.strip() for t in text.split(",") if t.strip()]
    if not names:
        raise FrontierError("--scheme: no scheme named")
    return [load_scheme(n) for n in names]


def _tasks(schemes, valences, depths, diagnose, only_5a, notes):
    tasks = []
    for scheme in schemes:
        kept, skipped = skip_notes(scheme, valences)
        notes += skipped
        tasks += [(scheme.path, scheme.data, N, depths, diagnose, only_5a) for N in kept]
    return sorted(tasks, key=lambda t: -t[2])          # costly valences first: balanced jobs


def _checkpoint_key(task):
    """What a checkpointed record must match to be reused: the scheme definition's hash, N, the caps,
    the mode, the diagnosis flag and the certify version."""
    from .model.canonical import content_hash
    path, data, N, depths, diagnose, only_5a = task
    return {"scheme_sha256": content_hash(data), "N": N, "depths": list(depths), "diagnose": diagnose,
            "only_5a": only_5a, "version": __version__}


def _read_checkpoint(path):
    """{json key: record} of a checkpoint file (one JSON line {"key", "record"} per finished valence; a
    truncated last line, from an interrupted run, is ignored)."""
    out = {}
    try:
        with open(path, encoding="utf-8") as handle:
            for line in handle:
                try:
                    item = json.loads(line)
                    out[json.dumps(item["key"], sort_keys=True)] = item["record"]
                except (ValueError, KeyError, TypeError):
                    continue
    except FileNotFoundError:
        pass
    except OSError as exc:
        raise FrontierError(f"--checkpoint: cannot read {path} ({exc.strerror or exc})") from None
    return out


def _append(path):
    """The checkpoint opened for appending, after a newline if a killed run left a line unfinished."""
    handle = open(path, "a+", encoding="utf-8")
    if handle.tell():
        handle.seek(handle.tell() - 1)
        last = handle.read(1)
        if last != "\n":
            handle.write("\n")
    return handle


def run_frontier(schemes, valences, depths, jobs=1, executor="local", diagnose=True, progress_stream=None,
                 command="", only_5a=False, checkpoint=None):
    """The frontier report (a JSON-able dict) of the schemes over the valences (only_5a: Condition 5.a alone).

    checkpoint: a file of finished records (JSON lines), appended to as valences finish and read at the
    start, so an interrupted run continues where it stopped (records of another scheme definition,
    version or option are not reused)."""
    from .cli import Progress
    spec = check_available(parse_executor(executor, jobs))
    notes, errors = [], []
    tasks = _tasks(schemes, valences, depths, diagnose, only_5a, notes)
    if not tasks:
        raise FrontierError("nothing to do: " + ("; ".join(notes) or "no requested valence is defined"))
    done = _read_checkpoint(checkpoint) if checkpoint else {}
    records = {s.name: [] for s in schemes}
    todo = []
    for task in tasks:
        rec = done.get(json.dumps(_checkpoint_key(task), sort_keys=True))
        (records[rec["scheme"]].append(rec) if rec is not None else todo.append(task))
    if len(todo) < len(tasks):
        notes.append(f"{len(tasks) - len(todo)} valences taken from the checkpoint {checkpoint}")
    progress = Progress(len(todo), progress_stream)
    t0 = time.perf_counter()
    with open_executor(spec) as client, (_append(checkpoint) if checkpoint else contextlib.nullcontext()) as saved:
        for i, rec in map_unordered(_frontier_task, todo, spec, client, key=lambda t: f"frontier-N{t[2]}"):
            if isinstance(rec, Lost):
                errors.append(f"{todo[i][1]['name']} N={todo[i][2]}: {rec.reason}")
                continue
            if "error" in rec:
                errors.append(rec["error"])
            elif saved is not None:
                saved.write(json.dumps({"key": _checkpoint_key(todo[i]), "record": rec}) + "\n")
                saved.flush()
            records[rec["scheme"]].append(rec)
            progress.step(rec["scheme"], rec["N"], {"certified": rec.get("certified_at") is not None},
                          rec["seconds_total"], False)
    report = {"tool": {"name": "certify", "version": __version__}, "command": command, "depths": depths,
              "mode": "condition_5a" if only_5a else "certificate",
              "notes": notes, "errors": errors, "wall_seconds": round(time.perf_counter() - t0, 1),
              "executor": spec.describe(), "schemes": []}
    for s in schemes:
        recs = sorted(records[s.name], key=lambda r: r["N"])
        report["schemes"].append({"scheme": s.name, "valences": _runs([r["N"] for r in recs]),
                                  "summary": summarise(recs, depths), "records": recs})
    return report


def _parser():
    p = argparse.ArgumentParser(prog="certify frontier", description=(
        "Where each scheme's proof ends, and why: which valences certify at which depth cap, the failing claim, "
        "patch, coordinate and inequality of the others, and a float64 diagnosis labelled NOT A PROOF. "
        "Computed in memory; writes no certificate."))
    p.add_argument("--scheme", help="scheme names or files, comma-separated, or 'all'")
    p.add_argument("--N", help="valences: a..b, a,b,c or a mix")
    p.add_argument("--max-depth", default=",".join(map(str, DEFAULT_DEPTHS)),
                   help="depth caps to try in turn, e.g. 10,12,14,16 (default) or 10..16")
    p.add_argument("--jobs", type=int, default=1, help="valences computed in parallel (default 1)")
    p.add_argument("--executor", default="local", help="local (default), dask or dask://HOST:PORT (as certify)")
    p.add_argument("--no-diagnosis", action="store_true", help="skip the float64 diagnosis")
    p.add_argument("--condition-5a-only", action="store_true",
                   help="only the eigenvector and Condition 5.a (no Table 3, no spectrum: fast at high N; a valence "
                        "is then reported as 'Condition 5.a proven at depth D', not as certified)")
    p.add_argument("--json", action="store_true", help="the report as JSON (same as --format json)")
    p.add_argument("--format", choices=("text", "json", "md"), default=None, help="text (default), json or md")
    p.add_argument("-o", "--output", default=None, help="write the report to FILE instead of stdout")
    p.add_argument("--checkpoint", default=None, metavar="FILE",
                   help="append each finished valence to FILE (JSON lines) and reuse the ones found there: an "
                        "interrupted run continues where it stopped")
    p.add_argument("--render", default=None, metavar="JSON",
                   help="format a report saved with --json -o JSON again (no computation)")
    return p


def _read_report(path):
    """A report written by ``certify frontier --json -o FILE`` (for --render)."""
    try:
        with open(path, encoding="utf-8") as handle:
            report = json.load(handle)
    except OSError as exc:
        raise FrontierError(f"--render: cannot read {path} ({exc.strerror or exc})") from None
    except ValueError as exc:
        raise FrontierError(f"--render: {path} is not JSON ({str(exc)[:80]})") from None
    if not isinstance(report, dict) or not {"tool", "depths", "schemes", "errors", "command"} <= set(report):
        raise FrontierError(f"--render: {path} is not a frontier report (certify frontier --json)")
    return report


def frontier_main(argv):
    """certify frontier ...: exit 0 (the report is complete, whatever it says), 2 bad input or a valence
    that could not be computed."""
    from .cli import parse_valences
    args = _parser().parse_args(argv)
    fmt = args.format or ("json" if args.json else "text")
    if args.render:
        report = _read_report(args.render)
    else:
        if not args.scheme or not args.N:
            raise FrontierError("--scheme and --N are required (or --render FILE)")
        if args.jobs < 1:
            raise FrontierError("--jobs must be >= 1")
        depths = parse_depths(args.max_depth)
        valences = parse_valences(args.N)
        schemes = _schemes(args.scheme)
        report = run_frontier(schemes, valences, depths, args.jobs, args.executor, not args.no_diagnosis,
                              sys.stderr, "certify frontier " + " ".join(argv), args.condition_5a_only,
                              args.checkpoint)
    text = {"json": lambda r: json.dumps(r, indent=1, sort_keys=True), "md": format_markdown,
            "text": format_text}[fmt](report)
    if args.output:
        from .certificate import write_atomic_text
        write_atomic_text(args.output, text if text.endswith("\n") else text + "\n")
    else:
        print(text)
    for note in report.get("notes", []):
        print(f"note: {note}", file=sys.stderr)
    return 2 if report["errors"] else 0
