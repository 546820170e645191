"""How closely a PPO robot follows the privileged ceiling on its own states: the robot drives, the
ceiling labels the same states (it reads the true world), step by step over a batch of episodes.

Run: python experiments/imitation_check.py --model RUN/model.pt [--preset group_strict] [--envs 20] [--steps 30]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from crowdnav.envs.observation import WorldObservation
from crowdnav.envs.vector_env import CrowdNavVectorEnv
from crowdnav.evaluation.artifacts import machine_description as machine
from crowdnav.policies.ppo_policy import load_ppo
from crowdnav.policies.privileged_rollout import PrivilegedRollout
from crowdnav.presets import load_preset


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--model", required=True, help="a ppo_group model file or training directory")
    parser.add_argument("--preset", default="group_strict")
    parser.add_argument("--envs", type=int, default=20)
    parser.add_argument("--steps", type=int, default=30)
    parser.add_argument("--seed", type=int, default=5)
    args = parser.parse_args()
    setting = load_preset(args.preset)
    robot = load_ppo("ppo_group", args.model, setting.robot.v_pref)
    slots = robot.policy.observation_space["groups"].shape[0]  # the observed slots it was trained with
    env = CrowdNavVectorEnv(args.envs, config=setting, observation="groups", max_humans=slots)
    ceiling = PrivilegedRollout(setting)
    obs, _ = env.reset(seed=args.seed)
    straight = env.actions[np.argmax(env.actions[:, 1])]  # full speed toward +y, where every goal lies
    print(f"machine: {machine()}, {time.strftime('%Y-%m-%d')}; {args.model} on {args.preset}, {args.envs} episodes")
    print("| step | agreement with the ceiling | robot walks straight | ceiling walks straight |")
    print("|---|---|---|---|")
    for step in range(args.steps):
        acted, labelled = robot.act(obs), ceiling.act(WorldObservation().observe(env.state))
        same = np.abs(acted - labelled).sum(axis=1) < 1e-9
        print(f"| {step} | {same.mean():.2f} | {(np.abs(acted - straight).sum(axis=1) < 1e-9).mean():.2f} | "
              f"{(np.abs(labelled - straight).sum(axis=1) < 1e-9).mean():.2f} |")
        index = np.argmin(((env.actions[None] - acted[:, None]) ** 2).sum(-1), axis=1)
        obs, *_ = env.step(index)


if __name__ == "__main__":
    main()
