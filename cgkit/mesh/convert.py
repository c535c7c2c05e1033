"""Conversions between cgkit's Mesh and trimesh, pyvista and libigl's (V, F).

Every attribute survives a round trip ``from_x(to_x(mesh))``:

- trimesh: normals as ``vertex_normals``, uv as ``TextureVisuals``, colors as
  8-bit ``ColorVisuals`` when there is no uv, and always (exactly, float64)
  in ``vertex_attributes['cgkit_colors']``; tangents in
  ``vertex_attributes['cgkit_tangents']``.
- pyvista: point data ``Normals`` (active normals), ``TCoords`` (active
  texture coordinates), ``colors`` and ``tangents``.
- libigl: ``(V, F)`` are plain contiguous float64 / int64 arrays.

Neither trimesh nor pyvista holds per-corner indices, so a mesh with
``uv_faces`` or ``normal_faces`` is first turned into per-vertex form by
:func:`split_corner_attributes` (vertices duplicated where the corners
differ): the round trip then gives the same per-corner values on a mesh with
split vertices.
"""

from __future__ import annotations

import numpy as np

from .._validate import as_faces, as_points
from .mesh import Mesh

__all__ = ["split_corner_attributes", "to_trimesh", "from_trimesh", "to_pyvista", "from_pyvista",
           "to_vf", "from_vf"]


def split_corner_attributes(mesh):
    """Turn per-corner uv/normal indices into per-vertex attributes.

    Parameters
    ----------
    mesh : Mesh

    Returns
    -------
    mesh : Mesh
        A mesh without ``uv_faces``/``normal_faces``: one vertex per distinct
        (position index, uv index, normal index) triple, in order of first
        use by the faces. Unchanged (the same object) if there were no
        per-corner indices.
    vertex_index : (K,) int64 ndarray
        The input vertex each output vertex copies.
    """
    _check_mesh(mesh)
    if mesh.uv_faces is None and mesh.normal_faces is None:
        return mesh, np.arange(mesh.n_vertices)
    F = mesh.faces
    keys = np.stack([F.ravel(),
                     (mesh.uv_faces if mesh.uv_faces is not None else F).ravel(),
                     (mesh.normal_faces if mesh.normal_faces is not None else F).ravel()], axis=1)
    _, first, inverse = np.unique(keys, axis=0, return_index=True, return_inverse=True)
    order = np.argsort(first, kind="stable")
    rank = np.empty_like(order)
    rank[order] = np.arange(order.size)
    k = keys[first[order]]
    vi = k[:, 0]
    kw = {"colors": None if mesh.colors is None else mesh.colors[vi],
          "tangents": None if mesh.tangents is None else mesh.tangents[vi]}
    if mesh.uv is not None:
        kw["uv"] = mesh.uv[k[:, 1]] if mesh.uv_faces is not None else mesh.uv[vi]
    if mesh.normals is not None:
        kw["normals"] = mesh.normals[k[:, 2]] if mesh.normal_faces is not None else mesh.normals[vi]
    return Mesh(mesh.vertices[vi], rank[inverse.reshape(-1)].reshape(F.shape), **kw), vi


def _check_mesh(mesh):
    if not isinstance(mesh, Mesh):
        raise TypeError(f"`mesh` must be a cgkit Mesh; got {type(mesh).__name__}")


def to_trimesh(mesh):
    """A ``trimesh.Trimesh`` (``process=False``, so nothing is merged or reordered).

    Parameters
    ----------
    mesh : Mesh

    Returns
    -------
    trimesh.Trimesh
        See the module docstring for where each attribute goes.
    """
    import trimesh

    m, _ = split_corner_attributes(mesh)
    visual = None
    if m.uv is not None:
        visual = trimesh.visual.TextureVisuals(uv=np.array(m.uv))
    elif m.colors is not None:
        c = np.clip(np.round(m.colors * 255.0), 0, 255).astype(np.uint8)
        visual = trimesh.visual.ColorVisuals(vertex_colors=c)
    tm = trimesh.Trimesh(np.array(m.vertices), np.array(m.faces),
                         vertex_normals=None if m.normals is None else np.array(m.normals),
                         visual=visual, process=False, validate=False)
    if m.colors is not None:
        tm.vertex_attributes["cgkit_colors"] = np.array(m.colors)
    if m.tangents is not None:
        tm.vertex_attributes["cgkit_tangents"] = np.array(m.tangents)
    return tm


