"""Condition 4.a as a theorem: the exact sigma threshold, and the admissible C_nu per valence.

Paper: Section 4, eq. (4.5) (the quartic det(K3 - lambda I) = lambda^4 - C lambda^3 + g lambda^2
+ h lambda + 2^-16 with g = -(3/2^10)(3c - 11), h = (128C - 80 + 18c - 2c^2)/2^15, c = cos(2 pi nu/N),
C = C_nu^N), and Section 5.2, Condition 4.a with the line (5.2) C = 25/64 - sigma (1 + c), whose
threshold sigma >= 29/2^10 the paper reads off plots (Figs. 3-4).

Proven here (the derivation: docs/condition4.md; the replay: :mod:`certify.check.replay_threshold`):

* every root of the quartic has modulus < 1/4 iff a0, ..., a4 > 0 and D3 > 0 (the Routh-Hurwitz
  conditions of the quartic's Moebius transform, polynomials in (c, C) with rational coefficients);
* along (5.2) the four roots have modulus < 1/4 for every c in (-1, 1] iff 9/320 < sigma < 19/48
  (both ends excluded: at sigma = 9/320 the quartic at c = 1 has the root lambda = 1/4, at
  sigma = 19/48 the root lambda = -1/4); the paper's 29/2^10 = 29/1024 > 9/320 = 28.8/2^10 is
  sufficient for the lower end but not sharp, and the paper states no upper end;
* at c = -1 every line gives C = 25/64, where lambda = 1/4 is a simple root and the other three
  have modulus < 1/4 (the paper's lambda_5 = 1/4 at nu = N/2).

The producer computes with python-flint (multivariate polynomials over Q, resultants, Arb root
isolation); the checker recomputes everything with Fractions and Sturm sequences.  The exact
conditions in (c, C) also give, per valence, the admissible open C-interval at each
c = cos(2 pi nu/N): :func:`admissible_C_intervals` (upper end: the root lambda = 1/4 piece
C < (349 - 27c - c^2)/960; lower end: lambda = -1/4 or a complex pair on |lambda| = 1/4), and
:func:`admissible` decides exactly whether given (c, C) in a cyclotomic field are admissible.
"""

import math
from fractions import Fraction

import flint
from flint import fmpq, fmpq_poly, fmpz_poly

from . import __version__
from .check.replay_threshold import COMPONENTS, CONDITIONS, SCHEMA
from .model.field import field

__all__ = ["SIGMA_LOWER", "SIGMA_UPPER", "PAPER_SIGMA", "build_threshold_certificate", "conditions_cC",
           "admissible", "admissible_C_intervals", "c_interval", "approx_quartic_roots", "approx_draw_region"]

SIGMA_LOWER = Fraction(9, 320)
SIGMA_UPPER = Fraction(19, 48)
PAPER_SIGMA = Fraction(29, 2 ** 10)
_CTX = flint.fmpq_mpoly_ctx.get(("c", "y"), "lex")       # y is C, or sigma along the line


def _q(x):
    return str(Fraction(int(x.p), int(x.q)) if isinstance(x, flint.fmpq) else Fraction(x))


def _frac(x):
    return Fraction(int(x.p), int(x.q))


# --- the polynomials ---------------------------------------------------------------------------

def _quartic_z(c, C):
    """Coefficients (lowest first) of q(z) = 256 p(z/4), p the quartic of (4.5)."""
    g = -fmpq(3, 2 ** 10) * (3 * c - 11)
    h = (128 * C - 80 + 18 * c - 2 * c ** 2) / 2 ** 15
    p = [fmpq(1, 2 ** 16) + 0 * c, h, g, -C, 1 + 0 * c]
    return [p[k] * fmpq(256, 4 ** k) for k in range(5)]


def _moebius(q, one):
    """a_0..a_n of (1-w)^n q((1+w)/(1-w)) (a_0 the coefficient of w^n)."""
    n = len(q) - 1
    by_power = [0 * one] * (n + 1)
    for k, qk in enumerate(q):
        factor = fmpq_poly([1, 1]) ** k * fmpq_poly([1, -1]) ** (n - k)
        for m in range(factor.degree() + 1):
            by_power[m] += qk * factor[m]
    return [by_power[n - i] for i in range(n + 1)]


