"""Numba kernels of marching cubes: a counting pass, then an emitting pass.

Both passes run in parallel over chunks of consecutive x-slabs (``prange``),
walking each slab row by row (a row is the line of nodes (i, j, :)). Within
a chunk the sign planes of slabs i, i + 1 (and i + 2 for emitting) are reused
from one slab to the next, so each value is classified about once per pass.
Output sizes are known exactly after the counting pass (per row: owned
vertices, triangles, extra vertices), so nothing grows; the scratch memory is
a few (ny, nz) byte planes per chunk and the (nx, ny) count tables.

The counting pass also checks that every value is finite (the check costs
one subtraction per value inside the classification it has to do anyway); the
public function raises before emitting anything if not.
"""

from __future__ import annotations

import numpy as np

from .._numba import jit, pjit, prange
from ._mc_cube import (_AMBIG, _LOOP_COUNT, _LOOP_EDGES, _LOOP_LEN, _TRI_COUNT, EXTRA_BASE, MAX_EXTRA,
                       MAX_TRIS, cell_triangles_kernel, corner_values_kernel, loop_apex_kernel,
                       loop_positions_kernel)
from ._mc_rows import (bits_plane_kernel, cells_empty_kernel, row_bits_kernel, row_can_own_kernel,
                       row_cum_kernel, sign_plane_kernel, column_codes_kernel)
from ._mc_vertices import global_id_kernel, trilinear_normal_kernel, write_row_vertices_kernel


# Below this many nodes the passes run serially: waking numba's thread pool costs
# more than the work (tens of milliseconds on a loaded machine).
PARALLEL_MIN_NODES = 1 << 21


@jit
def count_serial_kernel(values, level, row_vertices, row_faces, row_extra):
    """The counting pass in the calling thread; returns the flags of ``count_kernel``."""
    return _count_chunk(values, level, 0, values.shape[0], row_vertices, row_faces, row_extra)


@jit
def emit_serial_kernel(values, level, spacing, origin, row_voff, row_foff, row_eoff, n_main,
                       verts, normals, faces, edge_code, want_codes):
    """The emitting pass in the calling thread."""
    _emit_chunk(values, level, spacing, origin, row_voff, row_foff, row_eoff, n_main,
                verts, normals, faces, edge_code, want_codes, 0, values.shape[0])


@pjit
def count_kernel(values, level, n_chunks, row_vertices, row_faces, row_extra, flags):
    """Counting pass: owned vertices, triangles and extra vertices per row (i, j).

    ``flags[c]`` gets bit 0 when chunk c met a non-finite value and bit 1 when a
    cell had a corner exactly at the level (vertices merged on nodes).
    """
    nx = values.shape[0]
    for c in prange(n_chunks):
        i0 = c * nx // n_chunks
        i1 = (c + 1) * nx // n_chunks
        flags[c] = _count_chunk(values, level, i0, i1, row_vertices, row_faces, row_extra)


