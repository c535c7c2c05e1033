"""Sparse meshing of SDFs: skip the blocks the distance bound proves empty.

Pipeline (the dense result's grid, block by block):

1. Cull. Blocks of ``block_size`` cells start coarse (``block_size * 2^m``).
   The tree's value at a block's centre c and its Lipschitz constant L prove
   the block free of surface when ``|f(c)| > L r`` (r the half diagonal): no
   zero lies in the ball around c, so every sample in the block has the sign
   of f(c) and none of its cells can carry a triangle. Surviving blocks are
   split in 8 until they reach ``block_size``.
2. Evaluate. Each surviving block's ``(block_size + 1)^3`` samples, with the
   same fused grid kernel and integer-first point formula as the dense grid,
   so shared samples are bit-identical to the dense grid's.
3. Mesh. Blocks with a sign change are packed along x into one array, each
   framed by a copy of its first and last sample plane, and meshed by one
   :func:`~cgkit.implicit.marching_cubes.marching_cubes` call. Cells between
   a block plane and its copy repeat a face pattern, so every triangle they
   make has a vertex off the block: faces with such a vertex are dropped.
   Edge vertices are welded across blocks by their global edge and placed
   with the dense path's own arithmetic, ``i + t``, ``t = s0 / (s0 - s1)``;
   the rare cell-centre vertices are re-placed from a one-cell call.

Every cell of the grid lies in exactly one block and marching cubes decides a
cell from its 8 samples alone, so the result has exactly the dense mesh's
vertices and triangles (in another order). Valid only for finite Lipschitz
constants, hence for exact SDFs and bounds.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from .evaluate import evaluate, evaluate_blocks
from ._sparse_kernels import vertex_codes_kernel
from .marching_cubes import marching_cubes

__all__ = ["SparseStats", "sparse_marching_cubes"]


@dataclasses.dataclass(frozen=True)
class SparseStats:
    """What sparse meshing evaluated.

    Attributes
    ----------
    evaluated_points : int
        Samples evaluated (block centres plus all samples of surviving blocks).
    dense_points : int
        Samples of the dense grid.
    active_blocks : int
        Blocks evaluated in full; ``meshed_blocks`` of them had a sign change.
    """

    evaluated_points: int
    dense_points: int
    active_blocks: int
    meshed_blocks: int

    @property
    def fraction(self) -> float:
        """``evaluated_points / dense_points``."""
        return self.evaluated_points / self.dense_points if self.dense_points else 0.0


def _cull(sdf, shape, origin, spacing, B, dtype):
    """Offsets (M, 3) of the blocks that may carry surface, and the number of probes."""
    cells = np.array(shape) - 1
    nb = -(-cells // B)
    m = max(0, int(math.ceil(math.log2(max(1, nb.max())))) - 2)
    size = B << m
    axes = [np.arange(0, c, size) for c in cells]
    offs = np.stack(np.meshgrid(*axes, indexing="ij"), -1).reshape(-1, 3).astype(np.int64)
    L = sdf.lipschitz
    probes = 0
    while True:
        ext = np.minimum(size, cells - offs)
        centre = origin + (offs + 0.5 * ext) * spacing
        r = 0.5 * np.linalg.norm(ext * spacing, axis=1)
        f = evaluate(sdf, centre, dtype=dtype).astype(np.float64)
        probes += len(offs)
        # The relative margin covers rounding in f and in r.
        keep = np.abs(f) <= L * r * (1.0 + 1e-9) + 1e-12 * (1.0 + np.abs(f))
        offs = offs[keep]
        if size == B or len(offs) == 0:
            return offs, probes
        size //= 2
        kids = (offs[:, None, :] + size * np.array([[(a >> k) & 1 for k in range(3)] for a in range(8)])
                ).reshape(-1, 3)
        offs = kids[np.all(kids < cells, axis=1)]


def sparse_marching_cubes(sdf, shape, origin, spacing, *, block_size=8, dtype=np.float64):
    """Mesh of ``sdf``'s zero set on a grid, evaluating only near the surface.

    Inputs are validated by the caller (:func:`cgkit.implicit.mesh_sdf`).

    Returns
    -------
    vertices : ndarray, shape (V, 3)
    faces : ndarray, shape (F, 3)
    stats : SparseStats
    """
    shape = np.array(shape, dtype=np.int64)
    B = int(block_size)
    dense = int(np.prod(shape))
    if np.any(shape < 2):
        return np.zeros((0, 3)), np.zeros((0, 3), np.int64), SparseStats(0, dense, 0, 0)
    offs, probes = _cull(sdf, shape, origin, spacing, B, dtype)
    vals = evaluate_blocks(sdf, offs, (B + 1,) * 3, origin=origin, spacing=spacing, dtype=dtype)
    evaluated = probes + vals.size
    cells = shape - 1
    # Samples past the grid's end repeat the last plane: those cells then make
    # only triangles with an off-grid vertex, which are dropped like the frame's.
    for a in range(3):
        ext = np.minimum(B, cells[a] - offs[:, a])
        for b in np.flatnonzero(ext < B):
            sl = [b, slice(None), slice(None), slice(None)]
            src = list(sl)
            sl[a + 1] = slice(ext[b] + 1, None)
            src[a + 1] = slice(ext[b], ext[b] + 1)
            vals[tuple(sl)] = vals[tuple(src)]
    if len(offs) == 0:
        return np.zeros((0, 3)), np.zeros((0, 3), np.int64), SparseStats(int(evaluated), dense, 0, 0)
    flat = vals.reshape(len(vals), -1)
    mixed = (flat.min(1) < 0.0) & (flat.max(1) >= 0.0)
    vals, offs = vals[mixed], offs[mixed]
    stats = SparseStats(int(evaluated), dense, int(len(mixed)), int(len(offs)))
    if len(offs) == 0:
        return np.zeros((0, 3)), np.zeros((0, 3), np.int64), stats
    verts, faces = _mesh_packed(vals, offs, shape, B)
    return verts, faces, stats


def _mesh_packed(vals, offs, shape, B):
    """Mesh all blocks in one call, re-meshing alone the few whose vertices it cannot tell apart."""
    pos, key, faces, ambiguous = _mesh_part(vals, offs, shape, B, framed=True)
    parts = [(pos, key, faces[~np.isin(faces[:, 3], ambiguous)][:, :3])]
    n_keys = len(key)
    for b in ambiguous:
        p2, k2, f2, _ = _mesh_part(vals[b:b + 1], offs[b:b + 1], shape, B, framed=False)
        k2 = np.where(k2 < 0, k2 - n_keys, k2)  # keep centre-vertex keys unique
        n_keys += len(k2)
        parts.append((p2, k2, f2[:, :3]))
    # Weld: one vertex per global edge or node; centre vertices stay unique.
    base = np.cumsum([0] + [len(p[1]) for p in parts])
    pos = np.concatenate([p[0] for p in parts])
    key = np.concatenate([p[1] for p in parts])
    faces = np.concatenate([p[2] + b for p, b in zip(parts, base)])
    if len(faces) == 0:
        return np.zeros((0, 3)), np.zeros((0, 3), np.int64)
    used = np.zeros(len(key), bool)
    used[faces.reshape(-1)] = True
    ids = np.flatnonzero(used)
    k = key[ids]
    order = np.argsort(k, kind="stable")
    ks = k[order]
    new = np.empty(len(ks), bool)
    new[:1] = True
    new[1:] = ks[1:] != ks[:-1]
    label = np.cumsum(new) - 1
    remap = np.full(len(key), -1, np.int64)
    remap[ids[order]] = label
    return pos[ids[order[new]]], remap[faces]


def _mesh_part(vals, offs, shape, B, framed):
    """Marching cubes of blocks packed along x.

    Returns per-vertex exact global index-space positions and weld keys, faces
    (F, 4) as (v0, v1, v2, block) restricted to block cells, and the blocks
    whose vertices are ambiguous in the packed frame.
    """
    nblk = len(vals)
    if framed:  # planes per block: copy of plane 0, planes 0..B, copy of plane B
        S = B + 3
        packed = np.empty((nblk, S, B + 1, B + 1), dtype=vals.dtype)
        packed[:, 1:B + 2] = vals
        packed[:, 0] = vals[:, 0]
        packed[:, B + 2] = vals[:, B]
        packed = packed.reshape(nblk * S, B + 1, B + 1)
    else:
        S = B + 1
        packed = np.ascontiguousarray(vals.reshape(nblk * S, B + 1, B + 1))
    mesh = marching_cubes(packed, level=0.0)
    v = np.asarray(mesh.vertices)
    f = np.asarray(mesh.faces)
    if len(f) == 0:
        return np.zeros((0, 3)), np.zeros(0, np.int64), np.zeros((0, 4), np.int64), np.zeros(0, np.int64)
    pos = np.empty((len(v), 3))
    key = np.empty(len(v), np.int64)
    flags = np.empty(len(v), np.uint8)
    vertex_codes_kernel(packed, np.ascontiguousarray(v), np.ascontiguousarray(offs, dtype=np.int64), S,
                        1 if framed else 0, B, np.asarray(shape, dtype=np.int64), pos, key, flags)
    valid = (flags & 1).astype(bool)
    f = f[valid[f].all(1)]
    centre = np.flatnonzero(flags & 2)
    if len(centre):
        used = np.zeros(len(v), bool)
        used[f.reshape(-1)] = True
        for n in centre[used[centre]]:
            cell = np.floor(v[n]).astype(np.int64)
            pos[n] = _centre_vertex(packed, cell, v[n], pos[n])
        key[centre] = -1 - centre  # centre vertices are never shared
    blk = np.minimum(np.floor(v[:, 0]).astype(np.int64) // S, nblk - 1)
    ambiguous = np.unique(blk[(flags & 4).astype(bool)])
    faces = np.column_stack([f, blk[f[:, 0]]])
    return pos, key, faces, ambiguous


def _centre_vertex(packed, cell, v_packed, g):
    """Exact global position of a cell-centre vertex, re-made by meshing its cell alone."""
    i, j, k = cell
    one = marching_cubes(np.ascontiguousarray(packed[i:i + 2, j:j + 2, k:k + 2]), level=0.0)
    cand = np.asarray(one.vertices)
    inner = cand[np.sum((cand != 0.0) & (cand != 1.0), axis=1) >= 1]
    pick = inner[np.argmin(np.abs(inner - (v_packed - cell)).sum(1))]
    return g + pick
