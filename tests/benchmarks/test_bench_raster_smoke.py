"""The raster benchmark runs end to end on one tiny row (so the script cannot rot)."""

import json

import pytest

from benchmarks._harness import ProcessRunner


@pytest.mark.opengl
def test_bench_raster_quick_writes_a_table(tmp_path):
    with ProcessRunner() as probe:
        try:
            probe.prepare("probe", "benchmarks.peers.opengl:probe")
        except RuntimeError as exc:
            pytest.skip(f"no OpenGL (EGL) context for the peer: {exc}".splitlines()[0])
    from benchmarks.bench_raster import main

    main(["--quick", "--out", str(tmp_path)])
    payload = json.loads((tmp_path / "raster_quick.json").read_text())
    (row,) = payload["rows"]
    assert row["cgkit"]["median"] > 0 and row["opengl"]["median"] > 0
    assert row["cgkit/GL"] == pytest.approx(row["cgkit"]["median"] / row["opengl"]["median"])
    assert row["meets"] in ("yes", "NO")
    # The two renders of the row agree (sphere silhouette only): well under 1% of pixels.
    assert float(row["coverage differs"].rstrip("%")) < 1.0
    assert (tmp_path / "raster_quick.md").read_text().count("\n|") == 3
