"""Viewing: the view (camera) transform, projections and the viewport.

Conventions (see CONVENTIONS.md): right-handed, the camera looks down -z with
+y up; ``orthographic`` and ``persp_to_ortho`` take ``n`` and ``f`` as z
coordinates (``n > f``, both negative for perspective); the canonical view
volume is ``[-1, 1]^3`` with the near plane at ``z_ndc = +1``; ``perspective``
is scaled by -1 so that clip-space ``w = -z_camera > 0`` in front of the camera.
The OpenGL matrix is ``diag(1, 1, -1, 1) @ perspective(...)`` and the depth
buffer stores ``(1 - z_ndc) / 2``, which is OpenGL's window depth.
"""

from __future__ import annotations

import numpy as np

from .._validate import as_matrix, as_points, as_positive_int, as_scalar

__all__ = [
    "look_at", "orthographic", "persp_to_ortho", "perspective", "viewport",
    "model_view_projection", "depth_from_ndc", "ndc_from_depth", "OPENGL_FROM_CGKIT",
]

#: ``diag(1, 1, -1, 1)``: multiplies a cgkit projection into the OpenGL one.
OPENGL_FROM_CGKIT = np.diag([1.0, 1.0, -1.0, 1.0])
OPENGL_FROM_CGKIT.setflags(write=False)


def look_at(eye, target, up):
    """The view transform ``M_view = R_view T_view``.

    Parameters
    ----------
    eye : array_like, shape (3,)
        Camera position ``e``.
    target : array_like, shape (3,)
        A point the camera looks at; the gaze is ``g = normalize(target - eye)``.
    up : array_like, shape (3,)
        Up direction ``t``; only its component orthogonal to ``g`` is used.

    Returns
    -------
    ndarray, shape (4, 4)
        Maps ``eye`` to the origin, ``g`` to -z, the up direction to +y and
        ``g x t`` to +x.

    Raises
    ------
    ValueError
        If ``target == eye`` or ``up`` is parallel to the gaze (or zero).

    Notes
    -----
    ``T_view`` translates ``-e``; ``R_view`` has rows ``g x t``, ``t``,
    ``-g`` (the inverse of the rotation whose columns are those vectors).
    """
    e = as_points("eye", eye, 3, allow_single=True).reshape(3)
    tg = as_points("target", target, 3, allow_single=True).reshape(3)
    u = as_points("up", up, 3, allow_single=True).reshape(3)
    g = tg - e
    gn = np.linalg.norm(g)
    if gn == 0.0:
        raise ValueError("`target` equals `eye`: the gaze direction is undefined")
    g = g / gn
    un = np.linalg.norm(u)
    if un == 0.0:
        raise ValueError("`up` has zero length")
    t = u / un - np.dot(u / un, g) * g
    tn = np.linalg.norm(t)
    if tn < 1e-9:
        raise ValueError("`up` is parallel to the view direction (target - eye)")
    t = t / tn
    x = np.cross(g, t)
    r = np.eye(4)
    r[0, :3], r[1, :3], r[2, :3] = x, t, -g
    tr = np.eye(4)
    tr[:3, 3] = -e
    return r @ tr


def orthographic(l, r, b, t, n, f):
    """Orthographic projection of the box ``[l, r] x [b, t] x [f, n]`` to ``[-1, 1]^3``.

    Parameters
    ----------
    l, r, b, t : float
        Left, right, bottom, top; ``r > l``, ``t > b``.
    n, f : float
        z of the near and far planes; ``n > f`` (the camera looks down -z).

    Returns
    -------
    ndarray, shape (4, 4)
        ``M_ortho = S T``: translate the box center to the origin, then scale
        by ``(2/(r-l), 2/(t-b), 2/(n-f))``. ``z = n`` maps to +1, ``z = f`` to -1.
    """
    l, r = as_scalar("l", l), as_scalar("r", r)
    b, t = as_scalar("b", b), as_scalar("t", t)
    n, f = as_scalar("n", n), as_scalar("f", f)
    if not r > l:
        raise ValueError(f"`r` must be greater than `l`; got l={l}, r={r}")
    if not t > b:
        raise ValueError(f"`t` must be greater than `b`; got b={b}, t={t}")
    if not n > f:
        raise ValueError(f"`n` must be greater than `f` (z of near and far planes, looking down -z); got n={n}, f={f}")
    s = np.diag([2.0 / (r - l), 2.0 / (t - b), 2.0 / (n - f), 1.0])
    tr = np.eye(4)
    tr[:3, 3] = [-(r + l) / 2.0, -(t + b) / 2.0, -(n + f) / 2.0]
    return s @ tr


