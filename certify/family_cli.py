"""``certify family --scheme NAME --mode K --t A..B --N LIST [--family gamma|beta]``: scheme families
(certify.family); also ``certify family --scheme FAMILY.toml --N LIST`` and ``certify --scheme FAMILY.toml
--N LIST`` for a family file (:func:`family_file`: a mode, an affine family S + t Delta with
``[family.delta]``, two parameters with ``[family.delta.t]`` and ``[family.delta.u]``, or a scheme file with
``[parameters] t = [a, b]`` (and ``u = [c, d]``), :mod:`certify.model.parametric`).

Per valence, one line: the exact t-interval of the box on which S_t (every gamma_j plus
t cos(2 pi k (j - 1) / N); or every beta_j plus t (cos(2 pi k (j - 1) / N) + cos(2 pi k (j - 2) / N))) stays
certified, with the nature of each end, or why the theorem does not apply.
With ``--out DIR`` each analysed valence is also written as a family certificate,
``DIR/families/<scheme>-mode<k>/NXXX.json`` (schema ``certify-family/1``: the box as consecutive segments
"certified", "fails" and "undecided" (at most ``--resolution`` wide), with the scheme's own valence
certificate embedded), replayed by the checker (:mod:`certify.check.replay_family`) before it is written;
``certify verify DIR`` replays them again.  Exit status 0 (every valence analysed), 1 (some valence not
analysed: the reason is printed; or a fresh certificate that does not replay), 2 bad input.
"""

import argparse
import json
import re
import sys
from fractions import Fraction

from .family import DEFAULT_RESOLUTION, MIN_RESOLUTION, FamilyError, _short, analyse, family_certificate, show_number

__all__ = ["family_main", "parse_box", "family_data", "family_file", "run_family_file"]

DESCRIPTION = ("For the family S_t of a scheme whose gammas (or betas) move along one symmetric Fourier mode k "
               "(gamma_j + t cos(2 pi k (j - 1) / N)), prove per valence the exact t-interval of the box on which S_t "
               "stays certified (convergence, C1, bounded-curvature spectrum): only blocks k and N - k move, in one "
               "entry of the piece K3 of (4.5), so the answer is the admissible C-interval of the Condition 4 "
               "threshold theorem.  A beta mode (beta_j + t (cos(2 pi k (j - 1) / N) + cos(2 pi k (j - 2) / N))) "
               "moves only entries between pieces: certified for every t.  A family file (schemes/families/*.toml) "
               "may instead declare any direction Delta ([family.delta]) or write the weights in a parameter t "
               "([parameters]): every block is classified exactly and the certified t is the intersection of the "
               "intervals of the moving K3 (where block 1 moves, also where Condition 5.a is proven on t-pieces "
               "for every t); with two parameters t and u ([family.delta.t] and [family.delta.u], or "
               "[parameters] t and u) the box is partitioned into certified, failing and undecided sub-boxes.")


class UsageError(ValueError):
    pass


_RATIONAL = re.compile(r"-?[0-9]+(/[0-9]+)?")


def parse_box(text, what="--t"):
    """'a..b' with rationals a <= b ('-1/8..1/64') -> (Fraction(a), Fraction(b)); ``what`` names the input in a
    message (the option --t, or a file's parameter)."""
    parts = [p.strip() for p in text.split("..")]
    if len(parts) != 2 or not all(_RATIONAL.fullmatch(p) for p in parts):
        raise UsageError(f"{what}: cannot read {text[:40]!r} (use a..b with rationals p or p/q, e.g. -1/8..1/64)")
    if max(map(len, parts)) > 60:
        raise UsageError(f"{what}: an end of more than 60 characters")
    try:
        a, b = (Fraction(p) for p in parts)
    except ZeroDivisionError:
        raise UsageError(f"{what}: cannot read {text[:40]!r} (a zero denominator)") from None
    if a > b:
        raise UsageError(f"{what}: empty box {text[:40]!r} ({a} > {b})")
    return a, b


_FAMILY_KEYS = {"base", "weights", "mode", "t", "resolution", "delta", "u", "depth"}
_TOP_KEYS = {"format", "name", "title", "family"}


