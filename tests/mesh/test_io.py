import os

import numpy as np
import pytest
import trimesh
from hypothesis import HealthCheck, given, settings, strategies as st

from cgkit.mesh import io as mesh_io
from cgkit.mesh.io import read_mesh, write_mesh
from cgkit.mesh.mesh import Mesh
from cgkit.mesh.primitives import cube, icosphere


def _full_mesh():
    m = icosphere(level=1)
    rng = np.random.default_rng(0)
    return m.replace(vertices=m.vertices * 1.2345678901234567 + 1e-7,
                     colors=rng.random((m.n_vertices, 4)), tangents=rng.random((m.n_vertices, 4)))


def _per_corner_cube():
    # Welded positions, per-corner uv and normals: the typical OBJ layout.
    m = cube(2.0)
    V, inv = np.unique(m.vertices, axis=0, return_inverse=True)
    uv, uv_inv = np.unique(m.uv, axis=0, return_inverse=True)
    N, n_inv = np.unique(m.normals, axis=0, return_inverse=True)
    return Mesh(V, inv.reshape(-1)[m.faces], uv=uv, uv_faces=uv_inv.reshape(-1)[m.faces],
                normals=N, normal_faces=n_inv.reshape(-1)[m.faces])


STORED = {"obj": ("normals", "uv", "colors"), "ply": ("normals", "uv", "colors", "tangents"),
          "off": ("colors",)}


@pytest.mark.parametrize("fmt", ["obj", "ply", "off"])
def test_round_trip_is_exact(tmp_path, fmt):
    m = _full_mesh()
    if fmt == "obj":
        m = m.replace(colors=m.colors[:, :3])
    path = tmp_path / f"m.{fmt}"
    dropped = write_mesh(path, m)
    assert set(dropped) == {"normals", "uv", "colors", "tangents"} - set(STORED[fmt])
    r = read_mesh(path)
    np.testing.assert_array_equal(r.vertices, m.vertices)
    np.testing.assert_array_equal(r.faces, m.faces)
    for key in STORED[fmt]:
        np.testing.assert_array_equal(getattr(r, key), getattr(m, key))
    assert not [p for p in os.listdir(tmp_path) if p.startswith(".cgkit-")]


def test_stl_round_trip_exact_for_float32_coordinates(tmp_path):
    m = icosphere(level=1)
    m = Mesh(m.vertices.astype(np.float32).astype(np.float64), m.faces)
    _, inv = np.unique(m.vertices, axis=0, return_inverse=True)
    write_mesh(tmp_path / "m.stl", m)
    r = read_mesh(tmp_path / "m.stl")
    # The seam copies share positions, so STL (no sharing) comes back welded.
    np.testing.assert_array_equal(r.vertices[r.faces], m.vertices[m.faces])
    assert r.n_vertices == np.unique(m.vertices, axis=0).shape[0]


def test_obj_per_corner_indices_round_trip(tmp_path):
    m = _per_corner_cube()
    write_mesh(tmp_path / "c.obj", m)
    r = read_mesh(tmp_path / "c.obj")
    assert r.n_vertices == 8 and r.uv_faces is not None and r.normal_faces is not None
    for key in ("vertices", "faces", "uv", "uv_faces", "normals", "normal_faces"):
        np.testing.assert_array_equal(getattr(r, key), getattr(m, key))


def test_ply_splits_per_corner_attributes(tmp_path):
    m = _per_corner_cube()
    write_mesh(tmp_path / "c.ply", m)
    r = read_mesh(tmp_path / "c.ply")
    assert r.uv_faces is None and r.n_vertices == 24
    np.testing.assert_array_equal(r.vertices[r.faces], m.vertices[m.faces])
    np.testing.assert_array_equal(r.uv[r.faces], m.uv[m.uv_faces])
    np.testing.assert_array_equal(r.normals[r.faces], m.normals[m.normal_faces])


def test_written_files_match_trimesh_reading(tmp_path):
    m = _full_mesh()
    for fmt in ("ply", "off", "obj"):
        write_mesh(tmp_path / f"m.{fmt}", m.replace(colors=None, tangents=None))
        tm = trimesh.load(tmp_path / f"m.{fmt}", process=False, force="mesh")
        if fmt == "obj":  # trimesh re-indexes OBJ corners; compare per face corner
            np.testing.assert_array_equal(tm.vertices[tm.faces], m.vertices[m.faces])
        else:
            np.testing.assert_array_equal(tm.vertices, m.vertices)
            np.testing.assert_array_equal(tm.faces, m.faces)


@pytest.mark.parametrize("encoding", ["binary", "ascii"])
def test_read_ply_written_by_trimesh(tmp_path, encoding):
    m = icosphere(level=1)
    tm = trimesh.Trimesh(m.vertices, m.faces, vertex_normals=m.normals, process=False)
    (tmp_path / "t.ply").write_bytes(trimesh.exchange.ply.export_ply(tm, encoding=encoding, vertex_normal=True))
    r = read_mesh(tmp_path / "t.ply")
    # trimesh writes float32 positions (and 8 decimals in ASCII).
    if encoding == "binary":
        np.testing.assert_array_equal(r.vertices, m.vertices.astype(np.float32))
    np.testing.assert_allclose(r.vertices, m.vertices, atol=1e-7)
    np.testing.assert_array_equal(r.faces, m.faces)
    np.testing.assert_allclose(r.normals, m.normals, atol=1e-7)


