import runpy
from pathlib import Path

import numpy as np

from cgkit.image import load_image

DEMO = Path(__file__).resolve().parents[2] / "demos" / "viewing_pipeline.py"


def test_viewing_pipeline_demo_runs(tmp_path):
    mod = runpy.run_path(str(DEMO))
    out = mod["main"](str(tmp_path / "w.png"), 80, 60)
    img = load_image(out)
    assert img.shape == (60, 80) and img.max() == 1.0 and img.mean() < 0.5