def conditions_cC(c=None, C=None):
    """{a0..a4, D3}: the Routh-Hurwitz conditions (each > 0 iff all roots have modulus < 1/4), as
    polynomials in (c, C), or evaluated at given c, C (numbers of any ring, e.g. a cyclotomic field)."""
    if c is None:
        c, C = _CTX.gens()
    c, C = (fmpq(x.numerator, x.denominator) if isinstance(x, (int, Fraction)) else x for x in (c, C))
    one = c ** 0
    a = _moebius(_quartic_z(c, C), one)
    d3 = a[1] * a[2] * a[3] - a[0] * a[3] ** 2 - a[1] ** 2 * a[4]
    return dict(zip(CONDITIONS, a + [d3]))


def _along_sigma(P, name):
    c, s = _CTX.gens()
    out = P.compose(c, fmpq(25, 64) - s * (1 + c))
    if name == "a4":
        out, rem = divmod(out, 1 + c)
        assert rem == 0
    return out


def _univariate(P, var_index):
    """An mpoly in one variable as an fmpq_poly."""
    coeffs = {}
    for exps, v in P.to_dict().items():
        assert all(e == 0 for k, e in enumerate(exps) if k != var_index)
        coeffs[exps[var_index]] = v
    return fmpq_poly([coeffs.get(k, 0) for k in range(max(coeffs, default=0) + 1)])


def _monic(p):
    return p / p[p.degree()] if p.degree() >= 0 else p


def _critical(P):
    """{c=1, c=-1, resultant}: the monic critical polynomials in sigma of P(c, sigma)."""
    out = {"c=1": _univariate(P.subs({"c": 1}), 1), "c=-1": _univariate(P.subs({"c": -1}), 1)}
    out["resultant"] = (_univariate(P.resultant(P.derivative("c"), "c"), 1) if P.degrees()[0] >= 1
                        else fmpq_poly([1]))
    return {k: _monic(v) for k, v in out.items()}


def _bipoly_json(P):
    return sorted([int(e[0]), int(e[1]), _q(v)] for e, v in P.to_dict().items())


def _poly_json(p):
    return [_q(p[k]) for k in range(p.degree() + 1)]


# --- real roots, rigorously (Arb) ----------------------------------------------------------------

def _integer_poly(p):
    return fmpz_poly([int(p[k] * p.denom()) for k in range(p.degree() + 1)])


def _real_roots(p):
    """[(lo, hi, value or None)]: rational intervals, each holding one real root of p (Arb balls
    widened to dyadic ends), with the root itself where it is rational."""
    if p.degree() < 1:
        return []
    rational = [-_frac(f[0] / f[1]) for f, _ in fmpq_poly.factor(p)[1] if f.degree() == 1]
    out = []
    for root, _ in _integer_poly(p).complex_roots():
        if root.imag != 0:
            continue
        mid, rad = root.real.mid().man_exp(), root.real.rad().man_exp()
        m, r = Fraction(int(mid[0])) * Fraction(2) ** int(mid[1]), Fraction(int(rad[0])) * Fraction(2) ** int(rad[1])
        lo, hi = m - r, m + r
        value = next((v for v in rational if lo <= v <= hi), None)
        out.append((lo, hi, value) if value is None else (value, value, value))
    return out


def _roots_in_open(p, a, b):
    """Real roots of p (fmpq_poly, squarefree with no root at a or b) in (a, b), from Arb balls."""
    count = 0
    for root, _ in _integer_poly(p).complex_roots():
        if root.imag == 0:
            lo, hi = root.real.lower(), root.real.upper()
            assert not (lo <= a <= hi or lo <= b <= hi), "root ball meets an end point"
            count += bool(a < lo and hi < b)
    return count


def _simplest_between(a, b):
    """A dyadic rational strictly between a < b, of the least power-of-two denominator."""
    den = 1
    while True:
        k = math.floor(a * den) + 1
        if Fraction(k, den) < b:
            return Fraction(k, den)
        den *= 2


# --- the decomposition of the sigma-line -----------------------------------------------------------

def _sample(k, points):
    if not points:
        return Fraction(0)
    if k == 0:
        return Fraction(int(points[0][2]) - 1)
    if k == len(points):
        return Fraction(int(points[-1][3]) + 1)
    return _simplest_between(points[k - 1][3], points[k][2])


def _cell(P, s):
    p = _univariate(P.subs({"y": fmpq(s.numerator, s.denominator)}), 0)
    if p.degree() < 0:
        return {"roots": -1, "sign_at_1": 0, "holds": False}
    one = p(fmpq(1))
    roots = _roots_in_open(p, -1, 1) + (one == 0)
    sign = (one > 0) - (one < 0)
    return {"roots": roots, "sign_at_1": sign, "holds": roots == 0 and sign > 0}


