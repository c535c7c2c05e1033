import igl
import numpy as np
import pytest
import scipy.sparse as sp
import trimesh
from hypothesis import given, settings, strategies as st

from cgkit.mesh import (
    Mesh, boundary_edges, boundary_loops, boundary_vertices, edge_face_adjacency, edge_face_counts, edges,
    euler_characteristic, face_adjacency, face_components, genus, half_edges, inconsistent_edges,
    is_edge_manifold, is_vertex_manifold, non_manifold_edges, non_manifold_vertices, unique_edges,
    vertex_adjacency, vertex_components, vertex_face_adjacency,
)
from tests.mesh._mesh_cases import bumpy_grid, generated, icosphere, torus

GENERATED = generated()
GEN_IDS = [g[0] for g in GENERATED]


def _open_sphere():
    """An icosphere with two holes (a cap cut at each pole)."""
    v, f = icosphere(2)
    z = v[f].mean(axis=1)[:, 2]
    return v, f[np.abs(z) < 0.8]


def _same_partition(a, b):
    a, b = np.asarray(a), np.asarray(b)
    pairs = np.unique(np.stack([a, b], 1), axis=0)
    return len(pairs) == len(np.unique(a)) == len(np.unique(b))


def _canonical_cycle(loop):
    loop = list(loop)
    k = int(np.argmin(loop))
    fwd = loop[k:] + loop[:k]
    rev = [fwd[0]] + fwd[1:][::-1]
    return tuple(min(fwd, rev))


# -- cross-checks ---------------------------------------------------------------

@pytest.mark.parametrize("case", GENERATED, ids=GEN_IDS)
def test_edges_matches_igl_and_trimesh(case):
    _, v, f = case
    e = edges(f)
    ref = np.unique(np.sort(igl.edges(f), axis=1), axis=0)
    np.testing.assert_array_equal(e, ref)
    np.testing.assert_array_equal(e, np.unique(trimesh.Trimesh(v, f, process=False).edges_unique, axis=0))


@pytest.mark.parametrize("case", GENERATED, ids=GEN_IDS)
def test_unique_edges_face_edges_index_the_half_edges(case):
    _, _, f = case
    e, fe = unique_edges(f)
    np.testing.assert_array_equal(e[fe.ravel()], np.sort(half_edges(f), axis=1))
    assert edge_face_counts(f).sum() == 3 * len(f)


@pytest.mark.parametrize("case", GENERATED, ids=GEN_IDS)
def test_vertex_adjacency_matches_igl(case):
    _, v, f = case
    a = vertex_adjacency(f, n_vertices=len(v))
    ref = igl.adjacency_matrix(f)
    assert isinstance(a, sp.csr_matrix) and a.shape == (len(v), len(v))
    assert (a != (ref != 0).astype(np.int64)).nnz == 0


@pytest.mark.parametrize("case", GENERATED, ids=GEN_IDS)
def test_vertex_face_adjacency_matches_igl(case):
    _, v, f = case
    a = vertex_face_adjacency(f, n_vertices=len(v))
    vf, ni = igl.vertex_triangle_adjacency(f, len(v))
    for i in range(len(v)):
        np.testing.assert_array_equal(np.sort(a[i].indices), np.sort(vf[ni[i]:ni[i + 1]]))


@pytest.mark.parametrize("case", GENERATED, ids=GEN_IDS)
def test_face_adjacency_matches_trimesh(case):
    _, v, f = case
    a = face_adjacency(f).tocoo()
    ours = np.unique(np.sort(np.stack([a.row, a.col], 1), axis=1), axis=0)
    ref = np.unique(np.sort(trimesh.Trimesh(v, f, process=False).face_adjacency, axis=1), axis=0)
    np.testing.assert_array_equal(ours, ref)


def test_edge_face_adjacency_incidence():
    v, f = torus()
    a = edge_face_adjacency(f)
    assert a.shape == (len(edges(f)), len(f))
    np.testing.assert_array_equal(np.asarray(a.sum(axis=0)).ravel(), 3)
    np.testing.assert_array_equal(np.asarray(a.sum(axis=1)).ravel(), edge_face_counts(f))


