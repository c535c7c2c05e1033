"""Primitives: exact distances (|grad| = 1, distance to the sampled surface), bounds, conventions."""

import importlib.util

import numpy as np
import pytest
import trimesh
from matplotlib.path import Path

import cgkit.implicit as im
from tests.implicit.sdf_reference import central_gradient, distance_to_surface, lipschitz_ratio, reference_surface

EXACT = {
    "sphere": lambda: im.sphere(0.7, (0.1, -0.2, 0.05)),
    "box": lambda: im.box((0.6, 0.4, 0.3)),
    "rounded_box": lambda: im.rounded_box((0.6, 0.4, 0.3), 0.1),
    "torus": lambda: im.torus(0.6, 0.2),
    "capsule": lambda: im.capsule((-0.3, -0.2, -0.4), (0.4, 0.3, 0.3), 0.25),
    "capped_cylinder": lambda: im.capped_cylinder(0.4, 0.5),
    "capped_cone": lambda: im.capped_cone(0.5, 0.6, 0.2),
    "octahedron": lambda: im.octahedron(0.7),
    "extruded_polygon": lambda: im.extrude(im.polygon([[-0.5, -0.4], [0.6, -0.3], [0.1, 0.1], [0.3, 0.5],
                                                       [-0.4, 0.4]]), 0.3),
    "revolved_rectangle": lambda: im.revolve(im.rectangle((0.15, 0.3)), 0.45),
}


@pytest.mark.parametrize("name", sorted(EXACT))
def test_exact_primitive_matches_distance_to_sampled_surface(name):
    sdf = EXACT[name]()
    assert sdf.exact and sdf.lipschitz == 1.0
    surf = reference_surface(sdf)
    rng = np.random.default_rng(7)
    lo, hi = sdf.aabb
    p = rng.uniform(lo - 0.3, hi + 0.3, (400, 3))
    d = distance_to_surface(p, surf)
    f = sdf(p)
    # The reference mesh lies within ~h^2 of the surface on smooth parts but chamfers
    # sharp edges and corners by up to about two cells (h = 0.0125); non-exact
    # functions miss by far more (the ellipsoid below by > 0.05).
    err = np.abs(np.abs(f) - d)
    assert err.max() < 2 * 0.0125
    assert np.median(err) < 1e-3
    # |grad f| = 1 away from the medial axis: central differences never exceed 1
    # and equal 1 almost everywhere.
    grad = central_gradient(sdf, p)
    g = np.linalg.norm(grad, axis=1)
    assert g.max() < 1 + 1e-6
    smooth = np.abs(g - 1) < 1e-5
    assert np.mean(smooth) > 0.97
    # The distance is attained: stepping |f| along -grad f lands on the surface.
    q = p[smooth] - f[smooth, None] * grad[smooth]
    assert np.abs(sdf(q)).max() < 1e-5


@pytest.mark.parametrize("name", ["plane", "slab"])
def test_unbounded_primitives_are_exact_distances(name):
    n = np.array([1.0, 2.0, -2.0]) / 3.0
    sdf = im.plane(n, (0.1, 0.0, 0.0)) if name == "plane" else im.slab(n, 0.4, (0.1, 0.0, 0.0))
    p = np.random.default_rng(1).normal(size=(200, 3))
    s = (p - (0.1, 0, 0)) @ n
    expect = s if name == "plane" else np.abs(s) - 0.2
    np.testing.assert_allclose(sdf(p), expect, atol=1e-14)
    assert sdf.aabb is None and sdf.exact


def test_ellipsoid_is_a_bound_not_exact():
    sdf = im.ellipsoid((0.7, 0.4, 0.25))
    assert not sdf.exact and sdf.lipschitz == 1.0
    rng = np.random.default_rng(3)
    surf = reference_surface(sdf)
    p = rng.uniform(-1, 1, (400, 3))
    d = distance_to_surface(p, surf)
    f = sdf(p)
    assert np.all(np.abs(f) <= d + 2e-3)          # the bound property |f| <= L d, L = 1
    assert np.abs(np.abs(f) - d).max() > 0.05      # and genuinely not exact
    assert lipschitz_ratio(sdf, rng) <= 1 + 1e-9
    inside = ((p / (0.7, 0.4, 0.25)) ** 2).sum(1) < 1
    assert np.array_equal(f < 0, inside)


