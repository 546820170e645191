"""Whole-process costs as a user meets them: `crowdnav evaluate --policy orca` on 500 test
episodes (also with `--out`: writing their records) and on 1 episode with numba's cache warm, and
on 1 episode on an empty cache (a first run on a new machine: every kernel it needs compiles),
and the same with walls (`--preset corridor`: ORCA compiles its walls code); in the group setting (`--preset group_strict`: social force, walking groups) on 500
episodes, warm, and on 1 episode, empty; and a first `CrowdNavEnv` reset and step on an empty
cache (what a `gym.make` user waits for once per machine) and on a warm one (in every new process).

The commands alternate, each round in the same order, so that drifts of the machine's speed hit
all alike; the table gives min / median / max over the rounds, and each command's CPU seconds
(its processes together) and the blocks it read
from disk (0: the files came from the page cache, so a slow run was the CPU's). An empty cache
is a fresh NUMBA_CACHE_DIR per run. With `--baseline CHECKOUT` (another clone of crowdnav, e.g. an older
commit) every command also runs from that checkout's `src/`, alternating with this one's (the
`crowdnav` command as `python -m crowdnav.cli.main`), and the table adds the ratio of the medians.
`--only TEXT` runs the commands whose row names contain TEXT (e.g. `--only "warm cache"`).

    python benchmarks/bench_startup.py [--repeats 5] [--baseline /tmp/base] [--only TEXT]
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import NamedTuple

from common import host_speed, machine

EVALUATE = ["crowdnav", "evaluate", "--policy", "orca", "--quiet"]
CORRIDOR = EVALUATE + ["--preset", "corridor", "--episodes", "1"]
GROUPS = EVALUATE + ["--preset", "group_strict"]  # walking groups, social force
SQUARE = EVALUATE + ["--preset", "square_crossing", "--episodes", "1"]
DENSE = EVALUATE + ["--humans", "50", "--set", "scenario.circle_radius=20", "--episodes", "100"]  # 5100 agents a batch
FIRST_STEP = "from crowdnav.envs import CrowdNavEnv; env = CrowdNavEnv(); env.reset(seed=0); env.step(0)"
OUT = "{out}"  # a fresh directory for each run
RUNS = {  # the command, whether numba's cache starts empty, and its environment variables
    "`evaluate --policy orca`, 500 test episodes, warm cache": (EVALUATE, False, {}),
    "the same with `--out` (writing the summary, table and 500 records), warm cache":
        (EVALUATE + ["--out", OUT], False, {}),
    "`evaluate --policy orca`, 1 episode, warm cache": (EVALUATE + ["--episodes", "1"], False, {}),
    "`evaluate --policy orca`, 1 episode, empty cache": (EVALUATE + ["--episodes", "1"], True, {}),
    "`evaluate --policy orca --preset corridor` (walls), 1 episode, empty cache": (CORRIDOR, True, {}),
    "`evaluate --policy orca --preset group_strict` (groups), 500 test episodes, warm cache": (GROUPS, False, {}),
    "`evaluate --policy orca --preset group_strict` (groups), 1 episode, empty cache":
        (GROUPS + ["--episodes", "1"], True, {}),
    "`evaluate --policy orca --preset square_crossing`, 1 episode, empty cache": (SQUARE, True, {}),
    "`evaluate --policy orca --humans 50` (20 m circle), 100 episodes, empty cache": (DENSE, True, {}),
    "a first `CrowdNavEnv` reset and step, empty cache": ([sys.executable, "-c", FIRST_STEP], True, {}),
    "a first `CrowdNavEnv` reset and step, warm cache": ([sys.executable, "-c", FIRST_STEP], False, {}),
}


class Run(NamedTuple):
    seconds: float  # wall clock
    cpu: float  # user + system seconds of the process and the children it waited for
    blocks_read: int  # from disk (0: everything came from the page cache)


def timed(command: list[str], empty_cache: bool, variables: dict[str, str], checkout: Path | None = None) -> Run:
    """One whole process; `checkout`: run that clone's `src/` (`crowdnav` through `python -m`)."""
    env = {**os.environ, **variables}
    if checkout is not None:
        if command[0] == "crowdnav":
            command = [sys.executable, "-m", "crowdnav.cli.main", *command[1:]]
        env["PYTHONPATH"] = str(checkout / "src")
    with tempfile.TemporaryDirectory() as cache:
        command = [arg.replace(OUT, os.path.join(cache, "run")) for arg in command]
        if empty_cache:
            env["NUMBA_CACHE_DIR"] = cache
        before, start = resource.getrusage(resource.RUSAGE_CHILDREN), time.perf_counter()
        subprocess.run(command, check=True, stdout=subprocess.DEVNULL, env=env)
        seconds, after = time.perf_counter() - start, resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime
    return Run(seconds, cpu, after.ru_inblock - before.ru_inblock)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--baseline", type=Path, help="another crowdnav checkout, timed alternately")
    parser.add_argument("--only", default="", help="run only the commands whose names contain this")
    args = parser.parse_args()
    rows = {name: run for name, run in RUNS.items() if args.only in name}
    if not rows:
        parser.error(f"no command's name contains {args.only!r}")
    checkouts = {"crowdnav": None} if args.baseline is None else {
        "baseline": args.baseline.resolve(), "this checkout": Path(__file__).resolve().parents[1]}
    print(f"{machine()}, load average {os.getloadavg()[0]:.2f}, {host_speed()} before the runs")
    for checkout in checkouts.values():
        timed(EVALUATE, False, {}, checkout)  # fills the default cache
    runs: dict[tuple[str, str], list[Run]] = {(name, label): [] for name in rows for label in checkouts}
    for _ in range(args.repeats):
        for name, (command, empty_cache, variables) in rows.items():
            for label, checkout in checkouts.items():
                runs[name, label].append(timed(command, empty_cache, variables, checkout))
    print(f"load average {os.getloadavg()[0]:.2f}, {host_speed()} after the runs")
    seconds = {k: [run.seconds for run in v] for k, v in runs.items()}
    spread = {k: f"{min(v):.2f} / {statistics.median(v):.2f} / {max(v):.2f}" for k, v in seconds.items()}
    if args.baseline is None:
        print("| command | s (min / median / max) | CPU s, median | blocks read, max |")
        print("|---|---|---|---|")
        for name in rows:
            cpu = statistics.median(run.cpu for run in runs[name, "crowdnav"])
            blocks = max(run.blocks_read for run in runs[name, "crowdnav"])
            print(f"| {name} | {spread[name, 'crowdnav']} | {cpu:.2f} | {blocks} |")
        return
    print(f"| command | {args.baseline}, s | this checkout, s | baseline / this |")
    print("|---|---|---|---|")
    for name in rows:
        ratio = statistics.median(seconds[name, "baseline"]) / statistics.median(seconds[name, "this checkout"])
        print(f"| {name} | {spread[name, 'baseline']} | {spread[name, 'this checkout']} | {ratio:.2f} |")


if __name__ == "__main__":
    main()