def family_data(text):
    """The parsed TOML of ``text`` (a --scheme argument) if it names a .toml file of at most
    MAX_SCHEME_BYTES that parses and has a [family] table, else None (then it is read as a scheme file,
    whose reader says what is wrong with it)."""
    import tomllib
    from pathlib import Path
    from .model.scheme import MAX_SCHEME_BYTES
    path = Path(text)
    try:
        if path.suffix != ".toml" or not path.is_file() or path.stat().st_size > MAX_SCHEME_BYTES:
            return None
        with path.open("rb") as handle:
            data = tomllib.loads(handle.read(MAX_SCHEME_BYTES).decode("utf-8"))
    except (OSError, ValueError, RecursionError):     # TOMLDecodeError, UnicodeDecodeError, huge integers
        return None
    return data if "family" in data or "parameters" in data else None


def family_file(text, data):
    """(base scheme, weights moved, mode k, box, resolution) from the parsed family file ``data``
    (:func:`family_data`) read from the path ``text``:

        format = 1
        name = "nr-gamma-mode2"
        [family]
        base = "novara-romani"        # a scheme name, or a path relative to this file
        weights = "gamma"             # or "beta"
        mode = 2
        t = ["-1/4", "1/32"]
        resolution = "1/1048576"      # optional: the widest undecided segment

    or, in place of weights and mode, Delta (beta and/or gamma; t-free expressions of the scheme grammar):

        [family.delta]
        gamma = { default = "cos(2*pi*2*(j-1)/N) - cos(2*pi*3*(j-1)/N)" }

    which gives (base scheme, "affine", (name, Delta, None), box, resolution); a scheme file with
    ``[parameters]`` (:func:`_parametric_file`) gives (the file at t = 0, "affine", (name, Delta, the file's
    data, recorded as the family's source), box, resolution).  Raises UsageError with a one-line message for
    anything else."""
    from pathlib import Path
    from .model.scheme import load_scheme
    path = Path(text)
    if "parameters" in data:
        return _parametric_file(path, data)
    fam = data.get("family")
    extra = sorted(set(data) - _TOP_KEYS) + sorted(set(fam) - _FAMILY_KEYS if isinstance(fam, dict) else [])
    if data.get("format") != 1 or not isinstance(fam, dict) or extra:
        raise UsageError(f"{path}: a family file has format = 1 and a [family] table with {sorted(_FAMILY_KEYS)}"
                         + (f" (unknown: {extra[:4]})" if extra else ""))
    if "u" in fam:
        return _box_file(path, data, fam)
    if "depth" in fam:
        raise UsageError(f"{path}: [family] depth belongs to a two-parameter family (t and u)")
    if "delta" in fam:
        if "weights" in fam or "mode" in fam:
            raise UsageError(f"{path}: [family] has either delta (S + t Delta) or weights and mode (a Fourier mode)")
        from .model.scheme import NAME_PATTERN
        if not isinstance(data.get("name"), str) or not NAME_PATTERN.fullmatch(data["name"]):
            raise UsageError(f"{path}: an affine family needs a safe name (lower-case letters, digits, - and _)")
        if not isinstance(fam["delta"], dict) or not fam["delta"] or set(fam["delta"]) - {"beta", "gamma"}:
            raise UsageError(f"{path}: [family.delta] moves beta and/or gamma (alpha would move Conditions 2-3)")
    elif fam.get("weights", "gamma") not in ("gamma", "beta"):
        raise UsageError(f"{path}: [family] weights must be \"gamma\" or \"beta\"")
    elif type(fam.get("mode")) is not int or fam["mode"] < 2:
        raise UsageError(f"{path}: [family] mode must be an integer >= 2")
    t = fam.get("t")
    if not (isinstance(t, list) and len(t) == 2 and all(isinstance(x, str) for x in t)):
        raise UsageError(f"{path}: [family] t must be two rationals as strings, [\"a\", \"b\"]")
    box = parse_box(f"{t[0]}..{t[1]}", f"{path}: [family] t")
    resolution = _resolution(fam.get("resolution", str(DEFAULT_RESOLUTION)))
    base = fam.get("base")
    if not isinstance(base, str) or not base:
        raise UsageError(f"{path}: [family] base must name a scheme")
    relative = path.parent / base
    scheme = load_scheme(str(relative) if relative.suffix == ".toml" else base)
    if "delta" in fam:
        return scheme, "affine", (data["name"], fam["delta"], None), box, resolution
    return scheme, fam.get("weights", "gamma"), fam["mode"], box, resolution


