"""PPO rollout speed: crowdnav's batched SB3 adapter against SB3's DummyVecEnv of single envs.

Both collect PPO rollouts (env steps plus policy inference, no updates) with the same network
(the attention extractor over humans) in the group_strict setting, through SB3's own
`collect_rollouts`; then both run whole `learn` calls (rollouts and updates). Rounds alternate
between the two so that host load hits both alike; each round includes the resets of the
episodes that end in it. Run: python benchmarks/bench_ppo.py [--rounds 5]
"""

from __future__ import annotations

import argparse
import statistics
import time

import torch
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import CallbackList
from stable_baselines3.common.vec_env import DummyVecEnv

from common import machine, print_table
from crowdnav.envs import CrowdNavEnv
from crowdnav.envs.sb3 import SB3VecEnv
from crowdnav.policies.networks.attention_extractor import AttentionExtractor
from crowdnav.presets import load_preset

POLICY_KWARGS = {"net_arch": [64, 64], "features_extractor_class": AttentionExtractor,
                 "features_extractor_kwargs": {"entities": "humans"}}


def make_model(env, n_steps: int) -> PPO:
    return PPO("MultiInputPolicy", env, n_steps=n_steps, batch_size=1024, n_epochs=4, seed=0, device="cpu",
               policy_kwargs=POLICY_KWARGS)


def rollout_rate(model: PPO) -> float:
    """Env-steps per second of one `collect_rollouts` call."""
    callback = CallbackList([])
    callback.init_callback(model)
    start = time.perf_counter()
    model.collect_rollouts(model.env, callback, model.rollout_buffer, n_rollout_steps=model.n_steps)
    return model.n_steps * model.env.num_envs / (time.perf_counter() - start)


def learn_rate(model: PPO, steps: int) -> float:
    start = time.perf_counter()
    model.learn(steps, reset_num_timesteps=False)
    return steps / (time.perf_counter() - start)


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--envs", type=int, default=32, help="envs of the batched adapter")
    args = parser.parse_args()
    torch.set_num_threads(1)
    print(f"machine: {machine()}, torch {torch.__version__}, 1 thread")
    config = load_preset("group_strict")
    ours = make_model(SB3VecEnv.make(args.envs, config=config), 4096 // args.envs)
    dummy = make_model(DummyVecEnv([lambda: CrowdNavEnv(config=config) for _ in range(8)]), 512)
    for model in (ours, dummy):
        model._setup_learn(10**9)  # first reset, as learn() does
        rollout_rate(model)  # warm-up: numba compilation
        model.rollout_buffer.reset()
    rates = {"ours": [], "dummy": []}
    learn = {"ours": [], "dummy": []}
    for _ in range(args.rounds):
        for name, model in (("ours", ours), ("dummy", dummy)):
            rates[name].append(rollout_rate(model))
            model.rollout_buffer.reset()
            learn[name].append(learn_rate(model, 4096))
    rows = []
    for label, table in (("rollouts (no updates)", rates), ("learn (rollouts + updates)", learn)):
        for name, env in (("ours", f"SB3VecEnv over CrowdNavVectorEnv, {args.envs} envs"),
                          ("dummy", "DummyVecEnv of 8 CrowdNavEnv")):
            r = table[name]
            rows.append([label, env, f"{min(r):,.0f}", f"{statistics.median(r):,.0f}", f"{max(r):,.0f}"])
        rows.append([label, "ratio of medians", "", f"{statistics.median(table['ours']) / statistics.median(table['dummy']):.1f}x", ""])
    print_table(f"PPO env-steps per second, group_strict (10 humans), {args.rounds} alternating rounds of 4096 steps",
                ["phase", "env", "min", "median", "max"], rows)


if __name__ == "__main__":
    main()
