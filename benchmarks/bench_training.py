"""Training cost: one SGD step and one planner decision per network, and the paper protocol's floor.

The paper protocol makes 10,000 episodes x 100 batches = 1,000,000 SGD steps of batch 100 (plus
50 epochs of imitation); their time alone is a floor under any implementation of that recipe on
this machine. Run: python benchmarks/bench_training.py [--train PRESET] to also time a whole run.
"""

from __future__ import annotations

import argparse
import tempfile
import time

import numpy as np
import torch

from common import best_time, machine, print_table
from crowdnav.envs.vector_env import CrowdNavVectorEnv
from crowdnav.policies.features import HUMAN_DIM, MAP_DIM
from crowdnav.policies.networks import NETWORKS, make_network
from crowdnav.policies.value_planner import ValuePlanner
from crowdnav.presets import load_preset
from crowdnav.sim.simulator import make_reward, make_termination
from crowdnav.training.config import load_train_config
from crowdnav.training.replay import Batch, ReplayMemory
from crowdnav.training.td_value import sgd_step, train

PAPER_SGD_STEPS = 10_000 * 100 + 50 * 1_000  # RL batches + imitation epochs over ~100k samples


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--train", default=None, help="also time a whole `crowdnav train` run with this preset")
    parser.add_argument("--policy", default="sarl")
    args = parser.parse_args()
    print(f"machine: {machine()}, torch {torch.__version__}, {torch.get_num_threads()} threads")
    config = load_preset("crowdnav")
    # A privileged env: the simulator lookahead reads the humans' next velocities from the
    # observation, which the env computes once per step (their cost is the env's, not the decision's).
    env = CrowdNavVectorEnv(1, config=config, action_type="continuous", privileged=True)
    obs, _ = env.reset(options={"episode_seeds": [100]})
    for _ in range(8):
        obs, *_ = env.step(np.array([[0.0, 0.8]]))
    rng = np.random.default_rng(0)
    rows = []
    for name in NETWORKS:
        network = make_network(name)
        decisions = []
        for transition in ("simulator", "constant_velocity"):
            planner = ValuePlanner(network.eval(), config.time_step, config.gamma, make_reward(config),
                                   make_termination(config), transition=transition)
            decisions.append(best_time(lambda: planner.act(obs)))
        human_dim = HUMAN_DIM if network.local_map is None else HUMAN_DIM + MAP_DIM
        samples = Batch(rng.normal(size=(10_000, 6)).astype(np.float32),
                        rng.normal(size=(10_000, 5, human_dim)).astype(np.float32), np.ones((10_000, 5), bool),
                        rng.normal(size=10_000).astype(np.float32))
        memory, fresh = ReplayMemory(10_000, 5, 6, human_dim), ReplayMemory(10_000, 5, 6, human_dim, True)
        memory.push(samples)
        fresh.push(Batch(*samples[:4], *samples[:3], np.full(10_000, 0.97, np.float32)))
        optimizer = torch.optim.SGD(network.train().parameters(), lr=1e-3, momentum=0.9)
        target = make_network(name).eval()
        step = best_time(lambda: sgd_step(network, optimizer, memory.sample(rng, 100)))
        fresh_step = best_time(lambda: sgd_step(network, optimizer, fresh.sample(rng, 100), target))
        rows.append([name, *(f"{d * 1e3:.2f}" for d in decisions), f"{step * 1e3:.2f}", f"{fresh_step * 1e3:.2f}",
                     f"{PAPER_SGD_STEPS * step / 60:.0f}"])
    print_table("value networks (5 humans, batch 100)",
                ["network", "decision ms, simulator lookahead", "decision ms, constant velocity", "SGD step ms",
                 "SGD step ms, fresh targets", "paper SGD floor (min)"], rows)
    if args.train:
        with tempfile.TemporaryDirectory() as out:
            start = time.perf_counter()
            train(load_train_config(args.train, args.policy), out, progress=False)
            print(f"\n`crowdnav train --policy {args.policy} --preset {args.train}`: {time.perf_counter() - start:.0f} s")


if __name__ == "__main__":
    main()
