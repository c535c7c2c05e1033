import igl
import numpy as np
import pytest
import trimesh
from hypothesis import given, settings, strategies as st

from cgkit.mesh import (
    Mesh, inconsistent_edges, merge_duplicate_vertices, orient_faces, remove_degenerate_faces,
    remove_duplicate_faces, remove_faces, remove_unreferenced_vertices, validate,
)
from tests.mesh._mesh_cases import icosphere, torus


def _soup(v, f):
    """Every face with its own three vertices (a triangle soup)."""
    return v[f].reshape(-1, 3), np.arange(3 * len(f)).reshape(-1, 3)


def _outward(mesh):
    c = mesh.vertices[mesh.faces].mean(axis=1)
    return np.einsum("ij,ij->i", mesh.face_normals, c - mesh.vertices.mean(axis=0)) > 0


def test_merge_exact_duplicates_welds_a_soup():
    v, f = icosphere(2)
    sv, sf = _soup(v, f)
    m = Mesh(sv, sf, uv=sv[:, :2])
    merged, change = merge_duplicate_vertices(m)
    assert merged.n_vertices == len(v) and change.removed == len(sv) - len(v)
    np.testing.assert_array_equal(merged.vertices[merged.faces], sv[sf])  # geometry unchanged
    np.testing.assert_array_equal(merged.uv, merged.vertices[:, :2])      # attributes follow
    np.testing.assert_array_equal(change.vertex_map[sf], merged.faces)
    assert validate(merged.vertices, merged.faces).is_clean


def test_merge_within_tolerance_matches_igl_and_trimesh():
    v, f = icosphere(2)
    sv, sf = _soup(v, f)
    jitter = np.random.default_rng(1).uniform(-1e-7, 1e-7, sv.shape)
    m = Mesh(sv + jitter, sf)
    merged, change = merge_duplicate_vertices(m, tolerance=1e-5)
    assert merged.n_vertices == len(v)
    ref_v, _, _, ref_f = igl.remove_duplicate_vertices(m.vertices, m.faces, 1e-5)
    assert len(ref_v) == merged.n_vertices
    tm = trimesh.Trimesh(m.vertices, m.faces, process=False)
    tm.merge_vertices(digits_vertex=4)
    assert len(tm.vertices) == merged.n_vertices
    # the merged faces are the same triangles (as vertex position triples) as libigl's
    ours = np.sort(np.round(merged.vertices[merged.faces], 4).reshape(len(sf), -1), axis=0)
    assert np.array_equal(np.unique(ours, axis=0), np.unique(np.sort(
        np.round(ref_v[ref_f], 4).reshape(len(sf), -1), axis=0), axis=0))
    # each merged vertex keeps the exact position of the lowest-index vertex of its group
    first = np.full(merged.n_vertices, len(sv))
    np.minimum.at(first, change.vertex_map, np.arange(len(sv)))
    np.testing.assert_array_equal(merged.vertices, m.vertices[first])


def test_merge_does_nothing_when_all_distinct():
    v, f = icosphere(1)
    merged, change = merge_duplicate_vertices(Mesh(v, f), tolerance=1e-9)
    assert change.removed == 0
    np.testing.assert_array_equal(merged.faces, f)
    np.testing.assert_array_equal(change.vertex_map, np.arange(len(v)))


def test_merge_keeps_per_corner_attributes():
    v, f = icosphere(1)
    sv, sf = _soup(v, f)
    uv = np.random.default_rng(0).random((len(sv), 2))
    m = Mesh(sv, sf, uv=uv, uv_faces=sf)
    merged, _ = merge_duplicate_vertices(m)
    np.testing.assert_array_equal(merged.uv, uv)
    np.testing.assert_array_equal(merged.uv_faces, sf)


def test_remove_degenerate_and_duplicate_faces():
    v, f = icosphere(1)
    g = np.vstack([f, [[0, 0, 1]], f[:2, [1, 2, 0]]])
    m = Mesh(v, g, normals=np.zeros((3 * len(g), 3)) + [0, 0, 1], normal_faces=np.arange(3 * len(g)).reshape(-1, 3))
    clean, ch = remove_degenerate_faces(m)
    np.testing.assert_array_equal(ch.removed_faces, [len(f)])
    assert clean.n_faces == len(g) - 1 and clean.normal_faces.shape == (len(g) - 1, 3)
    clean2, ch2 = remove_duplicate_faces(clean)
    np.testing.assert_array_equal(ch2.removed_faces, [len(f), len(f) + 1])
    np.testing.assert_array_equal(clean2.faces, f)
    np.testing.assert_array_equal(ch2.kept_faces, np.arange(len(f)))
    assert validate(clean2.vertices, clean2.faces).is_clean


def test_remove_unreferenced_vertices_remaps_attributes():
    v, f = icosphere(1)
    extra = np.vstack([[[7, 7, 7]], v])  # vertex 0 unused now
    m = Mesh(extra, f + 1, colors=np.c_[extra, np.ones(len(extra))] / 10)
    out, ch = remove_unreferenced_vertices(m)
    np.testing.assert_array_equal(out.vertices, v)
    np.testing.assert_array_equal(out.faces, f)
    np.testing.assert_array_equal(out.colors[:, :3], v / 10)
    assert ch.vertex_map[0] == -1 and ch.removed == 1


