"""Kernels of sparse SDF meshing (see :mod:`cgkit.implicit.sparse`): weld keys and face filtering.

The blocks themselves are meshed by the marching-cubes kernels of
:mod:`cgkit.implicit._mc_kernels`, one work item per block.
"""

from __future__ import annotations

from .._numba import jit, pjit, prange


@pjit
def weld_keys_kernel(codes, verts, offs, vstart, n, shape, key, valid):
    """Global weld key and on-grid flag of every vertex of the blocks.

    ``key[v] = ((gi * ny + gj) * nz + gk) * 4 + axis`` for the edge or node
    vertex of block b with block-local code ``codes[v]`` (``vstart[b] <= v <
    vstart[b + 1]``, blocks of n^3 samples); the extra (cell) vertices after
    them get distinct negative keys. ``valid[v]``: the index-space position
    lies on the grid (blocks past the grid's end hold copies of its last plane).
    """
    n_main = codes.shape[0]
    for b in prange(offs.shape[0]):
        for v in range(vstart[b], vstart[b + 1]):
            c = codes[v] >> 2
            gi = offs[b, 0] + c // (n * n)
            gj = offs[b, 1] + (c // n) % n
            gk = offs[b, 2] + c % n
            key[v] = ((gi * shape[1] + gj) * shape[2] + gk) * 4 + (codes[v] & 3)
    for v in prange(n_main, verts.shape[0]):
        key[v] = -1 - (v - n_main)
    for v in prange(verts.shape[0]):
        valid[v] = verts[v, 0] <= shape[0] - 1 and verts[v, 1] <= shape[1] - 1 and verts[v, 2] <= shape[2] - 1


@jit
def keep_faces_kernel(faces, valid, used):
    """Compact ``faces`` in place to those with three valid vertices; mark their vertices
    in ``used``. Returns the number kept."""
    m = 0
    for f in range(faces.shape[0]):
        a, b, c = faces[f, 0], faces[f, 1], faces[f, 2]
        if valid[a] and valid[b] and valid[c]:
            faces[m, 0], faces[m, 1], faces[m, 2] = a, b, c
            used[a] = True
            used[b] = True
            used[c] = True
            m += 1
    return m
