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
