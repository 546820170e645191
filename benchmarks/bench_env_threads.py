"""Steady-state VectorEnv env-steps with the humans' model on one thread and on several, in one run.

Settings: ORCA humans, 5 on CrowdNav's 4 m circle, 20 on an 8 m one, 50 on a 20 m one; social
force with walking groups, the crowd-size study's 50 humans (`group_strict`, 15 groups, a 14 m
circle); 1024 envs (a training batch) and 100 (`crowdnav evaluate`'s batch). Two VectorEnvs of the same setting, one
with `threads=1` and one with `threads=N` (default: every CPU this process may use), step the
same random lattice actions, autoresets included, after a warm-up long enough for episodes to
end at scattered steps; their chunks of steps alternate, so both see the same host. The table
gives µs per env-step (min / median / max over the chunks), the share of the one-thread env's
time spent in its human model (its arrays and kernel), the ratio of the medians, and whether
the two ended in the same state (they must: `crowdnav.sim.env_threads`). `--busy` runs one
CPU-bound process (a Python loop) beside the whole run, as on a shared machine.

    python benchmarks/bench_env_threads.py [--chunks 20] [--threads N] [--busy]
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time

import numpy as np
from bench_steady_state import STUDY_50, spread

from common import host_speed, machine
from crowdnav.envs import CrowdNavVectorEnv
from crowdnav.sim.env_threads import default_threads

SETTINGS = {  # name: (preset, overrides)
    "ORCA, 5": ("crowdnav", {"scenario.num_humans": 5}),
    "ORCA, 20": ("crowdnav", {"scenario.num_humans": 20, "scenario.circle_radius": 8.0}),
    "ORCA, 50": ("crowdnav", {"scenario.num_humans": 50, "scenario.circle_radius": 20.0}),
    "social force and groups, 50": ("group_strict", STUDY_50),
}
ROWS = [("ORCA, 5", 1024), ("ORCA, 50", 1024), ("ORCA, 5", 100), ("ORCA, 20", 100), ("ORCA, 50", 100),
        ("social force and groups, 50", 1024), ("social force and groups, 50", 100)]


def compare(setting: str, envs: int, threads: int, warmup: int, chunks: int):
    steps_per_chunk = max(10, 10240 // envs)  # (a chunk of 10240 env-steps or more)
    preset, overrides = SETTINGS[setting]
    vecs = [CrowdNavVectorEnv(num_envs=envs, preset=preset, overrides=overrides, threads=t) for t in (1, threads)]
    rngs = [np.random.default_rng(0) for _ in vecs]
    steps = [lambda vec=vec, rng=rng: vec.step(rng.integers(0, 81, envs)) for vec, rng in zip(vecs, rngs)]
    for vec, step in zip(vecs, steps):
        vec.reset(seed=0)
        for _ in range(warmup):
            step()
    in_model = [0.0]
    velocities = vecs[0].sim.human_model.velocities

    def timed_velocities(*args):
        start = time.perf_counter()
        out = velocities(*args)
        in_model[0] += time.perf_counter() - start
        return out

    vecs[0].sim.human_model.velocities = timed_velocities  # (the one-thread env's human model, timed)
    times: list[list[float]] = [[], []]
    for _ in range(chunks):
        for k, step in enumerate(steps):
            start = time.perf_counter()
            for _ in range(steps_per_chunk):
                step()
            times[k].append((time.perf_counter() - start) / (steps_per_chunk * envs) * 1e6)
    same = all(np.array_equal(getattr(vecs[0].sim.state, name), getattr(vecs[1].sim.state, name))
               for name in ("human_position", "human_velocity", "robot_position", "time"))
    share = in_model[0] / (sum(times[0]) * steps_per_chunk * envs * 1e-6)
    return times, same, share


def table(args: argparse.Namespace) -> None:
    print(f"| humans | envs | µs per env-step, 1 thread | their model's share | {args.threads} threads "
          f"| 1 thread / {args.threads} | same state |")
    print("|---|---|---|---|---|---|---|")
    for setting, envs in ROWS:
        (one, many), same, share = compare(setting, envs, args.threads, 200, args.chunks)
        ratio = statistics.median(one) / statistics.median(many)
        print(f"| {setting} | {envs} | {spread(one)} | {share:.0%} | {spread(many)} | {ratio:.2f} | {same} |",
              flush=True)



def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--chunks", type=int, default=20)
    parser.add_argument("--threads", type=int, default=default_threads())
    parser.add_argument("--busy", action="store_true", help="one CPU-bound process beside the run")
    args = parser.parse_args()
    print(f"{machine()}, load average {os.getloadavg()[0]:.2f}, {host_speed()} before the runs"
          + ("; one CPU-bound process beside them" if args.busy else ""))
    hog = subprocess.Popen([sys.executable, "-c", "while True: pass"]) if args.busy else None
    try:
        table(args)
    finally:
        if hog is not None:
            hog.kill()
            hog.wait()


if __name__ == "__main__":
    main()
