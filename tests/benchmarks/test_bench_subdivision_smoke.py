from benchmarks import bench_subdivision


def test_bench_subdivision_quick_runs(tmp_path):
    table = bench_subdivision.main(["--quick", "--out", str(tmp_path)])
    assert (tmp_path / "subdivision_quick.md").exists()
    assert all(row["max_diff_vs_libigl"] <= 1e-12 for row in table.rows)
