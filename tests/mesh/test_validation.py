import numpy as np
import pytest

from cgkit.mesh import Mesh, ValidationReport, duplicate_faces, validate
from tests.mesh._mesh_cases import icosphere, torus


def test_clean_closed_mesh_reports_nothing():
    v, f = icosphere(2)
    r = validate(v, f)
    assert isinstance(r, ValidationReport)
    assert r.is_valid and r.is_clean and r.is_manifold and r.is_watertight
    assert r.problems() == {} and r.boundary_loops == []
    assert str(r).endswith("clean")


def test_each_problem_is_reported_by_index():
    v, f = icosphere(1)
    n = len(v)
    v = np.vstack([v, [[9, 9, 9], [np.nan, 0, 0], [np.inf, 1, 1]]])  # n unreferenced, n+1, n+2 non-finite
    extra = np.array([
        [0, 0, 1],            # repeated index: degenerate
        f[3, [1, 2, 0]],      # the same triangle as face 3, rotated: duplicate
        f[4, ::-1],           # face 4 reversed: duplicate and inconsistent on its edges
        [0, 1, n + 7],        # out of range
        [0, -1, 2],           # negative index: out of range
        [0, 1, n + 1],        # on a non-finite vertex
    ])
    g = np.vstack([f, extra])
    r = validate(v, g)
    F = len(f)
    np.testing.assert_array_equal(r.faces_out_of_range, [F + 3, F + 4])
    np.testing.assert_array_equal(r.nonfinite_vertices, [n + 1, n + 2])
    np.testing.assert_array_equal(r.degenerate_faces, [F])
    np.testing.assert_array_equal(r.duplicate_faces, [F + 1, F + 2])
    np.testing.assert_array_equal(r.unreferenced_vertices, [n, n + 2])
    assert len(r.non_manifold_edges) > 0          # three faces on the edges of faces 3 and 4
    assert not r.is_valid and not r.is_clean and not r.is_manifold
    assert "faces out of range" in str(r)


def test_zero_area_and_sliver_faces():
    v = np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0], [0.5, 1e-9, 0]], float)
    f = np.array([[0, 1, 3], [0, 2, 1], [0, 1, 4]])  # fine, collinear, thin but real
    r = validate(v, f)
    np.testing.assert_array_equal(r.degenerate_faces, [1])
    r = validate(v, f, area_tolerance=1e-6)
    np.testing.assert_array_equal(r.degenerate_faces, [1, 2])


def test_non_manifold_vertex_and_boundary_loops():
    bowtie = np.array([[0, 1, 2], [0, 3, 4]])
    v = np.random.default_rng(0).random((5, 3))
    r = validate(v, bowtie)
    np.testing.assert_array_equal(r.non_manifold_vertices, [0])
    assert r.is_valid and not r.is_manifold and not r.is_watertight
    assert len(r.boundary_loops) >= 1


def test_inconsistent_winding_is_reported():
    v, f = torus(12, 6)
    g = f.copy()
    g[[2, 7]] = g[[2, 7], ::-1]
    r = validate(v, g)
    assert len(r.inconsistent_edges) == 6
    assert r.problems() == {"inconsistent_edges": 6}


def test_duplicate_faces_ignores_order_and_winding():
    np.testing.assert_array_equal(duplicate_faces([[0, 1, 2], [1, 2, 3], [2, 0, 1], [1, 0, 2]]), [2, 3])
    assert duplicate_faces(np.zeros((0, 3), int)).shape == (0,)


def test_mesh_validation_property():
    v, f = icosphere(1)
    m = Mesh(np.vstack([v, [[5, 5, 5]]]), np.vstack([f, f[:1]]))
    r = m.validation
    np.testing.assert_array_equal(r.unreferenced_vertices, [len(v)])
    np.testing.assert_array_equal(r.duplicate_faces, [len(f)])
    assert m.validation is r


def test_empty_arrays_validate():
    r = validate(np.zeros((0, 3)), np.zeros((0, 3), int))
    assert r.is_valid and r.is_clean and not r.is_watertight
    r = validate(np.zeros((2, 3)), [])
    np.testing.assert_array_equal(r.unreferenced_vertices, [0, 1])


def test_validate_rejects_bad_shapes():
    with pytest.raises(ValueError, match="vertices"):
        validate(np.zeros((3, 2)), [[0, 1, 2]])
    with pytest.raises(ValueError, match="faces"):
        validate(np.zeros((3, 3)), [[0, 1]])
    with pytest.raises(TypeError, match="faces"):
        validate(np.zeros((3, 3)), [[0, 1, 1.5]])
    with pytest.raises(ValueError, match="area_tolerance"):
        validate(np.zeros((3, 3)), [[0, 1, 2]], area_tolerance=-1)
