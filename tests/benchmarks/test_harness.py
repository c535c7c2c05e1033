import time

import pytest

from benchmarks._harness import Local, ProcessRunner, Remote, Table, Timing, compare, peak_extra_memory


def test_compare_interleaves_and_reports_median():
    calls = []
    t = compare({"a": lambda: calls.append("a"), "b": Local(lambda: calls.append("b"))}, repeats=4, warmup=1)
    assert calls[:2] == ["a", "b"]  # warm-up round
    assert calls[2:] == ["a", "b", "b", "a", "a", "b", "b", "a"]  # order alternates per round
    assert len(t["a"].samples) == 4 and t["a"].median >= 0


def test_timing_statistics():
    t = Timing((1.0, 2.0, 3.0))
    assert t.median == 2.0 and t.spread == 1.0
    assert Timing((4.0,)).ratio_to(Timing((2.0,))) == 2.0


def test_process_runner_times_inside_child():
    with ProcessRunner() as runner:
        runner.prepare("sleep", "tests.benchmarks.test_harness:make_sleeper", seconds=0.05)
        assert Remote(runner, "sleep").once() >= 0.05
        assert runner.call("sleep") == "slept"
        with pytest.raises(RuntimeError, match="benchmark worker failed"):
            runner.prepare("bad", "tests.benchmarks.test_harness:does_not_exist")


def make_sleeper(seconds):
    def run():
        time.sleep(seconds)
        return "slept"
    return run


def setup_alloc(mib):
    return mib


def run_alloc(mib):
    import numpy as np
    a = np.ones(mib * 1024 * 1024 // 8)
    return float(a[-1])


def test_peak_extra_memory_sees_an_allocation():
    extra = peak_extra_memory("tests.benchmarks.test_harness:setup_alloc",
                              "tests.benchmarks.test_harness:run_alloc", mib=64)
    assert 60 * 2**20 <= extra <= 80 * 2**20


def test_table_writes_markdown_and_json(tmp_path):
    table = Table("demo", "Demo", ["case", "time"])
    table.add(case="x", time=Timing((0.5, 0.6)))
    with pytest.raises(ValueError, match="lacks columns"):
        table.add(case="y")
    md = table.write(tmp_path)
    assert "| x | 550.0 ms" in md.read_text()
    assert (tmp_path / "demo.json").exists()