@jit
def _count_chunk(values, level, i0, i1, row_vertices, row_faces, row_extra):
    nx, ny, nz = values.shape
    if i0 >= i1:
        return 0
    s0 = np.zeros((ny, nz), dtype=np.uint8)
    s1 = np.zeros((ny, nz), dtype=np.uint8)
    u0 = np.zeros(ny, dtype=np.int64)
    u1 = np.zeros(ny, dtype=np.int64)
    bits = np.zeros(nz, dtype=np.uint8)
    col = np.zeros(nz, dtype=np.uint8)
    s = np.empty(8)
    partner = np.empty(4, dtype=np.int64)
    pos = np.empty((12, 3))
    tris = np.empty((MAX_TRIS, 3), dtype=np.int64)
    extra_pos = np.empty((MAX_EXTRA, 3))
    merged = False
    ok = sign_plane_kernel(values, level, i0, s0, u0)
    for i in range(i0, i1):
        has_x = i + 1 < nx
        if has_x:
            ok &= sign_plane_kernel(values, level, i + 1, s1, u1)
        for j in range(ny):
            has_y = j + 1 < ny
            jy = j + 1 if has_y else j
            nv = 0
            if row_can_own_kernel(u0[j], u1[j], u0[jy], has_x, has_y):
                nv = row_bits_kernel(values, level, i, j, s0[j], s1[j], s0[jy], has_x, has_y, bits)
            row_vertices[i, j] = nv
            nf = 0
            ne = 0
            if has_x and has_y and not cells_empty_kernel(u0, u1, j):
                column_codes_kernel(s0, s1, j, col)
                for k in range(nz - 1):
                    c0, c1 = col[k], col[k + 1]
                    if c0 == c1 and (c0 == 0 or c0 == 15):
                        continue
                    case = np.int64(c0 & 15) | (np.int64(c1 & 15) << 4)
                    at_level = ((c0 | c1) & 16) != 0
                    base = case * 64
                    if not at_level and _AMBIG[case] == 0 and _LOOP_COUNT[base] < 2:
                        nf += _TRI_COUNT[base]
                        continue
                    corner_values_kernel(values, level, i, j, k, s)
                    if at_level:
                        merged = True
                    nt, nxe, idx, fast = cell_triangles_kernel(case, s, at_level, partner, pos, tris,
                                                               extra_pos, False)
                    nf += nt
                    ne += nxe
            row_faces[i, j] = nf
            row_extra[i, j] = ne
        s0, s1 = s1, s0
        u0, u1 = u1, u0
    return (0 if ok else 1) | (2 if merged else 0)


@pjit
def emit_kernel(values, level, spacing, origin, n_chunks, row_voff, row_foff, row_eoff, n_main,
                verts, normals, faces, edge_code, want_codes):
    """Emitting pass: write vertices, normals and faces at the offsets of the counting pass."""
    nx = values.shape[0]
    for c in prange(n_chunks):
        i0 = c * nx // n_chunks
        i1 = (c + 1) * nx // n_chunks
        _emit_chunk(values, level, spacing, origin, row_voff, row_foff, row_eoff, n_main,
                    verts, normals, faces, edge_code, want_codes, i0, i1)