def _box_file(path, data, fam):
    """family_file for a two-parameter family (:mod:`certify.family_box`): [family] base, t, u, optional depth,
    and [family.delta.t], [family.delta.u] (beta and/or gamma tables each); gives (base scheme, "affine-box",
    (name, {"t": Delta_t, "u": Delta_u}, depth, None), {"t": box, "u": box}, None)."""
    from .family_box import DEFAULT_DEPTH, MAX_DEPTH
    from .model.family import PARAMETERS
    from .model.scheme import NAME_PATTERN, load_scheme
    if {"weights", "mode", "resolution"} & set(fam):
        raise UsageError(f"{path}: a two-parameter family has base, t, u, depth and [family.delta.t], [family.delta.u]")
    if not isinstance(data.get("name"), str) or not NAME_PATTERN.fullmatch(data["name"]):
        raise UsageError(f"{path}: a family needs a safe name (lower-case letters, digits, - and _)")
    delta = fam.get("delta")
    if not isinstance(delta, dict) or sorted(delta) != sorted(PARAMETERS) or not all(
            isinstance(d, dict) and d and not set(d) - {"beta", "gamma"} for d in delta.values()):
        raise UsageError(f"{path}: [family.delta.t] and [family.delta.u] each move beta and/or gamma")
    box = {}
    for p in PARAMETERS:
        ends = fam.get(p)
        if not (isinstance(ends, list) and len(ends) == 2 and all(isinstance(x, str) for x in ends)):
            raise UsageError(f"{path}: [family] {p} must be two rationals as strings, [\"a\", \"b\"]")
        box[p] = parse_box(f"{ends[0]}..{ends[1]}", f"{path}: [family] {p}")
    depth = fam.get("depth", DEFAULT_DEPTH)
    if type(depth) is not int or not 0 <= depth <= MAX_DEPTH:
        raise UsageError(f"{path}: [family] depth must be an integer in 0..{MAX_DEPTH}")
    base = fam.get("base")
    if not isinstance(base, str) or not base:
        raise UsageError(f"{path}: [family] base must name a scheme")
    relative = path.parent / base
    scheme = load_scheme(str(relative) if relative.suffix == ".toml" else base)
    return scheme, "affine-box", (data["name"], delta, depth, None), box, None


def _parametric_file(path, data):
    """family_file for a [parameters] file (:mod:`certify.model.parametric`): the scheme at t = 0 (named
    ``<name>-at-t0``), "affine", (name, Delta, the file's data: recorded as the family's source), box,
    resolution; with t and u, "affine-box", (name, {"t": Delta_t, "u": Delta_u}, depth, the file's data),
    {"t": box, "u": box}, None."""
    from .family_box import DEFAULT_DEPTH, MAX_DEPTH
    from .model.scheme import NAME_PATTERN, SchemeError, scheme_from_data
    from .model.parametric import ParameterError, base_name, parametric_box, parametric_family
    if "family" in data:
        raise UsageError(f"{path}: a file has [parameters] or [family], not both")
    name = data.get("name")
    if not isinstance(name, str) or not NAME_PATTERN.fullmatch(name) or len(name) > 56:
        raise UsageError(f"{path}: a [parameters] file needs a safe name of at most 56 characters")
    two = isinstance(data.get("parameters"), dict) and "u" in data["parameters"]
    try:
        if two:
            base, deltas, ends, depth = parametric_box(data)
            box = {p: parse_box(f"{a}..{b}", f"{path}: [parameters] {p}") for p, (a, b) in ends.items()}
        else:
            base, delta, t, resolution = parametric_family(data)
            box = parse_box(f"{t[0]}..{t[1]}", f"{path}: [parameters] t")
        scheme = scheme_from_data({**base, "name": base_name(name)}, f"{path} at t = 0")
    except ParameterError as exc:
        raise UsageError(f"{path}: {exc}") from None
    except SchemeError as exc:
        raise UsageError(str(exc)) from None
    if not two:
        return scheme, "affine", (name, delta, data), box, _resolution(resolution or str(DEFAULT_RESOLUTION))
    depth = DEFAULT_DEPTH if depth is None else depth
    if type(depth) is not int or not 0 <= depth <= MAX_DEPTH:
        raise UsageError(f"{path}: [parameters] depth must be an integer in 0..{MAX_DEPTH}")
    return scheme, "affine-box", (name, deltas, depth, data), box, None


