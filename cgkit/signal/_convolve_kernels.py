"""Numba kernels for :mod:`cgkit.signal.convolve`.

All kernels work in *correlation form* on one 2D channel:
``out[y, x] = sum_{i, j} w[i, j] * ext[y + i - oy, x + j - ox]``, where ``ext``
is the image extended by the boundary mode (codes: 0 zero, 1 clamp, 2 wrap,
3 mirror; see ``_boundary.py``). The 1D passes are the same with one axis.
They take C-contiguous float32/float64 arrays, write into preallocated
``out`` and never validate (the public functions do).
"""

from __future__ import annotations

import numpy as np

from .._numba import jit, pjit, prange

__all__ = [
    "extend_index_kernel", "correlate_rows_kernel", "correlate_cols_kernel",
    "box_rows_kernel", "box_cols_kernel", "correlate2d_kernel",
]

_STRIP = 256  # column strip of the vertical running sum (fits L1 with its accumulator)


@jit
def extend_index_kernel(i, n, mode):
    """Index ``i`` mapped into ``[0, n)`` by ``mode``; -1 for outside under 'zero'."""
    if 0 <= i < n:
        return i
    if mode == 0:
        return -1
    if mode == 1:
        return 0 if i < 0 else n - 1
    if mode == 2:
        m = i % n
        return m + n if m < 0 else m
    p = 2 * n
    m = i % p
    if m < 0:
        m += p
    return m if m < n else p - 1 - m


@jit
def _extend_row(src_row, off, length, mode, buf):
    """``buf[m] = ext[m - off]`` for m < length (one row, extended by ``mode``)."""
    n = src_row.shape[0]
    for m in range(length):
        k = extend_index_kernel(m - off, n, mode)
        buf[m] = src_row[k] if k >= 0 else 0.0


@pjit
def correlate_rows_kernel(src, taps, off, mode, out):
    """Horizontal pass ``out[y, x] = sum_j taps[j] ext[y, x + j - off]``."""
    h, w = src.shape
    L = taps.shape[0]
    for y in prange(h):
        buf = np.empty(w + L - 1, dtype=src.dtype)
        _extend_row(src[y], off, w + L - 1, mode, buf)
        row = out[y]
        row[:] = 0.0
        for j in range(L):
            t = taps[j]
            if t != 0.0:
                for x in range(w):
                    row[x] += t * buf[x + j]


@pjit
def correlate_cols_kernel(src, taps, off, mode, out):
    """Vertical pass ``out[y, x] = sum_i taps[i] ext[y + i - off, x]``."""
    h, w = src.shape
    L = taps.shape[0]
    for y in prange(h):
        row = out[y]
        row[:] = 0.0
        for i in range(L):
            t = taps[i]
            r = extend_index_kernel(y + i - off, h, mode)
            if r >= 0 and t != 0.0:
                s = src[r]
                for x in range(w):
                    row[x] += t * s[x]


@pjit
def box_rows_kernel(src, size, off, mode, out):
    """Horizontal box ``out[y, x] = mean_{j < size} ext[y, x + j - off]`` by running sums."""
    h, w = src.shape
    inv = 1.0 / size
    for y in prange(h):
        buf = np.empty(w + size - 1, dtype=np.float64)
        _extend_row(src[y], off, w + size - 1, mode, buf)
        s = 0.0
        for j in range(size):
            s += buf[j]
        row = out[y]
        row[0] = s * inv
        for x in range(1, w):
            s += buf[x + size - 1] - buf[x - 1]
            row[x] = s * inv


@pjit
def box_cols_kernel(src, size, off, mode, out):
    """Vertical box ``out[y, x] = mean_{i < size} ext[y + i - off, x]`` by running sums.

    Parallel over column strips; each strip keeps a float64 accumulator row.
    """
    h, w = src.shape
    inv = 1.0 / size
    nstrip = (w + _STRIP - 1) // _STRIP
    for s_i in prange(nstrip):
        x0 = s_i * _STRIP
        x1 = min(w, x0 + _STRIP)
        acc = np.zeros(x1 - x0, dtype=np.float64)
        for i in range(size):
            r = extend_index_kernel(i - off, h, mode)
            if r >= 0:
                for x in range(x0, x1):
                    acc[x - x0] += src[r, x]
        for x in range(x0, x1):
            out[0, x] = acc[x - x0] * inv
        for y in range(1, h):
            ra = extend_index_kernel(y + size - 1 - off, h, mode)
            rs = extend_index_kernel(y - 1 - off, h, mode)
            if ra >= 0:
                for x in range(x0, x1):
                    acc[x - x0] += src[ra, x]
            if rs >= 0:
                for x in range(x0, x1):
                    acc[x - x0] -= src[rs, x]
            for x in range(x0, x1):
                out[y, x] = acc[x - x0] * inv


@pjit
def correlate2d_kernel(src, wts, oy, ox, mode, out):
    """Direct 2D ``out[y, x] = sum_{i, j} wts[i, j] ext[y + i - oy, x + j - ox]``."""
    h, w = src.shape
    ly, lx = wts.shape
    for y in prange(h):
        buf = np.empty(w + lx - 1, dtype=src.dtype)
        row = out[y]
        row[:] = 0.0
        for i in range(ly):
            r = extend_index_kernel(y + i - oy, h, mode)
            if r < 0:
                continue
            _extend_row(src[r], ox, w + lx - 1, mode, buf)
            for j in range(lx):
                t = wts[i, j]
                if t != 0.0:
                    for x in range(w):
                        row[x] += t * buf[x + j]
