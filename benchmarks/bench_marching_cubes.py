"""Benchmark: ``cgkit.implicit.marching_cubes`` against scikit-image, libigl and PyMCubes.

Peers, measured in the same run and interleaved: ``skimage.measure.marching_cubes``
(method 'lewiner' and 'lorensen'), ``igl.marching_cubes`` and ``mcubes.marching_cubes``.
Fields: a sphere and a torus (signed distances) and a gyroid, on n^3 grids over
[-1, 1]^3, float32 and float64. Each peer gets its native input prepared
outside the timed call (libigl: the values flattened with x fastest and the
(n^3, 3) grid positions, in float64). Peak extra memory is measured in a fresh
process with the harness's ``peak_extra_memory`` (resident-size rise of one
call after a warm call, with the heap trimmed in between so that freed pages
cannot be reused uncounted).

Targets: cgkit's time at most 0.6x the fastest peer at 256^3 and 512^3, at most
1.0x everywhere; peak extra memory on float32 input at most scikit-image's
(lewiner). A second table measures what refining the edge crossings against
the function buys (Hausdorff distance to the heart surface) and costs.

Run ``python -m benchmarks.bench_marching_cubes`` (``--quick`` for a smoke run,
``--out DIR`` to write the tables elsewhere).
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

from benchmarks._harness import Table, compare, fmt_bytes, peak_extra_memory, quick_mode

FIELDS = ("sphere", "torus", "gyroid")
PEERS = ("skimage-lewiner", "skimage-lorensen", "igl", "mcubes")
# libigl needs an (n^3, 3) float64 array of grid positions: 3.2 GB at 512^3, too much
# for the shared benchmark machine, so it is left out there.
IGL_MAX_N = 256


def _axis(n):
    return np.linspace(-1.0, 1.0, n)


def field(kind: str, n: int, dtype: str = "float32") -> np.ndarray:
    """The benchmark field on an n^3 grid over [-1, 1]^3, built slab by slab."""
    x = _axis(n)
    Y, Z = np.meshgrid(x, x, indexing="ij")
    out = np.empty((n, n, n), dtype=dtype)
    for i, xi in enumerate(x):
        if kind == "sphere":
            out[i] = np.sqrt(xi * xi + Y * Y + Z * Z) - 0.7
        elif kind == "torus":
            out[i] = np.sqrt((np.sqrt(xi * xi + Y * Y) - 0.55) ** 2 + Z * Z) - 0.25
        elif kind == "gyroid":
            a, b, c = 6.0 * xi, 6.0 * Y, 6.0 * Z
            out[i] = np.sin(a) * np.cos(b) + np.sin(b) * np.cos(c) + np.sin(c) * np.cos(a)
        else:
            raise ValueError(f"unknown field {kind!r}")
    return out


def setup(kind: str, n: int, dtype: str, peer: str) -> dict:
    """Inputs of one candidate: the grid, plus libigl's flattened values and positions."""
    values = field(kind, n, dtype)
    data = {"values": values, "n": n, "h": 2.0 / (n - 1)}
    if peer == "igl":
        x = _axis(n)
        X, Y, Z = np.meshgrid(x, x, x, indexing="ij")
        data["gv"] = np.stack([X.ravel(order="F"), Y.ravel(order="F"), Z.ravel(order="F")], axis=1)
        data["s"] = np.asfortranarray(values, dtype=np.float64).ravel(order="F")
        del X, Y, Z
    return data


def run_cgkit(data):
    from cgkit.implicit.marching_cubes import marching_cubes
    h = data["h"]
    m = marching_cubes(data["values"], spacing=(h, h, h), origin=(-1.0, -1.0, -1.0))
    return m.n_vertices, m.n_faces


def run_skimage_lewiner(data):
    from skimage.measure import marching_cubes
    h = data["h"]
    v, f, _, _ = marching_cubes(data["values"], 0.0, spacing=(h, h, h), method="lewiner")
    return len(v), len(f)


def run_skimage_lorensen(data):
    from skimage.measure import marching_cubes
    h = data["h"]
    v, f, _, _ = marching_cubes(data["values"], 0.0, spacing=(h, h, h), method="lorensen")
    return len(v), len(f)


def run_igl(data):
    import igl
    n = data["n"]
    v, f, _ = igl.marching_cubes(data["s"], data["gv"], n, n, n, 0.0)
    return len(v), len(f)


