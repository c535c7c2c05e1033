"""Marching cubes topology: every cube configuration, ambiguities, values at the iso-level."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.ndimage as ndi
from hypothesis import given, settings, strategies as st
from hypothesis.extra.numpy import arrays

from cgkit.implicit import _mc_cube, _mc_tables
from cgkit.implicit.marching_cubes import marching_cubes
from tests.implicit.test_marching_cubes_support import (assert_sound, euler_characteristic,
                                                        has_duplicate_faces, has_duplicate_vertices, is_balanced,
                                                        is_closed_oriented, triangle_areas)


def _embed_configurations(corner_values: np.ndarray) -> np.ndarray:
    """Put each row of 8 corner values in its own cell of a grid padded with -1.

    Cell b sits at nodes 3b + 1 .. 3b + 2 along each axis; the nodes in
    between are -1, so every configuration's positive region is enclosed and
    its surface is closed, independently of the others.
    """
    n_cfg = len(corner_values)
    b = int(np.ceil(n_cfg ** (1 / 3)))
    v = -np.ones((3 * b + 1,) * 3)
    blocks = np.stack(np.unravel_index(np.arange(n_cfg), (b, b, b)), axis=1)
    for c, (dx, dy, dz) in enumerate(_mc_tables.CORNER_OFFSETS):
        v[3 * blocks[:, 0] + 1 + dx, 3 * blocks[:, 1] + 1 + dy, 3 * blocks[:, 2] + 1 + dz] = corner_values[:, c]
    return v


def _random_configurations(draws: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    cases = np.repeat(np.arange(256), draws)
    signs = np.where((cases[:, None] >> np.arange(8)) & 1, 1.0, -1.0)
    return signs * rng.uniform(0.05, 1.0, size=signs.shape)


def test_all_256_configurations_and_ambiguous_variants_are_watertight():
    cfg = _random_configurations(24, seed=0)
    # The same draws decide faces both ways and make the interpolant tunnel or not.
    n_tubes = 0
    for s in cfg:
        case = int(sum(1 << c for c in range(8) if s[c] >= 0))
        bits = _mc_cube.face_bits_kernel(case, s)
        n_tubes += _mc_cube.tunnel_partners_kernel(case * 64 + bits, s, bits, np.empty(4, dtype=np.int64))
    assert n_tubes > 20
    m = marching_cubes(_embed_configurations(cfg))
    assert_sound(m)


def test_separated_and_tunnelled_diagonal_corners():
    # Corners 0 and 7 positive: two caps, or one tube when the interpolant joins them.
    sep = np.array([[0.1, -1, -1, -1, -1, -1, -1, 0.1]])
    tube = np.array([[1.0, -0.1, -0.1, -0.1, -0.1, -0.1, -0.1, 1.0]])
    ms = marching_cubes(_embed_configurations(sep))
    mt = marching_cubes(_embed_configurations(tube))
    for m in (ms, mt):
        assert_sound(m)
    assert euler_characteristic(ms.faces, ms.n_vertices) == 4  # two spheres
    assert euler_characteristic(mt.faces, mt.n_vertices) == 2  # one dumbbell


def test_interior_components_match_the_sampled_trilinear_interpolant():
    g = np.linspace(0.0, 1.0, 33)
    X, Y, Z = np.meshgrid(g, g, g, indexing="ij")
    weights = np.array([(X if dx else 1 - X) * (Y if dy else 1 - Y) * (Z if dz else 1 - Z)
                        for dx, dy, dz in _mc_tables.CORNER_OFFSETS])
    corner_index = [tuple(32 * _mc_tables.CORNER_OFFSETS[c]) for c in range(8)]
    rng = np.random.default_rng(1)
    checked = 0
    while checked < 60:
        s = rng.uniform(-1, 1, 8)
        case = int(sum(1 << c for c in range(8) if s[c] >= 0))
        bits = _mc_cube.face_bits_kernel(case, s)
        if _mc_tables.LOOP_COUNT[case * 64 + bits] < 2:
            continue
        checked += 1
        comp = np.empty(8, dtype=np.int64)
        _mc_cube.interior_components_kernel(s, bits, comp)
        field = np.tensordot(s, weights, 1)
        pos_label, _ = ndi.label(field >= 0)
        neg_label, _ = ndi.label(field < 0)
        label = [pos_label[corner_index[c]] if s[c] >= 0 else -neg_label[corner_index[c]] for c in range(8)]
        for a in range(8):
            for b in range(8):
                assert (comp[a] == comp[b]) == (label[a] == label[b])


nonzero = st.floats(0.01, 1.0).flatmap(lambda x: st.sampled_from([x, -x]))


@settings(deadline=None, max_examples=40)
@given(arrays(np.float64, (4, 4, 3), elements=nonzero))
def test_random_padded_fields_give_closed_manifold_surfaces(inner):
    v = -np.ones((6, 6, 5))
    v[1:5, 1:5, 1:4] = inner
    assert_sound(marching_cubes(v))


@settings(deadline=None, max_examples=40)
@given(arrays(np.int64, (4, 4, 4), elements=st.integers(-2, 2)), st.sampled_from([0, 1]))
def test_integer_quantized_fields_have_no_holes_or_degenerate_triangles(inner, level):
    # Many values sit exactly at the level: vertices merge on nodes. Pinches may make edges
    # non-manifold (the level set is), but there are no holes, duplicates or zero-area faces.
    v = -np.ones((6, 6, 6), dtype=np.int64)
    v[1:5, 1:5, 1:5] = inner
    m = marching_cubes(v, level=level)
    assert is_balanced(m.faces, m.n_vertices)
    assert not has_duplicate_faces(m.faces) and not has_duplicate_vertices(m.vertices)
    if m.n_faces:
        assert triangle_areas(m.vertices, m.faces).min() > 0


def test_one_node_thick_layer_at_the_level_cancels_to_one_closed_surface():
    # Found by hypothesis: at-level nodes between the padding and two inner negative nodes.
    v = -np.ones((6, 6, 6))
    v[1:5, 1:5, 1:5] = 0.0
    v[1:3, 3, 2] = -1.0
    m = marching_cubes(v)
    assert is_balanced(m.faces, m.n_vertices)
    assert not has_duplicate_faces(m.faces)
    assert triangle_areas(m.vertices, m.faces).min() > 0


def test_sphere_with_radius_on_grid_nodes_is_sound():
    i = np.arange(15) - 7.0
    X, Y, Z = np.meshgrid(i, i, i, indexing="ij")
    f = np.sqrt(X**2 + Y**2 + Z**2) - 5.0  # (±5, 0, 0), (±3, ±4, 0), ... lie exactly on the level
    assert (f == 0).sum() == 30
    m = marching_cubes(f)
    assert_sound(m)
    assert euler_characteristic(m.faces, m.n_vertices) == 2
    # Each at-level node carries exactly one vertex.
    on_node = np.all(m.vertices == np.round(m.vertices), axis=1)
    assert on_node.sum() == 30


def test_plane_lying_on_a_grid_plane():
    n = 9
    i = np.arange(n, dtype=float)
    X, Y, Z = np.meshgrid(i, i, i, indexing="ij")
    m = marching_cubes(Z - 4.0)
    assert m.n_vertices == n * n and m.n_faces == 2 * (n - 1) ** 2
    assert np.all(m.vertices[:, 2] == 4.0)
    assert triangle_areas(m.vertices, m.faces).min() == pytest.approx(0.5)
    assert not has_duplicate_faces(m.faces)
    assert np.allclose(m.normals, [0, 0, 1])


def test_face_decider_tie_is_resolved_once():
    # Every face value product ties (|s| = 1 everywhere), the hardest case for the decider.
    checker = np.array([[1.0 if bin(c).count("1") % 2 == 0 else -1.0 for c in range(8)]])
    for cfg in (checker, -checker):
        m = marching_cubes(_embed_configurations(cfg))
        assert_sound(m)
    i = np.arange(6)
    X, Y, Z = np.meshgrid(i, i, i, indexing="ij")
    board = np.where((X + Y + Z) % 2 == 0, 1.0, -1.0)
    board[[0, -1]] = board[:, [0, -1]] = board[:, :, [0, -1]] = -1.0
    m = marching_cubes(board)
    assert is_closed_oriented(m.faces, m.n_vertices) and not has_duplicate_faces(m.faces)
