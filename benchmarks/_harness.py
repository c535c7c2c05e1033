"""The shared benchmark harness.

Every benchmark measures cgkit and a named peer side by side, in the same run,
interleaved (the machine drifts by more than a factor of 1.5 over half an hour,
so a ratio is only meaningful between measurements taken together), repeats
each measurement, and reports median and spread and the ratio to the peer.

Pieces:

* :class:`Local` times a callable in this process; :class:`Remote` times a case
  prepared in a dedicated spawned process (:class:`ProcessRunner`), for peers
  that must not share a process with others (OpenGL contexts, see PITFALLS.md).
* :func:`compare` runs candidates interleaved, ``repeats`` rounds after
  ``warmup`` untimed rounds, and returns a :class:`Timing` per candidate.
  Every timed call runs with Python's cyclic garbage collector paused, as
  ``timeit`` does: a collection that happens to fall inside one call (a full
  one takes tens of milliseconds in a process holding numba's compiled
  objects) is noise, not the cost of the measured work.
* :func:`peak_extra_memory` runs a setup and a measured call in a fresh process
  and reports the peak resident memory the call added (VmHWM after a reset).
* :class:`Table` collects rows and writes ``benchmarks/results/<name>.md`` and
  ``.json`` with a header naming the machine state.
"""

from __future__ import annotations

import dataclasses
import ctypes
import gc
import importlib
import json
import multiprocessing as mp
import os
import platform
import statistics
import sys
import time
from pathlib import Path
from typing import Any, Callable

RESULTS = Path(__file__).resolve().parent / "results"

__all__ = [
    "Timing", "Local", "Remote", "ProcessRunner", "compare", "peak_extra_memory",
    "Table", "fmt_seconds", "quick_mode",
]


@dataclasses.dataclass(frozen=True)
class Timing:
    """Repeated measurements of one candidate, in seconds."""

    samples: tuple

    @property
    def median(self) -> float:
        return statistics.median(self.samples)

    @property
    def lo(self) -> float:
        return min(self.samples)

    @property
    def hi(self) -> float:
        return max(self.samples)

    @property
    def spread(self) -> float:
        """(max - min) / median: the relative spread of the repeats."""
        m = self.median
        return (self.hi - self.lo) / m if m > 0 else 0.0

    def ratio_to(self, other: "Timing") -> float:
        """Median of this candidate over the median of ``other``."""
        return self.median / other.median if other.median > 0 else float("inf")

    def __str__(self) -> str:
        return f"{fmt_seconds(self.median)} ±{100 * self.spread / 2:.0f}%"


class Local:
    """A candidate timed in this process: ``fn()`` is called once per round."""

    def __init__(self, fn: Callable[[], Any]):
        self.fn = fn

    def once(self) -> float:
        return _timed_call(self.fn)


def _timed_call(fn) -> float:
    """Seconds one call of ``fn`` takes, with the cyclic garbage collector paused."""
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        t0 = time.perf_counter()
        fn()
        return time.perf_counter() - t0
    finally:
        if was_enabled:
            gc.enable()


def _worker(conn, extra_path):
    sys.path[:0] = [p for p in extra_path if p not in sys.path]
    cases: dict[str, Callable[[], Any]] = {}
    while True:
        msg = conn.recv()
        op = msg[0]
        try:
            if op == "close":
                conn.send(("ok", None))
                return
            if op == "prepare":
                _, key, target, kwargs = msg
                mod, _, name = target.partition(":")
                factory = getattr(importlib.import_module(mod), name)
                cases[key] = factory(**kwargs)
                conn.send(("ok", None))
            elif op == "time":
                _, key = msg
                conn.send(("ok", _timed_call(cases[key])))
            elif op == "call":
                _, key = msg
                conn.send(("ok", cases[key]()))
            elif op == "drop":
                cases.pop(msg[1], None)
                conn.send(("ok", None))
            else:
                conn.send(("error", f"unknown op {op!r}"))
        except Exception as exc:  # reported to the parent, which raises
            import traceback
            conn.send(("error", f"{type(exc).__name__}: {exc}\n{traceback.format_exc()}"))


