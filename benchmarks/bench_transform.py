"""Batch point transforms: cgkit.transform.transform_points against a plain numpy matmul.

Peer: numpy, ``(np.c_[P, 1] @ M.T)`` then the divide by w, the way a batch of
points is transformed without cgkit. Both are timed interleaved in one run.

Run: ``python -m benchmarks.bench_transform [--quick]``.
"""

from __future__ import annotations

import numpy as np

from benchmarks._harness import Table, compare, fmt_bytes, peak_extra_memory, quick_mode
from cgkit.transform import perspective, rotate_y, scale, transform_points, translate


def _matrix(kind):
    if kind == "affine":
        return translate(1, 2, 3) @ rotate_y(0.4) @ scale(2, 1, 0.5)
    return perspective(1.0, 1.5, 0.1, 100.0) @ translate(0, 0, -5)


def numpy_transform(m, p):
    h = np.concatenate([p, np.ones((p.shape[0], 1))], axis=1) @ m.T
    if np.array_equal(m[3], [0, 0, 0, 1]):
        return h[:, :3]
    return h[:, :3] / h[:, 3:]


def setup_points(n, kind):
    rng = np.random.default_rng(0)
    return _matrix(kind), rng.normal(size=(n, 3))


def run_cgkit(data):
    transform_points(*data)


def run_numpy(data):
    numpy_transform(*data)


def main(argv=None):
    quick = quick_mode(argv)
    sizes = [10_000] if quick else [100_000, 1_000_000, 10_000_000]
    repeats = 3 if quick else 7
    table = Table("transform", "Batch transform of N points: cgkit.transform_points vs numpy matmul",
                  ["N", "matrix", "cgkit", "numpy", "ratio cgkit/numpy", "max abs diff",
                   "cgkit peak extra", "numpy peak extra"],
                  notes="Ratio < 1 means cgkit is faster. Peak extra memory: resident memory added by one "
                        "call, measured in a fresh process.")
    for n in sizes:
        for kind in ("affine", "projective"):
            m, p = setup_points(n, kind)
            t = compare({"cgkit": lambda: transform_points(m, p), "numpy": lambda: numpy_transform(m, p)},
                        repeats=repeats, warmup=1)
            diff = float(np.abs(transform_points(m, p) - numpy_transform(m, p)).max())
            mem_c = peak_extra_memory("benchmarks.bench_transform:setup_points",
                                      "benchmarks.bench_transform:run_cgkit", n=n, kind=kind)
            mem_n = peak_extra_memory("benchmarks.bench_transform:setup_points",
                                      "benchmarks.bench_transform:run_numpy", n=n, kind=kind)
            table.add(N=n, matrix=kind, cgkit=t["cgkit"], numpy=t["numpy"],
                      **{"ratio cgkit/numpy": t["cgkit"].ratio_to(t["numpy"]), "max abs diff": diff,
                         "cgkit peak extra": fmt_bytes(mem_c), "numpy peak extra": fmt_bytes(mem_n)})
    if not quick:
        table.write()
    return table


if __name__ == "__main__":
    main()