def _point_rule(pt, name, P, crit, left):
    if pt["condition"] != name:
        return "cell"
    if pt["component"] == "c=1":
        return "c=1"
    if left["sign_at_1"] < 0:
        return "sign_at_1"
    f = crit[pt["component"]]
    c, s = _CTX.gens()
    fs = sum((f[k] * s ** k for k in range(f.degree() + 1)), 0 * s)
    r = _univariate(P.resultant(fs, "y"), 0)
    if r.degree() >= 0 and r(fmpq(-1)) != 0 and r(fmpq(1)) != 0 and _roots_in_open(_monic(r), -1, 1) == 0:
        return "resultant"
    return "undecided"


def _coarsen(points):
    """Replace each ball-derived interval by the dyadic interval of least denominator containing it
    and staying inside the midpoints of its gaps to the neighbours (so the intervals stay disjoint,
    and each still holds its one root; the checker re-proves both)."""
    fine = [tuple(p["interval"]) for p in points]
    for k, p in enumerate(points):
        if "value" in p:
            continue
        lo, hi = fine[k]
        left = (fine[k - 1][1] + lo) / 2 if k else lo - 1
        right = (hi + fine[k + 1][0]) / 2 if k + 1 < len(fine) else hi + 1
        den = 1
        while not (left < Fraction(math.floor(lo * den), den) and Fraction(math.ceil(hi * den), den) < right):
            den *= 2
        p["interval"] = [Fraction(math.floor(lo * den), den), Fraction(math.ceil(hi * den), den)]


def _decomposition(conds):
    """Points (every real root of every critical polynomial, sorted), cells, rules."""
    points = []
    for name, (P, crit) in conds.items():
        for comp in COMPONENTS:
            for lo, hi, value in _real_roots(crit[comp]):
                pt = {"condition": name, "component": comp, "interval": [lo, hi]}
                if value is not None:
                    pt["value"] = value
                points.append(pt)
    points.sort(key=lambda p: p["interval"][0])
    _coarsen(points)
    for a, b in zip(points, points[1:]):
        assert a["interval"][1] < b["interval"][0], "overlapping isolating intervals"
    bounds = [(p["condition"], p["component"], p["interval"][0], p["interval"][1]) for p in points]
    cells = [{"sample": _sample(k, bounds), "truth": {n: _cell(conds[n][0], _sample(k, bounds)) for n in CONDITIONS}}
             for k in range(len(points) + 1)]
    rules = [{n: _point_rule(pt, n, conds[n][0], conds[n][1], cells[k]["truth"][n]) for n in CONDITIONS}
             for k, pt in enumerate(points)]
    return points, cells, rules


def _membership(points, cells, rules):
    """Cells and points inside the admissible set, and the claim (the open interval between two points)."""
    cell_in = [all(cell["truth"][n]["holds"] for n in CONDITIONS) for cell in cells]
    inside = [k for k, v in enumerate(cell_in) if v]
    lo_k, hi_k = inside[0] - 1, inside[-1]
    assert inside == list(range(lo_k + 1, hi_k + 1))
    return lo_k, hi_k


def _c_minus_one():
    c, C = fmpq(-1), fmpq(25, 64)
    q = fmpq_poly(_quartic_z(c, C))
    cubic, rem = divmod(q, fmpq_poly([-1, 1]))
    assert rem == 0
    b = _moebius([cubic[k] for k in range(4)], fmpq(1))
    return {"C": "25/64", "q": _poly_json(q), "cubic": _poly_json(cubic), "cubic_hurwitz": [_q(x) for x in b],
            "meaning": "q(z) = 256 p(z/4) at c = -1, C = 25/64 equals (z - 1) cubic(z); the cubic's Moebius "
                       "transform b0 w^3 + ... + b3 has b_i > 0 and b1 b2 > b0 b3: the other roots have |lambda| < 1/4"}


