"""approx_ (NOT A PROOF; a feasibility measurement for issue 11's nu = +-1 directions, docs/families.md):
does Condition 5.a, run on nets that are polynomials in t over a t-interval T, close its quadtrees?

For S + t Delta with Delta moving block 1, the eigenvector of 1/2 normalised at the source piece (w_s = 1,
s = the point (1, 0)) is P(t) / d(t), P of degree <= 2 (interpolated here from exact eigenvectors at
t = 0, 1, -1 and checked exactly at t = 1/3), d affine; the normalised characteristic mesh is
P(t) / P_37(t), and 5.a is invariant under a positive factor, so the nets of omega^k P_idx(t) conj(P_37(t))
(degree 4 in t) are tested: with t = a + w tau, tau in [0, 1], every linear form of the nets (second
differences, first differences) is a polynomial in tau, bounded by c_0 + sum_k max(c_k, 0) (above) and
c_0 + sum_k min(c_k, 0) (below).  Floats throughout (the rigorous version: integer grids with directed
rounding, as the checker's net_passes).

    .venv/bin/python tools/approx_nu1_feasibility.py [N] [width] [max_depth]
"""

import sys
from fractions import Fraction

import numpy as np

from certify.model.blocks import Block, fourier_block
from certify.model.linalg import half_eigenvector
from certify.model.nets import CHECKS, V37, net_layout
from certify.model.scheme import load_scheme
from certify.model.topology import INDEX
from certify.family import delta_scheme

K = 3 + 2 * 2 ** 0.5


def block_at(b0, b1, t):
    F = b0.field
    T = F(Fraction(t))
    rows = tuple(tuple(x + T * (y - x) for x, y in zip(r0, r1)) for r0, r1 in zip(b0.rows, b1.rows))
    return Block(b0.N, b0.nu, F, rows)


def eigen_poly(b0, b1):
    """Exact P0, P1, P2 (lists of 43 field elements, index 0 the centre) with P(t) = w(t) d(t)."""
    F = b0.field
    s = INDEX[(1, 0)]

    def w(t):
        v = half_eigenvector(block_at(b0, b1, t)).values
        inv = F.one / v[s - 1]
        return [F.zero] + [x * inv for x in v]

    # d(t): any affine function making w d a quadratic; take d = det(1/2 I - K3(t)) by interpolation of the
    # common denominator: find d(t) = 1 + delta t such that w_i(t) d(t) is quadratic for all i (4 samples)
    ts = [Fraction(0), Fraction(1), Fraction(-1), Fraction(1, 3)]
    ws = [w(t) for t in ts]
    # for a component i: w_i(t)(1 + delta t) = p0 + p1 t + p2 t^2 at 4 points: linear in (p0, p1, p2, delta)
    for i in range(1, 43):
        if any(not ws[k][i].is_zero() for k in range(4)) and not all(ws[k][i] == ws[0][i] for k in range(4)):
            break
    rows = [[F.one, F(t), F(t * t), -ws[k][i] * F(t)] for k, t in enumerate(ts)]
    rhs = [ws[k][i] for k in range(4)]
    from certify.model.linalg import exact_rref
    R, piv = exact_rref([r + [b] for r, b in zip(rows, rhs)], F)
    delta = R[3][4]
    d = [F.one + delta * F(t) for t in ts]
    vals = [[x * dk for x in wk] for wk, dk in zip(ws, d)]         # P(t_k) at t = 0, 1, -1, 1/3
    half = F(Fraction(1, 2))
    P0 = vals[0]
    P1 = [(a - b) * half for a, b in zip(vals[1], vals[2])]           # (P(1) - P(-1)) / 2
    P2 = [(a + b) * half - c for a, b, c in zip(vals[1], vals[2], vals[0])]
    third = F(Fraction(1, 3))
    assert all(p0 + p1 * third + p2 * third * third == v for p0, p1, p2, v in zip(P0, P1, P2, vals[3])), "not quadratic"
    return P0, P1, P2


def to_c(x):
    a = x.to_acb(64)
    return complex(float(a.real.mid()), float(a.imag.mid()))


def nets_poly(P, N, a, w):
    """24 checks x (5 coefficients in tau, 6, 6) floats for T = [a, a + w]."""
    P = [[to_c(x) for x in Pk] for Pk in P]                       # P[k][idx]
    p37 = np.array([P[k][V37] for k in range(3)])
    q = np.conj(p37)
    omega = np.exp(2j * np.pi / N)
    out = []
    for (ab, coord) in CHECKS:
        lay = net_layout(*ab)
        z = np.zeros((5, 6, 6), dtype=complex)
        for m in range(6):
            for n in range(6):
                k, idx = lay[m][n]
                if idx == 0:
                    continue
                pi = np.array([P[j][idx] for j in range(3)]) * omega ** k
                z[:, m, n] = np.convolve(pi, q)                      # degree 4 in t
        # Taylor shift t = a + w tau
        zz = np.zeros_like(z)
        from math import comb
        for j in range(5):
            for kk in range(j, 5):
                zz[j] += z[kk] * comb(kk, j) * a ** (kk - j) * w ** j
        out.append(zz.real if coord == "x" else zz.imag)
    return out


