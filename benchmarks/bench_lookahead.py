"""Cost of one SARL decision with each lookahead predictor, at 10 humans (group_relaxed's crowd).

The shipped SARL model plans over the 81 lattice actions; the predictor runs once per decision
(the humans' next step is the same for every candidate). Rounds alternate the predictors in one
process, each round timing `--calls` decisions of one env; the ratio is of the medians against
constant velocity. Run: python benchmarks/bench_lookahead.py [--rounds 7] [--calls 200]
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np
import torch

from common import machine, print_table, spread
from crowdnav.envs.vector_env import CrowdNavVectorEnv
from crowdnav.policies import make_policy
from crowdnav.presets import load_preset

PREDICTORS = ("constant_velocity", "learned", "simulator")


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--rounds", type=int, default=7)
    parser.add_argument("--calls", type=int, default=200)
    parser.add_argument("--preset", default="group_relaxed")
    args = parser.parse_args()
    torch.set_num_threads(1)
    config = load_preset(args.preset)
    env = CrowdNavVectorEnv(1, config=config, privileged=True)
    obs, _ = env.reset(seed=0)
    for _ in range(8):  # into the crossing, where the humans are close
        obs, *_ = env.step(np.array([40]))
    planners = {name: make_policy("sarl", config, lookahead=name) for name in PREDICTORS}
    times: dict[str, list[float]] = {name: [] for name in PREDICTORS}
    for planner in planners.values():
        planner.act(obs)  # warm-up
    for _ in range(args.rounds):
        for name, planner in planners.items():
            start = time.perf_counter()
            for _ in range(args.calls):
                planner.act(obs)
            times[name].append((time.perf_counter() - start) / args.calls * 1e6)
    base = statistics.median(times["constant_velocity"])
    rows = [[name, spread(times[name], 0), f"{statistics.median(times[name]) / base:.2f}"] for name in PREDICTORS]
    print(f"machine: {machine()}, torch {torch.__version__}, 1 thread; {args.preset}, "
          f"{config.scenario.num_humans} humans, one env")
    print_table("SARL decision (µs, min / median / max over rounds)", ["lookahead", "µs", "x constant velocity"], rows)


if __name__ == "__main__":
    main()