def _region():
    """The ends of the admissible C-interval as functions of c (see docs/condition4.md section 3)."""
    from .check.replay_threshold import REGION_SIGNS
    cC = conditions_cC()
    c, y = _CTX.gens()
    ends = {}
    for end, cond in (("U4", "a4"), ("L0", "a0"), ("L1", "a1")):
        P = cC[cond]
        alpha, beta = P.subs({"y": 0}), (P - P.subs({"y": 0})) / y
        ends[end] = -alpha / beta
    switch = _univariate(cC["a1"].compose(c, ends["L0"]), 0)
    switch = _monic(switch)
    (lo, hi, _), = [r for r in _real_roots(switch) if -1 < r[0] and r[1] < 1]
    den = 2 ** 16                      # an Arb ball rounded out to 2^-16 (the other root is near 27.9)
    interval = [Fraction(math.floor(lo * den), den), Fraction(math.ceil(hi * den), den)]
    signs = []
    for (end, cond), (left, right) in sorted(REGION_SIGNS.items()):
        g = _univariate(cC[cond].compose(c, ends[end]), 0)
        signs.append({"end": end, "condition": cond, "poly": _poly_json(g), "left": left, "right": right})
    return {"ends": {k: _poly_json(_univariate(v, 0)) for k, v in ends.items()},
            "switch": {"poly": _poly_json(switch), "interval": [_q(x) for x in interval],
                       "meaning": "c_x: a0 = a1 = 0 at C = L0(c), a double root lambda = -1/4"},
            "signs": signs}


_MEANING = {"a0": "q(-1) > 0 (boundary: a root lambda = -1/4)",
            "a1": "coefficient of w^3 > 0", "a2": "coefficient of w^2 > 0", "a3": "coefficient of w > 0",
            "a4": "q(1) > 0 (boundary: a root lambda = +1/4); along the line divided by 1 + c",
            "D3": "a1 a2 a3 - a0 a3^2 - a1^2 a4 > 0 (zero: two roots with z1 z2 = 1; on the region's boundary a complex pair on |lambda| = 1/4)"}


def build_threshold_certificate():
    """The content of the threshold certificate (schema certify-threshold/1): a pure function."""
    cC = conditions_cC()
    along = {n: _along_sigma(cC[n], n) for n in CONDITIONS}
    conds = {n: (P, _critical(P)) for n, P in along.items()}
    points, cells, rules = _decomposition(conds)
    lo_k, hi_k = _membership(points, cells, rules)
    assert points[lo_k].get("value") == SIGMA_LOWER and points[hi_k].get("value") == SIGMA_UPPER
    for pt in points:
        pt["interval"] = [_q(x) for x in pt["interval"]]
        if "value" in pt:
            pt["value"] = _q(pt["value"])
    for cell in cells:
        cell["sample"] = _q(cell["sample"])
    return {
        "schema": SCHEMA,
        "tool": {"name": "certify", "version": __version__},
        "quartic": "lambda^4 - C lambda^3 + g lambda^2 + h lambda + 2^-16, g = -(3/2^10)(3c - 11), "
                   "h = (128C - 80 + 18c - 2c^2)/2^15 (eq. (4.5)); z = 4 lambda; r(w) = (1-w)^4 q((1+w)/(1-w)) "
                   "= a0 w^4 + a1 w^3 + a2 w^2 + a3 w + a4; line (5.2): C = 25/64 - sigma (1 + c)",
        "conditions": [{"name": n, "meaning": _MEANING[n], "poly_cC": _bipoly_json(cC[n]),
                        "poly_c_sigma": _bipoly_json(conds[n][0]),
                        "critical": {k: _poly_json(v) for k, v in conds[n][1].items()}} for n in CONDITIONS],
        "points": points,
        "cells": cells,
        "point_rules": rules,
        "claim": {"statement": "all four roots of the quartic of (4.5) with C = 25/64 - sigma (1 + c) have modulus "
                               "< 1/4 for every c in (-1, 1] iff sigma_lower < sigma < sigma_upper",
                  "lower_point": lo_k, "upper_point": hi_k, "sigma_lower": _q(SIGMA_LOWER),
                  "sigma_upper": _q(SIGMA_UPPER), "paper_sigma": _q(PAPER_SIGMA)},
        "c_minus_one": _c_minus_one(),
        "region": _region(),
    }


# --- per valence --------------------------------------------------------------------------------

def admissible(c, C):
    """True iff every root of the quartic of (4.5) at (c, C) has modulus < 1/4, decided exactly:
    c, C exact real numbers (Fractions, or elements of a cyclotomic field with an exact sign)."""
    return all(_sign(v) > 0 for v in conditions_cC(c, C).values())


def _sign(v):
    if isinstance(v, (int, Fraction, flint.fmpq)):
        return (v > 0) - (v < 0)
    return v.sign()