def test_read_obj_written_by_trimesh(tmp_path):
    m = icosphere(level=1)
    tm = trimesh.Trimesh(m.vertices, m.faces, process=False)
    (tmp_path / "t.obj").write_text(trimesh.exchange.obj.export_obj(tm, digits=17))
    r = read_mesh(tmp_path / "t.obj")
    np.testing.assert_allclose(r.vertices[r.faces], m.vertices[m.faces], atol=1e-15)


def test_obj_negative_indices_comments_and_groups(tmp_path):
    (tmp_path / "n.obj").write_text(
        "# comment\nmtllib x.mtl\no thing\nv 0 0 0\nv 1 0 0\nv 0 1 0 # trailing\ng g1\nusemtl m\ns off\n"
        "vt 0 0\nvt 1 0\nvt 0 1\nf -3/-3 -2/-2 -1/-1\n")
    r = read_mesh(tmp_path / "n.obj")
    np.testing.assert_array_equal(r.faces, [[0, 1, 2]])
    np.testing.assert_array_equal(r.uv, [[0, 0], [1, 0], [0, 1]])


QUAD_FILES = {
    "obj": "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n",
    "off": "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n",
    "ply": ("ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
            "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n"),
}


@pytest.mark.parametrize("fmt", sorted(QUAD_FILES))
def test_read_mesh_rejects_quads_unless_triangulate(tmp_path, fmt):
    path = tmp_path / f"q.{fmt}"
    path.write_text(QUAD_FILES[fmt])
    with pytest.raises(ValueError, match="triangulate"):
        read_mesh(path)
    with pytest.raises(ValueError, match=str(path)):
        read_mesh(path)
    r = read_mesh(path, triangulate=True)
    np.testing.assert_array_equal(r.faces, [[0, 1, 2], [0, 2, 3]])


def test_read_mesh_rejects_missing_file(tmp_path):
    with pytest.raises(FileNotFoundError, match="nope.obj"):
        read_mesh(tmp_path / "nope.obj")


