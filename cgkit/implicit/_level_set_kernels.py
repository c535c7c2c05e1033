"""Kernels of level-set re-initialization (fast sweeping for |grad phi| = 1)."""

from __future__ import annotations

import math

import numpy as np

from .._numba import jit


@jit
def interface_distance_kernel(phi, spacing, dist, frozen):
    """Distances of the nodes next to the zero crossing, from linear interpolation.

    For a node with an opposite-signed (or zero) neighbour along axis a, the
    crossing lies at ``d_a = h_a phi_i / (phi_i - phi_j)`` (the nearer one of
    the two neighbours); the distance to the plane through the crossings is
    ``1 / sqrt(sum 1 / d_a^2)``. Other nodes get +inf.
    """
    nx, ny, nz = phi.shape
    for i in range(nx):
        for j in range(ny):
            for k in range(nz):
                p = phi[i, j, k]
                if p == 0.0:
                    dist[i, j, k] = 0.0
                    frozen[i, j, k] = True
                    continue
                inv = 0.0
                for a in range(3):
                    best = math.inf
                    for s in (-1, 1):
                        ii, jj, kk = i + s * (a == 0), j + s * (a == 1), k + s * (a == 2)
                        if ii < 0 or jj < 0 or kk < 0 or ii >= nx or jj >= ny or kk >= nz:
                            continue
                        q = phi[ii, jj, kk]
                        if (p > 0.0) != (q > 0.0) or q == 0.0:
                            d = spacing[a] * p / (p - q)
                            if d < best:
                                best = d
                    if best < math.inf:
                        inv += 1.0 / (best * best) if best > 0.0 else math.inf
                if inv > 0.0:
                    dist[i, j, k] = 1.0 / math.sqrt(inv) if inv < math.inf else 0.0
                    frozen[i, j, k] = True
                else:
                    dist[i, j, k] = math.inf
                    frozen[i, j, k] = False


@jit
def _solve_eikonal(a0, a1, a2, h0, h1, h2):
    """Largest root of sum ((u - a_m)^+ / h_m)^2 = 1 (Godunov upwind update)."""
    a = np.array([a0, a1, a2])
    h = np.array([h0, h1, h2])
    order = np.argsort(a)
    u = math.inf
    A = 0.0
    B = 0.0
    C = -1.0
    for m in range(3):
        am = a[order[m]]
        if am == math.inf:
            break
        hm = h[order[m]]
        w = 1.0 / (hm * hm)
        A += w
        B += am * w
        C += am * am * w
        disc = B * B - A * C
        if disc < 0.0:
            disc = 0.0
        u = (B + math.sqrt(disc)) / A
        if m == 2 or u <= a[order[m + 1]]:
            break
    return u


@jit
def fast_sweeping_kernel(dist, frozen, spacing, max_rounds, tol):
    """Gauss-Seidel sweeps in the 8 axis orderings until the largest change is <= tol.

    Returns the number of rounds (of 8 sweeps) done.
    """
    nx, ny, nz = dist.shape
    rounds = 0
    for r in range(max_rounds):
        change = 0.0
        for sweep in range(8):
            si = 1 if (sweep & 1) == 0 else -1
            sj = 1 if (sweep & 2) == 0 else -1
            sk = 1 if (sweep & 4) == 0 else -1
            for ci in range(nx):
                i = ci if si > 0 else nx - 1 - ci
                for cj in range(ny):
                    j = cj if sj > 0 else ny - 1 - cj
                    for ck in range(nz):
                        k = ck if sk > 0 else nz - 1 - ck
                        if frozen[i, j, k]:
                            continue
                        ax = min(dist[i - 1, j, k] if i > 0 else math.inf,
                                 dist[i + 1, j, k] if i < nx - 1 else math.inf)
                        ay = min(dist[i, j - 1, k] if j > 0 else math.inf,
                                 dist[i, j + 1, k] if j < ny - 1 else math.inf)
                        az = min(dist[i, j, k - 1] if k > 0 else math.inf,
                                 dist[i, j, k + 1] if k < nz - 1 else math.inf)
                        if ax == math.inf and ay == math.inf and az == math.inf:
                            continue
                        u = _solve_eikonal(ax, ay, az, spacing[0], spacing[1], spacing[2])
                        old = dist[i, j, k]
                        if u < old:
                            dist[i, j, k] = u
                            d = old - u if old < math.inf else math.inf
                            if d > change:
                                change = d
        rounds = r + 1
        if change <= tol:
            break
    return rounds
