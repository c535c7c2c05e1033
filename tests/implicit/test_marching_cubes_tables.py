"""The programmatically built marching-cubes tables."""

from __future__ import annotations

import numpy as np
import pytest

from cgkit.implicit import _mc_cube
from cgkit.implicit import _mc_tables as T


def _crossed_edges(case):
    return {e for e in range(12) if ((case >> int(T.EDGE_CORNERS[e, 0])) & 1) != ((case >> int(T.EDGE_CORNERS[e, 1])) & 1)}


def test_cube_geometry_tables_are_consistent():
    for e in range(12):
        lo, hi = T.EDGE_CORNERS[e]
        assert np.array_equal(T.CORNER_OFFSETS[hi] - T.CORNER_OFFSETS[lo], np.eye(3, dtype=int)[T.EDGE_AXIS[e]])
    faces_of_edge = {e: 0 for e in range(12)}
    for f in range(6):
        corners = T.FACE_CORNERS[f]
        assert np.all(T.CORNER_OFFSETS[corners, f // 2] == f % 2)
        for m in range(4):
            assert set(T.EDGE_CORNERS[T.FACE_EDGES[f, m]]) == {corners[m], corners[(m + 1) % 4]}
            faces_of_edge[int(T.FACE_EDGES[f, m])] += 1
    assert set(faces_of_edge.values()) == {2}


def test_ambiguous_faces_are_those_with_alternating_signs():
    assert T.CASE_AMBIGUOUS_FACES[0] == 0 and T.CASE_AMBIGUOUS_FACES[255] == 0
    assert T.CASE_AMBIGUOUS_FACES[0b00001001] == 1 << 4  # corners 0 and 3: the z = 0 face
    counts = np.array([bin(int(m)).count("1") for m in T.CASE_AMBIGUOUS_FACES])
    assert counts.max() == 6 and counts[0b10010110] == 6 and counts[0b01101001] == 6


@pytest.mark.parametrize("case", range(256))
def test_loops_cover_each_crossed_edge_once_for_every_decider_choice(case):
    amb = int(T.CASE_AMBIGUOUS_FACES[case])
    for bits in range(64):
        if bits & ~amb:
            continue
        idx = case * 64 + bits
        loops = [list(T.LOOP_EDGES[idx, T.LOOP_START[idx, li]:T.LOOP_START[idx, li] + T.LOOP_LEN[idx, li]])
                 for li in range(T.LOOP_COUNT[idx])]
        edges = [e for loop in loops for e in loop]
        assert sorted(edges) == sorted(_crossed_edges(case))
        assert all(len(loop) >= 3 for loop in loops)


def test_complementary_cases_give_reversed_loops():
    # Swapping inside and outside swaps which diagonal the decider connects.
    for case in range(256):
        amb = int(T.CASE_AMBIGUOUS_FACES[case])
        for bits in range(64):
            if bits & ~amb:
                continue
            a = {(l[m], l[(m + 1) % len(l)]) for l, _ in T.trace_loops(case, bits) for m in range(len(l))}
            b = {(l[(m + 1) % len(l)], l[m]) for l, _ in T.trace_loops(255 - case, amb & ~bits)
                 for m in range(len(l))}
            assert a == b


def test_single_corner_triangle_faces_the_positive_corner():
    mid = {e: 0.5 * (T.CORNER_OFFSETS[T.EDGE_CORNERS[e, 0]] + T.CORNER_OFFSETS[T.EDGE_CORNERS[e, 1]])
           for e in range(12)}
    for c in range(8):
        (loop, center), = T.trace_loops(1 << c, 0)
        p = [mid[e] for e in loop]
        normal = np.cross(p[1] - p[0], p[2] - p[0])
        assert np.dot(normal, T.CORNER_OFFSETS[c] - p[0]) > 0


def test_table_counts_match_the_triangle_generator():
    pos = np.full((12, 3), 0.5)
    tris = np.empty((_mc_cube.MAX_TRIS, 3), dtype=np.int64)
    extra = np.empty((_mc_cube.MAX_EXTRA, 3))
    partner = np.full(4, -1, dtype=np.int64)
    for idx in range(256 * 64):
        nt, nx = _mc_cube.cube_triangles_kernel(idx, partner, pos, tris, extra)
        assert (nt, nx) == (T.TRI_COUNT[idx], T.EXTRA_COUNT[idx])
        assert nx == T.LOOP_CENTER[idx].sum()
        expected = sum(T.LOOP_LEN[idx, li] - (0 if T.LOOP_CENTER[idx, li] else 2) for li in range(T.LOOP_COUNT[idx]))
        assert nt == expected


def test_tables_are_read_only():
    with pytest.raises(ValueError):
        T.LOOP_EDGES[0, 0] = 1
