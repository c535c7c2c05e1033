"""Numba kernels for batch transforms (no validation here; see transform3d.py)."""



from .._numba import pjit, prange


@pjit
def affine_points_kernel(m, points, out):
    """out[i] = M[:3, :3] @ points[i] + M[:3, 3] (M affine: last row 0 0 0 1)."""
    n = points.shape[0]
    for i in prange(n):
        x, y, z = points[i, 0], points[i, 1], points[i, 2]
        out[i, 0] = m[0, 0] * x + m[0, 1] * y + m[0, 2] * z + m[0, 3]
        out[i, 1] = m[1, 0] * x + m[1, 1] * y + m[1, 2] * z + m[1, 3]
        out[i, 2] = m[2, 0] * x + m[2, 1] * y + m[2, 2] * z + m[2, 3]


@pjit
def projective_points_kernel(m, points, out, w_out):
    """out[i] = (M @ (p, 1))[:3] / w, w_out[i] = w; rows with w == 0 are left as the raw xyz."""
    n = points.shape[0]
    for i in prange(n):
        x, y, z = points[i, 0], points[i, 1], points[i, 2]
        w = m[3, 0] * x + m[3, 1] * y + m[3, 2] * z + m[3, 3]
        w_out[i] = w
        inv = 1.0 / w if w != 0.0 else 1.0
        out[i, 0] = (m[0, 0] * x + m[0, 1] * y + m[0, 2] * z + m[0, 3]) * inv
        out[i, 1] = (m[1, 0] * x + m[1, 1] * y + m[1, 2] * z + m[1, 3]) * inv
        out[i, 2] = (m[2, 0] * x + m[2, 1] * y + m[2, 2] * z + m[2, 3]) * inv


@pjit
def homogeneous_points_kernel(m, points, out):
    """out[i] = M @ (p, 1), all four components (clip space)."""
    n = points.shape[0]
    for i in prange(n):
        x, y, z = points[i, 0], points[i, 1], points[i, 2]
        for r in range(4):
            out[i, r] = m[r, 0] * x + m[r, 1] * y + m[r, 2] * z + m[r, 3]


@pjit
def linear_vectors_kernel(m, vectors, out):
    """out[i] = M[:3, :3] @ v[i] (w = 0: translation does not apply)."""
    n = vectors.shape[0]
    for i in prange(n):
        x, y, z = vectors[i, 0], vectors[i, 1], vectors[i, 2]
        out[i, 0] = m[0, 0] * x + m[0, 1] * y + m[0, 2] * z
        out[i, 1] = m[1, 0] * x + m[1, 1] * y + m[1, 2] * z
        out[i, 2] = m[2, 0] * x + m[2, 1] * y + m[2, 2] * z