def run_mcubes(data):
    import mcubes
    v, f = mcubes.marching_cubes(data["values"], 0.0)
    return len(v), len(f)


RUN = {"cgkit": run_cgkit, "skimage-lewiner": run_skimage_lewiner, "skimage-lorensen": run_skimage_lorensen,
       "igl": run_igl, "mcubes": run_mcubes}
_RUN_NAME = {"cgkit": "run_cgkit", "skimage-lewiner": "run_skimage_lewiner",
             "skimage-lorensen": "run_skimage_lorensen", "igl": "run_igl", "mcubes": "run_mcubes"}


def _memory(kind, n, dtype, cand):
    mod = __name__ if __name__ != "__main__" else "benchmarks.bench_marching_cubes"
    return peak_extra_memory(f"{mod}:setup", f"{mod}:{_RUN_NAME[cand]}", kind=kind, n=n, dtype=dtype, peer=cand)


def speed_table(sizes, dtypes, repeats_for, memory_for, fields=FIELDS) -> Table:
    cols = ["field", "n", "dtype", "candidate", "time", "ratio_to_fastest_peer", "vertices", "faces",
            "peak_extra_memory", "target", "met"]
    notes = ("ratio_to_fastest_peer: cgkit's median over the fastest peer's median (same run, interleaved). "
             "Targets: ratio <= 0.6 at n >= 256, <= 1.0 everywhere; float32 peak extra memory <= "
             f"skimage-lewiner's. igl is left out above n = {IGL_MAX_N} (its (n^3, 3) float64 grid-position "
             "input alone is 3.2 GB at 512^3).")
    table = Table("marching_cubes", "Marching cubes: cgkit vs scikit-image, libigl, PyMCubes", cols, notes)
    for kind in fields:
        for n in sizes:
            for dtype in dtypes:
                cands = ["cgkit"] + [p for p in PEERS if p != "igl" or n <= IGL_MAX_N]
                datas = {c: setup(kind, n, dtype, c) if c == "igl" else None for c in cands}
                base = setup(kind, n, dtype, "cgkit")
                for c in cands:
                    if datas[c] is None:
                        datas[c] = base
                counts = {c: RUN[c](datas[c]) for c in cands}
                timings = compare({c: (lambda c=c: RUN[c](datas[c])) for c in cands},
                                  repeats=repeats_for(n), warmup=1)
                del datas, base
                mem = {c: _memory(kind, n, dtype, c) for c in cands if memory_for(n, dtype, c)}
                fastest = min(timings[p].median for p in cands if p != "cgkit")
                for c in cands:
                    ratio = timings[c].median / fastest
                    row = dict(field=kind, n=n, dtype=dtype, candidate=c, time=timings[c],
                               ratio_to_fastest_peer=round(ratio, 3), vertices=counts[c][0], faces=counts[c][1],
                               peak_extra_memory=fmt_bytes(mem[c]) if c in mem else "-", target="", met="")
                    if c == "cgkit":
                        goal = 0.6 if n >= 256 else 1.0
                        ok = ratio <= goal
                        targets = [f"time <= {goal}x"]
                        if dtype == "float32" and "cgkit" in mem and "skimage-lewiner" in mem:
                            targets.append("mem <= skimage")
                            ok = ok and mem["cgkit"] <= mem["skimage-lewiner"]
                        row.update(target=", ".join(targets), met="yes" if ok else "NO")
                    table.add(**row)
    return table


def _heart(p):
    x, y, z = p[:, 0], p[:, 1], p[:, 2]
    return (x**2 + 9 / 4 * y**2 + z**2 - 1) ** 3 - x**2 * z**3 - 9 / 80 * y**2 * z**3


def _heart_grid(n):
    x = np.linspace(-1.4, 1.4, n)
    X, Y, Z = np.meshgrid(x, x, x, indexing="ij")
    pts = np.stack([X.ravel(), Y.ravel(), Z.ravel()], axis=1)
    return _heart(pts).reshape(X.shape), x[1] - x[0]


def project_to_zero(fn, p, steps=12):
    """Newton projection of points ``p`` (M, 3) onto ``fn = 0`` along the numerical gradient."""
    for _ in range(steps):
        f = fn(p)
        g = np.stack([(fn(p + e) - fn(p - e)) / 2e-6 for e in np.eye(3) * 1e-6], axis=1)
        p = p - (f / np.maximum((g * g).sum(axis=1), 1e-30))[:, None] * g
    return p


