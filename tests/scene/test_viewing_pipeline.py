import numpy as np
import pytest

from cgkit.scene.viewing_pipeline import CUBE_EDGES, CUBE_VERTICES, draw_wireframe, viewing_pipeline
from cgkit.transform import Camera


def test_cube_topology():
    assert CUBE_VERTICES.shape == (8, 3) and CUBE_EDGES.shape == (12, 2)


def test_stages_are_consistent():
    cam = Camera(eye=(0, 0, 5), target=(0, 0, 0), up=(0, 1, 0), fov_y=np.pi / 2, near=1, far=10)
    s = viewing_pipeline(CUBE_VERTICES, cam, np.eye(4), 100, 100)
    np.testing.assert_allclose(s.ndc, s.clip[:, :3] / s.clip[:, 3:])
    np.testing.assert_allclose(s.clip[:, 3], -s.camera[:, 2])  # w = -z_camera
    # front face z = 1 lies 4 units away: x_ndc = 1/4 (fov 90 degrees); screen x = 50 + 50/4
    front = CUBE_VERTICES[:, 2] == 1
    np.testing.assert_allclose(np.abs(s.ndc[front, 0]), 0.25)
    np.testing.assert_allclose(sorted(set(np.round(s.screen[front, 0], 9))), [37.5, 62.5])


def test_behind_camera_is_rejected():
    cam = Camera(eye=(0, 0, 0.5), target=(0, 0, -1), up=(0, 1, 0))
    with pytest.raises(ValueError, match="behind the camera"):
        viewing_pipeline(CUBE_VERTICES, cam, np.eye(4), 10, 10)


def test_wireframe_coverage_of_a_horizontal_line():
    img = draw_wireframe(np.array([[0.0, 2.5], [10.0, 2.5]]), [(0, 1)], 10, 5, line_width=1.0)
    np.testing.assert_allclose(img[2], 1.0)  # pixel centers on the line
    np.testing.assert_allclose(img[1], 0.0)  # one pixel away: 1/2 + 1/2 - 1 = 0
