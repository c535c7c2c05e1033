import subprocess
import sys

import numpy as np

from cgkit.cli import main
from cgkit.image import load_image


def test_transforms_command_writes_the_wireframe(tmp_path, capsys):
    out = tmp_path / "cube.png"
    assert main(["transforms", "--out", str(out), "--width", "64", "--height", "48"]) == 0
    img = load_image(out)
    assert img.shape == (48, 64)
    assert 0.02 < (img > 0.5).mean() < 0.5  # lines drawn, not a blank or full image
    text = capsys.readouterr().out
    assert "M_projection" in text and "screen" in text


def test_console_script_module_runs():
    r = subprocess.run([sys.executable, "-m", "cgkit.cli", "--help"], capture_output=True, text=True)
    assert r.returncode == 0 and "transforms" in r.stdout
