"""The triangle ``Mesh``: a frozen bundle of validated, read-only arrays.

Conventions: vertices (N, 3) float64, faces (F, 3) int64, counter-clockwise
seen from outside (outward normals). Per-vertex attributes have N rows. For
meshes whose seams split attributes (as OBJ files do), ``uv_faces`` and
``normal_faces`` (F, 3) index into ``uv`` and ``normals`` corner by corner;
then ``uv``/``normals`` may have any number of rows.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .._validate import as_faces, as_points

__all__ = ["Mesh"]


def _readonly(a):
    if a is not None:
        a.setflags(write=False)
    return a


@dataclasses.dataclass(frozen=True, eq=False)
class Mesh:
    """A triangle mesh.

    Parameters
    ----------
    vertices : array_like, shape (N, 3)
        Vertex positions (float64).
    faces : array_like, shape (F, 3)
        Vertex indices per triangle (int64), counter-clockwise from outside.
    normals : array_like, shape (N, 3) or (K, 3), optional
        Per-vertex normals, or per-corner normals indexed by ``normal_faces``.
    uv : array_like, shape (N, 2) or (K, 2), optional
        Texture coordinates, per vertex or indexed by ``uv_faces``.
    colors : array_like, shape (N, 3) or (N, 4), optional
        Per-vertex linear colors in [0, 1].
    tangents : array_like, shape (N, 3) or (N, 4), optional
        Per-vertex tangents (a 4th component holds the bitangent sign).
    uv_faces, normal_faces : array_like, shape (F, 3), optional
        Per-corner indices into ``uv`` and ``normals``.

    Raises
    ------
    ValueError, TypeError
        On wrong shapes or dtypes, non-finite values or out-of-range indices,
        naming the field. Validation happens once, on construction; all
        arrays are then read-only.
    """

    vertices: np.ndarray
    faces: np.ndarray
    normals: np.ndarray | None = None
    uv: np.ndarray | None = None
    colors: np.ndarray | None = None
    tangents: np.ndarray | None = None
    uv_faces: np.ndarray | None = None
    normal_faces: np.ndarray | None = None

    def __post_init__(self):
        set_ = object.__setattr__
        v = np.array(as_points("vertices", np.reshape(self.vertices, (-1, 3)) if np.size(self.vertices) == 0
                               else self.vertices, 3), copy=True)
        n = v.shape[0]
        f = as_faces("faces", self.faces, n).copy()
        set_(self, "vertices", _readonly(v))
        set_(self, "faces", _readonly(f))

        def attr(name, value, dims, index_name):
            if value is None:
                return None
            a = np.array(as_points(name, value, dims), copy=True)
            idx = getattr(self, index_name) if index_name else None
            if idx is None and a.shape[0] != n:
                raise ValueError(f"`{name}` must have one row per vertex ({n}); got {a.shape[0]}")
            return _readonly(a)

        for idx_name, target in (("uv_faces", "uv"), ("normal_faces", "normals")):
            idx = getattr(self, idx_name)
            if idx is not None:
                if getattr(self, target) is None:
                    raise ValueError(f"`{idx_name}` is given but `{target}` is not")
                k = np.shape(getattr(self, target))[0]
                fi = as_faces(idx_name, idx, k).copy()
                if fi.shape[0] != f.shape[0]:
                    raise ValueError(f"`{idx_name}` must have one row per face ({f.shape[0]}); got {fi.shape[0]}")
                set_(self, idx_name, _readonly(fi))
        set_(self, "normals", attr("normals", self.normals, 3, "normal_faces"))
        set_(self, "uv", attr("uv", self.uv, 2, "uv_faces"))
        set_(self, "colors", attr("colors", self.colors, (3, 4), None))
        set_(self, "tangents", attr("tangents", self.tangents, (3, 4), None))

    @classmethod
    def empty(cls) -> "Mesh":
        """A mesh with no vertices and no faces."""
        return cls(np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int64))

    @property
    def n_vertices(self) -> int:
        return int(self.vertices.shape[0])

    @property
    def n_faces(self) -> int:
        return int(self.faces.shape[0])

    @property
    def is_empty(self) -> bool:
        """True if the mesh has no faces."""
        return self.n_faces == 0

    def replace(self, **changes) -> "Mesh":
        """A new, validated mesh with some fields replaced."""
        return dataclasses.replace(self, **changes)

    def __repr__(self) -> str:
        extras = [k for k in ("normals", "uv", "colors", "tangents") if getattr(self, k) is not None]
        return f"Mesh(n_vertices={self.n_vertices}, n_faces={self.n_faces}, attributes={extras})"
