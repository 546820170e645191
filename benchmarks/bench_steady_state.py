"""Steady-state cost of an env-step, autoresets included: CrowdNavVectorEnv resetting its ended
envs together (one kernel call) against one env at a time, in one run, and the single CrowdNavEnv.

After a warm-up long enough for the episodes to end at scattered steps, the steps are timed in
chunks; the table gives min / median / max over the chunks (µs per env-step) and the ratio of
the medians. Random lattice actions, ORCA humans, circle crossing (5 humans on CrowdNav's 4 m
circle; 50 on a 20 m circle), and social force humans in walking groups (`group_strict`: 10
humans in 3 groups, and the crowd-size study's 50 in 15 on a 14 m circle), whose batched resets
are `GroupCrossing.sample_batch`, and CrowdNav's square crossing (`SquareCrossing.sample_batch`);
the VectorEnv on its default threads unless `--threads N`
(`bench_env_threads.py` compares thread counts in one run).

    python benchmarks/bench_steady_state.py [--chunks 30] [--threads N] [--settings HUMANS ...]
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

import numpy as np

from common import host_speed, machine, spread
from crowdnav.envs import CrowdNavEnv, CrowdNavVectorEnv
from crowdnav.sim.env_threads import default_threads
from crowdnav.sim.scenarios.base import sample_episode

# The crowd-size study's largest group crowd (experiments/study/scaling.yaml).
STUDY_50 = {"scenario.num_humans": 50, "scenario.num_groups": 15, "scenario.circle_radius": 14.0, "time_limit": 70.0}
SETTINGS = {  # humans: (preset, overrides)
    "5": ("crowdnav", {"scenario.num_humans": 5}),
    "50": ("crowdnav", {"scenario.num_humans": 50, "scenario.circle_radius": 20.0}),
    "10 in 3 groups (group_strict)": ("group_strict", {}),
    "50 in 15 groups (group_strict)": ("group_strict", STUDY_50),
    "5 on a square (square_crossing)": ("square_crossing", {}),
}


def chunk_times(step, steps_per_chunk: int, chunks: int, env_steps_per_step: int) -> list[float]:
    times = []
    for _ in range(chunks):
        start = time.perf_counter()
        for _ in range(steps_per_chunk):
            step()
        times.append((time.perf_counter() - start) / (steps_per_chunk * env_steps_per_step) * 1e6)
    return times


class OneAtATime:
    """A scenario's episodes, one `sample_episode` per env (it hides `sample_batch` from the simulator)."""

    def __init__(self, scenario) -> None:
        self.scenario, self.max_humans, self.max_walls = scenario, scenario.max_humans, scenario.max_walls

    def sample(self, rng):
        return sample_episode(self.scenario, rng)

    def new_goal(self, rng, position):
        return self.scenario.new_goal(rng, position)


def vector_env(humans: str, envs: int, batched: bool, warmup: int, chunks: int, threads: int) -> list[float]:
    preset, overrides = SETTINGS[humans]
    vec = CrowdNavVectorEnv(num_envs=envs, preset=preset, overrides=overrides, threads=threads)
    if not batched:
        vec.sim.scenario = OneAtATime(vec.sim.scenario)
    vec.reset(seed=0)
    rng = np.random.default_rng(0)
    step = lambda: vec.step(rng.integers(0, 81, envs))  # noqa: E731
    for _ in range(warmup):
        step()
    return chunk_times(step, 10, chunks, envs)


def single_env(humans: str, warmup: int, chunks: int) -> list[float]:
    preset, overrides = SETTINGS[humans]
    env = CrowdNavEnv(preset, overrides=overrides)
    env.reset(seed=0)
    actions = iter(np.random.default_rng(0).integers(81, size=warmup + 200 * chunks).tolist())  # drawn up front

    def step():
        _, _, terminated, truncated, _ = env.step(next(actions))
        if terminated or truncated:
            env.reset()

    for _ in range(warmup):
        step()
    return chunk_times(step, 200, chunks, 1)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--chunks", type=int, default=30)
    parser.add_argument("--envs", type=int, default=1024)
    parser.add_argument("--threads", type=int, default=default_threads(), help="the VectorEnv's (default: its own)")
    parser.add_argument("--settings", nargs="+", default=list(SETTINGS), choices=list(SETTINGS), metavar="HUMANS",
                        help=f"the VectorEnv rows (default: all of {list(SETTINGS)})")
    args = parser.parse_args()
    print(f"{machine()}, load average {os.getloadavg()[0]:.2f}, {host_speed()} before the runs; "
          f"VectorEnv threads={args.threads}")
    print("| env | humans | envs | resets | µs per env-step (min / median / max) | one at a time / batched |")
    print("|---|---|---|---|---|---|")
    for humans in args.settings:
        batched = vector_env(humans, args.envs, True, 200, args.chunks, args.threads)
        one_at_a_time = vector_env(humans, args.envs, False, 200, args.chunks, args.threads)
        ratio = statistics.median(one_at_a_time) / statistics.median(batched)
        print(f"| VectorEnv | {humans} | {args.envs} | batched | {spread(batched)} | {ratio:.2f} |")
        print(f"| VectorEnv | {humans} | {args.envs} | one env at a time | {spread(one_at_a_time)} | |", flush=True)
    print(f"| Env | 5 | 1 | batched | {spread(single_env('5', 500, args.chunks))} | |")


if __name__ == "__main__":
    main()
