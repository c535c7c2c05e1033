"""The OBJ files in meshes/ are exactly what meshes/make_meshes.py makes."""

import importlib.util
from pathlib import Path

import numpy as np
import pytest

from cgkit.mesh.io import read_mesh

from ._shape_checks import edge_use, face_normal_agreement, signed_volume, weld

MESHES = Path(__file__).resolve().parents[2] / "meshes"


def _script():
    spec = importlib.util.spec_from_file_location("make_meshes", MESHES / "make_meshes.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _same_obj_text(made, shipped, unit):
    """Line by line, token by token equal, except that a number may differ by one unit in
    its last written decimal: a value the script rounds can sit at a rounding tie, and
    its last bit depends on the machine's floating-point paths (the teapot's
    2.1359375 written as 2.135937 on one machine and 2.135938 on another)."""
    a, b = made.splitlines(), shipped.splitlines()
    assert len(a) == len(b)
    for i, (la, lb) in enumerate(zip(a, b)):
        if la == lb:
            continue
        ta, tb = la.split(), lb.split()
        assert len(ta) == len(tb) and ta[0] == tb[0] and ta[0] in ("v", "vn", "vt"), (i, la, lb)
        for x, y in zip(ta[1:], tb[1:]):
            assert x == y or abs(float(x) - float(y)) <= 1.001 * unit, (i, la, lb)


def test_shipped_meshes_equal_script_output(tmp_path):
    script = _script()
    written = script.main([str(tmp_path)])
    names = sorted(p.name for p in written)
    assert names == sorted(p.name for p in MESHES.glob("*.obj"))
    for name in names:
        _same_obj_text((tmp_path / name).read_text(), (MESHES / name).read_text(), 10.0 ** -script.DECIMALS)


def test_the_shipped_mesh_comparison_allows_only_a_last_digit_tie():
    unit = 1e-6
    _same_obj_text("v 1 2.135938 0\nf 1/1/1 2/2/2 3/3/3\n", "v 1 2.135937 0\nf 1/1/1 2/2/2 3/3/3\n", unit)
    for made in ("v 1 2.135939 0\nf 1/1/1 2/2/2 3/3/3\n", "v 1 2.135937 0\nf 1/1/1 2/2/2 4/3/3\n",
                 "v 1 2.135937 0\n"):
        with pytest.raises(AssertionError):
            _same_obj_text(made, "v 1 2.135937 0\nf 1/1/1 2/2/2 3/3/3\n", unit)


@pytest.mark.parametrize("name", sorted(p.name for p in MESHES.glob("*.obj")))
def test_shipped_mesh_is_small_with_uv_normals_and_outward(name):
    path = MESHES / name
    assert path.stat().st_size < 300 * 1024
    m = read_mesh(path)
    assert m.uv is not None and m.normals is not None
    assert (face_normal_agreement(m) > 0.0).all()
    if name in ("plane.obj", "teapot.obj"):
        return
    assert signed_volume(m.vertices, m.faces) > 0
    _, Fw = weld(m.vertices, m.faces)
    hist, directed = edge_use(Fw)
    assert hist.nonzero()[0].tolist() == [2] and directed == 1  # watertight after welding seams


def test_sdf_blob_vertices_lie_on_the_surface():
    mod = _script()
    m = read_mesh(MESHES / "sdf_blob.obj")
    d = mod.blob_sdf()(m.vertices)
    step = 2.2 / 25
    assert np.abs(d).max() < 0.1 * step
    # outward: the SDF grows along the stored normals
    assert (mod.blob_sdf()(m.vertices + 1e-3 * m.normals) > d).all()
