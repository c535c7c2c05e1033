"""Kernels of sparse SDF meshing (see :mod:`cgkit.implicit.sparse`)."""

from __future__ import annotations

import math

import numpy as np

from .._numba import jit


@jit
def _edge_hits(packed, i, j, k, a, coord):
    """True if the edge from (i, j, k) along axis a is crossed and marching cubes
    places its vertex at exactly ``coord`` along a (``index + t``)."""
    nx, ny, nz = packed.shape
    i1, j1, k1 = i + (a == 0), j + (a == 1), k + (a == 2)
    if i < 0 or j < 0 or k < 0 or i1 >= nx or j1 >= ny or k1 >= nz:
        return False
    s0 = np.float64(packed[i, j, k])
    s1 = np.float64(packed[i1, j1, k1])
    if (s0 >= 0.0) == (s1 >= 0.0) or s0 == 0.0 or s1 == 0.0:
        return False
    t = s0 / (s0 - s1)
    lo = (i, j, k)[a]
    return (lo + t) == coord


@jit
def vertex_codes_kernel(packed, verts, offs, S, first, B, shape, pos, key, flags):
    """Identify each marching-cubes vertex of the packed blocks and place it globally.

    For vertex n: ``flags[n]`` bit 0 valid (on an edge or node of a block cell
    inside the grid), bit 1 cell-centre vertex, bit 2 ambiguous (several grid
    features give its packed position). ``pos[n]`` is its exact global
    index-space position (for edges ``i + t`` with the dense path's arithmetic;
    centre vertices get their cell corner, fixed by the caller) and ``key[n]``
    its weld key ``((gi * ny + gj) * nz + gk) * 4 + axis`` (axis 3 for nodes).
    """
    n0, n1, n2 = shape[0], shape[1], shape[2]
    nblk = offs.shape[0]
    for n in range(verts.shape[0]):
        c = (verts[n, 0], verts[n, 1], verts[n, 2])
        fl = (math.floor(c[0]), math.floor(c[1]), math.floor(c[2]))
        i, j, k = int(fl[0]), int(fl[1]), int(fl[2])
        nfrac = (c[0] != fl[0]) + (c[1] != fl[1]) + (c[2] != fl[2])
        axis = -1
        hits = 0
        ci, cj, ck = i, j, k
        if nfrac == 1:
            a = 0 if c[0] != fl[0] else (1 if c[1] != fl[1] else 2)
            if _edge_hits(packed, i, j, k, a, c[a]):
                axis, hits = a, 1
        elif nfrac == 0:
            if np.float64(packed[i, j, k]) == 0.0:
                axis, hits = 3, 1
            for a in range(3):
                for side in range(-1, 1):
                    li, lj, lk = i + side * (a == 0), j + side * (a == 1), k + side * (a == 2)
                    if _edge_hits(packed, li, lj, lk, a, c[a]):
                        hits += 1
                        if axis < 0:
                            axis, ci, cj, ck = a, li, lj, lk
        blk = ci // S
        if blk >= nblk:
            blk = nblk - 1
        lx = ci - blk * S - first
        flag = 0
        if hits > 1:
            flag |= 4
        step = (axis == 0, axis == 1, axis == 2)
        g0 = offs[blk, 0] + lx
        g1 = offs[blk, 1] + cj
        g2 = offs[blk, 2] + ck
        if axis < 0:
            flag |= 2
            ok = lx >= 0 and cj >= 0 and ck >= 0 and lx <= B - 1 and cj <= B - 1 and ck <= B - 1 \
                and g0 <= n0 - 2 and g1 <= n1 - 2 and g2 <= n2 - 2
        else:
            ok = lx >= 0 and cj >= 0 and ck >= 0 and lx + step[0] <= B and cj + step[1] <= B \
                and ck + step[2] <= B and g0 + step[0] <= n0 - 1 and g1 + step[1] <= n1 - 1 \
                and g2 + step[2] <= n2 - 1
        if ok:
            flag |= 1
        pos[n, 0], pos[n, 1], pos[n, 2] = g0, g1, g2
        if 0 <= axis < 3:
            i1, j1, k1 = ci + step[0], cj + step[1], ck + step[2]
            s0 = np.float64(packed[ci, cj, ck])
            s1 = np.float64(packed[i1, j1, k1])
            pos[n, axis] = (g0, g1, g2)[axis] + s0 / (s0 - s1)
        key[n] = ((g0 * n1 + g1) * n2 + g2) * 4 + (axis if axis >= 0 else 0)
        flags[n] = flag