def _in_C(P, c):
    """The coefficients (lowest first) in C of P(c, C), evaluated at c."""
    coeffs = {}
    for (i, j), v in P.to_dict().items():
        coeffs[int(j)] = coeffs.get(int(j), 0) + c ** int(i) * Fraction(int(v.p), int(v.q))
    return [coeffs.get(j, 0 * c) for j in range(max(coeffs) + 1)]


def _linear_end(P, c):
    """The root in C of a condition linear in C, at c."""
    b0, b1 = _in_C(P, c)
    return -b0 / b1


_UPPER, _LOWER = ("a4", "a3"), ("a0", "a1")


def _end(name, value, c):
    """value if every condition but ``name`` holds strictly at (c, value), else None."""
    vals = conditions_cC(c, value)
    return value if all(_sign(v) > 0 for k, v in vals.items() if k != name) else None


def _d3_root_ball(c, larger, prec=128):
    """An Arb ball of the smaller (or larger) root in C of D3(c, C) = 0."""
    g, b, a = [x.to_acb(prec).real for x in _in_C(conditions_cC()["D3"], c)]
    sq = (b * b - 4 * a * g).sqrt()
    r1, r2 = (-b + sq) / (2 * a), (-b - sq) / (2 * a)
    lo, hi = (r1, r2) if a < 0 else (r2, r1)
    return hi if larger else lo


def c_interval(c):
    """The ends of the admissible open C-interval at an exact real c in [-1, 1] (a Fraction or an element
    of any cyclotomic field): {"upper": end, "lower": end, "D3_quadratic": coefficients}, each end as in
    :func:`admissible_C_intervals`."""
    cC = conditions_cC()
    out = {"D3_quadratic": _in_C(cC["D3"], c)}
    for side, names, larger in (("upper", _UPPER, True), ("lower", _LOWER, False)):
        out[side] = next(((n, v) for n in names if (v := _end(n, _linear_end(cC[n], c), c)) is not None),
                         ("D3", _d3_root_ball(c, larger)))
    return out


def admissible_C_intervals(N):
    """Per nu = 0..N-1, the exact admissible open C-interval at c = cos(2 pi nu/N) (Q(zeta_N)).

    Each entry {"nu", "c", "lower", "upper", "D3_quadratic", "sigma"}: an end is (condition, exact
    value) when it is the root of a condition linear in C (upper: a4, C = (349 - 27c - c^2)/960, the
    root lambda = 1/4; lower: a0, C = -(c^2 - 45c + 429)/960, the root lambda = -1/4) and every other
    condition holds strictly there (decided exactly), else ("D3", Arb ball): the smaller (larger)
    root in C of the quadratic D3(c, C) = 0 whose exact coefficients (lowest first) are
    "D3_quadratic" (a complex pair on |lambda| = 1/4).  The interval is open: C_nu is admissible iff
    lower < C_nu < upper (:func:`admissible` decides that exactly).  "sigma" is the same interval on
    the line C = 25/64 - sigma (1 + c): (sigma_lo, sigma_hi) with sigma = (25/64 - C)/(1 + c), exact
    or an Arb ball; None at c = -1, where the line is the single point C = 25/64."""
    F = field(N)
    out = []
    for nu in range(N):
        c = F.cos_turns(Fraction(nu, N))
        entry = {"nu": nu, "c": c, **c_interval(c)}
        one_plus = 1 + c
        entry["sigma"] = None if one_plus.is_zero() else tuple(
            (Fraction(25, 64) - v) / one_plus if n != "D3" else (25 / 64 - v) / one_plus.to_acb(128).real
            for n, v in (entry["upper"], entry["lower"]))
        out.append(entry)
    return out


def approx_quartic_roots(c, C):
    """approx_: the four eigenvalues lambda_3..lambda_6 of (4.5) at float (c, C) (numpy; drawing only)."""
    import numpy as np
    g = -3 / 2 ** 10 * (3 * c - 11)
    h = (128 * C - 80 + 18 * c - 2 * c * c) / 2 ** 15
    return np.roots([1, -C, g, h, 2 ** -16])


# --- the figure (floats: drawing only) -----------------------------------------------------------------

def _approx_poly(coeffs):
    """approx_: a recorded polynomial (lowest first) as float coefficients for numpy (highest first)."""
    return [float(Fraction(x)) for x in reversed(coeffs)]