@settings(deadline=None, max_examples=25)
@given(st.integers(0, 2**31))
def test_orient_faces_restores_outward_winding(seed):
    v, f = torus(16, 8)
    rng = np.random.default_rng(seed)
    flips = rng.random(len(f)) < 0.4
    g = np.where(flips[:, None], f[:, [0, 2, 1]], f)
    m = Mesh(v, g)
    out, ch = orient_faces(m)
    assert ch.consistent and ch.n_components == 1
    assert len(inconsistent_edges(out.faces)) == 0
    # torus normals point away from the tube's core circle
    c = out.vertices[out.faces].mean(axis=1)
    core = np.c_[c[:, :2] / np.linalg.norm(c[:, :2], axis=1, keepdims=True), np.zeros(len(c))]
    assert (np.einsum("ij,ij->i", out.face_normals, c - core) > 0).all()
    np.testing.assert_array_equal(np.sort(ch.flipped_faces), np.flatnonzero(flips))


def test_orient_faces_matches_igl_bfs_orient_and_trimesh():
    v, f = icosphere(2)
    rng = np.random.default_rng(3)
    flips = rng.random(len(f)) < 0.5
    g = np.where(flips[:, None], f[:, [0, 2, 1]], f)
    ours, ch = orient_faces(Mesh(v, g), outward=False)
    ref, _ = igl.bfs_orient(g)
    # both consistent; equal up to a global flip of the component
    same = np.all(np.sort(ours.faces, 1) == np.sort(ref, 1))
    assert same
    nrm_ours, nrm_ref = ours.face_normals, Mesh(v, ref).face_normals
    dots = np.einsum("ij,ij->i", nrm_ours, nrm_ref)
    assert np.allclose(dots, 1.0) or np.allclose(dots, -1.0)
    tm = trimesh.Trimesh(v, g, process=False)
    trimesh.repair.fix_normals(tm)
    outward, _ = orient_faces(Mesh(v, g))
    np.testing.assert_allclose(outward.face_normals, tm.face_normals, atol=1e-12)
    assert _outward(outward).all()


def test_orient_faces_outward_per_closed_component_and_carries_uv_faces():
    v1, f1 = icosphere(1)
    v2, f2 = icosphere(1)
    v = np.vstack([v1, v2 + [5, 0, 0]])
    f = np.vstack([f1[:, ::-1], f2 + len(v1)])  # first sphere inside-out
    uvf = np.arange(3 * len(f)).reshape(-1, 3)
    m = Mesh(v, f, uv=np.zeros((3 * len(f), 2)), uv_faces=uvf)
    out, ch = orient_faces(m)
    assert ch.n_components == 2 and ch.consistent
    np.testing.assert_array_equal(np.sort(ch.flipped_faces), np.arange(len(f1)))
    np.testing.assert_array_equal(out.uv_faces[: len(f1)], uvf[: len(f1)][:, [0, 2, 1]])
    np.testing.assert_array_equal(out.faces[len(f1):], f[len(f1):])


def test_orient_faces_reports_non_orientable_moebius_strip():
    n = 12
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    # a Moebius strip: the band's two edges swap after one turn
    a = np.c_[np.cos(t), np.sin(t), np.zeros(n)]
    w = 0.3 * np.c_[np.cos(t / 2) * np.cos(t), np.cos(t / 2) * np.sin(t), np.sin(t / 2)]
    v = np.vstack([a - w, a + w])
    faces = []
    for i in range(n):
        j = (i + 1) % n
        lo_j, hi_j = (j, j + n) if j else (n, 0)  # the twist: sides swap at the seam
        faces += [[i, lo_j, hi_j], [i, hi_j, i + n]]
    m = Mesh(v, np.array(faces))
    out, ch = orient_faces(m)
    assert not ch.consistent
    assert len(inconsistent_edges(out.faces)) >= 1


def test_repairs_reject_non_mesh_and_bad_arguments():
    v, f = icosphere(0)
    m = Mesh(v, f)
    for fn in (merge_duplicate_vertices, remove_degenerate_faces, remove_duplicate_faces,
               remove_unreferenced_vertices, orient_faces):
        with pytest.raises(TypeError, match="mesh"):
            fn((v, f))
    with pytest.raises(ValueError, match="tolerance"):
        merge_duplicate_vertices(m, tolerance=-1.0)
    with pytest.raises(ValueError, match="area_tolerance"):
        remove_degenerate_faces(m, area_tolerance=np.nan)
    with pytest.raises(ValueError, match="face_ids"):
        remove_faces(m, [len(f)])
    with pytest.raises(TypeError, match="face_ids"):
        remove_faces(m, [0.5])
    with pytest.raises(TypeError, match="outward"):
        orient_faces(m, outward="yes")


def test_repairs_on_empty_mesh():
    m = Mesh.empty()
    assert merge_duplicate_vertices(m)[1].removed == 0
    assert remove_degenerate_faces(m)[0].n_faces == 0
    assert orient_faces(m)[1].consistent
