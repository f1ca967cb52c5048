"""Replay of the Condition 4.a threshold certificate (schema ``certify-threshold/1``, issue 11 item 1).

What is proven (paper, Section 4 eq. (4.5) and Section 5.2, Condition 4.a, eq. (5.2)).  The four
eigenvalues lambda_3..lambda_6 of a Fourier block are the roots of the quartic

    det(K3 - lambda I) = lambda^4 - C lambda^3 + g lambda^2 + h lambda + 2^-16,
    g = -(3/2^10)(3c - 11),  h = (128 C - 80 + 18 c - 2 c^2)/2^15,  c = cos(2 pi nu/N), C = C_nu^N.

With lambda = z/4, q(z) = 256 p(z/4) is monic; all roots have modulus < 1/4 iff all roots of q lie
in the open unit disc.  The Moebius map z = (1+w)/(1-w) sends the disc onto the open left
half-plane: r(w) = (1-w)^4 q((1+w)/(1-w)) = a0 w^4 + a1 w^3 + a2 w^2 + a3 w + a4 with a0 = q(-1),
a4 = q(1).  By the Routh-Hurwitz criterion for real quartics (Hurwitz determinants D1 = a1,
D2 = a1 a2 - a0 a3, D3 = a3 D2 - a1^2 a4, D4 = a4 D3), every root of q is in the open disc iff

    a0, a1, a2, a3, a4 > 0   and   D3 = a1 a2 a3 - a0 a3^2 - a1^2 a4 > 0

(with the a_i positive, D3 > 0 gives D2 > 0 and D4 > 0; conversely a stable real quartic has
positive coefficients).  The boundary pieces: a4 = 0 (a root lambda = +1/4), a0 = 0 (lambda = -1/4),
D3 = 0 (two roots with z1 z2 = 1, w1 + w2 = 0; on the boundary of the region, where no root is
outside the disc, a complex pair on |lambda| = 1/4).  These are polynomial inequalities
in (c, C) with rational coefficients, recomputed here from the formula above.

Along the paper's line C = 25/64 - sigma (1 + c) each condition becomes P(c, sigma) > 0 (a4 after
the exact factor 1 + c, positive on (-1, 1]).  The certificate claims the exact set of sigma for
which every P(., sigma) > 0 on c in (-1, 1].  It is replayed as a one-level cylindrical
decomposition of the sigma-line: for each condition the *critical polynomials* P(1, sigma),
P(-1, sigma) and Res_c(P, dP/dc) (which vanishes where the c-degree drops or a double root
appears) are recomputed; their real roots, isolated in the recorded disjoint rational intervals
(Sturm counts: exactly one root in each, and as many intervals as real roots), cut the line into
open cells on which every condition's truth is constant.  At each recorded rational sample the
truth is decided exactly (Sturm count of the roots in c in (-1, 1], sign at c = 1).  At each
critical point sigma* the truth of a condition is: that of its cell if sigma* is not one of its
critical roots; false if P(1, sigma*) = 0 or P(1, .) < 0 there; true if P(1, .) > 0 there and the
resultant Res_sigma(P(c, sigma), f(sigma)) (f the critical polynomial of sigma*) has no root in
c in [-1, 1].  The admissible set is then read off, and must equal the claimed open interval.

At c = -1 every line gives C = 25/64; there q(1) = 0 and q = (z - 1) q3 with q3 Hurwitz-stable
after the same transform (cubic criterion b_i > 0, b1 b2 > b0 b3): lambda = 1/4 is a simple root,
the other three have modulus < 1/4 (the paper's lambda_5 = 1/4 at nu = N/2).

Arithmetic: Python integers and :class:`fractions.Fraction` only (no python-flint, no numpy).
Every recorded datum passes through :mod:`certify.check.decode`; a violation raises
:class:`certify.check.errors.CheckFailure`.
"""

import math
from fractions import Fraction

from . import decode
from .envelope import read_document
from .errors import expect

__all__ = ["SCHEMA", "CONDITIONS", "COMPONENTS", "quartic_z", "hurwitz_cC", "along_sigma",
           "critical_polynomials", "roots_in", "real_root_count", "verify_threshold_content",
           "verify_threshold_file", "ThresholdResult"]

SCHEMA = "certify-threshold/1"
CONDITIONS = ("a0", "a1", "a2", "a3", "a4", "D3")
COMPONENTS = ("c=1", "c=-1", "resultant")
MAX_DEGREE = 64          # of any recorded univariate polynomial
MAX_POINTS = 256         # critical points on the sigma-line
MAX_TERMS = 256          # terms of a recorded bivariate polynomial
PAPER_SIGMA = Fraction(29, 2 ** 10)   # Condition 4.a's threshold as the paper states it
F = Fraction


