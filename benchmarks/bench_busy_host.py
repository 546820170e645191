"""`crowdnav evaluate --policy sarl` (500 test episodes, whole process) on a quiet host and beside
one CPU-bound process, with 1 torch thread (the default) and with 2.

Runs alternate (quiet, busy, quiet, busy, ...) so that drifts in the machine's speed hit both
alike; the busy process is a Python loop started before the run and killed after it.

    python benchmarks/bench_busy_host.py [--repeats 2] [--threads 1 2]
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))

from common import machine  # noqa: E402

COMMAND = ["crowdnav", "evaluate", "--policy", "sarl", "--quiet"]
BUSY = [sys.executable, "-c", "while True: pass"]


def timed(threads: int, busy: bool) -> float:
    hog = subprocess.Popen(BUSY) if busy else None
    try:
        time.sleep(0.5 if busy else 0.0)
        start = time.perf_counter()
        subprocess.run(COMMAND + ["--threads", str(threads)], check=True, stdout=subprocess.DEVNULL)
        return time.perf_counter() - start
    finally:
        if hog is not None:
            hog.kill()
            hog.wait()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=2)
    parser.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    args = parser.parse_args()
    print(f"{machine()}, load average {os.getloadavg()[0]:.2f} before the runs")
    print("| torch threads | quiet, s (min / median / max) | beside a busy process, s (min / median / max) "
          "| busy / quiet (medians) |")
    print("|---|---|---|---|")
    for threads in args.threads:
        quiet, busy = [], []
        for _ in range(args.repeats):
            quiet.append(timed(threads, False))
            busy.append(timed(threads, True))
        spread = lambda v: f"{min(v):.1f} / {statistics.median(v):.1f} / {max(v):.1f}"  # noqa: E731
        print(f"| {threads} | {spread(quiet)} | {spread(busy)} | {statistics.median(busy) / statistics.median(quiet):.2f} |",
              flush=True)


if __name__ == "__main__":
    main()
