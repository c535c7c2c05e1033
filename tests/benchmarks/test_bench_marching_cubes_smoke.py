"""Smoke test: the marching-cubes benchmark runs end to end on tiny grids."""

from __future__ import annotations

import json

from benchmarks import bench_marching_cubes


def test_bench_marching_cubes_quick(tmp_path):
    tables = bench_marching_cubes.main(["--quick", "--out", str(tmp_path)])
    assert [t.name for t in tables] == ["marching_cubes", "marching_cubes_refine"]
    rows = json.loads((tmp_path / "marching_cubes.json").read_text())["rows"]
    cgkit = [r for r in rows if r["candidate"] == "cgkit"]
    assert cgkit and all(r["met"] in ("yes", "NO") for r in cgkit)
    # Every candidate meshes the same field with the same number of vertices.
    for r in rows:
        same = [q["vertices"] for q in rows if (q["field"], q["n"], q["dtype"]) == (r["field"], r["n"], r["dtype"])]
        assert len(set(same)) == 1
    assert (tmp_path / "marching_cubes_refine.md").exists()
