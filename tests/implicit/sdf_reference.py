"""Independent references for the SDF tests: true distances from a fine reference mesh, canonical meshes."""

from __future__ import annotations

import igl
import numpy as np
from skimage.measure import marching_cubes as sk_marching_cubes


def reference_surface(sdf, spacing=0.0125, pad=0.05):
    """A fine triangle mesh of ``sdf``'s zero set (numpy evaluation + scikit-image marching cubes)."""
    lo, hi = (np.asarray(b) for b in sdf.aabb)
    lo, hi = lo - pad, hi + pad
    n = np.ceil((hi - lo) / spacing).astype(int) + 1
    axes = [lo[a] + np.arange(n[a]) * spacing for a in range(3)]
    g = np.stack(np.meshgrid(*axes, indexing="ij"), -1).reshape(-1, 3)
    vol = sdf(g).reshape(n)
    v, f, _, _ = sk_marching_cubes(vol, 0.0, spacing=(spacing,) * 3)
    return v + lo, f.astype(np.int64)


def distance_to_surface(points, surface):
    """Unsigned distance from points to the reference mesh (libigl)."""
    v, f = surface
    d2 = igl.point_mesh_squared_distance(np.ascontiguousarray(points, dtype=np.float64), v, f)[0]
    return np.sqrt(d2)


def central_gradient(sdf, points, h=1e-6):
    """Central-difference gradient through the numpy path."""
    g = np.empty_like(points)
    for a in range(3):
        e = np.zeros(3)
        e[a] = h
        g[:, a] = (sdf(points + e) - sdf(points - e)) / (2 * h)
    return g


def canonical(mesh):
    """Triangles as a sorted (F, 9) array of corner coordinates, each face rotated to start at its
    lexicographically smallest corner (orientation kept): equal arrays mean the same triangles."""
    v = np.asarray(mesh.vertices)
    tri = v[np.asarray(mesh.faces)]  # (F, 3, 3)
    if len(tri) == 0:
        return np.zeros((0, 9))
    start = np.array([min(range(3), key=lambda i: tuple(t[i])) for t in tri])
    rolled = np.stack([np.roll(t, -s, axis=0) for t, s in zip(tri, start)]).reshape(-1, 9)
    return rolled[np.lexsort(rolled.T[::-1])]


def lipschitz_ratio(sdf, rng, n=4000, scale=1.5, near=1e-3):
    """Largest |f(p) - f(q)| / |p - q| over random far and near pairs."""
    p = rng.uniform(-scale, scale, (n, 3))
    q = np.concatenate([rng.uniform(-scale, scale, (n // 2, 3)),
                        p[n // 2:] + rng.normal(0, near, (n - n // 2, 3))])
    return float(np.max(np.abs(sdf(p) - sdf(q)) / np.linalg.norm(p - q, axis=1)))