def _approx_lower_D3(content, cs):
    """approx_: the smaller root in C of D3(c, C) = 0 at float c (numpy), from the recorded D3."""
    import numpy as np
    terms = next(e["poly_cC"] for e in content["conditions"] if e["name"] == "D3")
    out = []
    for c in cs:
        coeffs = [sum(float(Fraction(v)) * c ** i for i, j, v in terms if j == k) for k in range(3)]
        out.append(min(np.roots(coeffs[::-1]).real))
    return np.array(out)


def _approx_panel(ax, curves, sigmas, ends, xlim, ylim):
    """approx_: one panel of the region figure (float curves from :func:`approx_draw_region`)."""
    cs, lower, upper, L0, c_x = curves
    right, left = cs >= c_x, cs <= c_x
    ax.fill_between(cs, lower, upper, color="#d9ead3", label="all |lambda_3..6| < 1/4")
    ax.plot(cs, upper, color="#1b7837", lw=1.6, label="lambda = +1/4 (a4 = 0)")
    ax.plot(cs[right], L0[right], color="#2166ac", lw=1.6, label="lambda = -1/4 (a0 = 0)")
    ax.plot(cs[left], lower[left], color="#762a83", lw=1.6, label="complex pair on |lambda| = 1/4 (D3 = 0)")
    for s in sigmas:
        red = s == PAPER_SIGMA
        ax.plot(cs, 25 / 64 - float(s) * (1 + cs), color="#d73027" if red else "0.45", lw=1.8 if red else 0.7,
                label="sigma = 29/2^10 (paper)" if red else ("sigma_i = (13 + 4i)/2^10" if s == sigmas[0] else None))
    for s, style in zip(ends, ("--", ":")):
        ax.plot(cs, 25 / 64 - float(s) * (1 + cs), color="k", ls=style, lw=1.2, label=f"sigma = {s} (exact end)")
    ax.axvline(c_x, color="0.6", lw=0.6)
    ax.set_xlim(*xlim)
    ax.set_ylim(*ylim)
    ax.set_xlabel("c = cos(2 pi nu / N)")
    ax.set_ylabel("C = C_nu")


def approx_draw_region(content, out, fmt="png"):
    """approx_: the admissible region in (c, C) with the sigma lines of Fig. 3, drawn from the
    certificate's recorded ends (two panels: the whole region, and the corner c -> 1 where the lines
    leave it through lambda = 1/4); same content, same bytes."""
    import numpy as np
    from .plot import STYLE, figure_bytes, matplotlib_module
    mpl = matplotlib_module()
    from matplotlib.figure import Figure
    region = content["region"]
    c_x = float(sum(Fraction(x) for x in region["switch"]["interval"]) / 2)
    U4, L0 = (np.poly1d(_approx_poly(region["ends"][k])) for k in ("U4", "L0"))
    cs = np.linspace(-1, 1, 801)
    curves = (cs, np.where(cs >= c_x, L0(cs), _approx_lower_D3(content, cs)), U4(cs), L0(cs), c_x)
    sigmas = [Fraction(13 + 4 * i, 2 ** 10) for i in range(9)]
    ends = [Fraction(content["claim"][k]) for k in ("sigma_lower", "sigma_upper")]
    with mpl.rc_context(STYLE):
        fig = Figure(figsize=(11, 5.4), dpi=100, layout="constrained")
        axes = fig.subplots(1, 2)
        for ax, (xlim, ylim) in zip(axes, (((-1, 1), (-0.6, 0.45)), ((0.7, 1.0), (0.330, 0.356)))):
            _approx_panel(ax, curves, sigmas, ends, xlim, ylim)
        axes[0].set_title("the admissible region and the lines of Fig. 3")
        axes[1].set_title(f"near c = 1: lines with sigma < {ends[0]} leave through lambda = 1/4")
        axes[0].text(c_x, -0.58, " c_x", color="0.4", fontsize=8)
        handles, labels = axes[0].get_legend_handles_labels()
        fig.legend(handles, labels, loc="outside lower center", ncol=4, fontsize=8, frameon=False)
        fig.suptitle(f"Condition 4.a: C = 25/64 - sigma (1 + c) keeps |lambda_3..6| < 1/4 for all c in (-1, 1] "
                     f"iff {ends[0]} < sigma < {ends[1]}")
        data = figure_bytes(fig, fmt)
    from .certificate import write_atomic_bytes
    write_atomic_bytes(out, data)
    return data