def _file_results(args, data, valences, out):
    """(results, resolution) of a family file for ``certify family --scheme FILE`` (no --mode, --t, --family)."""
    if args.mode is not None or args.t is not None or args.family != "gamma":
        raise UsageError(f"{args.scheme}: a family file gives the family and the box (no --mode, --t, --family)")
    scheme, weights, k, box, resolution = family_file(args.scheme, data)
    if args.resolution != str(DEFAULT_RESOLUTION):      # given on the command line: it overrides the file's
        resolution = _resolution(args.resolution)
    analyse_one = _analyser(scheme, weights, k, box, args.max_depth)
    return _kept_on_interrupt(analyse_one, valences, args.out, resolution, out), resolution


def _analyser(scheme, weights, k, box, max_depth):
    """N -> the FamilyResult (BoxResult for two parameters) of what :func:`family_file` read."""
    if weights == "affine-box":
        from .family_box import analyse_box
        name, deltas, depth, source = k
        return lambda N: analyse_box(scheme, deltas, box, N, max_depth, name, depth, source)
    if weights == "affine":
        from .family import analyse_affine
        name, delta, source = k
        return lambda N: analyse_affine(scheme, delta, box, N, max_depth, name, source)
    return lambda N: analyse(scheme, k, box, N, max_depth, weights)


def _kept_on_interrupt(analyse_one, valences, out_dir, resolution, out):
    """[analyse_one(N) for N in valences]; on an interrupt (Ctrl-C) the certificates of the valences analysed
    before it are written to ``out_dir`` (replayed first, as always) before the interrupt goes on."""
    done = []
    try:
        for N in valences:
            done.append(analyse_one(N))
    except KeyboardInterrupt:
        if out_dir is not None and done:
            _write(done, out_dir, resolution, out)
        raise
    return done


def run_family_file(args, data, out=None):
    """``certify --scheme family.toml --N ...`` (``data``: the file parsed by :func:`family_data`): as
    ``certify family`` with the file's base, weights, mode and box, writing the family certificates to
    --out (families/<folder>/NXXX.json)."""
    from .cli import parse_valences
    out = sys.stdout if out is None else out
    scheme, weights, k, box, resolution = family_file(args.scheme, data)
    results = _kept_on_interrupt(_analyser(scheme, weights, k, box, args.max_depth), parse_valences(args.N),
                                 args.out, resolution, out)
    for r in results:
        print(json.dumps(_json(r)) if args.json else r.line(), file=out)
    if len(results) > 1 and not args.json and not _boxed(results):
        print(_common_line(results), file=out)
    bad = _write(results, args.out, resolution, out)
    return 1 if bad or any(r.why for r in results) else 0


def _parser():
    p = argparse.ArgumentParser(prog="certify family", description=DESCRIPTION)
    p.add_argument("--scheme", required=True, help="a scheme name or file (its general rule's gamma is moved), or a "
                                                   "family file (schemes/families/*.toml: then no --mode, --t, --family)")
    p.add_argument("--mode", type=int, help="the Fourier mode k (2 <= k < N/2)")
    p.add_argument("--family", choices=("gamma", "beta"), default="gamma",
                   help="the weights moved: gamma (default; the piece K3 moves) or beta (only couplings move)")
    p.add_argument("--t", help="the parameter box a..b (rationals)")
    p.add_argument("--N", required=True, help="valences: a..b, a,b,c or a mix")
    p.add_argument("--max-depth", type=int, default=10, help="Condition 5.a's depth cap for the base scheme")
    p.add_argument("--json", action="store_true", help="one JSON object per valence instead of text")
    p.add_argument("--table", choices=TABLE_FORMATS, default=None,
                   help="one table of the valences instead of text: md, csv or tex (booktabs), for a paper")
    p.add_argument("--out", default=None, metavar="DIR",
                   help="write family certificates to DIR/families/<scheme>-mode<k>/NXXX.json (replayed first)")
    p.add_argument("--figure", default=None, metavar="FILE",
                   help="also draw the certified t-interval per valence (PNG, SVG or PDF; needs certify[plot])")
    p.add_argument("--resolution", default=str(DEFAULT_RESOLUTION),
                   help=f"the widest undecided segment of a certificate, a rational (default {DEFAULT_RESOLUTION})")
    return p


def _resolution(text):
    try:
        r = Fraction(text)
    except (ValueError, ZeroDivisionError):
        raise UsageError(f"--resolution: cannot read {text[:40]!r}") from None
    if not MIN_RESOLUTION <= r <= 1 or len(str(r)) > 40:
        raise UsageError("--resolution: use a rational in [1/2^96, 1] of at most 40 characters")
    return r


