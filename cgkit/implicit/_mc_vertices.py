"""Vertex output of marching cubes: positions, grid-gradient normals, global vertex ids.

Vertex ownership: node (i, j, k) owns its *node vertex* (present when its
value equals the level exactly and a 6-neighbour is below it: every crossed
edge at that node puts its vertex on the node) and the vertices of the
crossed edges to (i+1, j, k), (i, j+1, k), (i, j, k+1) whose positive end is
not exactly at the level. Per node, ``bits`` holds: bit 0..2 = owns the
x/y/z edge vertex, bit 3 = owns a node vertex, bit 4 = node is positive. A
vertex id is ``row_offset + cum[k] + rank`` with rank in the order (node
vertex, x, y, z), ``cum`` the exclusive prefix of the row's counts.
"""

from __future__ import annotations

import numpy as np

from .._numba import jit
from ._mc_cube import _CORNER_OFFSETS, _EDGE_AXIS, _EDGE_CORNERS


@jit
def _axis_difference(values, i, j, k, a, h):
    """Central difference (one-sided at the border) of the raw values at node (i, j, k) along axis a."""
    nx, ny, nz = values.shape
    if a == 0:
        x, n = np.int64(i), nx
    elif a == 1:
        x, n = np.int64(j), ny
    else:
        x, n = np.int64(k), nz
    lo = x - 1 if x > 0 else x
    hi = x + 1 if x + 1 < n else x
    il, jl, kl = np.int64(i), np.int64(j), np.int64(k)
    ih, jh, kh = il, jl, kl
    if a == 0:
        il, ih = lo, hi
    elif a == 1:
        jl, jh = lo, hi
    else:
        kl, kh = lo, hi
    return (np.float64(values[ih, jh, kh]) - np.float64(values[il, jl, kl])) / ((hi - lo) * h)


@jit
def _node_gradient(values, i, j, k, spacing):
    """Grid gradient (gx, gy, gz) at node (i, j, k); scalars, so no scratch array per call."""
    return (_axis_difference(values, i, j, k, 0, spacing[0]), _axis_difference(values, i, j, k, 1, spacing[1]),
            _axis_difference(values, i, j, k, 2, spacing[2]))


@jit
def _normalize_into(out, row, gx, gy, gz, fx, fy, fz):
    """``out[row] = g / |g|``, or the fallback f when g vanishes or is not finite."""
    nrm = np.sqrt(gx * gx + gy * gy + gz * gz)
    if nrm > 0.0 and np.isfinite(nrm):
        out[row, 0], out[row, 1], out[row, 2] = gx / nrm, gy / nrm, gz / nrm
    else:
        out[row, 0], out[row, 1], out[row, 2] = fx, fy, fz


@jit
def write_row_vertices_kernel(values, level, i, j, spacing, origin, bits, cum, base, verts, normals,
                              edge_code, want_codes, ioff, want_normals):
    """Vertices (and normals, codes) owned by row (i, j), written from id ``base``.

    Positions are ``origin + (ioff + index + t) * spacing``: ``ioff`` is the
    integer index of ``values[0, 0, 0]`` in a larger grid (zeros for a whole
    grid), added before ``t`` so that a block of a grid places its vertices
    with the same arithmetic as the whole grid does.
    """
    nx, ny, nz = values.shape
    for k in range(nz):
        b = bits[k]
        if (b & 15) == 0:
            continue
        vid = base + cum[k]
        gi, gj, gk = ioff[0] + i, ioff[1] + j, ioff[2] + k
        px = origin[0] + gi * spacing[0]
        py = origin[1] + gj * spacing[1]
        pz = origin[2] + gk * spacing[2]
        if b & 8:
            verts[vid, 0], verts[vid, 1], verts[vid, 2] = px, py, pz
            if want_normals:
                gx, gy, gz = _node_gradient(values, i, j, k, spacing)
                _normalize_into(normals, vid, gx, gy, gz, 0.0, 0.0, 1.0)
            if want_codes:
                edge_code[vid] = ((i * ny + j) * nz + k) * 4 + 3
            vid += 1
        for a in range(3):
            if not (b >> a) & 1:
                continue
            i1, j1, k1 = i + (a == 0), j + (a == 1), k + (a == 2)
            s0 = np.float64(values[i, j, k]) - level
            s1 = np.float64(values[i1, j1, k1]) - level
            t = s0 / (s0 - s1)
            verts[vid, 0], verts[vid, 1], verts[vid, 2] = px, py, pz
            if a == 0:
                verts[vid, 0] = origin[0] + (gi + t) * spacing[0]
            elif a == 1:
                verts[vid, 1] = origin[1] + (gj + t) * spacing[1]
            else:
                verts[vid, 2] = origin[2] + (gk + t) * spacing[2]
            if want_normals:
                ax, ay, az = _node_gradient(values, i, j, k, spacing)
                bx, by, bz = _node_gradient(values, i1, j1, k1, spacing)
                f = 1.0 if s1 > s0 else -1.0
                _normalize_into(normals, vid, (1.0 - t) * ax + t * bx, (1.0 - t) * ay + t * by,
                                (1.0 - t) * az + t * bz, f if a == 0 else 0.0, f if a == 1 else 0.0,
                                f if a == 2 else 0.0)
            if want_codes:
                edge_code[vid] = ((i * ny + j) * nz + k) * 4 + a
            vid += 1


@jit
def global_id_kernel(e_local, j, k, b0, b1, cum, row_base):
    """Global vertex id of a local edge id (0..11) or corner id (12..19) of cell (i, j, k).

    ``b0``, ``b1`` are the vertex-bit planes of slabs i and i + 1; ``cum[dx,
    (j + dy) & 1]`` the prefix row and ``row_base[dx, (j + dy) & 1]`` the
    first id of grid row (i + dx, j + dy).
    """
    if e_local < 12:
        lo = _EDGE_CORNERS[e_local, 0]
        a = _EDGE_AXIS[e_local]
    else:
        lo = e_local - 12
        a = -1
    dx, dy, dz = _CORNER_OFFSETS[lo, 0], _CORNER_OFFSETS[lo, 1], _CORNER_OFFSETS[lo, 2]
    kk = k + dz
    par = (j + dy) & 1
    base = row_base[dx, par] + cum[dx, par, kk]
    if a < 0:
        return base
    b = b0[j + dy, kk] if dx == 0 else b1[j + dy, kk]
    rank = (b >> 3) & 1
    for aa in range(a):
        rank += (b >> aa) & 1
    return base + rank


@jit
def trilinear_normal_kernel(values, i, j, k, spacing, p, out, row):
    """Normal at local point p of cell (i, j, k): trilinear blend of the corner gradients."""
    gx = 0.0
    gy = 0.0
    gz = 0.0
    for c in range(8):
        w = 1.0
        for d in range(3):
            w *= p[d] if _CORNER_OFFSETS[c, d] == 1 else 1.0 - p[d]
        cx, cy, cz = _node_gradient(values, i + _CORNER_OFFSETS[c, 0], j + _CORNER_OFFSETS[c, 1],
                                    k + _CORNER_OFFSETS[c, 2], spacing)
        gx += w * cx
        gy += w * cy
        gz += w * cz
    _normalize_into(out, row, gx, gy, gz, 0.0, 0.0, 1.0)
