"""Every implicit-surface demo runs small and headless."""

import importlib.util
from pathlib import Path

DEMOS = Path(__file__).resolve().parents[2] / "demos"


def _load(name):
    spec = importlib.util.spec_from_file_location(name, DEMOS / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_csg_demo(tmp_path):
    mesh = _load("implicit_csg").main(["--resolution", "32", "--out", str(tmp_path)])
    assert mesh.n_faces > 0 and (tmp_path / "implicit_csg.ply").stat().st_size > 0


def test_fractals_demo(tmp_path):
    mesh = _load("implicit_fractals").main(["--size", "40", "--menger-resolution", "27", "--menger-iterations", "2",
                                          "--out", str(tmp_path)])
    assert mesh.n_faces > 0
    assert (tmp_path / "mandelbrot.png").exists() and (tmp_path / "julia.png").exists()


def test_level_set_demo():
    # 25 samples: the same level-set grid (hence the same fused kernel) as test_level_set.py
    mesh = _load("implicit_level_set").main(["--n", "25"])
    assert mesh.n_faces > 0
