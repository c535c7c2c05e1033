"""Rotations: axis-angle (Rodrigues), quaternions, Euler angles, re-orthonormalization.

Constructors return 4x4 homogeneous matrices (the course's form); extractors
accept 3x3 or 4x4 matrices and read the upper-left 3x3 block.

Quaternions are ``(w, x, y, z)``, scalar first, unit length, ``w >= 0`` when
returned. (scipy's ``Rotation.as_quat`` is scalar last, ``(x, y, z, w)``.)
"""

from __future__ import annotations

import numpy as np

from .._validate import as_points, as_scalar, check_finite
from .vectors import dual_matrix

__all__ = [
    "axis_angle_to_matrix", "matrix_to_axis_angle", "quaternion_to_matrix",
    "matrix_to_quaternion", "matrix_to_euler_xyz", "orthonormalize", "is_rotation",
]


def _rotation_block(name, m, tol=1e-6):
    a = np.asarray(m, dtype=np.float64)
    if a.shape not in ((3, 3), (4, 4)):
        raise ValueError(f"`{name}` must have shape (3, 3) or (4, 4); got {a.shape}")
    check_finite(name, a)
    r = a[:3, :3]
    if not is_rotation(r, tol=tol):
        raise ValueError(f"`{name}` is not a rotation (orthonormal with determinant +1) to within {tol}")
    return r


def is_rotation(m, *, tol: float = 1e-9) -> bool:
    """True if the upper-left 3x3 block of ``m`` is orthonormal with det +1, to ``tol``."""
    r = np.asarray(m, dtype=np.float64)[:3, :3]
    if r.shape != (3, 3) or not np.isfinite(r).all():
        return False
    return bool(np.abs(r.T @ r - np.eye(3)).max() <= tol and abs(np.linalg.det(r) - 1.0) <= tol)


def axis_angle_to_matrix(axis, angle):
    """Rotation by ``angle`` about ``axis`` (Rodrigues' formula).

    Parameters
    ----------
    axis : array_like, shape (3,)
        Rotation axis; normalized here.
    angle : float
        Radians, counter-clockwise looking down the axis towards the origin.

    Returns
    -------
    ndarray, shape (4, 4)

    Raises
    ------
    ValueError
        If ``axis`` has zero length.

    Notes
    -----
    ``R(n, a) = cos(a) I + (1 - cos(a)) n n^T + sin(a) N`` with ``N`` the dual
    matrix of ``n``. The formula is a 3x3 identity; the course prints ``N`` as a
    4x4 matrix with a 1 in its corner, which would make the homogeneous corner
    ``cos a + sin a`` instead of 1. Here the 3x3 result is embedded in a 4x4
    matrix with corner 1.
    """
    n = as_points("axis", axis, 3, allow_single=True).reshape(3)
    length = np.linalg.norm(n)
    if length == 0.0:
        raise ValueError("`axis` has zero length")
    n = n / length
    a = as_scalar("angle", angle)
    c, s = np.cos(a), np.sin(a)
    m = np.eye(4)
    m[:3, :3] = c * np.eye(3) + (1.0 - c) * np.outer(n, n) + s * dual_matrix(n)
    return m


