"""Reading and writing mesh files: OBJ, PLY, OFF and STL, always as a cgkit Mesh.

What each format stores (attributes a format cannot hold are dropped and
reported by :func:`write_mesh`'s return value):

======  ==========================================================  =========
format  stored                                                      precision
======  ==========================================================  =========
OBJ     positions, uv, normals, per-corner uv/normal indices,       exact
        vertex colors (``v x y z r g b`` extension)
PLY     positions, normals, uv, colors, tangents (per vertex;       exact
        per-corner attributes are written by splitting vertices)    (double)
OFF     positions, colors (COFF)                                    exact
STL     positions of the triangles (no sharing, no attributes)      float32
======  ==========================================================  =========

OBJ, PLY and OFF are read and written by cgkit itself: trimesh merges OBJ
corners (losing per-corner indices), stores PLY as float32 and drops custom
PLY properties, and rounds OFF to 10 digits. STL goes through trimesh; STL
stores float32 triangles, so reading merges bit-identical corners back into
shared vertices, and a round trip is exact for float32-representable
coordinates.

Saving is atomic: the file is written to a temporary file in the same
directory and renamed over the target, so a failed save leaves nothing
behind (and an existing file untouched).
"""

from __future__ import annotations

import io as _io
import os
import tempfile

import numpy as np

from ._io_obj import format_obj, parse_obj
from ._io_off import format_off, parse_off
from ._io_ply import format_ply, parse_ply
from .convert import split_corner_attributes
from .mesh import Mesh

__all__ = ["read_mesh", "write_mesh", "FORMATS"]

FORMATS = ("obj", "ply", "off", "stl")

_STORED = {
    "obj": ("normals", "uv", "colors", "uv_faces", "normal_faces"),
    "ply": ("normals", "uv", "colors", "tangents", "uv_faces", "normal_faces"),
    "off": ("colors",),
    "stl": (),
}


def _format(path, file_format, argname):
    if file_format is None:
        ext = os.path.splitext(os.fspath(path))[1].lower().lstrip(".")
        if ext not in FORMATS:
            raise ValueError(f"`{argname}` {os.fspath(path)!r} has an unknown extension {ext!r}; "
                             f"expected one of {', '.join(FORMATS)} (or pass file_format=)")
        return ext
    if not isinstance(file_format, str) or file_format.lower() not in FORMATS:
        raise ValueError(f"`file_format` must be one of {', '.join(map(repr, FORMATS))}; got {file_format!r}")
    return file_format.lower()


def _parse_stl(data, name):
    import trimesh

    # trimesh reads truncated STL files without complaint; check the size first.
    is_ascii = data[:5].lower() == b"solid" and b"facet" in data[:1000]
    if is_ascii:
        if b"endsolid" not in data[-1000:]:
            raise ValueError(f"{name}: ASCII STL is truncated (no 'endsolid')")
    else:
        if len(data) < 84:
            raise ValueError(f"{name}: binary STL is truncated (shorter than its 84-byte header)")
        count = int(np.frombuffer(data, "<u4", 1, 80)[0])
        if len(data) < 84 + 50 * count:
            raise ValueError(f"{name}: binary STL is truncated ({count} triangles need "
                             f"{84 + 50 * count} bytes; the file has {len(data)})")
    try:
        tm = trimesh.load(_io.BytesIO(data), file_type="stl", process=False, force="mesh")
    except Exception as exc:  # trimesh raises assorted types for bad files; re-raise with the name
        raise ValueError(f"{name}: cannot read STL ({type(exc).__name__}: {exc})") from None
    corners = np.asarray(tm.vertices, dtype=np.float64)
    faces = np.asarray(tm.faces, dtype=np.int64)
    if not np.isfinite(corners).all():
        raise ValueError(f"{name}: non-finite value in the vertices")
    if corners.size == 0:
        return Mesh.empty()
    # Re-share bit-identical corners, numbered in order of first use.
    _, first, inverse = np.unique(corners, axis=0, return_index=True, return_inverse=True)
    order = np.argsort(first, kind="stable")
    rank = np.empty_like(order)
    rank[order] = np.arange(order.size)
    return Mesh(corners[first[order]], rank[inverse.reshape(-1)][faces])


def _format_stl(mesh):
    import trimesh

    tm = trimesh.Trimesh(mesh.vertices, mesh.faces, process=False)
    return tm.export(file_type="stl")