def _write(results, out_dir, resolution, out):
    """Each analysed valence's certificate, replayed by the checker, then written atomically."""
    from pathlib import Path
    from .certificate import document_text, write_atomic_text
    from .check.errors import CheckFailure
    from .check.replay_family import verify_family_content
    bad = 0
    for r in results:
        if r.why:
            continue
        content = family_certificate(r, resolution) if not _boxed([r]) else _box_certificate(r)
        try:
            checked = verify_family_content(json.loads(json.dumps(content)))
        except CheckFailure as exc:                 # a producer bug: never written
            print(f"FAIL (fresh family certificate N={r.N}): {exc}", file=out)
            bad += 1
            continue
        path = Path(out_dir) / "families" / checked.folder / f"N{r.N:03d}.json"
        path.parent.mkdir(parents=True, exist_ok=True)
        write_atomic_text(path, document_text(content))
        print(f"{checked.line()} [written to {path}]", file=out)
    return bad


def _boxed(results):
    from .family_box import BoxResult
    return any(isinstance(r, BoxResult) for r in results)


def _box_certificate(r):
    from .family_box import box_certificate
    return box_certificate(r)


def _common_line(results):
    """One line: the t certified at every valence asked for (certify.family.common_interval)."""
    from .family import common_interval
    from .valences import show_valences
    Ns = f"N = {show_valences([r.N for r in results])}"
    if any(r.why for r in results):
        return f"all valences ({Ns}): not every valence was analysed"
    try:
        common = common_interval(results)
    except FamilyError as exc:
        return f"all valences ({Ns}): {exc}"
    if common is None:
        return f"all valences ({Ns}): no t of the box is certified at every valence"
    a, b, a_closed, b_closed, Na, Nb = common
    return (f"all valences ({Ns}): certified at every valence exactly for t in {'[' if a_closed else '('}"
            f"{_short(a)}, {_short(b)}{']' if b_closed else ')'} (the lower end from N={Na}, the upper from N={Nb})")


def _json(r):
    if _boxed([r]):
        from .model.canonical import content_hash
        out = {"N": r.N, "family": "affine-box", "name": r.name, "why": r.why, "depth": r.depth,
               "box": {p: [str(a), str(b)] for p, (a, b) in r.box.items()}, "delta": r.deltas,
               "delta_sha256": content_hash(r.deltas)}
        if not r.why:
            verdicts = "cfun" if r.charmap is not None else "cfu"         # 'n': Condition 5.a unproven
            out["area"] = {v: str(r.area(v)) for v in verdicts}
            out["sub_boxes"] = {v: sum(1 for *_, w in r.leaves if w == v) for v in verdicts}
        return out
    out = {"N": r.N, "k": r.k, "family": r.family, "box": [str(r.box[0]), str(r.box[1])], "why": r.why}
    if r.family == "affine":
        from .model.canonical import content_hash
        out.update(k=r.name, delta=r.delta, delta_sha256=content_hash(r.delta))
    if not r.why:
        out["ends"] = {side: {"condition": cond, "t": show_number(v)} for side, (cond, v) in r.ends.items()}
        out["certified"] = None if r.certified is None else {
            "lo": show_number(r.certified[0]), "hi": show_number(r.certified[1]), "lo_closed": r.certified[2],
            "hi_closed": r.certified[3]}
    return out


TABLE_FORMATS = ("md", "csv", "tex")


def table_rows(results):
    """(header, rows) of the results of this run, one row per valence, every cell a string: for one parameter
    N, the certified t (exact ends, brackets for closed ends), the lower and the upper end (what happens
    there, at which t); for a box N, the fractions of its area certified, failing and undecided (exact) and
    the counts of sub-boxes.  A valence not analysed says why."""
    if _boxed(results):
        moves = any(r.charmap is not None for r in results)        # block 1 moves: a column for 'n' (5.a unproven)
        verdicts, names = ("cfun", ["certified", "failing", "undecided", "5.a unproven"]) if moves else \
            ("cfu", ["certified", "failing", "undecided"])
        header = ["N"] + names + [f"sub-boxes ({' / '.join(names)})"]
        rows = []
        for r in results:
            if r.why:
                rows.append([str(r.N), f"not analysed: {r.why}"] + [""] * len(verdicts))
                continue
            counts = " / ".join(str(sum(1 for *_, v in r.leaves if v == w)) for w in verdicts)
            rows.append([str(r.N)] + [str(r.area(v)) for v in verdicts] + [counts])
        return header, rows
    header, rows = ["N", "certified t", "lower end", "upper end"], []
    for r in results:
        if r.why:
            rows.append([str(r.N), f"not analysed: {r.why}", "", ""])
            continue
        ends = [f"{r.ends[side][0]} at {_short(r.ends[side][1])}" if side in r.ends else "" for side in ("lower", "upper")]
        if r.certified is None:
            rows.append([str(r.N), "none"] + ends)
            continue
        lo, hi, lo_closed, hi_closed = r.certified
        rows.append([str(r.N), f"{'[' if lo_closed else '('}{_short(lo)}, {_short(hi)}{']' if hi_closed else ')'}"] + ends)
    return header, rows


