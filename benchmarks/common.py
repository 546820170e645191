"""Timing helpers shared by the benchmark scripts."""

from __future__ import annotations

import statistics
import subprocess
import sys
import time
from collections.abc import Callable

from crowdnav.evaluation.artifacts import machine_description


def best_time(run: Callable[[], object], repeats: int = 7, min_seconds: float = 0.3) -> float:
    """Seconds per call: the best of `repeats` rounds, each long enough to time reliably."""
    run()  # warm-up (numba compilation, caches)
    calls = 1
    while True:
        start = time.perf_counter()
        for _ in range(calls):
            run()
        elapsed = time.perf_counter() - start
        if elapsed >= min_seconds / 4:
            break
        calls *= 2
    best = elapsed / calls
    for _ in range(repeats - 1):
        start = time.perf_counter()
        for _ in range(calls):
            run()
        best = min(best, (time.perf_counter() - start) / calls)
    return best


def machine() -> str:
    return machine_description()


DEPENDENCIES = "import numpy, numba, gymnasium, pydantic"  # what a crowdnav process imports besides itself


def host_speed() -> str:
    """The VM's speed of the moment, by two fixed references (a shared host drifts by 2x, and its
    CPU-bound and memory-bound speeds drift apart): a pure-Python loop (median of 5) and a fresh
    interpreter importing crowdnav's dependencies (median of 3), the fixed cost of a warm run."""
    loops = []
    for _ in range(5):
        start, total = time.perf_counter(), 0
        for i in range(1_000_000):
            total += i * i
        loops.append(time.perf_counter() - start)
    imports = []
    for _ in range(3):
        start = time.perf_counter()
        subprocess.run([sys.executable, "-c", DEPENDENCIES], check=True)
        imports.append(time.perf_counter() - start)
    return f"reference loop {1e3 * statistics.median(loops):.0f} ms, reference import {1e3 * statistics.median(imports):.0f} ms"


def spread(values: list[float], digits: int = 2) -> str:
    """min / median / max of `values`, the way the benchmarks report a spread."""
    return " / ".join(f"{v:.{digits}f}" for v in (min(values), statistics.median(values), max(values)))


def print_table(title: str, header: list[str], rows: list[list[str]]) -> None:
    widths = [max(len(str(x)) for x in col) for col in zip(header, *rows)]
    print(f"\n{title}")
    print("  ".join(h.rjust(w) for h, w in zip(header, widths)))
    for row in rows:
        print("  ".join(str(x).rjust(w) for x, w in zip(row, widths)))
