"""Level sets: trilinear interpolation, sampling, mesh <-> level set, CSG with SDFs, re-initialization."""

import numpy as np
import pytest
import trimesh
from scipy.interpolate import RegularGridInterpolator

import cgkit.implicit as im


def _grid_sphere(r=0.6, n=25, lo=-1.0):
    h = -2 * lo / (n - 1)
    return im.level_set_from_function(im.sphere(r), (n, n, n), origin=(lo,) * 3, spacing=h), h


def test_trilinear_interpolation_matches_scipy():
    rng = np.random.default_rng(0)
    v = rng.normal(size=(5, 6, 7))
    o, h = np.array([-1.0, 0.5, 2.0]), np.array([0.2, 0.3, 0.1])
    ls = im.LevelSet(v, o, h)
    axes = [o[a] + h[a] * np.arange(v.shape[a]) for a in range(3)]
    p = o + rng.random((500, 3)) * (np.array(v.shape) - 1) * h
    np.testing.assert_allclose(ls(p), RegularGridInterpolator(axes, v)(p), atol=1e-12)
    np.testing.assert_allclose(im.evaluate(ls, p), ls(p), atol=1e-12)  # fused path


def test_interpolant_gradient_matches_finite_differences_and_nodes_are_reproduced():
    ls, h = _grid_sphere()
    p = np.random.default_rng(1).uniform(-0.7, 0.7, (200, 3))
    g = im.gradient(ls, p)
    e = 1e-7
    num = np.stack([(ls(p + e * np.eye(3)[a]) - ls(p - e * np.eye(3)[a])) / (2 * e) for a in range(3)], 1)
    np.testing.assert_allclose(g, num, atol=1e-5)
    nodes = im.grid_points(ls.shape, origin=ls.origin, spacing=ls.spacing)
    np.testing.assert_allclose(ls(nodes), ls.values.reshape(-1), atol=1e-15)


def test_outside_the_grid_adds_the_distance_to_the_box_and_bound_holds():
    ls, h = _grid_sphere()
    p = np.array([[3.0, 0.0, 0.0]])
    np.testing.assert_allclose(ls(p), ls([[1.0, 0, 0]]) + 2.0)
    rng = np.random.default_rng(2)
    a, b = rng.uniform(-2, 2, (3000, 3)), rng.uniform(-2, 2, (3000, 3))
    ratio = np.abs(ls(a) - ls(b)) / np.linalg.norm(a - b, axis=1)
    assert ratio.max() <= ls.lipschitz


def test_csg_between_level_set_and_analytic_sdf():
    ls, h = _grid_sphere()
    cut = ls - im.box(0.3, (0.6, 0, 0))
    p = np.random.default_rng(3).uniform(-1, 1, (1000, 3))
    np.testing.assert_allclose(cut(p), np.maximum(ls(p), -im.box(0.3, (0.6, 0, 0))(p)))
    np.testing.assert_allclose(im.evaluate(cut, p), cut(p), atol=1e-12)
    m = im.mesh_sdf(cut, bounds=((-1, -1, -1), (1, 1, 1)), resolution=24)
    assert m.n_faces > 0


def test_level_set_from_mesh_matches_trimesh_sphere_and_back():
    mesh = trimesh.creation.icosphere(subdivisions=3, radius=0.6)
    n = 17
    ls = im.level_set_from_mesh(mesh.vertices, mesh.faces, (n, n, n), origin=(-1, -1, -1), spacing=2 / (n - 1))
    nodes = im.grid_points(ls.shape, origin=ls.origin, spacing=ls.spacing)
    np.testing.assert_allclose(ls.values.reshape(-1), np.linalg.norm(nodes, axis=1) - 0.6, atol=0.01)
    back = im.level_set_to_mesh(ls)
    r = np.linalg.norm(np.asarray(back.vertices), axis=1)
    assert np.abs(r - 0.6).max() < 0.02


def test_reinitialize_a_distorted_sphere_to_its_distance():
    n = 33
    x = np.linspace(-1, 1, n)
    X, Y, Z = np.meshgrid(x, x, x, indexing="ij")
    R = np.sqrt(X ** 2 + Y ** 2 + Z ** 2)
    phi = (R - 0.6) * np.exp(X) * (1 + Y ** 2)  # same zero set, far from a distance
    h = x[1] - x[0]
    ls = im.LevelSet(phi, (-1, -1, -1), h)
    out = im.reinitialize(ls)
    err = np.abs(out.values - (R - 0.6))
    assert err.max() < 1.5 * h                         # first-order scheme
    assert np.array_equal(out.values > 0, phi > 0)     # signs (the zero set) kept
    band = np.abs(R - 0.6) < 2 * h
    assert err[band].max() < 0.25 * h                  # accurate at the front
    g = np.linalg.norm(np.stack(np.gradient(out.values, h)), axis=0)
    assert np.median(np.abs(g[(R > 0.3) & (R < 0.9)] - 1)) < 0.05


def test_reinitialize_keeps_a_plane_exact():
    n = 12
    x = np.linspace(0, 1, n)
    X, Y, Z = np.meshgrid(x, x, x, indexing="ij")
    ls = im.LevelSet(3.0 * (X - 0.43), (0, 0, 0), x[1] - x[0])
    np.testing.assert_allclose(im.reinitialize(ls).values, X - 0.43, atol=1e-12)


@pytest.mark.parametrize("call, arg", [
    (lambda: im.LevelSet(np.zeros((1, 4, 4))), "values"),
    (lambda: im.LevelSet(np.full((2, 2, 2), np.nan)), "values"),
    (lambda: im.LevelSet(np.zeros((2, 2, 2)), spacing=0), "spacing"),
    (lambda: im.reinitialize(im.LevelSet(np.ones((3, 3, 3)))), "level_set"),
    (lambda: im.level_set_from_mesh(np.zeros((3, 3)), np.zeros((0, 3), int), (2, 2, 2)), "faces"),
])
def test_level_set_rejects_bad_arguments(call, arg):
    with pytest.raises(ValueError, match=arg):
        call()