def persp_to_ortho(n, f):
    """The course's ``M_persp->ortho``: squish the frustum into a box.

    Parameters
    ----------
    n, f : float
        z of the near and far planes, ``0 > n > f``.

    Returns
    -------
    ndarray, shape (4, 4)
        ``[[n, 0, 0, 0], [0, n, 0, 0], [0, 0, n + f, -n f], [0, 0, 1, 0]]``.
        Points on the near plane are unchanged; on the far plane z stays f.
    """
    n, f = as_scalar("n", n), as_scalar("f", f)
    if not n < 0:
        raise ValueError(f"`n` must be negative (the near plane lies at z = n < 0); got {n}")
    if not f < n:
        raise ValueError(f"`f` must be less than `n` (farther down -z); got n={n}, f={f}")
    return np.array([[n, 0, 0, 0], [0, n, 0, 0], [0, 0, n + f, -n * f], [0, 0, 1, 0]], dtype=np.float64)


def perspective(fov_y, aspect, near, far):
    """Perspective projection ``-(M_ortho M_persp->ortho)``.

    Parameters
    ----------
    fov_y : float
        Vertical field of view in radians, in ``(0, pi)``.
    aspect : float
        Width over height, > 0.
    near, far : float
        Positive distances to the near and far planes, ``0 < near < far``.

    Returns
    -------
    ndarray, shape (4, 4)
        Clip-space ``w = -z_camera``; after the divide the near plane is at
        ``z_ndc = +1`` and the far plane at -1.

    Notes
    -----
    With ``n = -near`` and ``f = -far``, ``t = tan(fov_y / 2) |n|`` and
    ``r = aspect t``; the frustum is squished to the box ``[-r, r] x [-t, t] x
    [f, n]`` and that box is mapped to the canonical cube. The overall sign
    (-1) does not change the projective map but makes ``w`` positive in front
    of the camera, so clipping can test ``w > 0``. The OpenGL matrix
    ``gluPerspective`` equals ``diag(1, 1, -1, 1) @ perspective(...)``.
    """
    fov_y = as_scalar("fov_y", fov_y, lo=0.0, hi=np.pi, lo_open=True, hi_open=True)
    aspect = as_scalar("aspect", aspect, lo=0.0, lo_open=True)
    near = as_scalar("near", near, lo=0.0, lo_open=True)
    far = as_scalar("far", far)
    if not far > near:
        raise ValueError(f"`far` must be greater than `near`; got near={near}, far={far}")
    n, f = -near, -far
    t = np.tan(fov_y / 2.0) * abs(n)
    r = aspect * t
    return -(orthographic(-r, r, -t, t, n, f) @ persp_to_ortho(n, f))


def viewport(width, height):
    """The viewport transform: ``[-1, 1]^2`` to ``[0, width] x [0, height]``.

    Origin at the bottom-left, y up; z passes through unchanged. Pixel
    ``(x, y)`` covers ``[x, x+1] x [y, y+1]`` with its center at ``(x + 0.5, y + 0.5)``.

    Returns
    -------
    ndarray, shape (4, 4)
        ``[[w/2, 0, 0, w/2], [0, h/2, 0, h/2], [0, 0, 1, 0], [0, 0, 0, 1]]``.
    """
    w = as_positive_int("width", width)
    h = as_positive_int("height", height)
    return np.array([[w / 2, 0, 0, w / 2], [0, h / 2, 0, h / 2], [0, 0, 1, 0], [0, 0, 0, 1]], dtype=np.float64)


def model_view_projection(model, view, projection):
    """``M_mvp = projection @ view @ model`` (model applied first)."""
    return as_matrix("projection", projection) @ as_matrix("view", view) @ as_matrix("model", model)


def depth_from_ndc(z_ndc):
    """Depth-buffer value ``(1 - z_ndc) / 2``: 0 at the near plane, 1 at the far plane."""
    return (1.0 - np.asarray(z_ndc, dtype=np.float64)) * 0.5


def ndc_from_depth(depth):
    """Inverse of :func:`depth_from_ndc`: ``z_ndc = 1 - 2 depth``."""
    return 1.0 - 2.0 * np.asarray(depth, dtype=np.float64)
