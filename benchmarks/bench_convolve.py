"""Convolution: cgkit.signal.convolve against scipy and scikit-image.

Run ``python -m benchmarks.bench_convolve [--quick] [--out DIR]`` from the repo
root. Images are 2048 x 2048 float32 and float64 (64 x 64 with ``--quick``),
kernels of size 3, 9, 33, 129: a box, a Gaussian (``sigma = (L // 2) / 4``, so
``truncate = 4`` gives exactly L taps) and a non-separable disk. The boundary
is zero ('zero' = scipy 'constant'), the one mode every peer supports, so every
peer computes the same result (checked: the max abs difference is reported).

For every case all cgkit methods (direct, separable, fft) and 'auto' are timed
together with the peers, interleaved, and the table reports 'auto' against the
fastest peer and against cgkit's own fastest method. A candidate whose first
call takes over ``SLOW`` seconds is timed once (that call) instead of
``repeats`` times; one predicted (from the same candidate at the previous
kernel size, scaled by the tap count) to exceed ``SKIP`` seconds is not run
and its time is marked as extrapolated ("~"); with ``--only`` (rerun some rows
into ``convolve_recheck``) a direct candidate at L >= 65 with no smaller size
run is predicted from a lower bound of 0.2 ns per tap and pixel.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import scipy.ndimage as ndi
import scipy.signal as ss
from skimage.filters import gaussian as sk_gaussian

from benchmarks._harness import Table, Timing, compare, fmt_seconds, quick_mode
from cgkit.signal.convolve import choose_method, convolve, separate_kernel
from cgkit.signal.kernels import box_kernel, gaussian_kernel

SLOW = 2.0
SKIP = 10.0
#: candidates whose time grows with the tap count L**2 (the only ones extrapolated)
DIRECT = ("ndimage.convolve", "cgkit:direct")


def disk_kernel(L: int) -> np.ndarray:
    """A normalized disk of radius (L - 1) / 2 + 1/4 on L x L taps (rank > 1: not separable)."""
    d = np.arange(L) - L // 2
    k = (np.hypot(*np.meshgrid(d, d)) <= (L - 1) / 2 + 0.25).astype(np.float64)
    return k / k.sum()


def candidates(img, kind, L):
    """Name -> zero-argument callable computing the same zero-boundary convolution."""
    sigma = (L // 2) / 4.0
    k2 = {"box": box_kernel(L), "gaussian": gaussian_kernel(sigma, radius=L // 2),
          "disk": disk_kernel(L)}[kind]
    kd = k2.astype(img.dtype)
    c = {f"cgkit:{m}": (lambda m=m: convolve(img, k2, mode="zero", method=m))
         for m in ("auto", "direct", "separable", "fft")}
    if separate_kernel(k2) is None:
        del c["cgkit:separable"]
    c["ndimage.convolve"] = lambda: ndi.convolve(img, kd, mode="constant")
    c["signal.fftconvolve"] = lambda: ss.fftconvolve(img, kd, mode="same")
    c["signal.oaconvolve"] = lambda: ss.oaconvolve(img, kd, mode="same")
    if kind != "disk":
        k1 = (box_kernel(L, ndim=1) if kind == "box" else gaussian_kernel(sigma, radius=L // 2, ndim=1))
        k1 = k1.astype(img.dtype)
        c["ndimage.convolve1d x2"] = lambda: ndi.convolve1d(
            ndi.convolve1d(img, k1, axis=1, mode="constant"), k1, axis=0, mode="constant")
    if kind == "box":
        c["ndimage.uniform_filter"] = lambda: ndi.uniform_filter(img, L, mode="constant")
    if kind == "gaussian":
        c["ndimage.gaussian_filter"] = lambda: ndi.gaussian_filter(img, sigma, mode="constant",
                                                                   truncate=4.0)
        c["skimage.gaussian"] = lambda: sk_gaussian(img, sigma=sigma, mode="constant", truncate=4.0,
                                                    preserve_range=True)
    return c, k2


def run_case(img, kind, L, prev, repeats):
    """Time one case; ``prev`` holds (L, seconds) of slow candidates for extrapolation."""
    cands, k2 = candidates(img, kind, L)
    times, extrapolated, ref, diff = {}, set(), None, {}
    fast = {}
    for name, fn in cands.items():
        if name in DIRECT and name not in prev and L >= 65:
            # no smaller size was run (--only): a lower bound of 0.2 ns per tap and pixel
            prev[name] = (L, img.size * L * L * 0.2e-9)
        if name in prev and name in DIRECT:
            L0, t0 = prev[name]
            guess = t0 * (L / L0) ** 2
            if guess > SKIP:
                times[name] = Timing((guess,))
                extrapolated.add(name)
                prev[name] = (L, guess)
                continue
        if name.startswith("cgkit:"):
            fn()  # JIT compilation (a new dtype or kernel path) is not part of any timing
        t = time.perf_counter()
        out = fn()  # the first timed call also gives the result check
        t = time.perf_counter() - t
        if name == "cgkit:auto":
            ref = out
        diff[name] = out
        if t > SLOW:
            times[name] = Timing((t,))
            prev[name] = (L, t)
        else:
            fast[name] = fn
            if t > 0.2:
                prev[name] = (L, t)
    times.update(compare(fast, repeats=repeats, warmup=0))
    err = {n: float(np.abs(o.astype(np.float64) - ref).max()) for n, o in diff.items()}
    return times, extrapolated, err, k2


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--out", default=None, help="results directory (default benchmarks/results)")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--only", default=None,
                    help="rerun some rows, e.g. 'float64:gaussian:129,float64:disk:3', into "
                         "convolve_recheck.md")
    args = ap.parse_args(argv)
    quick = args.quick or quick_mode([])
    n = 64 if quick else 2048
    sizes = (3, 9) if quick else (3, 9, 33, 129)
    only = None if args.only is None else {tuple(c.split(":")) for c in args.only.split(",")}
    repeats = 2 if quick else args.repeats
    rng = np.random.default_rng(0)
    base = rng.random((n, n))
    table = Table(
        "convolve_quick" if quick else ("convolve_recheck" if only else "convolve"),
        f"convolve: {n}x{n} images, zero boundary, cgkit 'auto' vs the fastest peer",
        ["dtype", "kernel", "L", "auto", "auto picks", "cgkit best", "pick/cgkit best",
         "fastest peer", "auto/peer", "max |diff| to auto", "all timings (ms)"],
        notes=("Medians of interleaved repeats (± half the spread). Timings marked ~ are "
               f"extrapolated (first call predicted over {SKIP:.0f} s from the previous size, "
               "scaled by the tap count), not measured; a candidate slower than "
               f"{SLOW:.0f} s was timed once. The peers run on one core; cgkit uses both "
               "(numba prange, scipy.fft workers=-1). 'pick/cgkit best' compares the explicit run of the "
               "method 'auto' picks with cgkit's fastest method (1 when the pick is the fastest); "
               "'auto/peer' uses the timing of the 'auto' call itself. 'max |diff|' is over all "
               "candidates."),
    )
    for dtype in (np.float32, np.float64):
        img = np.ascontiguousarray(base, dtype=dtype)
        for kind in ("box", "gaussian", "disk"):
            prev = {}
            for L in sizes:
                if only is not None and (np.dtype(dtype).name, kind, str(L)) not in only:
                    continue
                times, extra, err, k2 = run_case(img, kind, L, prev, repeats)
                cg = {k: v for k, v in times.items() if k.startswith("cgkit:") and k != "cgkit:auto"}
                peers = {k: v for k, v in times.items() if not k.startswith("cgkit:")}
                best_cg = min(cg, key=lambda k: cg[k].median)
                best_peer = min(peers, key=lambda k: peers[k].median)
                pick = choose_method(img.shape, k2, dtype=dtype)
                auto = times["cgkit:auto"]
                allt = ", ".join(f"{k}={'~' if k in extra else ''}{v.median * 1e3:.1f}"
                                 for k, v in sorted(times.items(), key=lambda kv: kv[1].median))
                table.add(**{
                    "dtype": np.dtype(dtype).name, "kernel": kind, "L": L, "auto": auto,
                    "auto picks": pick,
                    "cgkit best": f"{best_cg[6:]} {fmt_seconds(cg[best_cg].median)}",
                    "pick/cgkit best": cg[f"cgkit:{pick}"].ratio_to(cg[best_cg]),
                    "fastest peer": f"{best_peer} {'~' if best_peer in extra else ''}"
                                    f"{fmt_seconds(peers[best_peer].median)}",
                    "auto/peer": auto.ratio_to(peers[best_peer]),
                    "max |diff| to auto": f"{max(err.values()):.1e}",
                    "all timings (ms)": allt,
                })
    table.write(args.out)
    return table


if __name__ == "__main__":
    main()