class ProcessRunner:
    """A dedicated spawned process that prepares and times cases.

    ``prepare(key, "module:factory", **kwargs)`` imports ``module`` in the
    child and calls ``factory(**kwargs)``, which must return a zero-argument
    callable (the measured work). ``time(key)`` runs it once and returns the
    seconds measured inside the child, so pipe overhead is not counted.
    ``call(key)`` runs it and returns its (picklable) result.
    """

    def __init__(self):
        ctx = mp.get_context("spawn")
        self._conn, child = ctx.Pipe()
        root = str(Path(__file__).resolve().parent.parent)
        self._proc = ctx.Process(target=_worker, args=(child, [root]), daemon=True)
        self._proc.start()

    def _ask(self, *msg):
        self._conn.send(msg)
        status, value = self._conn.recv()
        if status != "ok":
            raise RuntimeError(f"benchmark worker failed: {value}")
        return value

    def prepare(self, key: str, target: str, **kwargs) -> None:
        self._ask("prepare", key, target, kwargs)

    def time(self, key: str) -> float:
        return self._ask("time", key)

    def call(self, key: str):
        return self._ask("call", key)

    def drop(self, key: str) -> None:
        self._ask("drop", key)

    def close(self) -> None:
        if self._proc.is_alive():
            try:
                self._ask("close")
            except (EOFError, BrokenPipeError, RuntimeError):
                pass
            self._proc.join(timeout=10)
        if self._proc.is_alive():
            self._proc.kill()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


class Remote:
    """A candidate prepared in a :class:`ProcessRunner` under ``key``."""

    def __init__(self, runner: ProcessRunner, key: str):
        self.runner, self.key = runner, key

    def once(self) -> float:
        return self.runner.time(self.key)


def compare(candidates: dict, *, repeats: int = 5, warmup: int = 1) -> dict[str, Timing]:
    """Time candidates interleaved, round by round.

    Parameters
    ----------
    candidates : dict of str to Local, Remote or callable
        A plain callable is wrapped in :class:`Local`.
    repeats : int
        Timed rounds; each round times every candidate once, in turn.
    warmup : int
        Untimed rounds first (JIT compilation, caches, page faults).

    Returns
    -------
    dict of str to Timing
    """
    cands = {k: (v if hasattr(v, "once") else Local(v)) for k, v in candidates.items()}
    for _ in range(warmup):
        for c in cands.values():
            c.once()
    samples = {k: [] for k in cands}
    for r in range(repeats):
        # Alternate the order each round so neither candidate always runs first.
        order = list(cands) if r % 2 == 0 else list(reversed(list(cands)))
        for k in order:
            samples[k].append(cands[k].once())
    return {k: Timing(tuple(v)) for k, v in samples.items()}


def _read_status_kib(field: str) -> int:
    with open("/proc/self/status") as fh:
        for line in fh:
            if line.startswith(field + ":"):
                return int(line.split()[1])
    return 0


def _memory_child(conn, extra_path, setup, run, kwargs):
    sys.path[:0] = [p for p in extra_path if p not in sys.path]
    try:
        def load(target):
            mod, _, name = target.partition(":")
            return getattr(importlib.import_module(mod), name)
        data = load(setup)(**kwargs)
        fn = load(run)
        fn(data)  # warm: compile kernels, fault in code, before the baseline
        # Hand the warm run's freed heap pages back to the kernel, or the
        # measured run would reuse them without raising the resident size and
        # its allocations would go uncounted (how much glibc keeps depends on
        # its adaptive mmap threshold, so it differs between candidates).
        ctypes.CDLL("libc.so.6").malloc_trim(0)
        with open("/proc/self/clear_refs", "w") as fh:
            fh.write("5")  # resets VmHWM to the current RSS
        base = _read_status_kib("VmRSS")
        fn(data)
        peak = _read_status_kib("VmHWM")
        conn.send(("ok", (peak - base) * 1024))
    except Exception as exc:
        conn.send(("error", f"{type(exc).__name__}: {exc}"))


