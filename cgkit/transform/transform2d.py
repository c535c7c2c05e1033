"""2D homogeneous transforms (3x3 matrices acting on column vectors ``(x, y, 1)``)."""

from __future__ import annotations

import numpy as np

from .._validate import as_matrix, as_points, as_scalar

__all__ = [
    "scale_2d", "reflect_x_2d", "reflect_y_2d", "shear_x_2d", "shear_y_2d", "rotate_2d",
    "translate_2d", "rotate_about_2d", "compose", "inverse",
]


def scale_2d(sx, sy=None):
    """Scale ``S(sx, sy)``; ``sy`` defaults to ``sx`` (uniform).

    Examples
    --------
    >>> scale_2d(2.0, 3.0) @ [1.0, 1.0, 1.0]
    array([2., 3., 1.])
    """
    sx = as_scalar("sx", sx)
    sy = sx if sy is None else as_scalar("sy", sy)
    return np.diag([sx, sy, 1.0])


def reflect_x_2d():
    """Reflection ``x -> -x`` (the course's ``R_x``: mirror about the y axis)."""
    return np.diag([-1.0, 1.0, 1.0])


def reflect_y_2d():
    """Reflection ``y -> -y`` (the course's ``R_y``: mirror about the x axis)."""
    return np.diag([1.0, -1.0, 1.0])


def shear_x_2d(a):
    """Horizontal shear ``x' = x + a y`` (the course's ``Sh(a)``)."""
    m = np.eye(3)
    m[0, 1] = as_scalar("a", a)
    return m


def shear_y_2d(a):
    """Vertical shear ``y' = y + a x``."""
    m = np.eye(3)
    m[1, 0] = as_scalar("a", a)
    return m


def rotate_2d(theta):
    """Counter-clockwise rotation by ``theta`` radians about the origin."""
    t = as_scalar("theta", theta)
    c, s = np.cos(t), np.sin(t)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def translate_2d(tx, ty):
    """Translation ``T(tx, ty)``."""
    m = np.eye(3)
    m[0, 2], m[1, 2] = as_scalar("tx", tx), as_scalar("ty", ty)
    return m


def rotate_about_2d(theta, center):
    """Rotation by ``theta`` about ``center``: ``T(c) R(theta) T(-c)``.

    The course's decomposition: translate the center to the origin, rotate,
    translate back.
    """
    cx, cy = as_points("center", center, 2, allow_single=True).reshape(2)
    return translate_2d(cx, cy) @ rotate_2d(theta) @ translate_2d(-cx, -cy)


def compose(*matrices):
    """Compose transforms right to left: ``compose(A3, A2, A1) = A3 @ A2 @ A1``.

    ``A1`` is applied first, as in the course's ``A_n(...A_2(A_1(x)))``.
    All matrices must be square and of one size.
    """
    if not matrices:
        raise ValueError("`matrices` must hold at least one matrix")
    n = np.asarray(matrices[0]).shape[0]
    out = np.eye(n)
    for i, m in enumerate(matrices):
        out = out @ as_matrix(f"matrices[{i}]", m, (n, n))
    return out


def inverse(m):
    """Inverse of a square homogeneous transform.

    Raises
    ------
    ValueError
        If ``m`` is singular (its condition number exceeds ``1 / eps``).
    """
    a = np.asarray(m, dtype=np.float64)
    if a.ndim != 2 or a.shape[0] != a.shape[1]:
        raise ValueError(f"`m` must be a square matrix; got shape {a.shape}")
    a = as_matrix("m", a, a.shape)
    if np.linalg.cond(a) > 1.0 / np.finfo(float).eps:
        raise ValueError("`m` is singular and has no inverse")
    return np.linalg.inv(a)
