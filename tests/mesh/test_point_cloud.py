import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from cgkit.mesh import Mesh, estimate_normals, sample_surface
from tests.mesh._mesh_cases import icosphere, torus


def _sphere_points(n=4000, seed=0):
    p = np.random.default_rng(seed).standard_normal((n, 3))
    return p / np.linalg.norm(p, axis=1, keepdims=True)


def test_sphere_normals_match_analytic():
    p = _sphere_points()
    n, valid = estimate_normals(p, k=16, mesh=Mesh(*icosphere(3)))
    assert valid.all()
    cos = np.einsum("ij,ij->i", n, p)
    angle = np.degrees(np.arccos(np.clip(cos, -1, 1)))
    # oriented outward, and accurate: the PCA error of an off-centre cap grows
    # like its radius h ~ sqrt(4k / n) ~ 0.13 rad, so a few degrees at worst
    assert angle.max() < np.degrees(0.5 * np.sqrt(4 * 16 / 4000)) + 1.0
    assert np.median(angle) < 1.0 and np.percentile(angle, 99) < 3.0
    np.testing.assert_allclose(np.linalg.norm(n, axis=1), 1.0, atol=1e-12)


def test_normals_of_points_sampled_on_a_mesh_face_outward():
    m = Mesh(*torus(32, 16))
    s = sample_surface(m, 3000, seed=4)
    n, valid = estimate_normals(s.points, k=12, mesh=m)
    assert valid.all()
    assert (np.einsum("ij,ij->i", n, s.attributes["face_normals"]) > 0.8).all()


def test_plane_normals_oriented_by_direction():
    rng = np.random.default_rng(1)
    p = np.c_[rng.random((500, 2)), np.zeros(500)]
    up, _ = estimate_normals(p, k=10, direction=[0, 0.1, 1])
    down, _ = estimate_normals(p, k=10, direction=[0, 0, -1])
    np.testing.assert_allclose(up, [[0, 0, 1]] * 500, atol=1e-12)
    np.testing.assert_allclose(down, [[0, 0, -1]] * 500, atol=1e-12)


def test_unoriented_normals_are_axes():
    p = _sphere_points(1000, seed=2)
    n, valid = estimate_normals(p, k=12)
    assert valid.all()
    assert (np.abs(np.einsum("ij,ij->i", n, p)) > 0.99).all()


def test_collinear_neighbourhoods_are_invalid():
    p = np.c_[np.linspace(0, 1, 30), np.zeros(30), np.zeros(30)]
    n, valid = estimate_normals(p, k=5)
    assert not valid.any() and not n.any()
    single = np.vstack([np.zeros((5, 3)), p])
    n2, valid2 = estimate_normals(single, k=4)
    assert not valid2[:5].any()


@settings(deadline=None, max_examples=20)
@given(st.tuples(*[st.floats(-np.pi, np.pi)] * 2), st.floats(1e-2, 1e2))
def test_normals_rotate_with_a_plane(angles, scale):
    a, b = angles
    d = np.array([np.cos(a) * np.cos(b), np.sin(a) * np.cos(b), np.sin(b)])
    u = np.cross(d, [1.0, 0, 0] if abs(d[0]) < 0.9 else [0, 1.0, 0])
    u /= np.linalg.norm(u)
    w = np.cross(d, u)
    xy = np.random.default_rng(0).random((200, 2)) * scale
    p = xy[:, :1] * u + xy[:, 1:] * w + 5.0 * d
    n, valid = estimate_normals(p, k=8, direction=d)
    assert valid.all()
    np.testing.assert_allclose(n, np.broadcast_to(d, n.shape), atol=1e-9)


def test_empty_cloud_gives_shaped_output():
    n, valid = estimate_normals(np.zeros((0, 3)))
    assert n.shape == (0, 3) and valid.shape == (0,)


def test_estimate_normals_rejects_bad_input():
    p = _sphere_points(50)
    with pytest.raises(ValueError, match="points"):
        estimate_normals(p[:, :2])
    with pytest.raises(ValueError, match="points"):
        estimate_normals(np.vstack([p, [[np.nan, 0, 0]]]))
    with pytest.raises(ValueError, match="k"):
        estimate_normals(p, k=2)
    with pytest.raises(ValueError, match="k"):
        estimate_normals(p, k=51)
    with pytest.raises(TypeError, match="k"):
        estimate_normals(p, k=4.5)
    with pytest.raises(ValueError, match="direction"):
        estimate_normals(p, direction=[0, 0, 0])
    with pytest.raises(ValueError, match="direction"):
        estimate_normals(p, direction=[0, 1])
    with pytest.raises(ValueError, match="direction"):
        estimate_normals(p, direction=[0, 0, 1], mesh=Mesh(*icosphere(1)))
    with pytest.raises(TypeError, match="mesh"):
        estimate_normals(p, mesh=icosphere(1))
