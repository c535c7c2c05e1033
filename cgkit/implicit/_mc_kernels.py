"""Numba kernels of marching cubes: a counting pass, then an emitting pass.

Both passes run in parallel over x-slabs (``prange`` over i) and walk the grid
row by row (a row is the line of nodes (i, j, :)). Output sizes are known
exactly after the counting pass, so nothing grows; the only scratch memory is
a few rows of per-node bits and the (nx, ny) tables of per-row counts.

Vertex ownership: node (i, j, k) owns its *node vertex* (present when its
value equals the level exactly and a 6-neighbour is below the level, every
crossed edge at that node puts its vertex on it) and the vertices of the
crossed edges to (i+1, j, k), (i, j+1, k), (i, j, k+1) whose positive end is
not exactly at the level. Per node, ``bits`` holds: bit 0..2 = owns the x/y/z
edge vertex, bit 3 = owns a node vertex, bit 4 = node is positive (>= level).
A vertex id is ``row_offset + cum[k] + rank`` with rank in the order
(node vertex, x, y, z). Extra vertices (loop centres, tube rings) come after
all of those, numbered per row.
"""

from __future__ import annotations

import numpy as np

from .._numba import jit, pjit, prange
from ._mc_cube import (EXTRA_BASE, MAX_EXTRA, MAX_TRIS, _CORNER_OFFSETS, _EDGE_AXIS, _EDGE_CORNERS,
                       canonical_kernel, cube_triangles_kernel, face_bits_kernel, local_positions_kernel,
                       tunnel_partners_kernel)
from ._mc_tables import EXTRA_COUNT, LOOP_COUNT, TRI_COUNT

_TRI_COUNT = np.ascontiguousarray(TRI_COUNT, dtype=np.int8)
_EXTRA_COUNT = np.ascontiguousarray(EXTRA_COUNT, dtype=np.int8)
_LOOP_COUNT = np.ascontiguousarray(LOOP_COUNT, dtype=np.int8)
_POP = np.array([bin(b & 15).count("1") for b in range(32)], dtype=np.int64)


@jit
def row_scan_kernel(values, level, i, j, bits, cum):
    """Fill ``bits[k]`` and the exclusive prefix ``cum[k]`` of owned vertices of row (i, j)."""
    nx, ny, nz = values.shape
    total = 0
    for k in range(nz):
        s = np.float64(values[i, j, k]) - level
        p = s >= 0.0
        b = 16 if p else 0
        if i + 1 < nx:
            t = np.float64(values[i + 1, j, k]) - level
            if (t >= 0.0) != p and (s if p else t) != 0.0:
                b |= 1
        if j + 1 < ny:
            t = np.float64(values[i, j + 1, k]) - level
            if (t >= 0.0) != p and (s if p else t) != 0.0:
                b |= 2
        if k + 1 < nz:
            t = np.float64(values[i, j, k + 1]) - level
            if (t >= 0.0) != p and (s if p else t) != 0.0:
                b |= 4
        if s == 0.0:
            low = ((i > 0 and np.float64(values[i - 1, j, k]) - level < 0.0)
                   or (i + 1 < nx and np.float64(values[i + 1, j, k]) - level < 0.0)
                   or (j > 0 and np.float64(values[i, j - 1, k]) - level < 0.0)
                   or (j + 1 < ny and np.float64(values[i, j + 1, k]) - level < 0.0)
                   or (k > 0 and np.float64(values[i, j, k - 1]) - level < 0.0)
                   or (k + 1 < nz and np.float64(values[i, j, k + 1]) - level < 0.0))
            if low:
                b |= 8
        bits[k] = b
        cum[k] = total
        total += _POP[b]
    cum[nz] = total
    return total


@jit
def _cube_case(bits, k):
    """Case index from the positive bits of the four rows (r = dx + 2 dy) at k and k + 1."""
    case = 0
    for r in range(4):
        if bits[r, k] & 16:
            case |= 1 << r
        if bits[r, k + 1] & 16:
            case |= 1 << (r + 4)
    return case


