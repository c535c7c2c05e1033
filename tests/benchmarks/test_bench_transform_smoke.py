from benchmarks import bench_transform


def test_bench_transform_quick_runs_and_agrees():
    table = bench_transform.main(["--quick"])
    assert len(table.rows) == 2
    for row in table.rows:
        assert row["max abs diff"] < 1e-9
