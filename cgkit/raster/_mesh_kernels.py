"""Numba kernels of ``render_mesh``'s default fragment functions."""

from __future__ import annotations

import numpy as np

from .._numba import jit, pjit, prange


@jit(inline="always")
def _interpolate3(values, faces, f, bary, i):
    """``sum_j bary[i, j] * values[faces[f, j]]`` for (N, 3) ``values``."""
    x = 0.0
    y = 0.0
    z = 0.0
    for j in range(3):
        v = faces[f, j]
        b = bary[i, j]
        x += b * values[v, 0]
        y += b * values[v, 1]
        z += b * values[v, 2]
    return x, y, z


@pjit
def normal_color_kernel(normals, faces, face, bary, out):
    """``out = normalize(sum b_i n_i) * 0.5 + 0.5`` (0.5 where the normal is zero)."""
    for i in prange(face.shape[0]):
        nx, ny, nz = _interpolate3(normals, faces, face[i], bary, i)
        n = np.sqrt(nx * nx + ny * ny + nz * nz)
        s = 0.5 / n if n > 0.0 else 0.0
        out[i, 0] = nx * s + 0.5
        out[i, 1] = ny * s + 0.5
        out[i, 2] = nz * s + 0.5


@pjit
def headlight_kernel(normals, positions, faces, face, bary, eye, out):
    """Blinn-Phong-like grey with a head light, per fragment.

    ``N = normalize(sum b_i n_i)``, ``P = sum b_i p_i``,
    ``L = H = normalize(eye - P)``,
    ``c = 0.1 + 0.7 max(0, N.L) + 0.2 max(0, N.H)^32``.
    """
    for i in prange(face.shape[0]):
        nx, ny, nz = _interpolate3(normals, faces, face[i], bary, i)
        px, py, pz = _interpolate3(positions, faces, face[i], bary, i)
        lx = eye[0] - px
        ly = eye[1] - py
        lz = eye[2] - pz
        nn = np.sqrt(nx * nx + ny * ny + nz * nz)
        ln = np.sqrt(lx * lx + ly * ly + lz * lz)
        c = 0.1
        if nn > 0.0 and ln > 0.0:
            d = (nx * lx + ny * ly + nz * lz) / (nn * ln)
            if d > 0.0:
                c += 0.7 * d + 0.2 * d ** 32
        out[i, 0] = c
        out[i, 1] = c
        out[i, 2] = c