def render_table(results, fmt):
    """The table of :func:`table_rows` as Markdown, CSV (the csv module's dialect) or a LaTeX booktabs tabular."""
    import csv
    import io
    from .report import tex_escape
    header, rows = table_rows(results)
    if fmt == "csv":
        buf = io.StringIO()
        csv.writer(buf, lineterminator="\n").writerows([header] + rows)
        return buf.getvalue()
    if fmt == "tex":
        lines = [r"\begin{tabular}{" + "l" * len(header) + "}", r"\toprule", " & ".join(map(tex_escape, header)) + r" \\",
                 r"\midrule"] + [" & ".join(map(tex_escape, row)) + r" \\" for row in rows] + [r"\bottomrule", r"\end{tabular}"]
        return "\n".join(lines) + "\n"
    cell = lambda x: x.replace("\\", "\\\\").replace("|", "\\|")      # noqa: E731
    return "\n".join("| " + " | ".join(map(cell, row)) + " |" for row in [header, ["---"] * len(header)] + rows) + "\n"


def family_main(argv, out=None):
    from .cli import parse_valences
    from .model.scheme import SchemeError, load_scheme
    out = sys.stdout if out is None else out
    args = _parser().parse_args(argv)
    try:
        valences = parse_valences(args.N)
        if not 0 <= args.max_depth <= 30:
            raise UsageError("--max-depth: use 0..30")
        data = family_data(args.scheme)
        if data is not None:
            results, resolution = _file_results(args, data, valences, out)
        else:
            if args.mode is None or args.t is None:
                raise UsageError("--mode and --t are required with a scheme (a family file gives them)")
            box = parse_box(args.t)
            if args.mode < 2:
                raise UsageError(f"--mode: {args.mode} (use an integer k >= 2; the theorem also needs k < N/2)")
            resolution = _resolution(args.resolution)
            scheme = load_scheme(args.scheme)
            results = _kept_on_interrupt(lambda N: analyse(scheme, args.mode, box, N, args.max_depth, args.family),
                                         valences, args.out, resolution, out)
    except (UsageError, FamilyError, SchemeError, ValueError) as exc:
        print(f"certify: error: {exc}", file=sys.stderr)
        return 2
    if args.table is not None:
        out.write(render_table(results, args.table))
    else:
        for r in results:
            print(json.dumps(_json(r)) if args.json else r.line(), file=out)
        if len(results) > 1 and not args.json and not _boxed(results):
            print(_common_line(results), file=out)
    if args.figure is not None:
        from .family import approx_draw_family
        from .plot import drawn
        fmt = args.figure.rsplit(".", 1)[-1].lower()
        fmt = fmt if fmt in ("png", "svg", "pdf") else "png"
        if _boxed(results):              # the partition of the box at the first valence analysed
            from .family_box import approx_draw_box
            done = [r for r in results if not r.why]
            draw = (lambda: approx_draw_box(done[0], args.figure, fmt)) if done else (lambda: None)
        else:
            draw = lambda: approx_draw_family(results, args.figure, fmt)      # noqa: E731
        if drawn(draw, args.figure):
            return 2
    bad = 0
    if args.out is not None:
        try:
            bad = _write(results, args.out, resolution, out)
        except OSError as exc:
            print(f"certify: error: {exc.filename or args.out}: {exc.strerror or exc}", file=sys.stderr)
            return 2
        except FamilyError as exc:
            print(f"certify: error: {exc}", file=sys.stderr)
            return 2
    return 1 if bad or any(r.why for r in results) else 0


if __name__ == "__main__":
    sys.exit(family_main(sys.argv[1:]))
