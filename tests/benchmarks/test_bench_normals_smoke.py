"""The normals benchmark runs end to end in quick mode (so the script cannot rot)."""

import json

from benchmarks import bench_normals


def test_bench_normals_quick_writes_a_table(tmp_path):
    table = bench_normals.main(["--quick", "--out", str(tmp_path)])
    assert (tmp_path / "normals_quick.md").exists()
    data = json.loads((tmp_path / "normals_quick.json").read_text())
    assert len(data["rows"]) == 6  # two sizes x three weightings
    assert all(row["max_diff_vs_libigl"] <= 1e-12 for row in table.rows)