# --- univariate polynomials: tuples of Fractions, lowest degree first, no trailing zeros ---------

def _trim(p):
    p = list(p)
    while p and p[-1] == 0:
        p.pop()
    return tuple(p)


def _add(p, q):
    n = max(len(p), len(q))
    return _trim([(p[k] if k < len(p) else 0) + (q[k] if k < len(q) else 0) for k in range(n)])


def _scale(p, k):
    return _trim([k * x for x in p])


def _mul(p, q):
    if not p or not q:
        return ()
    out = [F(0)] * (len(p) + len(q) - 1)
    for i, x in enumerate(p):
        if x:
            for j, y in enumerate(q):
                out[i + j] += x * y
    return _trim(out)


def _divmod(p, d):
    """(quotient, remainder) of p by d != 0."""
    p, q = list(p), [F(0)] * max(len(p) - len(d) + 1, 1)
    while len(_trim(p)) >= len(d):
        p = list(_trim(p))
        k, t = len(p) - len(d), p[-1] / d[-1]
        q[k] = t
        for i, y in enumerate(d):
            p[i + k] -= t * y
    return _trim(q), _trim(p)


def _eval(p, x):
    v = F(0)
    for a in reversed(p):
        v = v * x + a
    return v


def _deriv(p):
    return _trim([k * p[k] for k in range(1, len(p))])


def _sign(x):
    return (x > 0) - (x < 0)


def _monic(p):
    return _scale(p, 1 / p[-1]) if p else p