@jit
def _corner_values(values, level, i, j, k, s):
    at_level = False
    for c in range(8):
        v = np.float64(values[i + _CORNER_OFFSETS[c, 0], j + _CORNER_OFFSETS[c, 1],
                              k + _CORNER_OFFSETS[c, 2]]) - level
        s[c] = v
        if v == 0.0:
            at_level = True
    return at_level


@jit
def cell_triangles_kernel(case, s, at_level, partner, pos, tris, extra_pos, need_geometry):
    """Triangles of a cell with corner-merged ids and degenerate ones dropped.

    ``s`` holds the 8 corner values minus the level, ``at_level`` whether one
    is exactly 0. Returns (n_triangles, n_extra, table_index, fast) where
    ``fast`` means the table counts apply and ``tris`` was not filled (only
    when not ``need_geometry``).
    """
    bits = face_bits_kernel(case, s)
    idx = case * 64 + bits
    tubes = 0
    if _LOOP_COUNT[idx] >= 2:
        tubes = tunnel_partners_kernel(idx, s, bits, partner)
    else:
        partner[0] = -1
    if not need_geometry and not at_level and tubes == 0:
        return _TRI_COUNT[idx], _EXTRA_COUNT[idx], idx, True
    if tubes == 0:
        for li in range(4):
            partner[li] = -1
    local_positions_kernel(s, pos)
    nt, nx = cube_triangles_kernel(idx, partner, pos, tris, extra_pos)
    if at_level:
        kept = 0
        for m in range(nt):
            a, b, c = tris[m, 0], tris[m, 1], tris[m, 2]
            if a < 12:
                a = canonical_kernel(s, a)
            if b < 12:
                b = canonical_kernel(s, b)
            if c < 12:
                c = canonical_kernel(s, c)
            if a != b and b != c and a != c:
                tris[kept, 0], tris[kept, 1], tris[kept, 2] = a, b, c
                kept += 1
        nt = kept
    return nt, nx, idx, False


@pjit
def count_kernel(values, level, row_vertices, row_faces, row_extra):
    """Counting pass: owned vertices, triangles and extra vertices per row (i, j)."""
    nx = values.shape[0]
    for ii in prange(nx):
        _count_slab(values, level, np.int64(ii), row_vertices, row_faces, row_extra)


@jit
def _count_slab(values, level, i, row_vertices, row_faces, row_extra):
    nx, ny, nz = values.shape
    bits = np.zeros((4, nz), dtype=np.uint8)
    cum = np.zeros((4, nz + 1), dtype=np.int64)
    s = np.empty(8)
    partner = np.empty(4, dtype=np.int64)
    pos = np.empty((12, 3))
    tris = np.empty((MAX_TRIS, 3), dtype=np.int64)
    extra_pos = np.empty((MAX_EXTRA, 3))
    i1 = min(i + 1, nx - 1)
    row_vertices[i, 0] = row_scan_kernel(values, level, i, 0, bits[0], cum[0])
    row_scan_kernel(values, level, i1, 0, bits[1], cum[1])
    for j in range(ny):
        if j + 1 < ny:
            row_vertices[i, j + 1] = row_scan_kernel(values, level, i, j + 1, bits[2], cum[2])
            row_scan_kernel(values, level, i1, j + 1, bits[3], cum[3])
        nf = 0
        ne = 0
        if i + 1 < nx and j + 1 < ny:
            for k in range(nz - 1):
                case = _cube_case(bits, k)
                if case == 0 or case == 255:
                    continue
                at_level = _corner_values(values, level, i, j, k, s)
                nt, nxe, idx, fast = cell_triangles_kernel(case, s, at_level, partner, pos, tris,
                                                           extra_pos, False)
                nf += nt
                ne += nxe
        row_faces[i, j] = nf
        row_extra[i, j] = ne
        bits[0], bits[1] = bits[2], bits[3]
        cum[0], cum[1] = cum[2], cum[3]


