"""Run every benchmark: ``python -m benchmarks [--quick] [name ...]``.

Each ``benchmarks/bench_*.py`` script defines ``main(argv)``; this runs them one
after another (each in its own process, so no script's threads, JIT state or
OpenGL context leaks into the next) and writes their tables to
``benchmarks/results/``. Names restrict the run (``python -m benchmarks transform``).
"""

import subprocess
import sys
from pathlib import Path


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    flags = [a for a in argv if a.startswith("-")]
    names = [a for a in argv if not a.startswith("-")]
    here = Path(__file__).resolve().parent
    scripts = sorted(here.glob("bench_*.py"))
    if names:
        scripts = [s for s in scripts if any(n in s.stem for n in names)]
    failed = []
    for script in scripts:
        print(f"== {script.stem}", flush=True)
        rc = subprocess.call([sys.executable, "-m", f"benchmarks.{script.stem}", *flags], cwd=here.parent)
        if rc:
            failed.append(script.stem)
    if failed:
        print("failed:", ", ".join(failed))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
