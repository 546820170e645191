"""ORCA's agent arrays written by NumPy (`write_agents`) and by a kernel (`fill_agents_kernel`,
what `ORCAHumans` uses from `FILL_KERNEL_MIN_ENVS` envs on), in one run.

Two VectorEnvs of the same setting (ORCA humans, 1024 envs: 5 on CrowdNav's 4 m circle, 50 on a
20 m one) step the same random lattice actions, autoresets included, one with each fill; their
chunks of steps alternate, so both see the same host. Then each fill alone on a stepped state.
The table gives µs (min / median / max over the chunks) and the ratios of the medians; the two
envs must end in the same state.

    python benchmarks/bench_agent_fill.py [--chunks 20]
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

import numpy as np

import crowdnav.sim.humans.orca as orca
from bench_steady_state import spread
from common import host_speed, machine
from crowdnav.envs import CrowdNavVectorEnv
from crowdnav.sim.humans.orca_kernel import AgentArrays

SETTINGS = {"5": {"scenario.num_humans": 5}, "50": {"scenario.num_humans": 50, "scenario.circle_radius": 20.0}}
ENVS = 1024
KERNEL, NUMPY = orca.FILL_KERNEL_MIN_ENVS, 10**12  # thresholds: the kernel from 512 envs on, or never


def steady_state(overrides: dict, chunks: int) -> tuple[list[list[float]], bool]:
    """µs per env-step of the kernel-filled and the NumPy-filled env, chunks alternating."""
    vecs = [CrowdNavVectorEnv(ENVS, overrides=overrides) for _ in range(2)]
    rngs = [np.random.default_rng(0) for _ in vecs]
    times: list[list[float]] = [[], []]
    for vec in vecs:
        vec.reset(seed=0)
    for chunk in range(chunks + 2):  # the first two: warm-up
        for k, (vec, rng, threshold) in enumerate(zip(vecs, rngs, (KERNEL, NUMPY))):
            orca.FILL_KERNEL_MIN_ENVS = threshold
            start = time.perf_counter()
            for _ in range(50):
                vec.step(rng.integers(0, 81, ENVS))
            if chunk >= 2:
                times[k].append((time.perf_counter() - start) / (50 * ENVS) * 1e6)
    orca.FILL_KERNEL_MIN_ENVS = KERNEL
    same = all(np.array_equal(getattr(vecs[0].sim.state, name), getattr(vecs[1].sim.state, name))
               for name in ("human_position", "human_velocity", "robot_position", "time"))
    return times, same


def fills(overrides: dict, chunks: int) -> list[list[float]]:
    """µs per call of `fill_agents_kernel` and `write_agents` on a stepped state, alternating."""
    vec = CrowdNavVectorEnv(ENVS, overrides=overrides)
    vec.reset(seed=0)
    for _ in range(20):
        vec.step(np.zeros(ENVS, dtype=int))
    s, running = vec.sim.state, np.ones(ENVS, dtype=bool)
    agents = AgentArrays().get(ENVS, s.max_humans + 1)
    runs = [lambda: orca.fill_agents_kernel(s.human_position, s.human_velocity, s.human_radius, s.human_v_pref,
                                            s.human_active, s.human_goal, s.robot_position, s.robot_velocity,
                                            s.robot_radius, s.robot_v_pref, s.robot_visible, running, 0.01, *agents),
            lambda: orca.write_agents(s, running, 0.01, agents)]
    times: list[list[float]] = [[], []]
    for _ in range(chunks):
        for k, run in enumerate(runs):
            start = time.perf_counter()
            for _ in range(100):
                run()
            times[k].append((time.perf_counter() - start) / 100 * 1e6)
    return times


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--chunks", type=int, default=20)
    args = parser.parse_args()
    print(f"{machine()}, load average {os.getloadavg()[0]:.2f}, {host_speed()} before the runs")
    print("| humans | measure | kernel | NumPy | NumPy / kernel | same state |")
    print("|---|---|---|---|---|---|")
    for humans, overrides in SETTINGS.items():
        (kernel, numpy), same = steady_state(overrides, args.chunks)
        ratio = statistics.median(numpy) / statistics.median(kernel)
        print(f"| {humans} | µs per env-step, {ENVS} envs | {spread(kernel)} | {spread(numpy)} | {ratio:.2f} "
              f"| {same} |")
        kernel, numpy = fills(overrides, args.chunks)
        ratio = statistics.median(numpy) / statistics.median(kernel)
        print(f"| {humans} | µs per fill | {spread(kernel)} | {spread(numpy)} | {ratio:.2f} | |", flush=True)


if __name__ == "__main__":
    main()
