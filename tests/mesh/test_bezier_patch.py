import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from cgkit.mesh.bezier import bezier_casteljau
from cgkit.mesh.bezier_patch import (bezier_patch, bezier_patch_derivatives, bezier_patch_normals,
                                     tessellate_bezier_patch)

from ._shape_checks import face_normal_agreement


def _net(seed=0, m=3, n=2):
    rng = np.random.default_rng(seed)
    g = np.stack(np.meshgrid(np.linspace(0, 1, m + 1), np.linspace(0, 1, n + 1), indexing="ij"), -1)
    return np.concatenate([g, 0.2 * rng.standard_normal((m + 1, n + 1, 1))], axis=-1)


def test_patch_boundaries_are_bezier_curves():
    P = _net()
    t = np.linspace(0, 1, 7)
    np.testing.assert_allclose(bezier_patch(P, t, 0.0), bezier_casteljau(P[:, 0], t), atol=1e-14)
    np.testing.assert_allclose(bezier_patch(P, 1.0, t), bezier_casteljau(P[-1], t), atol=1e-14)
    np.testing.assert_array_equal(bezier_patch(P, 0.0, 0.0), P[0, 0])


def test_bilinear_patch_exact():
    P = np.array([[[0.0, 0, 0], [0, 1, 0]], [[1, 0, 0], [1, 1, 1]]])
    u, v = 0.25, 0.75
    expected = (1 - u) * (1 - v) * P[0, 0] + (1 - u) * v * P[0, 1] + u * (1 - v) * P[1, 0] + u * v * P[1, 1]
    np.testing.assert_allclose(bezier_patch(P, u, v), expected, atol=1e-15)


@settings(deadline=None, max_examples=20)
@given(st.integers(0, 1000), st.floats(0.05, 0.95), st.floats(0.05, 0.95))
def test_patch_derivatives_match_finite_differences(seed, u, v):
    P = _net(seed)
    S, Su, Sv, Suv = bezier_patch_derivatives(P, u, v)
    h = 1e-6
    np.testing.assert_allclose(Su, (bezier_patch(P, u + h, v) - bezier_patch(P, u - h, v)) / (2 * h), atol=1e-7)
    np.testing.assert_allclose(Sv, (bezier_patch(P, u, v + h) - bezier_patch(P, u, v - h)) / (2 * h), atol=1e-7)
    fd = (bezier_patch_derivatives(P, u, v + h)[1] - bezier_patch_derivatives(P, u, v - h)[1]) / (2 * h)
    np.testing.assert_allclose(Suv, fd, atol=1e-6)


def test_normals_at_collapsed_edge_use_the_limit():
    # A cubic patch with its whole v = 0 row collapsed to the apex of a cone.
    phi = np.linspace(0, np.pi / 2, 4)
    ring = np.stack([np.cos(phi), np.sin(phi), np.zeros(4)], 1)
    apex = np.array([0.0, 0.0, 1.0])
    P = np.stack([apex + (ring - apex) * s for s in (0.0, 1 / 3, 2 / 3, 1.0)], axis=1)  # P[i, j]: j = 0 apex
    N, valid = bezier_patch_normals(P, np.linspace(0, 1, 5), 0.0)
    assert valid.all()
    Nin, _ = bezier_patch_normals(P, np.linspace(0, 1, 5), 1e-7)
    np.testing.assert_allclose(N, Nin, atol=1e-5)


def test_tessellate_patch_uv_normals_and_winding():
    P = _net(2)
    m = tessellate_bezier_patch(P, resolution=(5, 4))
    assert m.n_vertices == 6 * 5 and m.n_faces == 2 * 5 * 4
    np.testing.assert_allclose(m.vertices, bezier_patch(P, m.uv[:, 0], m.uv[:, 1]), atol=1e-15)
    np.testing.assert_allclose(np.linalg.norm(m.normals, axis=1), 1.0, atol=1e-14)
    assert (face_normal_agreement(m) > 0.9).all()


def test_tessellate_flat_patch_normals_are_plus_z():
    P = _net(0) * [1, 1, 0]
    m = tessellate_bezier_patch(P, resolution=3)
    np.testing.assert_allclose(m.normals, np.tile([0, 0, 1.0], (m.n_vertices, 1)), atol=1e-15)


def test_tessellate_drops_collapsed_triangles():
    phi = np.linspace(0, np.pi / 2, 4)
    ring = np.stack([np.cos(phi), np.sin(phi), np.zeros(4)], 1)
    P = np.stack([ring * s for s in (0.0, 1 / 3, 2 / 3, 1.0)], axis=1)
    m = tessellate_bezier_patch(P, resolution=4)
    assert m.n_faces == 2 * 16 - 4
    assert np.isfinite(m.normals).all()


def test_bezier_patch_rejects_arguments():
    with pytest.raises(ValueError, match="control_net"):
        bezier_patch(np.zeros((4, 4)), 0.5, 0.5)
    with pytest.raises(ValueError, match="`u`"):
        bezier_patch(_net(), 1.5, 0.5)
    with pytest.raises(ValueError, match="resolution"):
        tessellate_bezier_patch(_net(), resolution=0)
    with pytest.raises(ValueError, match="control_net"):
        tessellate_bezier_patch(np.zeros((2, 2, 2)))
