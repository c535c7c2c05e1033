"""The Utah teapot, tessellated from Martin Newell's 32 bicubic Bezier patches."""

from __future__ import annotations

import numpy as np

from .._validate import as_positive_int
from ._teapot_data import PATCHES_ONE_BASED, POINTS
from .bezier_patch import tessellate_bezier_patch
from .mesh import Mesh

__all__ = ["teapot_control_nets", "teapot"]


def teapot_control_nets(*, y_up=True):
    """The 32 control nets of the Utah teapot.

    Parameters
    ----------
    y_up : bool
        True: rotate the data's z-up frame to cgkit's y-up world,
        ``(x, y, z) -> (x, z, -y)`` (a rotation, so orientation is kept).

    Returns
    -------
    (32, 4, 4, 3) float64 ndarray
        ``nets[k, i, j]``; the data's own (u, v) order, in which
        ``S_u x S_v`` points *into* the teapot (see :func:`teapot`).
    """
    idx = np.array(PATCHES_ONE_BASED.split(), dtype=np.int64).reshape(32, 4, 4) - 1
    pts = np.array(POINTS.split(), dtype=np.float64).reshape(306, 3)
    if y_up:
        pts = np.stack([pts[:, 0], pts[:, 2], -pts[:, 1]], axis=1)
    return pts[idx]


def teapot(resolution=8, *, y_up=True):
    """The Utah teapot as a triangle mesh with uv and analytic normals.

    Parameters
    ----------
    resolution : int
        Quads per patch side (each of the 32 patches gives a
        ``resolution x resolution`` grid).
    y_up : bool
        Rotate to y-up (the default, cgkit's world) or keep the data's z-up.

    Returns
    -------
    Mesh
        ``32 (resolution + 1)^2`` vertices: each patch has its own grid, so
        vertices are split along patch borders (positions there agree to
        rounding, ~1e-15), and ``uv`` is each patch's own (u, v) in [0, 1]^2.
        Normals are the patches' analytic unit normals. Faces are
        counter-clockwise seen from outside; triangles collapsed at the lid
        knob and bottom centre are dropped. The base teapot of 3.15 units
        height sits on the plane y = 0 (z = 0 when ``y_up`` is False).

    Notes
    -----
    In Newell's data ``S_u x S_v`` points inward on every patch, so each net
    is transposed (u and v swapped) before tessellation to make the faces
    outward. The teapot is not watertight: the lid rests in the rim with a
    gap, and the spout and handle pierce the body without being trimmed.

    Examples
    --------
    >>> m = teapot(4)
    >>> m.n_vertices, m.n_faces
    (800, 992)
    """
    r = as_positive_int("resolution", resolution)
    parts = [tessellate_bezier_patch(net.swapaxes(0, 1), resolution=r)
             for net in teapot_control_nets(y_up=y_up)]
    off = np.cumsum([0] + [m.n_vertices for m in parts[:-1]])
    return Mesh(np.concatenate([m.vertices for m in parts]),
                np.concatenate([m.faces + o for m, o in zip(parts, off)]),
                normals=np.concatenate([m.normals for m in parts]),
                uv=np.concatenate([m.uv for m in parts]))
