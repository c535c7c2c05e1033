"""Loop and midpoint subdivision: cgkit vs libigl and trimesh, same run.

``python -m benchmarks.bench_subdivision [--quick] [--out DIR]``

Mesh: a jittered geodesic sphere (welded, closed) of about 20k and 330k faces,
one subdivision step. Candidates start from plain arrays each round:
cgkit's ``loop_subdivision`` / ``midpoint_subdivision`` (validation
included), ``igl.loop`` / ``igl.upsample``, and trimesh's
``remesh.subdivide_loop`` / ``remesh.subdivide``. No speed target is set by
the issue; the results must equal libigl's to 1e-12 (same vertex order).
"""

from __future__ import annotations

import sys

import numpy as np

from benchmarks._harness import Table, compare, quick_mode


def geodesic_sphere(level: int, seed: int = 0):
    """(vertices, faces) of a jittered, welded icosphere with 20 * 4**level faces."""
    from cgkit.mesh.primitives import _ICO_F, _ICO_V
    from cgkit.mesh.subdivision import midpoint_subdivision

    v, f = _ICO_V / np.linalg.norm(_ICO_V, axis=1, keepdims=True), _ICO_F
    for _ in range(level):
        v, f = midpoint_subdivision(v, f)
        v /= np.linalg.norm(v, axis=1, keepdims=True)
    v = v * (1 + 0.01 * np.random.default_rng(seed).standard_normal((len(v), 1)))
    return np.ascontiguousarray(v), np.ascontiguousarray(f)


def main(argv=None) -> Table:
    argv = sys.argv[1:] if argv is None else list(argv)
    quick = quick_mode(argv)
    out_dir = argv[argv.index("--out") + 1] if "--out" in argv else None

    import igl
    from trimesh import remesh

    from cgkit.mesh.subdivision import loop_subdivision, midpoint_subdivision

    levels = [2, 3] if quick else [5, 7]
    repeats = 2 if quick else 7
    table = Table(
        "subdivision_quick" if quick else "subdivision",
        "One step of Loop / midpoint subdivision: cgkit vs libigl and trimesh",
        ["faces", "scheme", "cgkit", "libigl", "trimesh", "ratio_vs_libigl", "ratio_vs_trimesh",
         "max_diff_vs_libigl"],
        notes="Median of interleaved rounds (± half the relative spread). Jittered welded icosphere.",
    )
    for level in levels:
        v, f = geodesic_sphere(level)
        for scheme, ours, theirs, tri in (
            ("loop", loop_subdivision, igl.loop, remesh.subdivide_loop),
            ("midpoint", midpoint_subdivision, igl.upsample, remesh.subdivide),
        ):
            t = compare({"cgkit": lambda: ours(v, f), "libigl": lambda: theirs(v, f),
                         "trimesh": lambda: tri(v, f)}, repeats=repeats, warmup=1)
            a, b = ours(v, f), theirs(v, f)
            same_faces = np.array_equal(a[1], b[1])
            diff = float(np.abs(a[0] - b[0]).max()) if same_faces else float("inf")
            table.add(faces=int(f.shape[0]), scheme=scheme, cgkit=t["cgkit"], libigl=t["libigl"],
                      trimesh=t["trimesh"], ratio_vs_libigl=t["cgkit"].ratio_to(t["libigl"]),
                      ratio_vs_trimesh=t["cgkit"].ratio_to(t["trimesh"]), max_diff_vs_libigl=diff)
    table.write(out_dir)
    return table


if __name__ == "__main__":
    main()