@jit
def _emit_chunk(values, level, spacing, origin, row_voff, row_foff, row_eoff, n_main,
                verts, normals, faces, edge_code, want_codes, i0, i1):
    nx, ny, nz = values.shape
    if i0 >= i1:
        return
    s0 = np.zeros((ny, nz), dtype=np.uint8)
    s1 = np.zeros((ny, nz), dtype=np.uint8)
    s2 = np.zeros((ny, nz), dtype=np.uint8)
    u0 = np.zeros(ny, dtype=np.int64)
    u1 = np.zeros(ny, dtype=np.int64)
    u2 = np.zeros(ny, dtype=np.int64)
    b0 = np.zeros((ny, nz), dtype=np.uint8)
    b1 = np.zeros((ny, nz), dtype=np.uint8)
    # Prefix rows and first ids of grid rows (i + dx, j + dy), slot [dx, (j + dy) & 1].
    cum = np.zeros((2, 2, nz + 1), dtype=np.int64)
    cum_row = np.full((2, 2), -1, dtype=np.int64)
    row_base = np.zeros((2, 2), dtype=np.int64)
    col = np.zeros(nz, dtype=np.uint8)
    s = np.empty(8)
    partner = np.empty(4, dtype=np.int64)
    pos = np.empty((12, 3))
    tris = np.empty((MAX_TRIS, 3), dtype=np.int64)
    extra_pos = np.empty((MAX_EXTRA, 3))
    gid = np.empty(EXTRA_BASE + MAX_EXTRA, dtype=np.int64)
    loop_ids = np.empty(12, dtype=np.int64)
    lp = np.empty((12, 3))
    sign_plane_kernel(values, level, i0, s0, u0)
    if i0 + 1 < nx:
        sign_plane_kernel(values, level, i0 + 1, s1, u1)
    bits_plane_kernel(values, level, i0, s0, s1, u0, u1, i0 + 1 < nx, b0)
    for i in range(i0, i1):
        has_x = i + 1 < nx
        if i + 2 < nx:
            sign_plane_kernel(values, level, i + 2, s2, u2)
        if has_x:
            bits_plane_kernel(values, level, i + 1, s1, s2, u1, u2, i + 2 < nx, b1)
        cum_row[:, :] = -1
        for j in range(ny):
            has_y = j + 1 < ny
            jy = j + 1 if has_y else j
            own = row_can_own_kernel(u0[j], u1[j], u0[jy], has_x, has_y)
            cells = has_x and has_y and not cells_empty_kernel(u0, u1, j)
            if not own and not cells:
                continue
            for dx in range(2):
                for dy in range(2):
                    jj = j + dy
                    if (dx == 1 and not has_x) or jj >= ny or (not cells and dx + dy != 0):
                        continue
                    par = jj & 1
                    if cum_row[dx, par] != jj:
                        row_cum_kernel(b0[jj] if dx == 0 else b1[jj], cum[dx, par])
                        cum_row[dx, par] = jj
                        row_base[dx, par] = row_voff[i + dx, jj]
            if own:
                write_row_vertices_kernel(values, level, i, j, spacing, origin, b0[j], cum[0, j & 1],
                                          row_voff[i, j], verts, normals, edge_code, want_codes)
            if not cells:
                continue
            fid = row_foff[i, j]
            xid = n_main + row_eoff[i, j]
            column_codes_kernel(s0, s1, j, col)
            for k in range(nz - 1):
                c0, c1 = col[k], col[k + 1]
                if c0 == c1 and (c0 == 0 or c0 == 15):
                    continue
                case = np.int64(c0 & 15) | (np.int64(c1 & 15) << 4)
                at_level = ((c0 | c1) & 16) != 0
                base = case * 64
                if not at_level and _AMBIG[case] == 0 and _LOOP_COUNT[base] == 1:
                    # One disk, no ambiguity: the common case, without the general machinery.
                    ln = _LOOP_LEN[base, 0]
                    for m in range(ln):
                        loop_ids[m] = global_id_kernel(_LOOP_EDGES[base, m], j, k, b0, b1, cum, row_base)
                    a0 = 0
                    if ln > 3:
                        corner_values_kernel(values, level, i, j, k, s)
                        loop_positions_kernel(base, 0, ln, s, lp)
                        a0 = loop_apex_kernel(ln, lp)
                    for m in range(1, ln - 1):
                        faces[fid, 0] = loop_ids[a0]
                        faces[fid, 1] = loop_ids[(a0 + m) % ln]
                        faces[fid, 2] = loop_ids[(a0 + m + 1) % ln]
                        fid += 1
                    continue
                corner_values_kernel(values, level, i, j, k, s)
                nt, nxe, idx, fast = cell_triangles_kernel(case, s, at_level, partner, pos, tris,
                                                           extra_pos, True)
                for m in range(nxe):
                    gid[EXTRA_BASE + m] = xid + m
                    verts[xid + m, 0] = origin[0] + (i + extra_pos[m, 0]) * spacing[0]
                    verts[xid + m, 1] = origin[1] + (j + extra_pos[m, 1]) * spacing[1]
                    verts[xid + m, 2] = origin[2] + (k + extra_pos[m, 2]) * spacing[2]
                    trilinear_normal_kernel(values, i, j, k, spacing, extra_pos[m], normals, xid + m)
                xid += nxe
                for m in range(nt):
                    for q in range(3):
                        lid = tris[m, q]
                        if lid < EXTRA_BASE:
                            faces[fid, q] = global_id_kernel(lid, j, k, b0, b1, cum, row_base)
                        else:
                            faces[fid, q] = gid[lid]
                    fid += 1
        s0, s1, s2 = s1, s2, s0
        u0, u1, u2 = u1, u2, u0
        b0, b1 = b1, b0