def read_mesh(path, *, file_format=None, triangulate=False):
    """Read a triangle mesh from an OBJ, PLY, OFF or STL file.

    Parameters
    ----------
    path : str or os.PathLike
        File to read; the format comes from the extension unless
        ``file_format`` is given.
    file_format : {'obj', 'ply', 'off', 'stl'}, optional
        Override the extension.
    triangulate : bool
        Fan-triangulate polygons (faces with more than 3 corners). Without
        it a polygon is an error. Fans are correct for convex polygons.

    Returns
    -------
    Mesh
        OBJ files keep per-corner uv/normal indices (``uv_faces``,
        ``normal_faces``) unless they simply repeat the position indices, in
        which case the attributes are per vertex.

    Raises
    ------
    FileNotFoundError
        If ``path`` does not exist (naming it).
    ValueError
        For a malformed, truncated or non-finite file, or polygons without
        ``triangulate``; the message names the file (and the line for OBJ).
    """
    fmt = _format(path, file_format, "path")
    name = os.fspath(path)
    if not os.path.exists(name):
        raise FileNotFoundError(f"`path` {name!r} does not exist")
    if os.path.isdir(name):
        raise IsADirectoryError(f"`path` {name!r} is a directory")
    with open(name, "rb") as fh:
        data = fh.read()
    try:
        if fmt == "obj":
            return parse_obj(data.decode("utf-8", "replace"), name, triangulate=triangulate)
        if fmt == "off":
            return parse_off(data.decode("utf-8", "replace"), name, triangulate=triangulate)
        if fmt == "ply":
            return parse_ply(data, name, triangulate=triangulate)
        return _parse_stl(data, name)
    except (ValueError, TypeError) as exc:
        if name in str(exc):
            raise
        # Errors from the Mesh's own validation: add the file name.
        raise type(exc)(f"{name}: {exc}") from exc


def write_mesh(path, mesh, *, file_format=None):
    """Write a Mesh to an OBJ, PLY, OFF or STL file, atomically.

    Parameters
    ----------
    path : str or os.PathLike
        Target file; its directory must exist. The format comes from the
        extension unless ``file_format`` is given.
    mesh : Mesh
        The mesh to write.
    file_format : {'obj', 'ply', 'off', 'stl'}, optional
        Override the extension.

    Returns
    -------
    tuple of str
        Names of the mesh's attributes the format could not store (see the
        module docstring's table); empty when everything was written.

    Raises
    ------
    TypeError
        If ``mesh`` is not a Mesh.
    FileNotFoundError
        If the target directory does not exist.

    Notes
    -----
    The data are written to a temporary file beside the target and renamed
    over it (``os.replace``); on any error the temporary file is removed and
    the target is left as it was.

    Examples
    --------
    >>> import os, tempfile
    >>> from cgkit.mesh.primitives import cube
    >>> path = os.path.join(tempfile.mkdtemp(), "cube.obj")
    >>> write_mesh(path, cube().replace(tangents=[[1.0, 0, 0]] * 24))
    ('tangents',)
    >>> read_mesh(path).n_faces
    12
    """
    if not isinstance(mesh, Mesh):
        raise TypeError(f"`mesh` must be a cgkit Mesh; got {type(mesh).__name__}")
    fmt = _format(path, file_format, "path")
    name = os.fspath(path)
    folder = os.path.dirname(os.path.abspath(name))
    if not os.path.isdir(folder):
        raise FileNotFoundError(f"`path` {name!r}: directory {folder!r} does not exist")
    present = [k for k in ("normals", "uv", "colors", "tangents", "uv_faces", "normal_faces")
               if getattr(mesh, k) is not None]
    dropped = tuple(k for k in present if k not in _STORED[fmt])
    if fmt == "obj":
        payload = format_obj(mesh).encode("utf-8")
    elif fmt == "ply":
        payload = format_ply(split_corner_attributes(mesh)[0])
    elif fmt == "off":
        payload = format_off(mesh).encode("utf-8")
    else:
        payload = _format_stl(mesh)
    fd, tmp = tempfile.mkstemp(prefix=".cgkit-", suffix=".tmp", dir=folder)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(payload)
        os.chmod(tmp, 0o644)  # mkstemp creates 0600; give the file ordinary permissions
        os.replace(tmp, name)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise
    return dropped
