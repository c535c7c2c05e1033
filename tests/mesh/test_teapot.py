import numpy as np
import pytest

from cgkit.mesh.bezier_patch import bezier_patch_normals
from cgkit.mesh.teapot import teapot, teapot_control_nets

from ._shape_checks import edge_use, face_normal_agreement, signed_volume, weld


def test_teapot_data_shape_and_symmetry():
    nets = teapot_control_nets(y_up=False)
    assert nets.shape == (32, 4, 4, 3)
    pts = np.unique(nets.reshape(-1, 3), axis=0)
    # The teapot is symmetric under y -> -y in its own z-up frame.
    mirrored = np.unique(pts * [1, -1, 1], axis=0)
    np.testing.assert_array_equal(mirrored, pts)
    np.testing.assert_array_equal(teapot_control_nets(y_up=True)[..., 1], nets[..., 2])


@pytest.mark.parametrize("resolution", [4, 8])
def test_teapot_outward_consistent_and_known_boundary(resolution):
    m = teapot(resolution)
    assert m.n_vertices == 32 * (resolution + 1) ** 2
    # 8 patches collapse one side (lid knob, bottom): one triangle per quad there.
    assert m.n_faces == 32 * 2 * resolution ** 2 - 8 * resolution
    assert signed_volume(m.vertices, m.faces) > 0
    # Positive everywhere; lowest at the sharply bent spout tip of a coarse tessellation.
    assert (face_normal_agreement(m) > 0.0).all()
    assert np.median(face_normal_agreement(m)) > 0.99
    _, Fw = weld(m.vertices, m.faces, tol=1e-9)
    hist, directed = edge_use(Fw)
    assert directed == 1  # consistently oriented across patches
    # Open along the lid/rim gap (2 loops of 4r edges) and the spout and handle ends (4 loops of 2r).
    assert hist[1] == 16 * resolution
    assert hist.nonzero()[0].tolist() == [1, 2]


def test_teapot_bounds_and_up_axis():
    m = teapot(6)
    lo, hi = m.vertices.min(0), m.vertices.max(0)
    np.testing.assert_allclose([lo[1], hi[1]], [0.0, 3.15], atol=1e-12)
    np.testing.assert_allclose([lo[0], lo[2], hi[2]], [-3.0, -2.0, 2.0], atol=1e-12)
    mz = teapot(6, y_up=False)
    np.testing.assert_allclose(mz.vertices[:, 2].max(), 3.15, atol=1e-12)


def test_teapot_lid_knob_and_bottom_normals():
    m = teapot(4)
    top = m.vertices[:, 1] == m.vertices[:, 1].max()
    np.testing.assert_allclose(m.normals[top], np.tile([0, 1.0, 0], (top.sum(), 1)), atol=1e-12)
    bottom = np.linalg.norm(m.vertices, axis=1) < 1e-12
    np.testing.assert_allclose(m.normals[bottom], np.tile([0, -1.0, 0], (bottom.sum(), 1)), atol=1e-12)
    nets = teapot_control_nets()
    _, valid = bezier_patch_normals(nets[20].swapaxes(0, 1), np.linspace(0, 1, 5), np.linspace(0, 1, 5))
    assert valid.all()


def test_teapot_rejects_resolution():
    with pytest.raises(ValueError, match="resolution"):
        teapot(0)
