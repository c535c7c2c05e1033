"""demos/pyvista_view.py renders headless (in its own process: see PITFALLS.md)."""

import subprocess
import sys
from pathlib import Path

import imageio.v3 as iio
import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.opengl
@pytest.mark.parametrize("mesh, extra", [("teapot.obj", ["--checker"]), ("sdf_blob.obj", [])])
def test_pyvista_view_renders_png_off_screen(tmp_path, mesh, extra):
    out = tmp_path / "view.png"
    cmd = [sys.executable, str(ROOT / "demos" / "pyvista_view.py"), str(ROOT / "meshes" / mesh),
           "--off-screen", "--output", str(out), "--size", "160", "120", *extra]
    proc = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=180)
    assert proc.returncode == 0, proc.stderr
    img = iio.imread(out)
    assert img.shape[:2] == (120, 160)
    rgb = img[..., :3].astype(np.int64)
    background = rgb[0, 0]
    covered = (np.abs(rgb - background).sum(axis=-1) > 30).mean()
    assert 0.05 < covered < 0.95  # the mesh is in view and does not fill the frame
    assert rgb.std() > 10.0  # shaded, not a flat colour
