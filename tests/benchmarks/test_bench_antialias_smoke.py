import json

from benchmarks import bench_antialias


def test_bench_antialias_quick_runs_and_writes_table_and_plot(tmp_path):
    assert bench_antialias.main(["--quick", "--out", str(tmp_path)]) == 0
    payload = json.loads((tmp_path / "antialias_quick.json").read_text())
    rows = payload["rows"]
    methods = {r["method"] for r in rows}
    for m in ("point", "ssaa_2x2", "ssaa_4x4", "ssaa_8x8", "rotated_4x4", "jittered_4x4", "fxaa_12",
              "taa_4", "taa_16", "taa_64", "prefilter_exact"):
        assert m in methods
    assert {r["scene"] for r in rows} == {"zone_plate", "triangles"}
    by = {(r["scene"], r["method"]): r for r in rows}
    for scene in ("zone_plate", "triangles"):
        assert by[(scene, "prefilter_exact")]["rmse"] == 0.0
        assert by[(scene, "ssaa_8x8")]["rmse"] < by[(scene, "point")]["rmse"]
        assert by[(scene, "ssaa_8x8")]["alias_energy"] < by[(scene, "point")]["alias_energy"]
    assert (tmp_path / "antialias_quick.md").read_text().startswith("# Antialiasing")
    assert (tmp_path / "antialias_quick.png").stat().st_size > 10_000