def matrix_to_quaternion(m, *, tol: float = 1e-6):
    """Unit quaternion ``(w, x, y, z)`` of a rotation matrix, in canonical sign.

    ``q`` and ``-q`` are the same rotation; the one returned has ``w > 0``, or
    for a half-turn (``w == 0``) its first nonzero component positive.

    Uses Shepperd's method: the largest of ``4w^2, 4x^2, 4y^2, 4z^2`` (all
    read off the diagonal) is taken by square root, the rest by division, so
    no square root of a small, cancelled number is ever taken; the extraction
    is equally accurate at angle 0 and angle pi.

    Raises
    ------
    ValueError
        If ``m`` is not a rotation to within ``tol``.
    """
    r = _rotation_block("m", m, tol)
    tr = r[0, 0] + r[1, 1] + r[2, 2]
    cand = np.array([1.0 + tr, 1.0 + 2 * r[0, 0] - tr, 1.0 + 2 * r[1, 1] - tr, 1.0 + 2 * r[2, 2] - tr])
    k = int(np.argmax(cand))
    s = 2.0 * np.sqrt(cand[k])  # = 4 * q_k
    if k == 0:
        q = [s / 4, (r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s]
    elif k == 1:
        q = [(r[2, 1] - r[1, 2]) / s, s / 4, (r[0, 1] + r[1, 0]) / s, (r[0, 2] + r[2, 0]) / s]
    elif k == 2:
        q = [(r[0, 2] - r[2, 0]) / s, (r[0, 1] + r[1, 0]) / s, s / 4, (r[1, 2] + r[2, 1]) / s]
    else:
        q = [(r[1, 0] - r[0, 1]) / s, (r[0, 2] + r[2, 0]) / s, (r[1, 2] + r[2, 1]) / s, s / 4]
    q = np.asarray(q)
    q /= np.linalg.norm(q)
    return _canonical(q)


def _canonical(q):
    # q and -q are the same rotation: pick w > 0, or at w == 0 the first nonzero component > 0.
    lead = q[np.flatnonzero(q)[0]]
    return -q if lead < 0 else q


def quaternion_to_matrix(q):
    """Rotation matrix (4x4) of a quaternion ``(w, x, y, z)`` (normalized here).

    Raises
    ------
    ValueError
        If ``q`` has zero length.
    """
    q = as_points("q", q, 4, allow_single=True).reshape(4)
    n = np.linalg.norm(q)
    if n == 0.0:
        raise ValueError("`q` has zero length")
    w, x, y, z = q / n
    m = np.eye(4)
    m[:3, :3] = [
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ]
    return m


def matrix_to_axis_angle(m, *, tol: float = 1e-6):
    """Axis and angle of a rotation matrix (the inverse of Rodrigues' formula).

    Returns
    -------
    axis : ndarray, shape (3,)
        Unit axis. For the identity (angle 0) the axis is undefined and
        ``(1, 0, 0)`` is returned.
    angle : float
        In ``[0, pi]``. At exactly pi, ``axis`` and ``-axis`` are the same
        rotation; either may be returned.

    Notes
    -----
    Computed through :func:`matrix_to_quaternion` as
    ``angle = 2 atan2(|v|, w)``, ``axis = v / |v|``: stable near 0 (no
    ``arccos`` of a number near 1) and near pi (no division by ``sin``).
    """
    q = matrix_to_quaternion(m, tol=tol)
    v = q[1:]
    nv = np.linalg.norm(v)
    angle = 2.0 * np.arctan2(nv, q[0])
    if nv == 0.0:
        return np.array([1.0, 0.0, 0.0]), 0.0
    return v / nv, float(angle)


def matrix_to_euler_xyz(m, *, tol: float = 1e-6):
    """Angles ``(alpha, beta, gamma)`` with ``m = R_x(alpha) R_y(beta) R_z(gamma)``.

    ``beta`` is in ``[-pi/2, pi/2]``. At gimbal lock (``|beta| = pi/2``) only
    ``alpha +- gamma`` is determined; ``gamma = 0`` is returned.
    """
    r = _rotation_block("m", m, tol)
    cb = np.hypot(r[0, 0], r[0, 1])
    beta = np.arctan2(r[0, 2], cb)
    if cb > 1e-12:
        alpha = np.arctan2(-r[1, 2], r[2, 2])
        gamma = np.arctan2(-r[0, 1], r[0, 0])
    else:
        alpha = np.arctan2(r[2, 1], r[1, 1])
        gamma = 0.0
    return float(alpha), float(beta), float(gamma)


def orthonormalize(m):
    """The rotation nearest to ``m`` (in the Frobenius norm).

    Use it to remove the drift of long products of rotations. Computed by
    the polar decomposition ``U V^T`` of the SVD, with the sign fixed so the
    determinant is +1. A 4x4 input keeps its last row and column.

    Raises
    ------
    ValueError
        If ``m`` is not (3, 3) or (4, 4), is not finite, or its 3x3 block is
        singular.
    """
    a = np.array(m, dtype=np.float64)
    if a.shape not in ((3, 3), (4, 4)):
        raise ValueError(f"`m` must have shape (3, 3) or (4, 4); got {a.shape}")
    check_finite("m", a)
    u, s, vt = np.linalg.svd(a[:3, :3])
    if s[-1] <= 1e-12 * max(s[0], np.finfo(float).tiny):
        raise ValueError("`m` has a singular 3x3 block; it is not near a rotation")
    d = np.sign(np.linalg.det(u @ vt))
    a[:3, :3] = (u * [1.0, 1.0, d]) @ vt
    return a