@pytest.mark.parametrize("fmt", ["ply", "stl", "off", "obj"])
def test_read_mesh_rejects_truncated_file(tmp_path, fmt):
    # trimesh itself reads a half STL file silently; cgkit checks the size.
    m = icosphere(level=1)
    full = tmp_path / f"full.{fmt}"
    write_mesh(full, m)
    data = full.read_bytes()
    cut = tmp_path / f"cut.{fmt}"
    if fmt == "obj":  # cut in the middle of a face line
        text = data.decode()
        cut.write_text(text[: text.rindex("f ") + 5])
    else:
        cut.write_bytes(data[: len(data) // 2 + 3])
    with pytest.raises(ValueError, match="cut"):
        read_mesh(cut)


@pytest.mark.parametrize("fmt, text", [
    ("obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n"),
    ("off", "OFF\n3 1 0\n0 0 0\ninf 0 0\n0 1 0\n3 0 1 2\n"),
])
def test_read_mesh_rejects_non_finite_values(tmp_path, fmt, text):
    path = tmp_path / f"bad.{fmt}"
    path.write_text(text)
    with pytest.raises(ValueError, match="non-finite"):
        read_mesh(path)


def test_read_mesh_rejects_out_of_range_index_naming_file(tmp_path):
    path = tmp_path / "oor.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n")
    with pytest.raises(ValueError, match="oor.obj"):
        read_mesh(path)


def test_read_mesh_rejects_unknown_extension(tmp_path):
    with pytest.raises(ValueError, match="path"):
        read_mesh(tmp_path / "m.xyz")
    with pytest.raises(ValueError, match="file_format"):
        read_mesh(tmp_path / "m.obj", file_format="gltf")


def test_write_mesh_failure_leaves_existing_file_untouched(tmp_path, monkeypatch):
    path = tmp_path / "keep.obj"
    write_mesh(path, cube())
    before = path.read_bytes()

    def boom(_):
        raise RuntimeError("disk full")
    monkeypatch.setattr(mesh_io, "format_obj", boom)
    with pytest.raises(RuntimeError):
        write_mesh(path, icosphere())
    assert path.read_bytes() == before
    assert os.listdir(tmp_path) == ["keep.obj"]


def test_write_mesh_failure_mid_write_removes_temp_file(tmp_path, monkeypatch):
    path = tmp_path / "new.ply"
    real_replace = os.replace

    def failing_replace(a, b):
        raise OSError("rename failed")
    monkeypatch.setattr(mesh_io.os, "replace", failing_replace)
    with pytest.raises(OSError):
        write_mesh(path, cube())
    monkeypatch.setattr(mesh_io.os, "replace", real_replace)
    assert os.listdir(tmp_path) == []


def test_write_mesh_rejects_arguments(tmp_path):
    with pytest.raises(TypeError, match="mesh"):
        write_mesh(tmp_path / "a.obj", (np.zeros((3, 3)), [[0, 1, 2]]))
    with pytest.raises(FileNotFoundError, match="path"):
        write_mesh(tmp_path / "missing" / "a.obj", cube())
    with pytest.raises(ValueError, match="path"):
        write_mesh(tmp_path / "a.abc", cube())
    assert os.listdir(tmp_path) == []


def test_empty_mesh_round_trip(tmp_path):
    for fmt in ("obj", "ply", "off"):
        write_mesh(tmp_path / f"e.{fmt}", Mesh.empty())
        r = read_mesh(tmp_path / f"e.{fmt}")
        assert r.vertices.shape == (0, 3) and r.faces.shape == (0, 3)


def test_read_ascii_stl_and_reject_truncated_ascii_stl(tmp_path):
    m = cube()
    tm = trimesh.Trimesh(m.vertices, m.faces, process=False)
    text = trimesh.exchange.stl.export_stl_ascii(tm)
    (tmp_path / "a.stl").write_text(text)
    r = read_mesh(tmp_path / "a.stl")
    np.testing.assert_allclose(r.vertices[r.faces], m.vertices[m.faces])
    (tmp_path / "cut.stl").write_text(text[: len(text) // 2])
    with pytest.raises(ValueError, match="truncated"):
        read_mesh(tmp_path / "cut.stl")


def test_read_off_and_colored_ply_written_by_trimesh(tmp_path):
    m = icosphere(level=1)
    colors = np.random.default_rng(5).integers(0, 256, (m.n_vertices, 4)).astype(np.uint8)
    tm = trimesh.Trimesh(m.vertices, m.faces, vertex_colors=colors, process=False)
    (tmp_path / "t.off").write_text(trimesh.exchange.off.export_off(tm))
    r = read_mesh(tmp_path / "t.off")
    np.testing.assert_allclose(r.vertices, m.vertices, atol=1e-9)  # trimesh writes 10 decimals
    np.testing.assert_array_equal(r.faces, m.faces)
    (tmp_path / "c.ply").write_bytes(trimesh.exchange.ply.export_ply(tm))
    r = read_mesh(tmp_path / "c.ply")
    np.testing.assert_array_equal(r.colors, colors / 255.0)  # uchar colors come back in [0, 1]


@pytest.mark.parametrize("keep", [("normals",), ("uv",), ()])
def test_obj_round_trip_with_partial_attributes(tmp_path, keep):
    m = icosphere(level=1)
    m = Mesh(m.vertices, m.faces, **{k: getattr(m, k) for k in keep})
    write_mesh(tmp_path / "p.obj", m)
    text = (tmp_path / "p.obj").read_text()
    face = next(line for line in text.splitlines() if line.startswith("f "))
    assert face.count("//") == (3 if keep == ("normals",) else 0)
    r = read_mesh(tmp_path / "p.obj")
    for key in ("vertices", "faces", "normals", "uv"):
        a, b = getattr(r, key), getattr(m, key)
        assert (a is None) == (b is None)
        if a is not None:
            np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("header", [
    "ply\nformat ascii 1.0\nelement vertex x\nend_header\n",
    "ply\nformat ascii 1.0\nelement vertex 1\nproperty list foo int vertex_indices\nend_header\n",
    "ply\nformat ascii 1.0\nproperty float x\nend_header\n",
    "ply\nformat binary_middle_endian 1.0\nend_header\n",
    "not a ply file\n",
])
def test_read_ply_rejects_malformed_header_naming_file(tmp_path, header):
    path = tmp_path / "bad.ply"
    path.write_text(header)
    with pytest.raises(ValueError, match="bad.ply"):
        read_mesh(path)


def test_read_off_counts_on_header_line_and_rejects_non_off(tmp_path):
    (tmp_path / "h.off").write_text("OFF 3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
    assert read_mesh(tmp_path / "h.off").n_faces == 1
    (tmp_path / "x.off").write_text("PLY\n3 1 0\n")
    with pytest.raises(ValueError, match="x.off"):
        read_mesh(tmp_path / "x.off")


@settings(deadline=None, max_examples=25, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.lists(st.floats(allow_nan=False, allow_infinity=False, width=64), min_size=9, max_size=30),
       st.sampled_from(["obj", "ply", "off"]))
def test_round_trip_exact_for_any_finite_floats(tmp_path, values, fmt):
    n = len(values) // 3
    V = np.array(values[:3 * n]).reshape(n, 3)
    F = np.array([[i, (i + 1) % n, (i + 2) % n] for i in range(n)])
    path = tmp_path / f"h.{fmt}"
    write_mesh(path, Mesh(V, F))
    r = read_mesh(path)
    np.testing.assert_array_equal(r.vertices, V)
    np.testing.assert_array_equal(r.faces, F)
