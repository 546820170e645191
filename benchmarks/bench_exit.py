"""What a `crowdnav` process spends after its command has returned: the interpreter's teardown (a
normal exit, `sys.exit(main())`) against `crowdnav.cli.main.run`'s exit, which skips it (the
`crowdnav` command's), for `evaluate --policy orca --episodes 1` on a warm numba cache and on an
empty one (a first run, whose compiled kernels a teardown frees). Each process prints the time
when its command returned; the script takes the time until the process has ended, and the whole
process's wall time. The two exits alternate, each round in the same order; min / median / max
over the rounds.

    python benchmarks/bench_exit.py [--repeats 7]
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time

from common import host_speed, machine, print_table, spread

# The command, its return time printed, then the exit under test.
SCRIPT = """
import sys, time
import crowdnav.cli.main as cli
command = cli.main
def main(argv=None):
    status = command(argv)
    print(repr(time.time()), file=sys.stderr, flush=True)
    return status
cli.main = main
if sys.argv.pop(1) == "run":
    cli.run()
sys.exit(main())
"""
COMMAND = ["evaluate", "--policy", "orca", "--episodes", "1", "--quiet"]
EXITS = {"normal exit (teardown)": "normal", "`run`'s exit": "run"}


def timed(exit_mode: str, empty_cache: bool) -> tuple[float, float]:
    """(seconds from the command's return to the process's end, the process's wall seconds)."""
    with tempfile.TemporaryDirectory() as cache:
        env = {**os.environ, **({"NUMBA_CACHE_DIR": cache} if empty_cache else {})}
        start = time.perf_counter()
        proc = subprocess.run([sys.executable, "-c", SCRIPT, exit_mode, *COMMAND], stdout=subprocess.DEVNULL,
                              stderr=subprocess.PIPE, text=True, check=True, env=env)
        ended, wall = time.time(), time.perf_counter() - start
    return ended - float(proc.stderr.strip().splitlines()[-1]), wall


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    args = parser.parse_args()
    print(machine(), host_speed(), "before the runs")
    timed("normal", False)  # a warm cache for the warm rows
    results: dict[tuple[str, bool], list[tuple[float, float]]] = {}
    for _ in range(args.repeats):
        for empty_cache in (False, True):
            for mode in EXITS.values():
                results.setdefault((mode, empty_cache), []).append(timed(mode, empty_cache))
    print(host_speed(), "after the runs")
    rows = []
    for empty_cache in (False, True):
        for name, mode in EXITS.items():
            runs = results[mode, empty_cache]
            rows.append([f"1 episode, {'empty' if empty_cache else 'warm'} cache, {name}",
                         spread([r[0] for r in runs], 3), spread([r[1] for r in runs], 3)])
    print_table("", ["`evaluate --policy orca`", "after the command, s", "whole process, s"], rows)


if __name__ == "__main__":
    main()
