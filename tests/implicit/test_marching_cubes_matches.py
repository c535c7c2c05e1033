"""Marching cubes cross-checked against scikit-image (Lewiner) and libigl.

Vertices lie on grid edges, so meshes are matched edge by edge: a vertex's key
is the grid edge (lower node, axis) it lies on. scikit-image computes in
float32 and returns vertices in index order (the first column is the first
array axis, which cgkit calls x); libigl takes the values with x varying
fastest and computes in float64.
"""

from __future__ import annotations

import igl
import numpy as np
import pytest
from skimage.measure import marching_cubes as sk_marching_cubes

from cgkit.implicit import _mc_tables
from cgkit.implicit.marching_cubes import marching_cubes
from tests.implicit.test_marching_cubes_support import assert_sound, grid, signed_volume


def _sphere(p):
    return np.linalg.norm(p, axis=1) - 0.6


def _torus(p):
    q = np.linalg.norm(p[:, :2], axis=1) - 0.55
    return np.sqrt(q**2 + p[:, 2] ** 2) - 0.25


def _ellipsoids(p):
    # Two ellipsoids touching at the origin (both values vanish there).
    axes = np.array([0.35, 0.25, 0.2])
    f1 = (((p - [-0.35, 0, 0]) / axes) ** 2).sum(axis=1) - 1
    f2 = (((p - [0.35, 0, 0]) / axes) ** 2).sum(axis=1) - 1
    return np.minimum(f1, f2)


def _heart(p):
    x, y, z = p[:, 0], p[:, 1], p[:, 2]
    return (x**2 + 9 / 4 * y**2 + z**2 - 1) ** 3 - x**2 * z**3 - 9 / 80 * y**2 * z**3


def _gyroid(p):
    x, y, z = (3 * p).T
    return np.sin(x) * np.cos(y) + np.sin(y) * np.cos(z) + np.sin(z) * np.cos(x)


FIELDS = {"sphere": (_sphere, 1.0), "torus": (_torus, 1.0), "ellipsoids": (_ellipsoids, 0.8),
          "heart": (_heart, 1.4), "gyroid": (_gyroid, 1.0)}


def _sample(name, n):
    fn, half = FIELDS[name]
    (X, Y, Z), h, o = grid(n, -half, half)
    pts = np.stack([X.ravel(), Y.ravel(), Z.ravel()], axis=1)
    return fn, fn(pts).reshape(X.shape), h, o


def _edge_keys(vertices, spacing, origin):
    """(key, on_edge) per vertex: key = (i, j, k, axis) of the grid edge it lies on."""
    q = (vertices - origin) / spacing
    r = np.round(q)
    frac = np.abs(q - r) > 1e-4
    on_edge = frac.sum(axis=1) <= 1
    axis = np.where(frac.any(axis=1), np.argmax(frac, axis=1), 3)
    lower = np.where(frac, np.floor(q), r).astype(np.int64)
    keys = [tuple(x) for x in np.column_stack([lower, axis])]
    return keys, on_edge


def _match(ours, theirs_vertices, spacing, origin):
    k1, e1 = _edge_keys(ours.vertices, spacing, origin)
    k2, e2 = _edge_keys(theirs_vertices, spacing, origin)
    a = {k: v for k, v, e in zip(k1, ours.vertices, e1) if e}
    b = {k: v for k, v, e in zip(k2, theirs_vertices, e2) if e}
    assert a.keys() == b.keys()
    keys = list(a)
    return np.abs(np.array([a[k] for k in keys]) - np.array([b[k] for k in keys])).max()


def _ambiguous_cells(values, level=0.0):
    """Cells whose configuration has an ambiguous face or more than one contour loop."""
    pos = values >= level
    case = np.zeros(tuple(s - 1 for s in values.shape), dtype=np.int64)
    for c, (dx, dy, dz) in enumerate(_mc_tables.CORNER_OFFSETS):
        case |= pos[dx:dx + case.shape[0], dy:dy + case.shape[1], dz:dz + case.shape[2]].astype(np.int64) << c
    amb = (_mc_tables.CASE_AMBIGUOUS_FACES[case] != 0) | (_mc_tables.LOOP_COUNT[case * 64] > 1)
    return int(amb.sum())


def _project(fn, p, steps=12):
    """Newton projection onto fn = 0 along the (numerical) gradient."""
    for _ in range(steps):
        f = fn(p)
        g = np.stack([(fn(p + e) - fn(p - e)) / 2e-6 for e in np.eye(3) * 1e-6], axis=1)
        p = p - (f / np.maximum((g * g).sum(axis=1), 1e-30))[:, None] * g
    return p


def _hausdorff(fn, vertices, faces, surface_points):
    samples = np.vstack([vertices, vertices[faces].mean(axis=1)])
    to_surface = np.linalg.norm(samples - _project(fn, samples), axis=1).max()
    d2, _, _ = igl.point_mesh_squared_distance(surface_points, vertices, faces)
    return max(to_surface, float(np.sqrt(d2.max())))


@pytest.mark.parametrize("name", list(FIELDS))
def test_marching_cubes_matches_skimage(name):
    fn, f, h, o = _sample(name, 40)
    ours = marching_cubes(f, spacing=h, origin=o)
    sv, sf, _, _ = sk_marching_cubes(f, 0.0, spacing=tuple(h), method="lewiner")
    sv = sv.astype(np.float64) + o
    if name != "gyroid":  # the gyroid leaves the box: open surface
        assert_sound(ours, vertex_manifold=True)
    assert _match(ours, sv, h, o) < 1e-6
    if _ambiguous_cells(f) == 0:
        assert (ours.n_vertices, ours.n_faces) == (len(sv), len(sf))
    # Hausdorff distance to the analytic surface, no worse than scikit-image's.
    _, ffine, hf, of = _sample(name, 57)
    surf = _project(fn, marching_cubes(ffine, spacing=hf, origin=of).vertices)
    if name == "gyroid":
        surf = surf[np.abs(surf).max(axis=1) < 0.9]
    ours_h = _hausdorff(fn, ours.vertices, ours.faces, surf)
    sk_h = _hausdorff(fn, sv, sf, surf)
    # Up to scikit-image's float32 rounding of vertex positions (1e-6 of a cell).
    assert ours_h <= sk_h + 1e-6 * h[0]


@pytest.mark.parametrize("name", list(FIELDS))
def test_marching_cubes_matches_igl(name):
    fn, f, h, o = _sample(name, 32)
    ours = marching_cubes(f, spacing=h, origin=o)
    n = f.shape[0]
    (X, Y, Z), _, _ = grid(n, o[0], o[0] + h[0] * (n - 1))
    gv = np.stack([X.ravel(order="F"), Y.ravel(order="F"), Z.ravel(order="F")], axis=1)
    iv, if_, _ = igl.marching_cubes(f.ravel(order="F"), gv, n, n, n, 0.0)
    assert _match(ours, iv, h, o) < 1e-9
    if _ambiguous_cells(f) == 0:
        assert (ours.n_vertices, ours.n_faces) == (len(iv), len(if_))
        if name != "gyroid":  # same orientation: outward for these negative-inside fields
            assert signed_volume(ours.vertices, ours.faces) == pytest.approx(signed_volume(iv, if_), rel=1e-3)

