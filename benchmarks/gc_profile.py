"""Python's garbage collector in one process: how many collections of each generation ran and for
how long (gc callbacks), in a `crowdnav` command (split into those while its parser is built,
which imports the packages, and those after) or in a first `CrowdNavEnv` reset and step.

    python benchmarks/gc_profile.py [--empty-cache] evaluate --policy orca --episodes 1 --out /tmp/run --overwrite -q
    python benchmarks/gc_profile.py [--empty-cache] --env

With `--empty-cache` numba's cache is a fresh directory (a first run: everything compiles).
"""

from __future__ import annotations

import argparse
import gc
import os
import sys
import tempfile
import time


class Collections:
    """Counts and seconds of collections by generation, under the current phase's name."""

    def __init__(self) -> None:
        self.phase = "start-up"
        self.counts: dict[str, list[int]] = {}
        self.seconds: dict[str, list[float]] = {}
        self._started = 0.0

    def __call__(self, event: str, info: dict) -> None:
        if event == "start":
            self._started = time.perf_counter()
            return
        generation = info["generation"]
        self.counts.setdefault(self.phase, [0, 0, 0])[generation] += 1
        self.seconds.setdefault(self.phase, [0.0, 0.0, 0.0])[generation] += time.perf_counter() - self._started


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--empty-cache", action="store_true")
    parser.add_argument("--env", action="store_true", help="a first CrowdNavEnv reset and step instead of a command")
    args, command = parser.parse_known_args()
    if not args.env and not command:
        parser.error("give a crowdnav command (e.g. evaluate --policy orca --episodes 1 --out DIR -q) or --env")
    cache = tempfile.TemporaryDirectory() if args.empty_cache else None
    if cache is not None:
        os.environ["NUMBA_CACHE_DIR"] = cache.name  # before numba is imported
    collections = Collections()
    gc.callbacks.append(collections)
    start = time.perf_counter()
    if args.env:
        from crowdnav.envs import CrowdNavEnv

        env = CrowdNavEnv()
        env.reset(seed=0)
        env.step(0)
    else:
        from crowdnav.cli import main as cli

        build_parser = cli.build_parser

        def timed_build_parser():
            collections.phase = "building the parser"
            try:
                return build_parser()
            finally:
                collections.phase = "the command"

        cli.build_parser = timed_build_parser
        status = cli.main(command)
        if status:
            sys.exit(status)
    total = time.perf_counter() - start
    gc.callbacks.remove(collections)
    print(f"{'--env' if args.env else ' '.join(command)}: {total:.2f} s in all{', empty cache' * args.empty_cache}")
    print("| phase | collections (gen 0 / 1 / 2) | s collecting (gen 0 / 1 / 2) | s in all |")
    print("|---|---|---|---|")
    for phase, counts in collections.counts.items():
        seconds = collections.seconds[phase]
        print(f"| {phase} | {' / '.join(map(str, counts))} | {' / '.join(f'{s:.3f}' for s in seconds)} "
              f"| {sum(seconds):.3f} |")


if __name__ == "__main__":
    main()