def from_trimesh(tm):
    """A Mesh from a ``trimesh.Trimesh``.

    Parameters
    ----------
    tm : trimesh.Trimesh

    Returns
    -------
    Mesh
        Normals only if the Trimesh holds vertex normals (given, loaded, or
        already computed and cached by trimesh; a Trimesh whose normals were
        never asked for gives ``normals=None`` rather than triggering trimesh's
        own computation), uv from
        ``TextureVisuals``, colors from ``cgkit_colors`` or else 8-bit
        vertex colors / 255, tangents from ``cgkit_tangents``.
    """
    import trimesh

    if not isinstance(tm, trimesh.Trimesh):
        raise TypeError(f"`tm` must be a trimesh.Trimesh; got {type(tm).__name__}")
    V = np.asarray(tm.vertices, dtype=np.float64)
    kw = {}
    # trimesh keeps given/loaded normals in its cache and computes them otherwise.
    if "vertex_normals" in getattr(tm, "_cache", {}):
        kw["normals"] = np.asarray(tm.vertex_normals, dtype=np.float64)
    uv = getattr(tm.visual, "uv", None)
    if uv is not None and len(uv) == len(V):
        kw["uv"] = np.asarray(uv, dtype=np.float64)
    attrs = tm.vertex_attributes
    if "cgkit_colors" in attrs:
        kw["colors"] = np.asarray(attrs["cgkit_colors"], dtype=np.float64)
    elif getattr(tm.visual, "kind", None) == "vertex":
        kw["colors"] = np.asarray(tm.visual.vertex_colors, dtype=np.float64) / 255.0
    if "cgkit_tangents" in attrs:
        kw["tangents"] = np.asarray(attrs["cgkit_tangents"], dtype=np.float64)
    return Mesh(V, np.asarray(tm.faces, dtype=np.int64), **kw)


def to_pyvista(mesh):
    """A ``pyvista.PolyData`` of triangles with the attributes as point data.

    Parameters
    ----------
    mesh : Mesh

    Returns
    -------
    pyvista.PolyData
    """
    import pyvista as pv

    m, _ = split_corner_attributes(mesh)
    cells = np.hstack([np.full((m.n_faces, 1), 3, dtype=np.int64), m.faces]).ravel()
    poly = pv.PolyData(np.array(m.vertices), cells if m.n_faces else None)
    if m.normals is not None:
        poly.point_data["Normals"] = np.array(m.normals)
        poly.point_data.active_normals_name = "Normals"
    if m.uv is not None:
        poly.point_data["TCoords"] = np.array(m.uv)
        poly.point_data.active_texture_coordinates_name = "TCoords"
    if m.colors is not None:
        poly.point_data["colors"] = np.array(m.colors)
    if m.tangents is not None:
        poly.point_data["tangents"] = np.array(m.tangents)
    return poly


def from_pyvista(poly, *, triangulate=True):
    """A Mesh from a ``pyvista.PolyData``.

    Parameters
    ----------
    poly : pyvista.PolyData
        Surface; lines and vertex cells are ignored.
    triangulate : bool
        Triangulate polygons and strips (pyvista's ``triangulate``); when
        False, a polygon is an error.

    Returns
    -------
    Mesh
        Normals from the active normals (or ``Normals``), uv from the active
        texture coordinates, ``colors`` (8-bit arrays divided by 255) and
        ``tangents`` point data.
    """
    import pyvista as pv

    if not isinstance(poly, pv.PolyData):
        raise TypeError(f"`poly` must be a pyvista.PolyData (use extract_surface() first); "
                        f"got {type(poly).__name__}")
    if poly.n_cells and not poly.is_all_triangles and np.asarray(poly.faces).size:
        if not triangulate:
            raise ValueError("`poly` has polygons or strips that are not triangles "
                             "(pass triangulate=True)")
        poly = poly.triangulate()
    V = np.asarray(poly.points, dtype=np.float64).reshape(-1, 3)
    faces = np.asarray(poly.faces, dtype=np.int64)
    if faces.size and (faces.size % 4 or np.any(faces.reshape(-1, 4)[:, 0] != 3)):
        raise ValueError("`poly` still has non-triangle polygons after triangulation")
    F = faces.reshape(-1, 4)[:, 1:] if faces.size else np.zeros((0, 3), np.int64)
    pd = poly.point_data
    kw = {}
    normals = pd.active_normals if pd.active_normals is not None else pd.get("Normals")
    if normals is not None:
        kw["normals"] = np.asarray(normals, dtype=np.float64)
    tc = pd.active_texture_coordinates
    if tc is not None:
        kw["uv"] = np.asarray(tc, dtype=np.float64)
    if "colors" in pd:
        c = np.asarray(pd["colors"])
        kw["colors"] = c / 255.0 if c.dtype.kind in "iu" else c.astype(np.float64)
    if "tangents" in pd:
        kw["tangents"] = np.asarray(pd["tangents"], dtype=np.float64)
    return Mesh(V, F, **kw)


def to_vf(mesh):
    """The (V, F) pair libigl functions take.

    Returns
    -------
    V : (N, 3) float64 ndarray, C-contiguous copy
    F : (F, 3) int64 ndarray, C-contiguous copy

    Examples
    --------
    >>> from cgkit.mesh.primitives import cube
    >>> V, F = to_vf(cube())
    >>> V.shape, F.shape
    ((24, 3), (12, 3))
    """
    _check_mesh(mesh)
    return np.array(mesh.vertices, order="C"), np.array(mesh.faces, order="C")


def from_vf(V, F, **attributes):
    """A Mesh from libigl-style arrays.

    Parameters
    ----------
    V : (N, 3) float array_like
    F : (F, 3) int array_like
    **attributes
        Any other Mesh field (``normals``, ``uv``, ``colors``, ...).
    """
    Va = as_points("V", V, 3)
    return Mesh(Va, as_faces("F", F, Va.shape[0]), **attributes)
