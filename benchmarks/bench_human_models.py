"""Human-model step cost at 5, 20, 100 and 1000 humans, for one env and for batches of envs.

Humans stand uniformly at random in a square sized for 0.25 humans per m^2, each walking to a
random goal, so that every size sees a similar local density. Run: python benchmarks/bench_human_models.py
"""

from __future__ import annotations

import argparse

import numpy as np

from common import best_time, machine, print_table
from crowdnav.presets import load_preset
from crowdnav.sim.simulator import make_human_model
from crowdnav.sim.state import empty_state

MODELS = {"orca": {"type": "orca"}, "social_force": {"type": "social_force"}, "linear": {"type": "linear"}}


def crowd_state(num_envs: int, num_humans: int, seed: int = 0):
    rng = np.random.default_rng(seed)
    side = np.sqrt(num_humans / 0.25)
    s = empty_state(num_envs, num_humans, 0)
    s.human_position[:] = rng.uniform(-side / 2, side / 2, (num_envs, num_humans, 2))
    s.human_goal[:] = rng.uniform(-side / 2, side / 2, (num_envs, num_humans, 2))
    s.human_velocity[:] = rng.uniform(-0.5, 0.5, (num_envs, num_humans, 2))
    s.human_active[:] = True
    s.robot_position[:] = side  # out of the way and invisible
    return s


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--quick", action="store_true", help="fewer sizes, for a smoke run")
    args = parser.parse_args()
    sizes = [5, 20] if args.quick else [5, 20, 100, 1000]
    batches = [1, 64] if args.quick else [1, 64, 256]
    print(f"machine: {machine()}")
    rows = []
    for name, model_cfg in MODELS.items():
        model = make_human_model(load_preset("crowdnav", {"human_model": model_cfg}))
        for n in sizes:
            for e in batches:
                if n * e > 64_000:
                    continue
                state = crowd_state(e, n)
                running = np.ones(e, dtype=bool)
                seconds = best_time(lambda: model.velocities(state, 0.25, running))
                rows.append([name, n, e, f"{seconds * 1e3:.3f}", f"{seconds / e * 1e6:.2f}",
                             f"{e / seconds:,.0f}"])
    print_table("human model step (velocities for all humans of all envs)",
                ["model", "humans", "envs", "ms/call", "us/env-step", "env-steps/s"], rows)


if __name__ == "__main__":
    main()