@jit
def _node_gradient(values, i, j, k, spacing, g):
    """Central differences (one-sided at the border) of the raw values at node (i, j, k)."""
    nx, ny, nz = values.shape
    for a in range(3):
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
        g[a] = (np.float64(values[ih, jh, kh]) - np.float64(values[il, jl, kl])) / ((hi - lo) * spacing[a])


@jit
def _normalize_into(out, row, g, fallback):
    nrm = np.sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2])
    if nrm > 0.0 and np.isfinite(nrm):
        for d in range(3):
            out[row, d] = g[d] / nrm
    else:
        for d in range(3):
            out[row, d] = fallback[d]


@jit
def _write_row_vertices(values, level, i, j, spacing, origin, bits, cum, base, verts, normals,
                        edge_code, want_codes):
    nx, ny, nz = values.shape
    g0 = np.empty(3)
    g1 = np.empty(3)
    g = np.empty(3)
    fb = np.zeros(3)
    for k in range(nz):
        b = bits[k]
        if (b & 15) == 0:
            continue
        vid = base + cum[k]
        px = origin[0] + i * spacing[0]
        py = origin[1] + j * spacing[1]
        pz = origin[2] + k * spacing[2]
        if b & 8:
            verts[vid, 0], verts[vid, 1], verts[vid, 2] = px, py, pz
            _node_gradient(values, i, j, k, spacing, g)
            fb[0], fb[1], fb[2] = 0.0, 0.0, 1.0
            _normalize_into(normals, vid, g, fb)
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
                verts[vid, 0] = origin[0] + (i + t) * spacing[0]
            elif a == 1:
                verts[vid, 1] = origin[1] + (j + t) * spacing[1]
            else:
                verts[vid, 2] = origin[2] + (k + t) * spacing[2]
            _node_gradient(values, i, j, k, spacing, g0)
            _node_gradient(values, i1, j1, k1, spacing, g1)
            for d in range(3):
                g[d] = (1.0 - t) * g0[d] + t * g1[d]
                fb[d] = 0.0
            fb[a] = 1.0 if s1 > s0 else -1.0
            _normalize_into(normals, vid, g, fb)
            if want_codes:
                edge_code[vid] = ((i * ny + j) * nz + k) * 4 + a
            vid += 1


@jit
def _global_id(e_local, k, bits, cum, row_base):
    """Global vertex id of a local edge id (0..11) or corner id (12..19) of cell (., ., k)."""
    if e_local < 12:
        lo = _EDGE_CORNERS[e_local, 0]
        a = _EDGE_AXIS[e_local]
        r = _CORNER_OFFSETS[lo, 0] + 2 * _CORNER_OFFSETS[lo, 1]
        kk = k + _CORNER_OFFSETS[lo, 2]
        b = bits[r, kk]
        rank = (b >> 3) & 1
        for aa in range(a):
            rank += (b >> aa) & 1
        return row_base[r] + cum[r, kk] + rank
    c = e_local - 12
    r = _CORNER_OFFSETS[c, 0] + 2 * _CORNER_OFFSETS[c, 1]
    kk = k + _CORNER_OFFSETS[c, 2]
    return row_base[r] + cum[r, kk]


@jit
def _trilinear_normal(values, i, j, k, spacing, p, out, row):
    """Normal at local point p of cell (i, j, k): trilinear blend of the corner gradients."""
    g = np.zeros(3)
    gc = np.empty(3)
    for c in range(8):
        w = 1.0
        for d in range(3):
            w *= p[d] if _CORNER_OFFSETS[c, d] == 1 else 1.0 - p[d]
        _node_gradient(values, i + _CORNER_OFFSETS[c, 0], j + _CORNER_OFFSETS[c, 1],
                       k + _CORNER_OFFSETS[c, 2], spacing, gc)
        for d in range(3):
            g[d] += w * gc[d]
    fb = np.array([0.0, 0.0, 1.0])
    _normalize_into(out, row, g, fb)


