import igl
import numpy as np
import pytest
import pyvista as pv
import trimesh

from cgkit.mesh.convert import (from_pyvista, from_trimesh, from_vf, split_corner_attributes, to_pyvista,
                                to_trimesh, to_vf)
from cgkit.mesh.mesh import Mesh
from cgkit.mesh.primitives import cube, icosphere, plane_grid

FIELDS = ("vertices", "faces", "normals", "uv", "colors", "tangents")


def _full_mesh():
    m = icosphere(level=1)
    rng = np.random.default_rng(0)
    return m.replace(colors=rng.random((m.n_vertices, 4)), tangents=rng.random((m.n_vertices, 4)))


def _per_corner_cube():
    m = cube(2.0)
    V, inv = np.unique(m.vertices, axis=0, return_inverse=True)
    uv, uv_inv = np.unique(m.uv, axis=0, return_inverse=True)
    return Mesh(V, inv.reshape(-1)[m.faces], uv=uv, uv_faces=uv_inv.reshape(-1)[m.faces],
                normals=m.normals, normal_faces=m.faces, colors=np.random.default_rng(2).random((8, 3)))


@pytest.mark.parametrize("to, back", [(to_trimesh, from_trimesh), (to_pyvista, from_pyvista)])
def test_round_trip_keeps_every_attribute(to, back):
    m = _full_mesh()
    r = back(to(m))
    for key in FIELDS:
        np.testing.assert_array_equal(getattr(r, key), getattr(m, key), err_msg=key)


@pytest.mark.parametrize("to, back", [(to_trimesh, from_trimesh), (to_pyvista, from_pyvista)])
def test_round_trip_of_per_corner_mesh_keeps_corner_values(to, back):
    m = _per_corner_cube()
    r = back(to(m))
    assert r.uv_faces is None and r.n_vertices == 24
    np.testing.assert_array_equal(r.vertices[r.faces], m.vertices[m.faces])
    np.testing.assert_array_equal(r.uv[r.faces], m.uv[m.uv_faces])
    np.testing.assert_array_equal(r.normals[r.faces], m.normals[m.normal_faces])
    np.testing.assert_array_equal(r.colors[r.faces], m.colors[m.faces])


def test_split_corner_attributes_is_identity_without_corner_indices():
    m = icosphere(level=0)
    same, idx = split_corner_attributes(m)
    assert same is m
    np.testing.assert_array_equal(idx, np.arange(m.n_vertices))


def test_to_trimesh_exposes_attributes_to_trimesh():
    m = _full_mesh()
    tm = to_trimesh(m)
    np.testing.assert_array_equal(tm.vertex_normals, m.normals)
    np.testing.assert_array_equal(tm.visual.uv, m.uv)
    assert len(tm.vertices) == m.n_vertices  # process=False: nothing merged
    c = to_trimesh(m.replace(uv=None)).visual.vertex_colors
    np.testing.assert_array_equal(c, np.round(m.colors * 255).astype(np.uint8))


def test_from_trimesh_ignores_lazily_computed_normals_and_reads_8bit_colors():
    tm = trimesh.creation.icosphere(1)
    tm.visual.vertex_colors = np.tile([255, 0, 51, 255], (len(tm.vertices), 1)).astype(np.uint8)
    r = from_trimesh(tm)
    assert r.normals is None
    np.testing.assert_allclose(r.colors[0], [1, 0, 0.2, 1])
    # Once trimesh has computed (and cached) normals, they are the Trimesh's own.
    np.testing.assert_array_equal(from_trimesh(tm.copy()).vertices, tm.vertices)
    computed = np.array(tm.vertex_normals)
    np.testing.assert_array_equal(from_trimesh(tm).normals, computed)


def test_to_pyvista_sets_active_normals_and_texture_coordinates():
    m = _full_mesh()
    poly = to_pyvista(m)
    np.testing.assert_array_equal(poly.point_data.active_normals, m.normals)
    np.testing.assert_array_equal(poly.active_texture_coordinates, m.uv)
    assert poly.n_cells == m.n_faces and poly.is_all_triangles


def test_from_pyvista_triangulates_quads():
    quads = pv.Plane(i_resolution=3, j_resolution=2)
    assert not quads.is_all_triangles
    with pytest.raises(ValueError, match="poly"):
        from_pyvista(quads, triangulate=False)
    r = from_pyvista(quads)
    assert r.n_faces == 12
    area = 0.5 * np.linalg.norm(np.cross(*(r.vertices[r.faces[:, k]] - r.vertices[r.faces[:, 0]]
                                           for k in (1, 2))), axis=1).sum()
    assert area == pytest.approx(quads.area)
    assert r.uv is not None  # pv.Plane carries texture coordinates


def test_from_pyvista_rejects_other_datasets():
    with pytest.raises(TypeError, match="poly"):
        from_pyvista(pv.ImageData(dimensions=(2, 2, 2)))


def test_vf_round_trip_and_igl_accepts_arrays():
    m = plane_grid(nx=2, ny=3)
    V, F = to_vf(m)
    assert V.flags.c_contiguous and V.dtype == np.float64 and F.dtype == np.int64
    np.testing.assert_allclose(igl.doublearea(V, F).sum() / 2, 4.0)
    r = from_vf(V, F, normals=m.normals, uv=m.uv)
    for key in ("vertices", "faces", "normals", "uv"):
        np.testing.assert_array_equal(getattr(r, key), getattr(m, key))


def test_from_vf_rejects_bad_arrays():
    with pytest.raises(ValueError, match="`V`"):
        from_vf(np.zeros((3, 2)), [[0, 1, 2]])
    with pytest.raises(ValueError, match="`F`"):
        from_vf(np.zeros((3, 3)), [[0, 1, 3]])
    with pytest.raises(TypeError, match="mesh"):
        to_vf((np.zeros((3, 3)), [[0, 1, 2]]))
    with pytest.raises(TypeError, match="tm"):
        from_trimesh(pv.Sphere())


def test_from_pyvista_example_meshes_offline():
    from pyvista import examples

    for load in (examples.load_airplane, examples.load_ant):
        poly = load()
        m = from_pyvista(poly)
        tri = poly.triangulate()
        assert m.n_faces == tri.n_cells
        np.testing.assert_array_equal(m.vertices, np.asarray(tri.points, dtype=np.float64))
