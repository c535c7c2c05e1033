import numpy as np
import pytest

from cgkit.transform import (
    add_homogeneous, dehomogenize, is_point, is_vector, midpoint, subtract_homogeneous, to_point, to_vector,
)


def test_points_and_vectors_have_w_one_and_zero():
    np.testing.assert_array_equal(to_point([1, 2, 3]), [1, 2, 3, 1])
    np.testing.assert_array_equal(to_vector([[1, 2]]), [[1, 2, 0]])
    assert is_point(to_point([1, 2, 3])) and is_vector(to_vector([1, 2, 3]))


def test_course_point_vector_algebra():
    p, q = to_point([1, 2, 3]), to_point([4, 6, 3])
    v = subtract_homogeneous(q, p)  # point - point = vector
    np.testing.assert_array_equal(v, [3, 4, 0, 0])
    np.testing.assert_array_equal(add_homogeneous(p, v), q)  # point + vector = point
    np.testing.assert_array_equal(add_homogeneous(v, v), [6, 8, 0, 0])  # vector + vector = vector
    np.testing.assert_array_equal(subtract_homogeneous(q, v), p)  # point - vector = point
    # a point with w = 2 is the same point: the algebra normalizes first
    np.testing.assert_array_equal(add_homogeneous([2, 4, 6, 2], v), q)


def test_point_plus_point_rejected_midpoint_explicit():
    p, q = to_point([0, 0, 0]), to_point([2, 4, 6])
    with pytest.raises(ValueError, match="point \\+ point"):
        add_homogeneous(p, q)
    np.testing.assert_array_equal(midpoint(p, q), [1, 2, 3, 1])
    with pytest.raises(ValueError, match="`q` must be a point"):
        midpoint(p, to_vector([1, 0, 0]))
    with pytest.raises(ValueError, match="vector - point"):
        subtract_homogeneous(to_vector([1, 0, 0]), p)


def test_dehomogenize_divides_and_rejects_w_zero():
    np.testing.assert_array_equal(dehomogenize([[2, 4, 6, 2], [1, 1, 1, -1]]), [[1, 2, 3], [-1, -1, -1]])
    np.testing.assert_array_equal(dehomogenize([3, 6, 3]), [1, 2])
    with pytest.raises(ValueError, match="`h` has w = 0"):
        dehomogenize([1, 2, 3, 0])