def _primitive(p):
    """The integer polynomial of the same signs: p times a positive rational, with content 1."""
    den = 1
    for x in p:
        den = den * x.denominator // math.gcd(den, x.denominator)
    ints = [int(x * den) for x in p]
    g = 0
    for x in ints:
        g = math.gcd(g, x)
    return [x // g for x in ints] if g else []


def _int_rem(p, d):
    """A positive multiple of the remainder of integer polynomials p by d (pseudo-division by |lc d|)."""
    p, lead = list(p), abs(d[-1])
    while len(p) >= len(d):
        t, k = p[-1], len(p) - len(d)
        p = [x * lead for x in p]
        q = t * lead // d[-1]
        for i, y in enumerate(d):
            p[i + k] -= q * y
        while p and p[-1] == 0:
            p.pop()
    return p


def _chain(p):
    """p, p', -rem(p, p'), ... with each entry scaled by a positive constant to an integer
    polynomial of content 1 (positive scalings leave every sign count unchanged); the last entry
    is gcd(p, p') up to a constant."""
    chain = [_primitive(p), _primitive(_deriv(p))]
    while chain[-1]:
        chain.append(_primitive([F(-x) for x in _int_rem(chain[-2], chain[-1])]))
    return chain[:-1]


def _sturm(p):
    """The Sturm chain of the square-free part p / gcd(p, p') (same distinct roots as p; its chain
    ends in a constant, so the count of Sturm's theorem holds on (a, b] for any a < b)."""
    chain = _chain(p)
    if len(chain[-1]) > 1:
        quo, rem = _divmod(p, tuple(F(x) for x in chain[-1]))
        expect(not rem, "internal: gcd does not divide")
        chain = _chain(quo)
    return chain


def _sign_at(p, x):
    """The sign of an integer polynomial at a rational x = a/b (b > 0), in integers."""
    a, b = x.numerator, x.denominator
    total, bk = 0, 1
    for coef in reversed(p):            # Horner on b^n p(a/b) = sum_k p_k a^k b^(n-k)
        total = total * a + coef * bk
        bk *= b
    return (total > 0) - (total < 0)


def _variations(chain, x):
    signs = [s for s in (_sign_at(p, x) for p in chain) if s]
    return sum(1 for a, b in zip(signs, signs[1:]) if a != b)


def roots_in(p, a, b):
    """The number of distinct real roots of p != 0 in (a, b], a < b (Sturm's theorem)."""
    expect(bool(p), "Sturm count of the zero polynomial")
    if len(p) == 1:
        return 0
    chain = _sturm(p)
    return _variations(chain, F(a)) - _variations(chain, F(b))


def _cauchy_bound(p):
    """B with every root of p strictly inside (-B, B)."""
    return 1 + max(abs(x / p[-1]) for x in p[:-1]) if len(p) > 1 else F(1)


def real_root_count(p):
    """The number of distinct real roots of p != 0."""
    b = _cauchy_bound(p)
    return roots_in(p, -b, b)


# --- bivariate polynomials in (c, y): dicts {(i, j): Fraction}, y = C or sigma ----------------

def _badd(*ps):
    out = {}
    for p in ps:
        for k, v in p.items():
            out[k] = out.get(k, 0) + v
    return {k: v for k, v in out.items() if v}


def _bmul(*ps):
    out = {(0, 0): F(1)}
    for p in ps:
        acc = {}
        for (i, j), v in out.items():
            for (k, m), w in p.items():
                acc[(i + k, j + m)] = acc.get((i + k, j + m), 0) + v * w
        out = {k: v for k, v in acc.items() if v}
    return out


def _bscale(p, x):
    return {k: v * x for k, v in p.items() if v * x}


def _bconst(x):
    return {(0, 0): F(x)} if x else {}


_c, _y = {(1, 0): F(1)}, {(0, 1): F(1)}


def _bpow(p, n):
    return _bmul(*([p] * n)) if n else _bconst(1)


def _at_c(p, c0):
    """p(c0, y) as a univariate polynomial in y."""
    out = {}
    for (i, j), v in p.items():
        out[j] = out.get(j, 0) + v * F(c0) ** i
    return _trim([out.get(j, 0) for j in range(max(out, default=-1) + 1)])


def _at_y(p, y0):
    """p(c, y0) as a univariate polynomial in c."""
    return _at_c({(j, i): v for (i, j), v in p.items()}, y0)


def _substitute_y(p, Y):
    """p(c, Y(c, y))."""
    return _badd(*[_bmul(_bconst(v), _bpow(_c, i), _bpow(Y, j)) for (i, j), v in p.items()])


def _degrees(p):
    return max((i for i, _ in p), default=0), max((j for _, j in p), default=0)


# --- the quartic and its Hurwitz conditions (eq. (4.5)) -----------------------------------------

def quartic_z(c_var=_c, C_var=_y):
    """Coefficients (lowest first) of q(z) = 256 p(z/4), p(lambda) the quartic of (4.5), as
    bivariate polynomials in (c, C)."""
    g = _bscale(_badd(_bscale(c_var, 3), _bconst(-11)), F(-3, 2 ** 10))
    h = _bscale(_badd(_bscale(C_var, 128), _bconst(-80), _bscale(c_var, 18), _bscale(_bmul(c_var, c_var), -2)),
                F(1, 2 ** 15))
    p = [_bconst(F(1, 2 ** 16)), h, g, _bscale(C_var, -1), _bconst(1)]     # lambda^0 .. lambda^4
    return [_bscale(p[k], F(256, 4 ** k)) for k in range(5)]


def _moebius(q):
    """Coefficients a_0..a_n (a_0 of w^n, a_n of w^0) of (1-w)^n q((1+w)/(1-w)), n = len(q) - 1."""
    n = len(q) - 1
    one_plus, one_minus = (F(1), F(1)), (F(1), F(-1))
    by_power = {}
    for k, qk in enumerate(q):
        factor = _mul(_power(one_plus, k), _power(one_minus, n - k))
        for m, x in enumerate(factor):
            by_power[m] = _badd(by_power.get(m, {}), _bscale(qk, x))
    return [by_power.get(n - i, {}) for i in range(n + 1)]


def _power(p, n):
    out = (F(1),)
    for _ in range(n):
        out = _mul(out, p)
    return out


def hurwitz_cC():
    """The six conditions a0..a4, D3 (each must be > 0) as bivariate polynomials in (c, C)."""
    a = _moebius(quartic_z())
    d3 = _badd(_bmul(a[1], a[2], a[3]), _bscale(_bmul(a[0], a[3], a[3]), -1), _bscale(_bmul(a[1], a[1], a[4]), -1))
    return dict(zip(CONDITIONS, a + [d3]))


def along_sigma(P, name):
    """P(c, 25/64 - sigma (1 + c)) as a polynomial in (c, sigma); for a4 divided exactly by 1 + c
    (a4 vanishes identically at c = -1: the root lambda = 1/4 of every line there)."""
    line = _badd(_bconst(F(25, 64)), _bscale(_y, -1), _bscale(_bmul(_c, _y), -1))
    out = _substitute_y(P, line)
    if name == "a4":
        out = _divide_one_plus_c(out)
    return out


def _divide_one_plus_c(p):
    """p / (1 + c) exactly (CheckFailure if 1 + c does not divide p)."""
    dc, dy = _degrees(p)
    out = {}
    for j in range(dy + 1):
        col = _trim([p.get((i, j), F(0)) for i in range(dc + 1)])
        quo, rem = _divmod(col, (F(1), F(1)))
        expect(not rem, "a4: 1 + c does not divide a4 along the sigma-line")
        out.update({(i, j): v for i, v in enumerate(quo) if v})
    return out


# --- resultants by evaluation and interpolation -----------------------------------------------

def _det(m):
    """Determinant of a square matrix of Fractions (Gaussian elimination)."""
    m = [list(r) for r in m]
    n, det = len(m), F(1)
    for k in range(n):
        piv = next((i for i in range(k, n) if m[i][k]), None)
        if piv is None:
            return F(0)
        if piv != k:
            m[k], m[piv], det = m[piv], m[k], -det
        det *= m[k][k]
        for i in range(k + 1, n):
            t = m[i][k] / m[k][k]
            if t:
                for j in range(k, n):
                    m[i][j] -= t * m[k][j]
    return det


def _sylvester_det(f, g):
    """Res(f, g) of coefficient lists (lowest first) with formal degrees len - 1."""
    m, n = len(f) - 1, len(g) - 1
    rows = [[F(0)] * i + list(reversed(f)) + [F(0)] * (n - 1 - i) for i in range(n)]
    rows += [[F(0)] * i + list(reversed(g)) + [F(0)] * (m - 1 - i) for i in range(m)]
    return _det(rows) if rows else F(1)


def _interpolate(xs, ys):
    """The polynomial of degree < len(xs) through (xs, ys) (Newton's divided differences)."""
    coef, n = list(ys), len(xs)
    for j in range(1, n):
        for i in range(n - 1, j - 1, -1):
            coef[i] = (coef[i] - coef[i - 1]) / (xs[i] - xs[i - j])
    out = ()
    for i in range(n - 1, -1, -1):
        out = _add(_mul(out, (-xs[i], F(1))), (coef[i],))
    return out


def _columns(p, var):
    """p as a list over the powers of ``var`` ("c" or "y") of univariate polynomials in the other."""
    dc, dy = _degrees(p)
    if var == "c":
        return [_trim([p.get((i, j), F(0)) for j in range(dy + 1)]) for i in range(dc + 1)]
    return [_trim([p.get((i, j), F(0)) for i in range(dc + 1)]) for j in range(dy + 1)]


def _resultant(p, q, var):
    """Res_var(p, q) with formal degrees, a polynomial in the other variable: the Sylvester
    determinant evaluated at deg + 1 integers and interpolated (deg bounded row by row)."""
    cp, cq = _columns(p, var), _columns(q, var)
    m, n = len(cp) - 1, len(cq) - 1
    bound = n * max(len(x) - 1 for x in cp) + m * max(len(x) - 1 for x in cq)
    xs = [F(k) for k in range(bound + 1)]
    ys = [_sylvester_det([_eval(x, t) for x in cp], [_eval(x, t) for x in cq]) for t in xs]
    return _interpolate(xs, ys)


def _bderiv_c(p):
    return {(i - 1, j): i * v for (i, j), v in p.items() if i}


def critical_polynomials(P):
    """The monic critical polynomials in sigma of a condition P(c, sigma): P(1, .), P(-1, .) and
    Res_c(P, dP/dc) (a constant polynomial has no root and is recorded as [1])."""
    dc, _ = _degrees(P)
    res = _resultant(P, _bderiv_c(P), "c") if dc >= 1 else (F(1),)
    out = {"c=1": _at_c(P, 1), "c=-1": _at_c(P, -1), "resultant": res}
    for k, v in out.items():
        expect(bool(v), f"critical polynomial {k} is identically zero")
    return {k: _monic(v) for k, v in out.items()}


# --- decoding ---------------------------------------------------------------------------------

def _poly(obj, what):
    decode.array(obj, what, max_len=MAX_DEGREE + 1)
    return _trim([decode.rational(x, f"{what} coefficient {k}") for k, x in enumerate(obj)])


def _bipoly(obj, what):
    decode.array(obj, what, max_len=MAX_TERMS)
    out = {}
    for n, term in enumerate(obj):
        decode.array(term, f"{what} term {n}", length=3)
        i = decode.integer(term[0], f"{what} term {n} (power of c)", 0, MAX_DEGREE)
        j = decode.integer(term[1], f"{what} term {n} (power of y)", 0, MAX_DEGREE)
        expect((i, j) not in out, f"{what}: the monomial c^{i} y^{j} is recorded twice")
        out[(i, j)] = decode.rational(term[2], f"{what} term {n} (coefficient)")
    return {k: v for k, v in out.items() if v}


def _interval(obj, what):
    decode.array(obj, what, length=2)
    lo, hi = decode.rational(obj[0], f"{what} (lower)"), decode.rational(obj[1], f"{what} (upper)")
    expect(lo <= hi, f"{what}: lower end {lo} above upper end {hi}")
    return lo, hi


def _isolates(f, lo, hi):
    """True if [lo, hi] holds exactly one root of f."""
    if lo == hi:
        return _eval(f, lo) == 0
    return roots_in(f, lo, hi) + (_eval(f, lo) == 0) == 1


# --- the replay -------------------------------------------------------------------------------

class ThresholdResult:
    """Outcome of a threshold replay that succeeded: the admissible sigma interval (exact), messages."""

    def __init__(self, lower, upper, paper, notes):
        self.lower, self.upper, self.paper, self.notes = lower, upper, paper, notes

    def line(self):
        return (f"OK condition 4.a threshold: sigma in ({self.lower}, {self.upper}) exactly "
                f"(paper: sigma >= {self.paper}); " + "; ".join(self.notes))


def _check_conditions(content):
    """The recorded conditions (in (c, C) and along the line) and their critical polynomials must
    be the ones recomputed from (4.5).  Returns {name: (P(c, sigma), {component: poly})}."""
    recorded = decode.array(content.get("conditions"), "conditions", length=len(CONDITIONS))
    fresh = hurwitz_cC()
    out = {}
    for k, (name, entry) in enumerate(zip(CONDITIONS, recorded)):
        what = f"condition {name}"
        decode.mapping(entry, what, ("name", "poly_cC", "poly_c_sigma", "critical"))
        expect(entry["name"] == name, f"conditions[{k}]: name {str(entry['name'])[:20]!r}, expected {name!r}")
        expect(_bipoly(entry["poly_cC"], f"{what}: poly_cC") == fresh[name],
               f"{what}: the recorded polynomial in (c, C) is not the one of (4.5)")
        P = along_sigma(fresh[name], name)
        expect(_bipoly(entry["poly_c_sigma"], f"{what}: poly_c_sigma") == P,
               f"{what}: the recorded polynomial along C = 25/64 - sigma (1 + c) is wrong")
        crit = critical_polynomials(P)
        decode.mapping(entry["critical"], f"{what}: critical", COMPONENTS)
        for comp in COMPONENTS:
            expect(_poly(entry["critical"][comp], f"{what}: critical {comp}") == crit[comp],
                   f"{what}: the recorded critical polynomial {comp} is wrong")
        out[name] = (P, crit)
    return out


def _check_points(content, conds):
    """The recorded critical points: disjoint isolating intervals, sorted, one per real root of
    every critical polynomial.  Returns [(condition, component, lo, hi, value or None)]."""
    points = decode.array(content.get("points"), "points", max_len=MAX_POINTS)
    out = []
    for k, pt in enumerate(points):
        what = f"point {k}"
        decode.mapping(pt, what, ("condition", "component", "interval"))
        name = decode.string(pt["condition"], f"{what} condition", allowed=CONDITIONS)
        comp = decode.string(pt["component"], f"{what} component", allowed=COMPONENTS)
        lo, hi = _interval(pt["interval"], f"{what} interval")
        f = conds[name][1][comp]
        expect(_isolates(f, lo, hi), f"{what}: [{lo}, {hi}] does not isolate one root of {name}'s {comp} polynomial")
        value = None
        if "value" in pt:
            value = decode.rational(pt["value"], f"{what} value")
            expect(lo <= value <= hi and _eval(f, value) == 0, f"{what}: {value} is not the root in its interval")
        if out:
            expect(out[-1][3] < lo, f"{what}: its interval is not above (and disjoint from) the previous one")
        out.append((name, comp, lo, hi, value))
    for name, (_, crit) in conds.items():
        for comp, f in crit.items():
            listed = sum(1 for p in out if p[:2] == (name, comp))
            expect(listed == real_root_count(f),
                   f"condition {name}: {comp} has {real_root_count(f)} real roots, {listed} points recorded")
    return out


def _cell_truth(P, s):
    """(roots in (-1, 1], sign at c = 1, holds) of P(., s) for a rational sample s."""
    p = _at_y(P, s)
    roots = roots_in(p, F(-1), F(1)) if p else -1
    sign1 = _sign(_eval(p, F(1)))
    return roots, sign1, roots == 0 and sign1 > 0


def _check_cells(content, conds, points):
    """Samples between the points, and each condition's recorded truth there (replayed)."""
    cells = decode.array(content.get("cells"), "cells", length=len(points) + 1)
    truths = []
    for k, cell in enumerate(cells):
        what = f"cell {k}"
        decode.mapping(cell, what, ("sample", "truth"))
        s = decode.rational(cell["sample"], f"{what} sample")
        expect(k == 0 or points[k - 1][3] < s, f"{what}: sample {s} is not above point {k - 1}")
        expect(k == len(points) or s < points[k][2], f"{what}: sample {s} is not below point {k}")
        decode.mapping(cell["truth"], f"{what} truth", CONDITIONS)
        row = {}
        for name in CONDITIONS:
            rec = decode.mapping(cell["truth"][name], f"{what} truth {name}", ("roots", "sign_at_1", "holds"))
            recorded = (decode.integer(rec["roots"], f"{what} truth {name} roots", -1, MAX_DEGREE),
                        decode.integer(rec["sign_at_1"], f"{what} truth {name} sign_at_1", -1, 1),
                        decode.boolean(rec["holds"], f"{what} truth {name} holds"))
            got = _cell_truth(conds[name][0], s)
            expect(recorded == got,
                   f"{what} (sigma = {s}): condition {name} recorded {rec['roots']}, {rec['sign_at_1']}, "
                   f"{rec['holds']}; replayed {got[0]} roots in (-1, 1], sign {got[1]} at c = 1, holds {got[2]}")
            row[name] = got[2], got[1]
        truths.append(row)
    return truths


def _point_truth(k, pt, conds, cells, name, rule):
    """The truth of condition ``name`` at point k by the recorded ``rule`` (replayed)."""
    own, comp = pt[0] == name, pt[1]
    left, right = cells[k][name], cells[k + 1][name]
    what = f"point {k}, condition {name}"
    if not own:
        expect(rule == "cell", f"{what}: rule {rule!r}, expected 'cell' (not one of its critical points)")
        expect(left[0] == right[0], f"{what}: its truth differs on the two sides of a point that is not critical for it")
        return left[0]
    if rule == "c=1":
        expect(comp == "c=1", f"{what}: rule 'c=1' at a root of the {comp} polynomial")
        return False
    expect(comp != "c=1", f"{what}: a root of P(1, .) must use rule 'c=1'")
    if rule == "sign_at_1":
        expect(left[1] < 0, f"{what}: rule 'sign_at_1' but P(1, .) > 0 there")
        return False
    if rule == "resultant":
        expect(left[1] > 0, f"{what}: rule 'resultant' needs P(1, .) > 0 there")
        f = conds[name][1][comp]
        r = _resultant(conds[name][0], {(0, j): v for j, v in enumerate(f)}, "y")
        expect(bool(r), f"{what}: the resultant in sigma vanishes identically")
        expect(_eval(r, F(-1)) != 0 and roots_in(r, F(-1), F(1)) == 0,
               f"{what}: the resultant has a root in c in [-1, 1]; the rule does not apply")
        return True
    expect(rule == "undecided", f"{what}: unknown rule {str(rule)[:20]!r}")
    return None


def _check_point_truths(content, conds, points, cells):
    """Membership of every point and cell in the admissible set (all six conditions hold)."""
    recorded = decode.array(content.get("point_rules"), "point_rules", length=len(points))
    inside = []
    for k, pt in enumerate(points):
        rules = decode.mapping(recorded[k], f"point_rules[{k}]", CONDITIONS)
        truth = [_point_truth(k, pt, conds, cells, n, decode.string(rules[n], f"point {k} rule {n}", max_len=20))
                 for n in CONDITIONS]
        expect(False in truth or None not in truth, f"point {k}: undecided and no condition fails there")
        inside.append(False not in truth)
    return inside


def _check_claim(content, points, cells, point_inside):
    """The claimed admissible set: the open interval between two recorded points."""
    claim = decode.mapping(content.get("claim"), "claim", ("lower_point", "upper_point", "sigma_lower",
                                                           "sigma_upper", "paper_sigma"))
    n = len(points)
    lo_k = decode.integer(claim["lower_point"], "claim lower_point", 0, n - 1)
    hi_k = decode.integer(claim["upper_point"], "claim upper_point", lo_k + 1, n - 1)
    cell_inside = [all(row[c][0] for c in CONDITIONS) for row in cells]
    for k in range(n + 1):
        expect(cell_inside[k] == (lo_k < k <= hi_k), f"cell {k}: admissible is {cell_inside[k]}, the claim says otherwise")
    for k in range(n):
        expect(point_inside[k] == (lo_k < k < hi_k), f"point {k}: admissible is {point_inside[k]}, the claim says otherwise")
    ends = []
    for key, k in (("sigma_lower", lo_k), ("sigma_upper", hi_k)):
        value = decode.rational(claim[key], f"claim {key}")
        expect(points[k][4] == value, f"claim {key}: {value} is not the exact root of point {k}")
        ends.append(value)
    paper = decode.rational(claim["paper_sigma"], "claim paper_sigma")
    expect(paper == PAPER_SIGMA, f"claim paper_sigma: {paper} is not the paper's 29/2^10")
    return ends[0], ends[1], paper


def _split_at_one(q):
    """The cubic with q = (z - 1) cubic, z = 1 a simple root of q (CheckFailure naming what fails)."""
    cubic, rem = _divmod(q, (F(-1), F(1)))
    expect(not rem, "c_minus_one: z = 1 is not a root")
    expect(_eval(cubic, F(1)) != 0, "c_minus_one: z = 1 is a multiple root")
    return cubic


def _hurwitz_cubic(cubic):
    """(b0, b1, b2, b3), b0 of w^3, of (1 - w)^3 cubic((1 + w)/(1 - w)) for a real cubic whose roots all
    lie in the open unit disc, i.e. (Routh-Hurwitz for real cubics) b0, b1, b2, b3 > 0 and b1 b2 > b0 b3;
    CheckFailure otherwise."""
    b = [x.get((0, 0), F(0)) for x in _moebius([_bconst(v) for v in cubic])]
    expect(all(x > 0 for x in b) and b[1] * b[2] > b[0] * b[3],
           "c_minus_one: the cubic is not Hurwitz-stable after the Moebius map")
    return b


def _check_c_minus_one(content):
    """At c = -1 (C = 25/64 on every line): lambda = 1/4 is a simple root, the others < 1/4."""
    rec = decode.mapping(content.get("c_minus_one"), "c_minus_one", ("C", "q", "cubic", "cubic_hurwitz"))
    expect(decode.rational(rec["C"], "c_minus_one C") == F(25, 64), "c_minus_one: C must be 25/64")
    q = _trim([_eval(_at_y(qk, F(25, 64)), F(-1)) for qk in quartic_z()])
    expect(_poly(rec["q"], "c_minus_one q") == q, "c_minus_one: the recorded quartic is wrong")
    cubic = _split_at_one(q)
    expect(_poly(rec["cubic"], "c_minus_one cubic") == cubic, "c_minus_one: the recorded cubic is wrong")
    b = _hurwitz_cubic(cubic)
    recorded = decode.array(rec["cubic_hurwitz"], "c_minus_one cubic_hurwitz", length=4)
    got = [decode.rational(x, "c_minus_one cubic_hurwitz") for x in recorded]
    expect(got == b, "c_minus_one: the recorded transformed cubic is wrong")
    return "at c = -1 (C = 25/64) lambda = 1/4 is a simple root and the other three have modulus < 1/4"


# --- the region in (c, C): which boundary piece ends the admissible C-interval --------------------

#: (end, condition) -> (sign on [-1, c_x), sign on (c_x, 1]) of condition(c, end(c)); the argument
#: of docs/condition4.md section 3 needs exactly these.  Each condition is > 0 on one side of a
#: root in C (a0, a1: below; a3, a4: above; D3: between its two roots), a2 > 0 always.
REGION_SIGNS = {("U4", n): (1, 1) for n in ("a0", "a1", "a2", "a3", "D3")}
REGION_SIGNS.update({("L0", "a2"): (1, 1), ("L0", "a3"): (1, 1), ("L0", "a4"): (1, 1),
                     ("L0", "a1"): (-1, 1), ("L0", "D3"): (-1, 1),
                     ("L1", "a2"): (1, 1), ("L1", "a3"): (1, 1), ("L1", "a4"): (1, 1),
                     ("L1", "a0"): (1, -1), ("L1", "D3"): (-1, 1)})
_END_OF = {"U4": "a4", "L0": "a0", "L1": "a1"}


def _linear_root(P, what):
    """The root C(c) of a condition linear in C with a constant C-coefficient, as a polynomial in c."""
    cols = _columns(P, "y")
    expect(len(cols) == 2 and len(cols[1]) == 1, f"{what}: not linear in C with a constant coefficient")
    return _scale(cols[0], -1 / cols[1][0])


def _compose_C(P, end):
    """P(c, end(c)) as a univariate polynomial in c."""
    out = ()
    for (i, j), v in P.items():
        out = _add(out, _scale(_mul(_power((F(0), F(1)), i), _power(end, j)), v))
    return out


def _sign_pattern(g, m, lo, hi):
    """(sign on [-1, c_x), sign on (c_x, 1]) of g, c_x the root of m in [lo, hi] (in (-1, 1)), if g has
    no other root in [-1, 1]; None if that fails."""
    if not g or _eval(g, F(-1)) == 0 or _eval(g, F(1)) == 0:
        return None
    left, right = _sign(_eval(g, F(-1))), _sign(_eval(g, F(1)))
    n = roots_in(g, F(-1), F(1))
    if n == 0 and left == right:
        return left, right
    if n == 1 and left != right and not _divmod(g, m)[1] and roots_in(g, lo, hi) + (_eval(g, lo) == 0) == 1:
        return left, right
    return None


def _check_region(content, fresh):
    """The pieces of the admissible region: C < U4(c) for every c in [-1, 1]; C > L0(c) on [c_x, 1],
    C > C_-(c) (the smaller root of D3(c, .)) on [-1, c_x]; c_x the root of the recorded quadratic."""
    rec = decode.mapping(content.get("region"), "region", ("ends", "switch", "signs"))
    ends = decode.mapping(rec["ends"], "region ends", tuple(_END_OF))
    polys = {}
    for end, cond in _END_OF.items():
        polys[end] = _linear_root(fresh[cond], f"region end {end}")
        expect(_poly(ends[end], f"region end {end}") == polys[end], f"region: the recorded end {end} is wrong")
    sw = decode.mapping(rec["switch"], "region switch", ("poly", "interval"))
    m = _poly(sw["poly"], "region switch poly")
    lo, hi = _interval(sw["interval"], "region switch interval")
    expect(len(m) >= 2 and F(-1) < lo and hi < F(1) and _isolates(m, lo, hi),
           "region: the switch interval does not isolate one root of its polynomial inside (-1, 1)")
    signs = decode.array(rec["signs"], "region signs", length=len(REGION_SIGNS))
    seen = set()
    for k, entry in enumerate(signs):
        decode.mapping(entry, f"region signs[{k}]", ("end", "condition", "poly", "left", "right"))
        key = (decode.string(entry["end"], f"region signs[{k}] end", allowed=_END_OF),
               decode.string(entry["condition"], f"region signs[{k}] condition", allowed=CONDITIONS))
        expect(key in REGION_SIGNS and key not in seen, f"region signs[{k}]: {key} is not required or repeated")
        seen.add(key)
        g = _compose_C(fresh[key[1]], polys[key[0]])
        expect(_poly(entry["poly"], f"region signs[{k}] poly") == g, f"region signs[{k}]: {key} polynomial is wrong")
        expect((entry["left"], entry["right"]) == REGION_SIGNS[key] == _sign_pattern(g, m, lo, hi),
               f"region signs[{k}]: {key[1]} at C = {key[0]}(c) does not have the signs {REGION_SIGNS[key]}")
    return (f"the admissible C at c in [-1, 1] is below {_show_poly(polys['U4'])} (lambda = 1/4) and above "
            f"{_show_poly(polys['L0'])} (lambda = -1/4) for c >= c_x, above the smaller root of D3 (a complex "
            f"pair on |lambda| = 1/4) for c <= c_x, c_x in [{lo}, {hi}]")


def _show_poly(p):
    return " + ".join(f"({x}) c^{k}" if k else f"({x})" for k, x in enumerate(p) if x)


def verify_threshold_content(content):
    """Replay a threshold certificate's content; returns a :class:`ThresholdResult` or raises
    :class:`CheckFailure` naming the datum that does not replay."""
    decode.mapping(content, "content", ("schema", "tool", "conditions", "points", "cells", "point_rules",
                                        "claim", "c_minus_one", "region"))
    expect(content["schema"] == SCHEMA, f"unknown schema {str(content['schema'])[:60]!r} (expected {SCHEMA})")
    tool = decode.mapping(content["tool"], "tool", ("name", "version"))
    expect(tool["name"] == "certify", f"tool {str(tool['name'])[:40]!r} is not certify")
    conds = _check_conditions(content)
    points = _check_points(content, conds)
    cells = _check_cells(content, conds, points)
    point_inside = _check_point_truths(content, conds, points, cells)
    lower, upper, paper = _check_claim(content, points, cells, point_inside)
    note = _check_c_minus_one(content)
    region = _check_region(content, hurwitz_cC())
    where = ("inside" if lower < paper < upper else "outside")
    return ThresholdResult(lower, upper, paper, [f"the paper's {paper} is {where} it", note, region])


def verify_threshold_file(path):
    """Read a threshold certificate file (:func:`certify.check.envelope.read_document`: bounded size and
    nesting, schema, hash) and replay it."""
    return verify_threshold_content(read_document(path, SCHEMA)["certificate"])