def refine(c):
    """4 children of coefficient nets (5, 6, 6) by the 4-point rule (linear, per coefficient)."""
    def line(x, axis):
        x = np.moveaxis(x, axis, -1)
        new = (-x[..., 0:3] + 9 * x[..., 1:4] + 9 * x[..., 2:5] - x[..., 3:6]) / 16
        out = np.empty(x.shape[:-1] + (7,))
        out[..., 0::2], out[..., 1::2] = x[..., 1:5], new
        return np.moveaxis(out, -1, axis)
    f = line(line(c, 1), 2)
    return [f[:, r:r + 6, s:s + 6] for r in (0, 1) for s in (0, 1)]


def bounds(form):
    """(lower, upper) over tau in [0, 1] of polynomials given by coefficient arrays (5, ...)."""
    rest = form[1:]
    return form[0] + np.minimum(rest, 0).sum(axis=0), form[0] + np.maximum(rest, 0).sum(axis=0)


def passes(c):
    s = 2 * c[:, :, 1:5] - c[:, :, 0:4] - c[:, :, 2:6]
    s_lo, s_hi = bounds(s)
    c_hi = np.maximum(s_hi, -s_lo).max(axis=1)
    d = c[:, 1:, 2:4] - c[:, :-1, 2:4]
    d_lo, d_hi = bounds(d)
    low, high = d_lo.min(axis=1), d_hi.max(axis=1)
    S = c_hi[1:] + c_hi[:-1]
    if not (np.all(S < 4 * low) and np.all(low > 0)):
        return False
    P, Q = 4 * low - S, 4 * high + S
    return bool(np.all(Q[:-1] <= K * P[1:]) and np.all(Q[1:] <= K * P[:-1]))


def tree(c, depth, max_depth):
    """(closed, leaves) of the quadtree of one check."""
    if passes(c):
        return True, 1
    if depth == max_depth:
        return False, 1
    total = 0
    for child in refine(c):
        ok, n = tree(child, depth + 1, max_depth)
        total += n
        if not ok:
            return False, total
    return True, total


def main():
    N = int(sys.argv[1]) if len(sys.argv) > 1 else 7
    width = Fraction(sys.argv[2]) if len(sys.argv) > 2 else Fraction(1, 64)
    max_depth = int(sys.argv[3]) if len(sys.argv) > 3 else 10
    NR = load_scheme("novara-romani")
    delta = {"gamma": {"default": "cos(2*pi*(j-1)/N)"}}
    w0, w1 = NR.weights(N), delta_scheme(NR, delta, 1).weights(N)
    P = eigen_poly(fourier_block(w0, 1), fourier_block(w1, 1))
    lo = Fraction(sys.argv[4]) if len(sys.argv) > 4 else -4 * width
    hi = Fraction(sys.argv[5]) if len(sys.argv) > 5 else 4 * width
    steps = int((hi - lo) / width)
    for a in [lo + k * width for k in range(steps)]:
        nets = nets_poly(P, N, float(a), float(width))
        results = [tree(c, 0, max_depth) for c in nets]
        closed = all(ok for ok, _ in results)
        print(f"T = [{a}, {a + width}]: 5.a {'closes' if closed else 'does not close'} "
              f"({sum(ok for ok, _ in results)}/24 checks), leaves {sum(n for _, n in results)}")
    nets = nets_poly(P, N, 0.0, 0.0)
    results = [tree(c, 0, max_depth) for c in nets]
    print(f"t = 0 (w = 0): {sum(ok for ok, _ in results)}/24 checks close, leaves {sum(n for _, n in results)}")


if __name__ == "__main__":
    main()


def approx_adaptive(N=7, lo=Fraction(-1, 16), hi=Fraction(1, 16), min_width=Fraction(1, 1024), max_depth=12):
    """Bisect [lo, hi] until 5.a closes on each piece (or the piece reaches min_width): (closed pieces,
    open pieces, total leaves)."""
    NR = load_scheme("novara-romani")
    delta = {"gamma": {"default": "cos(2*pi*(j-1)/N)"}}
    w0, w1 = NR.weights(N), delta_scheme(NR, delta, 1).weights(N)
    P = eigen_poly(fourier_block(w0, 1), fourier_block(w1, 1))
    stack, closed, failed, leaves = [(lo, hi)], [], [], 0
    while stack:
        a, b = stack.pop()
        results = [tree(c, 0, max_depth) for c in nets_poly(P, N, float(a), float(b - a))]
        leaves += sum(n for _, n in results)
        if all(ok for ok, _ in results):
            closed.append((a, b))
        elif b - a <= min_width:
            failed.append((a, b))
        else:
            m = (a + b) / 2
            stack += [(m, b), (a, m)]
    return sorted(closed), sorted(failed), leaves