def peak_extra_memory(setup: str, run: str, **kwargs) -> int:
    """Peak resident memory (bytes) that ``run(setup(**kwargs))`` adds.

    ``setup`` and ``run`` are ``"module:function"`` strings, executed in a fresh
    spawned process so that nothing else shares the measurement. ``run`` is
    called once untimed first; then the peak-RSS counter is reset and ``run``
    is called again, and the peak over the baseline is returned.
    """
    ctx = mp.get_context("spawn")
    parent, child = ctx.Pipe()
    root = str(Path(__file__).resolve().parent.parent)
    p = ctx.Process(target=_memory_child, args=(child, [root], setup, run, kwargs), daemon=True)
    p.start()
    status, value = parent.recv()
    p.join(timeout=30)
    if status != "ok":
        raise RuntimeError(f"memory measurement failed: {value}")
    return int(value)


def fmt_seconds(s: float) -> str:
    if s >= 1:
        return f"{s:.2f} s"
    if s >= 1e-3:
        return f"{s * 1e3:.1f} ms"
    return f"{s * 1e6:.0f} us"


def fmt_bytes(b: float) -> str:
    for unit in ("B", "KiB", "MiB", "GiB"):
        if abs(b) < 1024 or unit == "GiB":
            return f"{b:.0f} {unit}" if unit == "B" else f"{b:.1f} {unit}"
        b /= 1024
    return f"{b:.1f} GiB"


def quick_mode(argv=None) -> bool:
    """True when ``--quick`` is on the command line or CGKIT_BENCH_QUICK=1."""
    argv = sys.argv[1:] if argv is None else argv
    return "--quick" in argv or os.environ.get("CGKIT_BENCH_QUICK") == "1"


def _machine() -> dict:
    try:
        import numba
        threads = numba.get_num_threads()
    except Exception:
        threads = None
    return {
        "date": time.strftime("%Y-%m-%d %H:%M:%S"),
        "python": platform.python_version(),
        "cpus": os.cpu_count(),
        "numba_threads": threads,
        "loadavg_1min": round(os.getloadavg()[0], 2),
    }


class Table:
    """Rows of a benchmark, written as Markdown and JSON under ``benchmarks/results``."""

    def __init__(self, name: str, title: str, columns: list[str], notes: str = ""):
        self.name, self.title, self.columns, self.notes = name, title, list(columns), notes
        self.rows: list[dict] = []
        self.machine = _machine()

    def add(self, **row) -> None:
        missing = [c for c in self.columns if c not in row]
        if missing:
            raise ValueError(f"row lacks columns {missing}")
        self.rows.append(row)
        print(" | ".join(f"{c}={_cell(row[c])}" for c in self.columns), flush=True)

    def markdown(self) -> str:
        m = self.machine
        head = [f"# {self.title}", "",
                f"Measured {m['date']}, Python {m['python']}, {m['cpus']} CPUs, "
                f"numba threads {m['numba_threads']}, 1-min load at start {m['loadavg_1min']}.", ""]
        if self.notes:
            head += [self.notes, ""]
        lines = ["| " + " | ".join(self.columns) + " |", "|" + "---|" * len(self.columns)]
        for row in self.rows:
            lines.append("| " + " | ".join(_cell(row[c]) for c in self.columns) + " |")
        return "\n".join(head + lines) + "\n"

    def write(self, directory: Path | None = None) -> Path:
        directory = Path(directory) if directory else RESULTS
        directory.mkdir(parents=True, exist_ok=True)
        md = directory / f"{self.name}.md"
        md.write_text(self.markdown())
        payload = {"title": self.title, "machine": self.machine, "columns": self.columns,
                   "rows": [{k: _jsonable(v) for k, v in r.items()} for r in self.rows]}
        (directory / f"{self.name}.json").write_text(json.dumps(payload, indent=1))
        print(f"wrote {md}")
        return md


def _cell(v) -> str:
    if isinstance(v, Timing):
        return str(v)
    if isinstance(v, float):
        return f"{v:.3g}"
    return str(v)


def _jsonable(v):
    if isinstance(v, Timing):
        return {"median": v.median, "min": v.lo, "max": v.hi, "samples": list(v.samples)}
    if isinstance(v, (int, float, str, bool)) or v is None:
        return v
    return str(v)
