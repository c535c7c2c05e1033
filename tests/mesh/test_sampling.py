import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy.spatial import cKDTree
from scipy.stats import chisquare

from cgkit.mesh import Mesh, SurfaceSamples, interpolate_attributes, poisson_disk_sample, sample_surface
from tests.mesh._mesh_cases import bumpy_grid, icosphere


def _uneven_mesh():
    """A grid whose faces have areas spread over a factor of ~20."""
    v, f = bumpy_grid(10, shuffle=False)
    x = np.abs(v[:, 0]) ** 2.5
    return Mesh(np.c_[x, v[:, 1:]], f)


def test_sample_density_is_uniform_by_area():
    m = _uneven_mesh()
    s = sample_surface(m, 40_000, seed=7)
    counts = np.bincount(s.face_ids, minlength=m.n_faces)
    expected = 40_000 * m.face_areas / m.area
    assert expected.min() > 5  # chi-square needs enough per cell
    _, p = chisquare(counts, expected)
    assert p > 1e-3
    # and a sampler that ignored areas would be rejected by the same test
    _, p_flat = chisquare(counts, np.full(m.n_faces, 40_000 / m.n_faces))
    assert p_flat < 1e-6


def test_points_are_uniform_inside_a_triangle():
    m = Mesh([[0, 0, 0], [3, 0, 0], [0.5, 2, 0]], [[0, 1, 2]])
    s = sample_surface(m, 20_000, seed=3)
    b = s.barycentric
    assert (b >= 0).all() and np.allclose(b.sum(axis=1), 1.0)
    # the four midpoint sub-triangles have equal area
    cell = np.where(b[:, 0] > 0.5, 0, np.where(b[:, 1] > 0.5, 1, np.where(b[:, 2] > 0.5, 2, 3)))
    _, p = chisquare(np.bincount(cell, minlength=4))
    assert p > 1e-3
    # without the square root the density piles up at vertex 0: this test sees it
    rng = np.random.default_rng(3)
    r1, r2 = rng.random(20_000), rng.random(20_000)
    naive = np.c_[1 - r1, r1 * (1 - r2), r1 * r2]
    naive_cell = np.where(naive[:, 0] > 0.5, 0, np.where(naive[:, 1] > 0.5, 1, np.where(naive[:, 2] > 0.5, 2, 3)))
    assert chisquare(np.bincount(naive_cell, minlength=4))[1] < 1e-6


def test_points_face_ids_and_barycentric_agree():
    v, f = icosphere(2)
    s = sample_surface(Mesh(v, f), 500, seed=1)
    assert isinstance(s, SurfaceSamples)
    np.testing.assert_allclose(s.points, np.einsum("sj,sjk->sk", s.barycentric, v[f[s.face_ids]]), atol=1e-15)


def test_attributes_are_interpolated():
    v, f = icosphere(2)
    uv = v[:, :2] * 0.5 + 0.5                      # linear in position
    colors = np.c_[v * 0.5 + 0.5]
    m = Mesh(v, f, normals=v, uv=uv, colors=colors)
    s = sample_surface(m, 300, seed=2)
    np.testing.assert_allclose(s.attributes["uv"], s.points[:, :2] * 0.5 + 0.5, atol=1e-14)
    np.testing.assert_allclose(s.attributes["colors"], s.points * 0.5 + 0.5, atol=1e-14)
    n = s.attributes["normals"]
    np.testing.assert_allclose(np.linalg.norm(n, axis=1), 1.0, atol=1e-14)
    np.testing.assert_allclose(n, s.points / np.linalg.norm(s.points, axis=1, keepdims=True), atol=1e-14)
    np.testing.assert_array_equal(s.attributes["face_normals"], m.face_normals[s.face_ids])


def test_per_corner_uv_is_interpolated_through_uv_faces():
    m = Mesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]],
             uv=[[9, 9], [0, 0], [1, 0], [0, 1]], uv_faces=[[1, 2, 3]])
    attrs = interpolate_attributes(m, np.array([0]), np.array([[0.2, 0.3, 0.5]]))
    np.testing.assert_allclose(attrs["uv"], [[0.3, 0.5]])
    np.testing.assert_allclose(attrs["normals"], [[0, 0, 1]])


def test_zero_area_faces_are_never_sampled():
    v, f = icosphere(1)
    g = np.vstack([f, [[0, 0, 1]] * 20])
    s = sample_surface(Mesh(v, g), 2000, seed=0)
    assert s.face_ids.max() < len(f)


def test_sampling_is_reproducible_and_empty_count_is_shaped():
    m = Mesh(*icosphere(1))
    a, b = sample_surface(m, 50, seed=11), sample_surface(m, 50, seed=11)
    np.testing.assert_array_equal(a.points, b.points)
    e = sample_surface(m, 0, seed=1)
    assert e.points.shape == (0, 3) and e.face_ids.shape == (0,) and e.barycentric.shape == (0, 3)


@pytest.mark.parametrize("r", [0.05, 0.12])
def test_poisson_disk_minimum_distance_holds(r):
    m = Mesh(*icosphere(3))
    s = poisson_disk_sample(m, r, seed=5)
    assert len(cKDTree(s.points).query_pairs(r)) == 0
    d, _ = cKDTree(s.points).query(s.points, k=2)
    assert d[:, 1].min() > r
    # close to a maximal packing: disks of radius r/2 cover 40-91% of the area
    cover = len(s.points) * np.pi * (r / 2) ** 2 / m.area
    assert 0.4 < cover < 0.91
    np.testing.assert_allclose(s.points, np.einsum("sj,sjk->sk", s.barycentric, m.vertices[m.faces[s.face_ids]]),
                               atol=1e-15)


@settings(deadline=None, max_examples=15)
@given(st.floats(0.08, 0.4), st.integers(0, 2**31))
def test_poisson_disk_property(r, seed):
    m = Mesh(*icosphere(2))
    s = poisson_disk_sample(m, r, seed=seed, oversample=4.0)
    assert len(s.points) >= 1
    assert len(cKDTree(s.points).query_pairs(r)) == 0


def test_sampling_rejects_bad_input():
    m = Mesh(*icosphere(1))
    with pytest.raises(TypeError, match="mesh"):
        sample_surface(icosphere(1), 10)
    with pytest.raises(ValueError, match="count"):
        sample_surface(m, -1)
    with pytest.raises(TypeError, match="count"):
        sample_surface(m, 2.5)
    with pytest.raises(ValueError, match="mesh"):
        sample_surface(Mesh.empty(), 10)
    with pytest.raises(ValueError, match="mesh"):
        sample_surface(Mesh([[0, 0, 0], [1, 0, 0], [2, 0, 0]], [[0, 1, 2]]), 10)
    with pytest.raises(ValueError, match="min_distance"):
        poisson_disk_sample(m, 0.0)
    with pytest.raises(ValueError, match="min_distance"):
        poisson_disk_sample(m, 1e-5)
    with pytest.raises(ValueError, match="oversample"):
        poisson_disk_sample(m, 0.1, oversample=0.5)
    with pytest.raises(TypeError, match="seed"):
        sample_surface(m, 3, seed="abc")
