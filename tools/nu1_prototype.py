"""WIP prototype (branch wip/nu1-charmap): Condition 5.a proven for every t of an interval T, for a direction
that moves block 1, with the exact pieces of the plan (docs/families.md "Next"): the exact P(t)
(certify.model.charmap_t), exact coefficient nets in tau (t = a + w tau) of omega^k P_idx(t) conj(P_37(t)),
enclosed on the checker's grid 2^-64 (replay_regularity._grid_interval), and quadtrees of
certify.check.poly_nets.  Not yet a certificate or a replay; the spectral side (block 1's K3 over T) and the
classification are not part of it.

    .venv/bin/python tools/nu1_prototype.py N a b [max_depth]
"""

import sys
import time
from fractions import Fraction
from math import comb

from certify.check.poly_nets import poly_net_passes, poly_refine_children
from certify.check.replay_regularity import _grid_interval
from certify.family import delta_scheme
from certify.model.blocks import fourier_block
from certify.model.charmap_t import affine_half_eigenvector
from certify.model.nets import CHECKS, V37, net_layout
from certify.model.scheme import load_scheme


def _mul(p, q, F):
    out = [F.zero] * (len(p) + len(q) - 1)
    for i, x in enumerate(p):
        for j, y in enumerate(q):
            out[i + j] = out[i + j] + x * y
    return out


def _shift(c, a, w, F):
    """Coefficients in tau of sum_k c_k (a + w tau)^k, exactly."""
    out = [F.zero] * len(c)
    for j in range(len(c)):
        for k in range(j, len(c)):
            out[j] = out[j] + c[k] * F(comb(k, j) * a ** (k - j) * w ** j)
    return out


def coefficient_nets(P, N, a, w, F):
    """For each of the 24 checks: (lo, hi), lists over the 5 coefficients of 6x6 integer nets."""
    conj37 = [P[k][V37].conj() for k in range(3)]
    cache, out = {}, []
    for (ab, coord) in CHECKS:
        lo = [[[0] * 6 for _ in range(6)] for _ in range(5)]
        hi = [[[0] * 6 for _ in range(6)] for _ in range(5)]
        for m, row in enumerate(net_layout(*ab)):
            for n, (k, idx) in enumerate(row):
                if idx == 0:
                    continue
                if (k, idx) not in cache:
                    rot = F.zeta(F.M // N * k)
                    cache[(k, idx)] = _shift(_mul([rot * P[j][idx] for j in range(3)], conj37, F), a, w, F)
                for j, c in enumerate(cache[(k, idx)]):
                    lo[j][m][n], hi[j][m][n] = _grid_interval(c, coord)
        out.append((lo, hi))
    return out


def tree(lo, hi, depth, max_depth):
    """(closed, leaves, tree string) of one check."""
    if poly_net_passes(lo, hi):
        return True, 1, "0"
    if depth == max_depth:
        return False, 1, "x"
    leaves, text = 0, "1"
    for c_lo, c_hi in poly_refine_children(lo, hi):
        ok, n, t = tree(c_lo, c_hi, depth + 1, max_depth)
        leaves, text = leaves + n, text + t
        if not ok:
            return False, leaves, text
    return True, leaves, text


def main():
    N, a, b = int(sys.argv[1]), Fraction(sys.argv[2]), Fraction(sys.argv[3])
    max_depth = int(sys.argv[4]) if len(sys.argv) > 4 else 12
    NR = load_scheme("novara-romani")
    delta = {"gamma": {"default": "cos(2*pi*(j-1)/N)"}}
    w0, w1 = NR.weights(N), delta_scheme(NR, delta, 1).weights(N)
    b0, b1 = fourier_block(w0, 1), fourier_block(w1, 1)
    t0 = time.perf_counter()
    P0, P1, P2 = affine_half_eigenvector(b0, b1)
    F = b0.field
    nets = coefficient_nets([P0, P1, P2], N, a, b - a, F)
    t1 = time.perf_counter()
    results = [tree(lo, hi, 0, max_depth) for lo, hi in nets]
    t2 = time.perf_counter()
    closed = sum(ok for ok, _, _ in results)
    print(f"N = {N}, T = [{a}, {b}]: {closed}/24 checks proven for every t of T, "
          f"{sum(n for _, n, _ in results)} leaves; exact nets {t1 - t0:.1f} s, quadtrees {t2 - t1:.1f} s")


if __name__ == "__main__":
    main()
