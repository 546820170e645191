"""Whole-process cost of `crowdnav evaluate --policy orca` as a user types it: 500 test episodes
and 1 episode with numba's cache warm, and 1 episode on an empty cache (a first run on a new
machine: every kernel compiles).

The three commands alternate, each round in the same order, so that drifts of the machine's
speed hit all alike; the table gives min / median / max over the rounds. An empty cache is a
fresh NUMBA_CACHE_DIR per run.

    python benchmarks/bench_startup.py [--repeats 5]
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import tempfile
import time

from common import machine

COMMAND = ["crowdnav", "evaluate", "--policy", "orca", "--quiet"]
RUNS = {
    "500 test episodes, warm cache": ([], False),
    "1 episode, warm cache": (["--episodes", "1"], False),
    "1 episode, empty cache": (["--episodes", "1"], True),
}


def timed(extra: list[str], empty_cache: bool) -> float:
    with tempfile.TemporaryDirectory() as cache:
        env = {**os.environ, "NUMBA_CACHE_DIR": cache} if empty_cache else None
        start = time.perf_counter()
        subprocess.run(COMMAND + extra, check=True, stdout=subprocess.DEVNULL, env=env)
        return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    print(f"{machine()}, load average {os.getloadavg()[0]:.2f} before the runs")
    timed([], False)  # fills the default cache
    seconds: dict[str, list[float]] = {name: [] for name in RUNS}
    for _ in range(args.repeats):
        for name, (extra, empty_cache) in RUNS.items():
            seconds[name].append(timed(extra, empty_cache))
    print(f"load average {os.getloadavg()[0]:.2f} after the runs")
    print("| `crowdnav evaluate --policy orca` | s (min / median / max) |")
    print("|---|---|")
    for name, values in seconds.items():
        print(f"| {name} | {min(values):.2f} / {statistics.median(values):.2f} / {max(values):.2f} |")


if __name__ == "__main__":
    main()
