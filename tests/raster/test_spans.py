"""The exact row spans of the visibility pass: the float quotient is corrected
with integer tests, so a span holds exactly the samples the edge test accepts."""

import numpy as np

from cgkit._numba import jit
from cgkit.raster._raster_kernels import _span


@jit
def _mismatches(rs, steps, n):
    bad = 0
    for i in range(rs.shape[0]):
        k0, k1 = _span(rs[i], steps[i], 0, n - 1)
        for k in range(n):
            if (rs[i] + k * steps[i] >= 0) != (k0 <= k <= k1):
                bad += 1
    return bad


def test_spans_equal_the_per_sample_edge_test():
    rng = np.random.default_rng(3)
    n = 96
    steps = np.concatenate([rng.integers(-2**25, 2**25, 4000), rng.integers(-40, 40, 4000), [0, 0]]) * 256
    k = rng.integers(-5, n + 5, steps.shape[0])
    delta = rng.integers(-1, 2, steps.shape[0])  # on, just before and just after a sample
    rs = -k * steps + delta
    rs[-2:] = [-1, 0]  # a horizontal edge: all or nothing
    big = rng.integers(-2**46, 2**46, 4000)  # large edge values (far guard-band vertices)
    assert _mismatches(rs.astype(np.int64), steps.astype(np.int64), n) == 0
    assert _mismatches(big.astype(np.int64), (rng.integers(-2**25, 2**25, 4000) * 256).astype(np.int64), n) == 0
