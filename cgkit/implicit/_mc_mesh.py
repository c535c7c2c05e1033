"""Wrap kernel output in a ``Mesh`` without a second copy of the arrays.

``Mesh(...)`` validates and copies every array, which doubles the peak memory
of marching cubes (the copies coexist with the kernel's output). The kernels'
output is valid by construction (float64 finite vertices, int64 faces indexing
them, unit normals per vertex; the tests check this against ``Mesh``'s own
validation), so this helper fills the frozen dataclass directly, making the
arrays read-only as ``Mesh`` does. For the lead: a ``Mesh`` constructor for
trusted arrays (no copy) would replace this module.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ..mesh.mesh import Mesh

__all__ = ["trusted_mesh"]


def trusted_mesh(vertices: np.ndarray, faces: np.ndarray, normals: np.ndarray) -> Mesh:
    """A ``Mesh`` holding these arrays themselves (made read-only), without validation.

    Parameters
    ----------
    vertices : ndarray, shape (N, 3), float64, C-contiguous
    faces : ndarray, shape (F, 3), int64, C-contiguous, indices in [0, N)
    normals : ndarray, shape (N, 3), float64, C-contiguous

    Returns
    -------
    Mesh
    """
    mesh = object.__new__(Mesh)
    for f in dataclasses.fields(Mesh):
        value = f.default if f.default is not dataclasses.MISSING else None
        object.__setattr__(mesh, f.name, value)
    for name, arr in (("vertices", vertices), ("faces", faces), ("normals", normals)):
        arr.setflags(write=False)
        object.__setattr__(mesh, name, arr)
    return mesh


def cancel_coincident_faces(faces: np.ndarray) -> np.ndarray:
    """Cancel triangles on the same three vertices as an oriented 2-chain.

    Faces with the same vertex set are counted with their orientation (+1 for
    an even rotation of the sorted triple, -1 for an odd one); each group
    keeps ``|net|`` copies in the direction of its net count, at the
    position of its first face. Opposite pairs (a zero-thickness sheet after
    merging vertices on at-level nodes) vanish; the boundary of the chain,
    and so closedness, is unchanged.

    Parameters
    ----------
    faces : ndarray, shape (F, 3), int64

    Returns
    -------
    ndarray, shape (F', 3), int64
    """
    srt = np.sort(faces, axis=1)
    rot = np.argmin(faces, axis=1)
    nxt = faces[np.arange(len(faces)), (rot + 1) % 3]
    sign = np.where(nxt == srt[:, 1], 1, -1)
    uniq, first, inverse = np.unique(srt, axis=0, return_index=True, return_inverse=True)
    inverse = inverse.reshape(-1)
    if len(uniq) == len(faces):
        return faces
    net = np.bincount(inverse, weights=sign, minlength=len(uniq)).astype(np.int64)
    keep = np.flatnonzero(net != 0)
    reps = np.abs(net[keep])
    order = np.argsort(first[keep], kind="stable")
    keep, reps = keep[order], reps[order]
    tri = uniq[keep].copy()
    neg = net[keep] < 0
    tri[neg] = tri[neg][:, [0, 2, 1]]
    return np.ascontiguousarray(np.repeat(tri, reps, axis=0))