@pytest.mark.parametrize("mesh", [_open_sphere, lambda: bumpy_grid(8)], ids=["two_holes", "grid"])
def test_boundary_loops_matches_igl(mesh):
    v, f = mesh()
    ours = boundary_loops(f)
    ref = igl.boundary_loop_all(f)
    assert sorted(map(_canonical_cycle, ours)) == sorted(map(_canonical_cycle, ref))
    for loop in ours:  # consecutive vertices are boundary half-edges, in face direction
        he = set(map(tuple, boundary_edges(f)))
        assert all((a, b) in he for a, b in zip(loop, np.roll(loop, -1)))


def test_boundary_edges_matches_trimesh():
    v, f = _open_sphere()
    tm = trimesh.Trimesh(v, f, process=False)
    idx = trimesh.grouping.group_rows(tm.edges_sorted, require_count=1)
    np.testing.assert_array_equal(np.unique(np.sort(boundary_edges(f), 1), axis=0),
                                  np.unique(tm.edges_sorted[idx], axis=0))
    mask = boundary_vertices(f, n_vertices=len(v))
    np.testing.assert_array_equal(np.flatnonzero(mask), np.unique(tm.edges_sorted[idx]))


@pytest.mark.parametrize("case", GENERATED, ids=GEN_IDS)
def test_manifoldness_matches_igl(case):
    _, v, f = case
    assert is_edge_manifold(f) == bool(igl.is_edge_manifold(f)[0])
    assert is_vertex_manifold(f) == bool(igl.is_vertex_manifold(f).all())


def test_non_manifold_cases_match_igl():
    fan = np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4]])          # three faces on edge (0, 1)
    bowtie = np.array([[0, 1, 2], [0, 3, 4]])                  # two fans joined at vertex 0
    np.testing.assert_array_equal(non_manifold_edges(fan), [[0, 1]])
    assert not is_edge_manifold(fan) and not igl.is_edge_manifold(fan)[0]
    assert len(non_manifold_vertices(fan)) == 0 and igl.is_vertex_manifold(fan).all()
    np.testing.assert_array_equal(non_manifold_vertices(bowtie), [0])
    np.testing.assert_array_equal(np.flatnonzero(~igl.is_vertex_manifold(bowtie)), [0])
    # two tetrahedra sharing one vertex: closed, edge-manifold, vertex 0 non-manifold
    tet = np.array([[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]])
    two = np.vstack([tet, np.where(tet == 0, 0, tet + 3)])
    np.testing.assert_array_equal(non_manifold_vertices(two), [0])
    np.testing.assert_array_equal(np.flatnonzero(~igl.is_vertex_manifold(two)), [0])


@pytest.mark.parametrize("case", GENERATED, ids=GEN_IDS)
def test_euler_characteristic_matches_igl_and_trimesh(case):
    _, v, f = case
    chi = euler_characteristic(f)
    assert chi == igl.euler_characteristic(f)
    assert chi == trimesh.Trimesh(v, f, process=False).euler_number


def test_genus_of_known_surfaces():
    v, s = icosphere(2)
    _, t = torus()
    assert euler_characteristic(s) == 2 and genus(s) == 0
    assert euler_characteristic(t) == 0 and genus(t) == 1
    both = np.vstack([s, t + len(v)])
    assert genus(both) == 1 and face_components(both)[0] == 2
    _, f = _open_sphere()
    assert genus(f) == 0 and len(boundary_loops(f)) == 2     # a cylinder: chi = 0
    holed_torus = t[1:]
    assert genus(holed_torus) == 1 and euler_characteristic(holed_torus) == -1
    tm = trimesh.Trimesh(*torus(), process=False)
    assert tm.euler_number == 0


@pytest.mark.parametrize("connectivity", ["edge", "vertex"])
def test_face_components_match_igl_and_trimesh(connectivity):
    v1, f1 = icosphere(1)
    v2, f2 = torus(12, 6)
    bowtie_extra = np.array([[0, len(v1) + len(v2), len(v1) + len(v2) + 1]])  # shares only vertex 0
    f = np.vstack([f1, f2 + len(v1), bowtie_extra])
    count, labels = face_components(f, connectivity=connectivity)
    if connectivity == "edge":
        ref_count, ref = igl.facet_components(f)
        assert count == ref_count == 3
        assert _same_partition(labels, ref)
    else:
        assert count == 2
        comps = trimesh.graph.connected_components(edges(f), nodes=np.arange(f.max() + 1))
        vl = np.empty(f.max() + 1, int)
        for k, c in enumerate(comps):
            vl[c] = k
        assert _same_partition(labels, vl[f[:, 0]])
    assert labels[0] == 0  # numbered by first appearance


