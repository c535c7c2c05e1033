"""Numba kernels of marching cubes: a counting pass, then an emitting pass.

Both passes run in parallel (``prange``) over work items: ranges of
consecutive x-slabs of one grid, or many small grids of one shape (the blocks
of sparse SDF meshing), one item each. A slab is walked row by row (a row is
the line of nodes (i, j, :)); within an item the sign planes of slabs i,
i + 1 (and i + 2 for emitting) are reused from one slab to the next, so each
value is classified about once per pass. Output sizes are known exactly after
the counting pass (per row: owned vertices, triangles, extra vertices), so
nothing grows; the scratch memory is a few (ny, nz) byte planes per parallel
chunk of items (allocated once per chunk, not per item) and the count tables.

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
# The emitting pass also runs in parallel on smaller grids once the counting pass has
# found this many triangles (a few milliseconds of serial work).
PARALLEL_MIN_FACES = 1 << 15


@jit
def count_serial_kernel(values, level, items, row_vertices, row_faces, row_extra, flags):
    """The counting pass in the calling thread (arguments as ``count_kernel``)."""
    scratch = count_scratch_kernel(values.shape[2], values.shape[3])
    for t in range(items.shape[0]):
        b = items[t, 0]
        flags[t] = count_range_kernel(values[b], level, items[t, 1], items[t, 2], row_vertices[b],
                                      row_faces[b], row_extra[b], scratch)


@jit
def emit_serial_kernel(values, level, spacing, origin, items, offs, row_voff, row_foff, row_eoff, n_main,
                       verts, normals, faces, edge_code, want_codes, want_normals):
    """The emitting pass in the calling thread (arguments as ``emit_kernel``)."""
    scratch = emit_scratch_kernel(values.shape[2], values.shape[3])
    for t in range(items.shape[0]):
        b = items[t, 0]
        emit_range_kernel(values[b], level, spacing, origin, row_voff[b], row_foff[b], row_eoff[b], n_main,
                          verts, normals, faces, edge_code, want_codes, items[t, 1], items[t, 2], offs[b],
                          want_normals, scratch)


@pjit
def count_kernel(values, level, items, n_chunks, row_vertices, row_faces, row_extra, flags):
    """Counting pass: owned vertices, triangles and extra vertices per row (i, j).

    ``values`` holds one or more grids of the same shape, (nb, nx, ny, nz);
    work item t is slabs ``[items[t, 1], items[t, 2])`` of grid ``items[t, 0]``
    (a whole grid split in slab ranges, or many small grids, one item each).
    The items are run in ``n_chunks`` parallel chunks, each allocating its
    scratch once. ``row_*`` have shape (nb, nx, ny). ``flags[t]`` gets bit 0
    when item t met a non-finite value and bit 1 when a cell had a corner
    exactly at the level (vertices merged on nodes).
    """
    m, ny, nz = items.shape[0], values.shape[2], values.shape[3]
    for c in prange(n_chunks):
        scratch = count_scratch_kernel(ny, nz)
        for t in range(c * m // n_chunks, (c + 1) * m // n_chunks):
            b = items[t, 0]
            flags[t] = count_range_kernel(values[b], level, items[t, 1], items[t, 2], row_vertices[b],
                                          row_faces[b], row_extra[b], scratch)


@jit
def count_scratch_kernel(ny, nz):
    """Scratch arrays of the counting pass over slabs of shape (ny, nz)."""
    return (np.zeros((ny, nz), dtype=np.uint8), np.zeros((ny, nz), dtype=np.uint8),
            np.zeros(ny, dtype=np.int64), np.zeros(ny, dtype=np.int64), np.zeros(nz, dtype=np.uint8),
            np.zeros(nz, dtype=np.uint8), np.empty(8), np.empty(4, dtype=np.int64), np.empty((12, 3)),
            np.empty((MAX_TRIS, 3), dtype=np.int64), np.empty((MAX_EXTRA, 3)))


@jit
def count_range_kernel(values, level, i0, i1, row_vertices, row_faces, row_extra, scratch):
    """Counting pass over slabs [i0, i1) with caller-owned scratch (see ``count_scratch_kernel``).

    Scratch is re-zeroed first, so reusing it across calls (one allocation
    for many small grids) behaves exactly like fresh arrays.
    """
    nx, ny, nz = values.shape
    if i0 >= i1:
        return 0
    s0, s1, u0, u1, bits, col, s, partner, pos, tris, extra_pos = scratch
    s0[:, :] = 0
    s1[:, :] = 0
    u0[:] = 0
    u1[:] = 0
    bits[:] = 0
    col[:] = 0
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
def emit_kernel(values, level, spacing, origin, items, n_chunks, offs, row_voff, row_foff, row_eoff, n_main,
                verts, normals, faces, edge_code, want_codes, want_normals):
    """Emitting pass: write vertices, normals and faces at the offsets of the counting pass.

    Grids and work items as in ``count_kernel``; the ``row_*`` offsets are
    global over all grids. Grid b's vertices are placed at ``origin +
    (offs[b] + index + t) * spacing`` (``offs`` zero for a whole grid).
    """
    m, ny, nz = items.shape[0], values.shape[2], values.shape[3]
    for c in prange(n_chunks):
        scratch = emit_scratch_kernel(ny, nz)
        for t in range(c * m // n_chunks, (c + 1) * m // n_chunks):
            b = items[t, 0]
            emit_range_kernel(values[b], level, spacing, origin, row_voff[b], row_foff[b], row_eoff[b], n_main,
                              verts, normals, faces, edge_code, want_codes, items[t, 1], items[t, 2], offs[b],
                              want_normals, scratch)


@jit
def emit_scratch_kernel(ny, nz):
    """Scratch arrays of the emitting pass over slabs of shape (ny, nz)."""
    planes = np.zeros((5, ny, nz), dtype=np.uint8)  # sign planes s0, s1, s2 and bit planes b0, b1
    summaries = np.zeros((3, ny), dtype=np.int64)
    # Prefix rows and first ids of grid rows (i + dx, j + dy), slot [dx, (j + dy) & 1].
    cum = np.zeros((2, 2, nz + 1), dtype=np.int64)
    cum_row = np.full((2, 2), -1, dtype=np.int64)
    row_base = np.zeros((2, 2), dtype=np.int64)
    col = np.zeros(nz, dtype=np.uint8)
    return (planes, summaries, cum, cum_row, row_base, col, np.empty(8), np.empty(4, dtype=np.int64),
            np.empty((12, 3)), np.empty((MAX_TRIS, 3), dtype=np.int64), np.empty((MAX_EXTRA, 3)),
            np.empty(EXTRA_BASE + MAX_EXTRA, dtype=np.int64), np.empty(12, dtype=np.int64), np.empty((12, 3)))


@jit
def emit_range_kernel(values, level, spacing, origin, row_voff, row_foff, row_eoff, n_main,
                      verts, normals, faces, edge_code, want_codes, i0, i1, ioff, want_normals, scratch):
    """Emitting pass over slabs [i0, i1) with caller-owned scratch (see ``emit_scratch_kernel``).

    ``ioff``: integer index of ``values[0, 0, 0]`` in the grid the positions
    refer to (see ``write_row_vertices_kernel``; zeros for a whole grid);
    ``want_normals`` False leaves ``normals`` unwritten. Scratch is re-zeroed
    first, so reuse across calls behaves exactly like fresh arrays.
    """
    nx, ny, nz = values.shape
    if i0 >= i1:
        return
    planes, summaries, cum, cum_row, row_base, col, s, partner, pos, tris, extra_pos, gid, loop_ids, lp = scratch
    planes[:, :, :] = 0
    summaries[:, :] = 0
    cum[:, :, :] = 0
    cum_row[:, :] = -1
    row_base[:, :] = 0
    col[:] = 0
    s0, s1, s2, b0, b1 = planes[0], planes[1], planes[2], planes[3], planes[4]
    u0, u1, u2 = summaries[0], summaries[1], summaries[2]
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
                                          row_voff[i, j], verts, normals, edge_code, want_codes, ioff,
                                          want_normals)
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
                    verts[xid + m, 0] = origin[0] + (ioff[0] + i + extra_pos[m, 0]) * spacing[0]
                    verts[xid + m, 1] = origin[1] + (ioff[1] + j + extra_pos[m, 1]) * spacing[1]
                    verts[xid + m, 2] = origin[2] + (ioff[2] + k + extra_pos[m, 2]) * spacing[2]
                    if want_normals:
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


@jit
def exclusive_prefix_kernel(counts):
    """Replace ``counts`` (flat) by its exclusive prefix sum, in place; returns the total.

    In place because the counts are not needed once the offsets exist: the
    offset arrays then take no memory of their own.
    """
    total = 0
    for i in range(counts.shape[0]):
        c = counts[i]
        counts[i] = total
        total += c
    return total
