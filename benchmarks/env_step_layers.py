"""Where a single `CrowdNavEnv` step's time goes: the same episodes (5 ORCA humans, random lattice
actions drawn up front, a new training episode whenever one ends) stepped through each layer in
turn, from the simulator up to the Gymnasium env, so that the difference between two rows is
the cost of a layer's own work (`CrowdNavEnv` steps in one kernel call, `crowdnav.envs.one_call_step`:
its row through the VectorEnv's layers is the path that call replaces); then some parts timed on
their own. Rounds alternate the rows.

    python benchmarks/env_step_layers.py [--steps 20000]
"""

from __future__ import annotations

import argparse
import itertools
import os
import statistics
import time
from typing import Callable

import numpy as np
from common import machine

from crowdnav.envs import CrowdNavEnv

ROUNDS = 7


def interleaved(runs: dict[str, tuple[Callable[[], object], int]]) -> dict[str, str]:
    """min / median / max over rounds of µs per call of each run, the runs alternating within
    every round so that the machine's drift hits all alike."""
    times: dict[str, list[float]] = {name: [] for name in runs}
    for run, _ in runs.values():
        run()
    for _ in range(ROUNDS):
        for name, (run, calls) in runs.items():
            start = time.perf_counter()
            for _ in range(calls):
                run()
            times[name].append((time.perf_counter() - start) / calls * 1e6)
    return {name: f"{min(t):.1f} / {statistics.median(t):.1f} / {max(t):.1f}" for name, t in times.items()}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=20000)
    args = parser.parse_args()
    env = CrowdNavEnv()
    env.reset(seed=0)
    sim, vector = env.sim, env.vector
    actions = np.random.default_rng(0).integers(81, size=100_000).tolist()
    velocities = [vector.actions[a][None] for a in range(len(vector.actions))]
    seeds = np.random.default_rng(1)
    step = itertools.count()

    def action() -> int:
        return actions[next(step) % len(actions)]

    def simulator() -> None:
        result = sim.step(velocities[action()])
        if result.terminated[0] or result.truncated[0]:
            sim.reset([vector.episode_seed_from(seeds)])

    def vector_env() -> None:
        _, _, terminated, truncated, _ = vector.step(np.array([action()]))
        if terminated[0] or truncated[0]:
            vector.reset()

    def gym_env() -> None:
        _, _, terminated, truncated, _ = env.step(action())
        if terminated or truncated:
            env.reset()

    layered = CrowdNavEnv()  # stepping through its one-env VectorEnv: the path before the one-call step
    layered._one_call = None
    layered.reset(seed=0)

    def layered_env() -> None:
        _, _, terminated, truncated, _ = layered.step(action())
        if terminated or truncated:
            layered.reset()

    running = np.ones(1, dtype=bool)

    def humans() -> None:
        sim.forget_planned()
        sim.planned_human_velocity(running)

    layers = interleaved({
        "CrowdSimulator.step, with its resets": (simulator, args.steps),
        "CrowdNavVectorEnv.step (1 env), with its resets": (vector_env, args.steps),
        "CrowdNavEnv.step, with its resets": (gym_env, args.steps),
        "CrowdNavEnv.step through the one-env VectorEnv's layers, with its resets": (layered_env, args.steps),
    })
    env.reset(seed=0)
    parts = interleaved({
        "the humans' velocities (ORCA, at an episode's start)": (humans, args.steps),
        "the observation": (vector.observe, args.steps),
        "CrowdNavEnv.reset (a new training episode)": (env.reset, args.steps // 10),
    })
    rows = list(layers.items()) + list(parts.items())
    print(f"{machine()}, load average {os.getloadavg()[0]:.2f}; min / median / max over {ROUNDS} rounds")
    print("| layer | µs per call |")
    print("|---|---|")
    for name, value in rows:
        print(f"| {name} | {value} |")


if __name__ == "__main__":
    main()
