import json

from benchmarks import bench_convolve


def test_bench_convolve_quick_runs(tmp_path):
    table = bench_convolve.main(["--quick", "--out", str(tmp_path)])
    data = json.loads((tmp_path / "convolve_quick.json").read_text())
    assert len(data["rows"]) == 2 * 3 * 2  # dtypes x kernels x sizes
    assert (tmp_path / "convolve_quick.md").exists()
    for row in table.rows:
        assert float(row["max |diff| to auto"]) < 1e-4