@pjit
def emit_kernel(values, level, spacing, origin, row_voff, row_foff, row_eoff, n_main,
                verts, normals, faces, edge_code, want_codes):
    """Emitting pass: write vertices, normals and faces at the offsets of the counting pass."""
    nx = values.shape[0]
    for ii in prange(nx):
        _emit_slab(values, level, spacing, origin, row_voff, row_foff, row_eoff, n_main,
                   verts, normals, faces, edge_code, want_codes, np.int64(ii))


@jit
def _emit_slab(values, level, spacing, origin, row_voff, row_foff, row_eoff, n_main,
               verts, normals, faces, edge_code, want_codes, i):
    nx, ny, nz = values.shape
    bits = np.zeros((4, nz), dtype=np.uint8)
    cum = np.zeros((4, nz + 1), dtype=np.int64)
    row_base = np.zeros(4, dtype=np.int64)
    s = np.empty(8)
    partner = np.empty(4, dtype=np.int64)
    pos = np.empty((12, 3))
    tris = np.empty((MAX_TRIS, 3), dtype=np.int64)
    extra_pos = np.empty((MAX_EXTRA, 3))
    gid = np.empty(EXTRA_BASE + MAX_EXTRA, dtype=np.int64)
    i1 = min(i + 1, nx - 1)
    row_scan_kernel(values, level, i, 0, bits[0], cum[0])
    row_scan_kernel(values, level, i1, 0, bits[1], cum[1])
    for j in range(ny):
        if j + 1 < ny:
            row_scan_kernel(values, level, i, j + 1, bits[2], cum[2])
            row_scan_kernel(values, level, i1, j + 1, bits[3], cum[3])
        _write_row_vertices(values, level, i, j, spacing, origin, bits[0], cum[0], row_voff[i, j],
                            verts, normals, edge_code, want_codes)
        if i + 1 < nx and j + 1 < ny:
            row_base[0] = row_voff[i, j]
            row_base[1] = row_voff[i1, j]
            row_base[2] = row_voff[i, j + 1]
            row_base[3] = row_voff[i1, j + 1]
            fid = row_foff[i, j]
            xid = n_main + row_eoff[i, j]
            for k in range(nz - 1):
                case = _cube_case(bits, k)
                if case == 0 or case == 255:
                    continue
                at_level = _corner_values(values, level, i, j, k, s)
                nt, nxe, idx, fast = cell_triangles_kernel(case, s, at_level, partner, pos, tris,
                                                           extra_pos, True)
                for m in range(nxe):
                    gid[EXTRA_BASE + m] = xid + m
                    verts[xid + m, 0] = origin[0] + (i + extra_pos[m, 0]) * spacing[0]
                    verts[xid + m, 1] = origin[1] + (j + extra_pos[m, 1]) * spacing[1]
                    verts[xid + m, 2] = origin[2] + (k + extra_pos[m, 2]) * spacing[2]
                    _trilinear_normal(values, i, j, k, spacing, extra_pos[m], normals, xid + m)
                xid += nxe
                for m in range(nt):
                    for q in range(3):
                        lid = tris[m, q]
                        if lid < EXTRA_BASE:
                            faces[fid, q] = _global_id(lid, k, bits, cum, row_base)
                        else:
                            faces[fid, q] = gid[lid]
                    fid += 1
        bits[0], bits[1] = bits[2], bits[3]
        cum[0], cum[1] = cum[2], cum[3]


@jit
def first_nonfinite_kernel(flat):
    """Index of the first NaN or infinity in ``flat``, or -1."""
    for n in range(flat.shape[0]):
        if not np.isfinite(flat[n]):
            return n
    return -1
