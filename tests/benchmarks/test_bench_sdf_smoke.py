"""The SDF benchmark script runs end to end (tiny sizes, results to a temp dir)."""

import json

from benchmarks import bench_sdf


def test_bench_sdf_quick_runs(tmp_path):
    bench_sdf.main(["--quick", "--out", str(tmp_path)])
    ev = json.loads((tmp_path / "sdf_evaluation.json").read_text())
    assert {r["nodes"] for r in ev["rows"]} == {3, 30}
    assert {(r["nodes"], r["dtype"]) for r in ev["rows"]} == {(3, "float64"), (3, "float32"), (30, "float64")}
    sp = json.loads((tmp_path / "sdf_sparse.json").read_text())
    assert sp["rows"][0]["same_faces"] is True