def hausdorff_to_implicit(fn, vertices, faces, surface_points):
    """Two-sided Hausdorff distance between a mesh and the surface ``fn = 0``.

    Mesh to surface: vertices and face centroids, each projected by Newton.
    Surface to mesh: ``surface_points`` (points on the surface) to the mesh.
    """
    import igl
    samples = np.vstack([vertices, vertices[faces].mean(axis=1)])
    to_surface = np.linalg.norm(samples - project_to_zero(fn, samples), axis=1).max()
    d2, _, _ = igl.point_mesh_squared_distance(surface_points, vertices, faces)
    return max(float(to_surface), float(np.sqrt(d2.max())))


def refine_table(sizes, repeats) -> Table:
    from cgkit.implicit.marching_cubes import marching_cubes
    cols = ["n", "refine", "time", "ratio_to_linear", "hausdorff", "hausdorff_in_cells", "max_abs_f_at_vertices"]
    notes = ("The heart (x^2 + 9/4 y^2 + z^2 - 1)^3 - x^2 z^3 - 9/80 y^2 z^3 = 0 on [-1.4, 1.4]^3, not a distance "
             "field. Hausdorff distance to the analytic surface (vertices and face centroids projected by Newton; "
             "surface samples from a 2x finer refined mesh to the mesh). Time includes the grid meshing; the "
             "function calls are numpy.")
    table = Table("marching_cubes_refine", "Marching cubes: what refining edge crossings buys and costs", cols, notes)
    for n in sizes:
        f, h = _heart_grid(n)
        kw = dict(spacing=(h, h, h), origin=(-1.4, -1.4, -1.4))
        ffine, hf = _heart_grid(2 * n)
        surf = project_to_zero(_heart, marching_cubes(ffine, spacing=(hf,) * 3, origin=(-1.4,) * 3,
                                                      function=_heart, refine="bisection").vertices)
        modes = {"none": None, "bisection": "bisection", "newton": "newton"}
        calls = {k: (lambda r=r: marching_cubes(f, function=_heart if r else None, refine=r, **kw))
                 for k, r in modes.items()}
        timings = compare(calls, repeats=repeats, warmup=1)
        for k in modes:
            m = calls[k]()
            hd = hausdorff_to_implicit(_heart, m.vertices, m.faces, surf)
            table.add(n=n, refine=k, time=timings[k], ratio_to_linear=round(timings[k].median / timings["none"].median, 2),
                      hausdorff=f"{hd:.3e}", hausdorff_in_cells=round(hd / h, 4),
                      max_abs_f_at_vertices=f"{np.abs(_heart(m.vertices)).max():.1e}")
    return table


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="tiny sizes, one repeat (smoke test)")
    parser.add_argument("--out", default=None, help="directory for the result tables")
    parser.add_argument("--sizes", default=None, help="comma-separated grid sizes (default 64,128,256,512)")
    args = parser.parse_args(argv)
    quick = args.quick or quick_mode(argv if argv is not None else [])
    t0 = time.time()
    if quick:
        sizes, refine_sizes = [12, 16], [12]
        tables = [speed_table(sizes, ["float32", "float64"], lambda n: 1,
                              lambda n, d, c: d == "float32" and n == 12 and c in ("cgkit", "skimage-lewiner"),
                              fields=("sphere", "gyroid")),
                  refine_table(refine_sizes, 1)]
    else:
        sizes = [int(s) for s in args.sizes.split(",")] if args.sizes else [64, 128, 256, 512]

        def memory_for(n, dtype, cand):
            if dtype != "float32":
                return cand in ("cgkit", "skimage-lewiner") and n <= 256
            return n <= 256 or cand in ("cgkit", "skimage-lewiner", "skimage-lorensen")

        tables = [speed_table(sizes, ["float32", "float64"], lambda n: 3 if n >= 512 else 5, memory_for),
                  refine_table([32, 64, 96], 3)]
    for t in tables:
        t.write(args.out)
    print(f"done in {time.time() - t0:.0f} s, load {os.getloadavg()[0]:.2f}")
    return tables


if __name__ == "__main__":
    main()