def test_vertex_components_match_igl():
    v1, f1 = icosphere(1)
    _, f2 = torus(12, 6)
    f = np.vstack([f1, f2 + len(v1)])
    n = f.max() + 3  # two isolated vertices at the end
    count, labels = vertex_components(f, n_vertices=n)
    assert count == 4
    assert _same_partition(labels[: f.max() + 1], igl.vertex_components(f))
    assert len({labels[-1], labels[-2]}) == 2


def test_inconsistent_edges_found():
    v, f = icosphere(1)
    assert len(inconsistent_edges(f)) == 0
    g = f.copy()
    g[5] = g[5, ::-1]
    bad = inconsistent_edges(g)
    np.testing.assert_array_equal(bad, np.unique(np.sort(half_edges(f[5:6]), 1), axis=0))


# -- properties --------------------------------------------------------------

@settings(deadline=None, max_examples=30)
@given(st.integers(0, 2**31), st.floats(0.1, 0.9))
def test_random_face_subsets_agree_with_igl(seed, keep):
    _, f = icosphere(2)
    rng = np.random.default_rng(seed)
    sub = f[rng.random(len(f)) < keep]
    if len(sub) == 0:
        return
    assert euler_characteristic(sub) == len(np.unique(sub)) - len(edges(sub)) + len(sub)
    ref_e = np.unique(np.sort(igl.edges(sub), 1), axis=0)
    np.testing.assert_array_equal(edges(sub), ref_e)
    count, labels = face_components(sub)
    ref_count, ref = igl.facet_components(sub)
    assert count == ref_count and _same_partition(labels, ref)
    # boundary half-edges chain into loops that use each exactly once
    loops = boundary_loops(sub)
    assert sum(len(lp) for lp in loops) == len(boundary_edges(sub))


# -- empty inputs and rejections --------------------------------------------------

def test_empty_faces_give_empty_results():
    f = np.zeros((0, 3), int)
    assert edges(f).shape == (0, 2) and unique_edges(f)[1].shape == (0, 3)
    assert vertex_adjacency(f, n_vertices=3).shape == (3, 3)
    assert vertex_face_adjacency(f, n_vertices=3).shape == (3, 0)
    assert face_adjacency(f).shape == (0, 0)
    assert boundary_loops(f) == [] and boundary_edges(f).shape == (0, 2)
    count, labels = face_components(f)
    assert count == 0 and labels.shape == (0,)
    assert vertex_components(f, n_vertices=2)[0] == 2
    assert euler_characteristic(f) == 0
    assert non_manifold_vertices(f).shape == (0,) and inconsistent_edges(f).shape == (0, 2)


@pytest.mark.parametrize("fn", [edges, boundary_loops, euler_characteristic, face_adjacency, genus,
                                non_manifold_vertices, inconsistent_edges])
def test_topology_rejects_bad_faces(fn):
    with pytest.raises(ValueError, match="faces"):
        fn(np.zeros((4, 4), int))
    with pytest.raises(ValueError, match="faces"):
        fn(np.array([[0, 1, -2]]))
    with pytest.raises(TypeError, match="faces"):
        fn(np.array([[0, 1, 2.5]]))


def test_adjacency_rejects_small_n_vertices():
    with pytest.raises(ValueError, match="n_vertices"):
        vertex_adjacency([[0, 1, 5]], n_vertices=3)


def test_genus_rejects_non_manifold():
    with pytest.raises(ValueError, match="faces"):
        genus(np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4]]))


def test_face_components_rejects_unknown_connectivity():
    with pytest.raises(ValueError, match="connectivity"):
        face_components([[0, 1, 2]], connectivity="corner")


def test_mesh_topology_properties_use_the_functions():
    v, f = _open_sphere()
    m = Mesh(v, f)
    np.testing.assert_array_equal(m.edges, edges(f))
    np.testing.assert_array_equal(m.face_edges, unique_edges(f)[1])
    assert (m.vertex_adjacency != vertex_adjacency(f, n_vertices=len(v))).nnz == 0
    assert m.vertex_faces.shape == (len(v), len(f)) and m.face_adjacency.shape == (len(f), len(f))
    assert m.edge_faces.shape == (len(m.edges), len(f))
    assert len(m.boundary_loops) == 2 and m.euler_characteristic == euler_characteristic(f)
    assert m.is_edge_manifold and not m.is_watertight
    assert Mesh(*icosphere(1)).is_watertight
    assert m.edges is m.edges
