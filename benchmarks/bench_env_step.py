"""Cost of one env-step through the Gymnasium Env and the batched VectorEnv (CrowdNav preset).

An env-step includes the humans' ORCA velocities, the robot's motion, the collision check, the
reward, outcomes, autoreset and the observation. Run: python benchmarks/bench_env_step.py
"""

from __future__ import annotations

import argparse

import numpy as np

from common import best_time, machine, print_table
from crowdnav.envs import CrowdNavEnv, CrowdNavVectorEnv


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--quick", action="store_true")
    args = parser.parse_args()
    print(f"machine: {machine()}")
    rows = []
    for humans in ([5] if args.quick else [5, 10, 20]):
        overrides = {"scenario.num_humans": humans, "scenario.circle_radius": max(4.0, humans * 0.4)}
        env = CrowdNavEnv(overrides=overrides)
        env.reset(seed=0)
        rng = np.random.default_rng(0)

        def single_step():
            _, _, terminated, truncated, _ = env.step(int(rng.integers(81)))
            if terminated or truncated:
                env.reset()

        seconds = best_time(single_step)
        rows.append(["Env", humans, 1, f"{seconds * 1e6:.1f}", f"{1 / seconds:,.0f}"])
        for e in ([64] if args.quick else [64, 256, 1024]):
            vec = CrowdNavVectorEnv(num_envs=e, overrides=overrides)
            vec.reset(seed=0)
            actions = rng.integers(0, 81, e)
            seconds = best_time(lambda: vec.step(actions))
            rows.append(["VectorEnv", humans, e, f"{seconds / e * 1e6:.2f}", f"{e / seconds:,.0f}"])
    print_table("env-step cost (ORCA humans, circle crossing, random lattice actions)",
                ["env", "humans", "envs", "us/env-step", "env-steps/s"], rows)


if __name__ == "__main__":
    main()
