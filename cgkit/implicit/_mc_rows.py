"""Row-level classification for marching cubes: sign rows and vertex bits.

A *row* is the line of nodes (i, j, :); a *plane* the rows of one slab i.
Sign codes per node: bit 0 = positive (``value - level >= 0``), bit 1 =
exactly at the level. Vertex bits per node are described in ``_mc_vertices``.
"""

from __future__ import annotations

import numpy as np

from .._numba import jit

POP = np.array([bin(b & 15).count("1") for b in range(32)], dtype=np.int64)

ROW_NEG, ROW_POS, ROW_MIXED, ROW_NONFINITE = 0, 1, 2, 3


@jit
def sign_row_kernel(values, level, i, j, out):
    """Sign codes of row (i, j) into ``out``; returns a row summary.

    The summary is ROW_NEG (all below the level), ROW_POS (all strictly
    above), ROW_MIXED (otherwise) or ROW_NONFINITE (a NaN or infinity).
    """
    nz = values.shape[2]
    acc_or = 0
    acc_and = 3
    finite = True
    for k in range(nz):
        x = np.float64(values[i, j, k])
        v = x - level
        c = np.int64(v >= 0.0) | (np.int64(v == 0.0) << 1)
        out[k] = c
        acc_or |= c
        acc_and &= c
        finite &= (x - x) == 0.0
    if not finite:
        return ROW_NONFINITE
    if acc_or & 2:
        return ROW_MIXED
    if acc_or == 0:
        return ROW_NEG
    return ROW_POS if acc_and == 1 else ROW_MIXED


@jit
def sign_plane_kernel(values, level, i, plane, summary):
    """Sign codes of every row of slab i; returns True if all values are finite."""
    ok = True
    for j in range(values.shape[1]):
        u = sign_row_kernel(values, level, i, j, plane[j])
        if u == ROW_NONFINITE:
            ok = False
            u = ROW_MIXED
        summary[j] = u
    return ok


@jit
def _neg(values, level, i, j, k):
    return np.float64(values[i, j, k]) - level < 0.0


@jit
def row_bits_kernel(values, level, i, j, s0, sx, sy, has_x, has_y, bits):
    """Vertex bits of row (i, j) into ``bits``; returns the row's owned-vertex count.

    ``s0``, ``sx``, ``sy`` are the sign rows of (i, j), (i + 1, j), (i, j + 1);
    ``has_x``/``has_y`` say whether those neighbours exist. A first,
    branch-free pass assumes no value is exactly at the level; rows that
    have one are redone node by node.
    """
    nz = values.shape[2]
    if not has_x:
        sx = s0
    if not has_y:
        sy = s0
    acc = 0
    total = 0
    for k in range(nz - 1):
        a = s0[k]
        b = ((a & 1) << 4) | ((a ^ sx[k]) & 1) | (((a ^ sy[k]) & 1) << 1) | (((a ^ s0[k + 1]) & 1) << 2)
        bits[k] = b
        acc |= a | sx[k] | sy[k]
        total += (b & 1) + ((b >> 1) & 1) + ((b >> 2) & 1)
    a = s0[nz - 1]
    b = ((a & 1) << 4) | ((a ^ sx[nz - 1]) & 1) | (((a ^ sy[nz - 1]) & 1) << 1)
    bits[nz - 1] = b
    acc |= a | sx[nz - 1] | sy[nz - 1]
    total += (b & 1) + ((b >> 1) & 1)
    if acc & 2:
        total = _row_bits_at_level(values, level, i, j, s0, sx, sy, has_x, has_y, bits)
    return total


@jit
def _row_bits_at_level(values, level, i, j, s0, sx, sy, has_x, has_y, bits):
    """Node-by-node vertex bits for a row touching values exactly at the level."""
    nz = values.shape[2]
    total = 0
    for k in range(nz):
        a = s0[k]
        p = a & 1
        b = 16 * p
        if has_x:
            c = sx[k]
            if (a ^ c) & 1 and not ((a if p else c) & 2):
                b |= 1
        if has_y:
            c = sy[k]
            if (a ^ c) & 1 and not ((a if p else c) & 2):
                b |= 2
        if k + 1 < nz:
            c = s0[k + 1]
            if (a ^ c) & 1 and not ((a if p else c) & 2):
                b |= 4
        if a & 2:
            low = ((has_x and not (sx[k] & 1)) or (has_y and not (sy[k] & 1))
                   or (k > 0 and not (s0[k - 1] & 1)) or (k + 1 < nz and not (s0[k + 1] & 1))
                   or (i > 0 and _neg(values, level, i - 1, j, k))
                   or (j > 0 and _neg(values, level, i, j - 1, k)))
            if low:
                b |= 8
        bits[k] = b
        total += POP[b]
    return total


@jit
def row_cum_kernel(bits, cum):
    """Exclusive prefix ``cum[k]`` of the owned-vertex counts of one row of bits."""
    total = 0
    for k in range(bits.shape[0]):
        cum[k] = total
        total += POP[bits[k]]
    cum[bits.shape[0]] = total


@jit
def row_can_own_kernel(u0, ux, uy, has_x, has_y):
    """Whether a row with summary ``u0`` (x/y neighbours ``ux``, ``uy``) can own a vertex."""
    if u0 == ROW_MIXED:
        return True
    return (has_x and ux != u0) or (has_y and uy != u0)


@jit
def bits_plane_kernel(values, level, i, s0, s1, u0, u1, has_x, bits):
    """Vertex bits of every row of slab i (rows that own nothing are zeroed)."""
    ny = values.shape[1]
    for j in range(ny):
        has_y = j + 1 < ny
        jy = j + 1 if has_y else j
        if row_can_own_kernel(u0[j], u1[j], u0[jy], has_x, has_y):
            row_bits_kernel(values, level, i, j, s0[j], s1[j], s0[jy], has_x, has_y, bits[j])
        else:
            bits[j, :] = 0


@jit
def cells_empty_kernel(u0, u1, j):
    """Whether the cells between rows (i, j), (i+1, j), (i, j+1), (i+1, j+1) are all one sign."""
    u = u0[j]
    return u != ROW_MIXED and u1[j] == u and u0[j + 1] == u and u1[j + 1] == u


@jit
def column_codes_kernel(s0, s1, j, col):
    """Per k, the signs of nodes (i, j), (i+1, j), (i, j+1), (i+1, j+1) as bits 0..3.

    Bit 4 is set when one of them is exactly at the level. The case of cell
    (i, j, k) is then ``(col[k] & 15) | (col[k + 1] & 15) << 4``.
    """
    a, b, c, d = s0[j], s1[j], s0[j + 1], s1[j + 1]
    for k in range(col.shape[0]):
        w = a[k] | b[k] | c[k] | d[k]
        col[k] = (a[k] & 1) | ((b[k] & 1) << 1) | ((c[k] & 1) << 2) | ((d[k] & 1) << 3) | ((w & 2) << 3)