def test_sign_is_opposite_to_trimesh(monkeypatch):
    # trimesh's spatial queries need the optional `rtree` package, which this
    # machine lacks; swap in trimesh's own brute-force closest point and a
    # winding-number inside test so that trimesh's signed_distance code runs.
    import igl
    import trimesh.ray.ray_triangle as rt
    if importlib.util.find_spec("rtree") is None:
        monkeypatch.setattr(trimesh.proximity, "closest_point", trimesh.proximity.closest_point_naive)
        monkeypatch.setattr(rt.RayMeshIntersector, "contains_points", lambda self, pts: igl.winding_number(
            np.asarray(self.mesh.vertices), np.asarray(self.mesh.faces, dtype=np.int64),
            np.asarray(pts, dtype=np.float64)) > 0.5)
    mesh = trimesh.creation.icosphere(subdivisions=3, radius=1.0)
    p = np.random.default_rng(0).uniform(-1.5, 1.5, (200, 3))
    ours = im.sphere(1.0)(p)
    theirs = trimesh.proximity.signed_distance(mesh, p)
    far = np.abs(ours) > 0.02
    assert np.all(np.sign(ours[far]) == -np.sign(theirs[far]))
    np.testing.assert_allclose(ours[far], -theirs[far], atol=5e-3)


def test_polygon_matches_matplotlib_path_and_edge_distance():
    v = np.array([[0, 0], [2, 0], [2, 2], [1, 0.7], [0, 2]], float)
    sdf = im.polygon(v)
    p = np.random.default_rng(2).uniform(-0.5, 2.5, (2000, 2))
    inside = Path(v).contains_points(p)
    f = sdf(p)
    assert np.array_equal(f < 0, inside)
    # unsigned distance: minimum over the edge segments
    d = np.full(len(p), np.inf)
    for a, b in zip(v, np.roll(v, -1, 0)):
        t = np.clip(((p - a) @ (b - a)) / ((b - a) @ (b - a)), 0, 1)
        d = np.minimum(d, np.linalg.norm(p - a - t[:, None] * (b - a), axis=1))
    np.testing.assert_allclose(np.abs(f), d, atol=1e-12)
    # winding does not matter
    np.testing.assert_allclose(im.polygon(v[::-1])(p), f, atol=1e-12)


def test_2d_circle_and_rectangle():
    p = np.random.default_rng(4).normal(size=(100, 2))
    np.testing.assert_allclose(im.circle(0.5, (0.1, 0.2))(p), np.linalg.norm(p - (0.1, 0.2), axis=1) - 0.5)
    q = np.abs(p) - (0.3, 0.2)
    expect = np.linalg.norm(np.maximum(q, 0), axis=1) + np.minimum(q.max(1), 0)
    np.testing.assert_allclose(im.rectangle((0.3, 0.2))(p), expect)


def test_capsule_with_equal_endpoints_is_a_sphere():
    p = np.random.default_rng(5).normal(size=(50, 3))
    np.testing.assert_allclose(im.capsule((1, 0, 0), (1, 0, 0), 0.3)(p), im.sphere(0.3, (1, 0, 0))(p))


def test_spindle_torus_is_flagged_not_exact():
    assert im.torus(0.6, 0.2).exact and not im.torus(0.2, 0.6).exact


def test_empty_points_give_empty_output():
    assert im.sphere()(np.zeros((0, 3))).shape == (0,)


def test_sphere_gradient_is_analytic():
    p = np.random.default_rng(6).normal(size=(20, 3))
    g = im.gradient(im.sphere(1.0, (0.5, 0, 0)), p)
    np.testing.assert_allclose(g, (p - (0.5, 0, 0)) / np.linalg.norm(p - (0.5, 0, 0), axis=1)[:, None])


@pytest.mark.parametrize("call, arg", [
    (lambda: im.sphere(-1.0), "radius"),
    (lambda: im.box((1, -1, 1)), "half_size"),
    (lambda: im.rounded_box((1, 1, 1), 2.0), "radius"),
    (lambda: im.torus(0.0, 0.1), "major_radius"),
    (lambda: im.capped_cone(1.0, 0.0, 0.0), "bottom_radius"),
    (lambda: im.plane((0, 0, 0)), "normal"),
    (lambda: im.slab((0, 0, 1), 0.0), "thickness"),
    (lambda: im.ellipsoid((1, 0, 1)), "radii"),
    (lambda: im.polygon([[0, 0], [1, 1]]), "vertices"),
    (lambda: im.polygon([[0, 0], [0, 0], [1, 1]]), "vertices"),
    (lambda: im.sphere(1.0, (0, 0)), "center"),
])
def test_primitives_reject_bad_arguments(call, arg):
    with pytest.raises(ValueError, match=arg):
        call()


def test_call_rejects_wrong_point_shape():
    with pytest.raises(ValueError, match="points"):
        im.sphere()(np.zeros((4, 2)))
    with pytest.raises(ValueError, match="points"):
        im.circle()(np.zeros((4, 3)))
