"""A validation report for raw (vertices, faces) arrays or a ``Mesh``: what is wrong, never silently fixed.

The report lists problems by index so the caller can decide; the repair
functions of :mod:`cgkit.mesh.repair` fix them explicitly.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .._validate import as_faces, as_points, as_scalar
from .boundary import boundary_loops
from .manifold import inconsistent_edges, non_manifold_edges, non_manifold_vertices
from .normals import face_areas, face_normals

__all__ = ["ValidationReport", "validate", "duplicate_faces"]


def _empty(shape=(0,)):
    return np.zeros(shape, np.int64)


@dataclasses.dataclass(frozen=True, eq=False)
class ValidationReport:
    """Problems found in a triangle mesh, by index.

    Attributes
    ----------
    n_vertices, n_faces : int
        Sizes of the checked arrays.
    faces_out_of_range : ndarray, shape (K,), int64
        Faces with an index outside ``[0, n_vertices)``.
    nonfinite_vertices : ndarray, shape (K,), int64
        Vertices with a NaN or infinite coordinate.
    degenerate_faces : ndarray, shape (K,), int64
        Faces without a normal (zero area to rounding, repeated indices; see
        :mod:`cgkit.mesh.normals`) or with area ``<= area_tolerance``, among
        faces in range on finite vertices.
    duplicate_faces : ndarray, shape (K,), int64
        Faces over the same three vertices as an earlier face (in any order or
        winding); the first occurrence is not listed.
    unreferenced_vertices : ndarray, shape (K,), int64
        Vertices no face uses.
    non_manifold_edges : ndarray, shape (K, 2), int64
        Edges shared by more than two faces.
    non_manifold_vertices : ndarray, shape (K,), int64
        Vertices whose faces do not form a single fan.
    inconsistent_edges : ndarray, shape (K, 2), int64
        Manifold edges whose two faces wind the same way.
    boundary_loops : list of ndarray
        Ordered boundary vertex loops (not an error: open meshes are valid).

    The topological checks run on the faces that are in range.
    """

    n_vertices: int
    n_faces: int
    faces_out_of_range: np.ndarray
    nonfinite_vertices: np.ndarray
    degenerate_faces: np.ndarray
    duplicate_faces: np.ndarray
    unreferenced_vertices: np.ndarray
    non_manifold_edges: np.ndarray
    non_manifold_vertices: np.ndarray
    inconsistent_edges: np.ndarray
    boundary_loops: list

    _PROBLEMS = ("faces_out_of_range", "nonfinite_vertices", "degenerate_faces", "duplicate_faces",
                 "unreferenced_vertices", "non_manifold_edges", "non_manifold_vertices",
                 "inconsistent_edges")

    @property
    def is_valid(self) -> bool:
        """True when a ``Mesh`` can hold these arrays (indices in range, finite vertices)."""
        return self.faces_out_of_range.size == 0 and self.nonfinite_vertices.size == 0

    @property
    def is_clean(self) -> bool:
        """True when no problem at all is listed (boundaries are allowed)."""
        return all(len(getattr(self, name)) == 0 for name in self._PROBLEMS)

    @property
    def is_manifold(self) -> bool:
        """True when every edge and vertex is manifold."""
        return len(self.non_manifold_edges) == 0 and len(self.non_manifold_vertices) == 0

    @property
    def is_watertight(self) -> bool:
        """True for a closed edge-manifold surface: no boundary, no non-manifold edge."""
        return self.n_faces > 0 and not self.boundary_loops and len(self.non_manifold_edges) == 0

    def problems(self) -> dict:
        """Counts of each listed problem that occurs, ``{name: count}``."""
        counts = {name: len(getattr(self, name)) for name in self._PROBLEMS}
        return {k: v for k, v in counts.items() if v}

    def __str__(self) -> str:
        found = self.problems()
        head = f"ValidationReport({self.n_vertices} vertices, {self.n_faces} faces, " \
               f"{len(self.boundary_loops)} boundary loop(s))"
        if not found:
            return head + ": clean"
        return head + ": " + ", ".join(f"{v} {k.replace('_', ' ')}" for k, v in found.items())


def duplicate_faces(faces):
    """Faces over the same vertex triple as an earlier face, in any order.

    Parameters
    ----------
    faces : array_like, shape (F, 3)
        Vertex indices per triangle.

    Returns
    -------
    ndarray, shape (K,), int64
        Ids of the later copies, sorted; the first occurrence is kept out.

    Examples
    --------
    >>> duplicate_faces([[0, 1, 2], [2, 1, 0], [1, 2, 0], [0, 1, 3]]).tolist()
    [1, 2]
    """
    f = as_faces("faces", faces)
    if f.shape[0] == 0:
        return _empty()
    _, first, inv = np.unique(np.sort(f, axis=1), axis=0, return_index=True, return_inverse=True)
    inv = inv.ravel()
    return np.flatnonzero(first[inv] != np.arange(f.shape[0])).astype(np.int64)


def validate(vertices, faces, *, area_tolerance: float = 0.0) -> ValidationReport:
    """Check raw mesh arrays and report every problem found.

    Parameters
    ----------
    vertices : array_like, shape (N, 3)
        Vertex positions; may hold NaN or infinity (reported).
    faces : array_like, shape (F, 3)
        Integer vertex indices; may be out of range (reported).
    area_tolerance : float
        Faces with area at or below this are degenerate too (default 0: only
        faces without a normal).

    Returns
    -------
    ValidationReport

    Raises
    ------
    ValueError, TypeError
        Only when the arrays do not have the shapes (N, 3) and (F, 3) or are
        not numeric; content problems go into the report.

    Examples
    --------
    >>> r = validate([[0, 0, 0], [1, 0, 0], [0, 1, 0], [5, 5, 5]], [[0, 1, 2], [0, 1, 7]])
    >>> r.faces_out_of_range.tolist(), r.unreferenced_vertices.tolist(), r.is_valid
    ([1], [3], False)
    """
    v = as_points("vertices", np.reshape(vertices, (-1, 3)) if np.size(vertices) == 0 else vertices,
                  3, finite=False)
    f = _faces_any_range(faces)
    tol = as_scalar("area_tolerance", area_tolerance, lo=0.0)
    n = v.shape[0]
    out_of_range = np.flatnonzero(((f < 0) | (f >= n)).any(axis=1)).astype(np.int64)
    ok = np.ones(f.shape[0], dtype=bool)
    ok[out_of_range] = False
    fin = f[ok]
    finite_v = np.isfinite(v).all(axis=1)
    nonfinite = np.flatnonzero(~finite_v).astype(np.int64)

    # Degenerate faces, on in-range faces whose vertices are finite.
    on_finite = finite_v[fin].all(axis=1)
    ids = np.flatnonzero(ok)[on_finite]
    g = fin[on_finite]
    if g.shape[0]:
        used = np.unique(g)
        remap = np.zeros(n, np.int64)
        remap[used] = np.arange(used.size)
        sub_v, sub_f = v[used], remap[g]
        _, face_ok = face_normals(sub_v, sub_f)
        degenerate = ids[~face_ok | (face_areas(sub_v, sub_f) <= tol)]
    else:
        degenerate = _empty()

    referenced = np.zeros(n, dtype=bool)
    referenced[fin.ravel()] = True
    dup = np.flatnonzero(ok)[duplicate_faces(fin)] if fin.shape[0] else _empty()
    return ValidationReport(
        n_vertices=n,
        n_faces=int(f.shape[0]),
        faces_out_of_range=out_of_range,
        nonfinite_vertices=nonfinite,
        degenerate_faces=np.asarray(degenerate, np.int64),
        duplicate_faces=np.asarray(dup, np.int64),
        unreferenced_vertices=np.flatnonzero(~referenced).astype(np.int64),
        non_manifold_edges=non_manifold_edges(fin),
        non_manifold_vertices=non_manifold_vertices(fin),
        inconsistent_edges=inconsistent_edges(fin),
        boundary_loops=boundary_loops(fin),
    )


def _faces_any_range(faces):
    """(F, 3) int64 faces, negative indices allowed (they are reported, not raised)."""
    a = np.asarray(faces)
    if a.size and a.dtype.kind in "iuf" and np.isfinite(a).all() and a.min() < 0:
        shifted = as_faces("faces", a - a.min())
        return shifted + a.min()
    return as_faces("faces", a)
