"""Cost of one decision against crowd size, for every robot policy (study part d).

One env; the crowd is the group setting's (walking groups of 2-4 and lone walkers, 3 groups per 10
humans) on a circle whose radius grows with the crowd (group_strict's 5 m for 10 humans, so the
humans keep their spacing along it). Learned
policies use the shipped models, or untrained networks of the same shape where none ships (the
weights do not change the cost). `ppo` attends over every human, `ppo_group` over the reduced
group state. Run: python benchmarks/bench_decision_scaling.py [--sizes 5 10 20 50 100 200]
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np
import torch

from common import machine, print_table
from crowdnav.envs.vector_env import CrowdNavVectorEnv
from crowdnav.policies import make_policy
from crowdnav.policies.model_files import ModelFileError
from crowdnav.presets import load_preset

POLICIES = ("orca", "social_force", "sarl", "lm_sarl", "ppo", "ppo_group")


def untrained_ppo(name: str, env: CrowdNavVectorEnv):
    from crowdnav.policies.ppo_policy import PPO_POLICIES, PPORobot, actor_critic

    policy = actor_critic(env.single_observation_space, env.single_action_space, PPO_POLICIES[name], [64, 64])
    return PPORobot(policy, PPO_POLICIES[name], env.config.robot.v_pref, discrete=True)


def decision_times(robot, obs: dict[str, np.ndarray], repeats: int) -> list[float]:
    robot.act(obs)  # warm-up
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        robot.act(obs)
        times.append(time.perf_counter() - start)
    return times


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--sizes", nargs="+", type=int, default=[5, 10, 20, 50, 100, 200])
    parser.add_argument("--policies", nargs="+", default=list(POLICIES), choices=POLICIES)
    parser.add_argument("--repeats", type=int, default=50)
    args = parser.parse_args()
    torch.set_num_threads(1)
    print(f"machine: {machine()}, torch {torch.__version__}, 1 thread")
    rows = []
    for n in args.sizes:
        radius = max(5.0, 0.5 * n)  # humans start on the circle: its length grows with the crowd
        config = load_preset("group_strict", {"scenario.num_humans": n, "scenario.num_groups": max(1, n * 3 // 10),
                                              "scenario.circle_radius": float(radius)})
        for name in args.policies:
            observation = "groups" if name == "ppo_group" else "humans"
            env = CrowdNavVectorEnv(1, config=config, action_type="continuous", observation=observation,
                                    privileged=name in ("sarl", "lm_sarl"))
            obs, _ = env.reset(options={"split": "test", "cases": [0]})
            for _ in range(8):  # into the crossing
                obs, *_ = env.step(np.array([[0.0, 0.5]]))
            try:
                robot = make_policy(name, config)
            except ModelFileError:
                robot = untrained_ppo(name, env)
            times = decision_times(robot, obs, args.repeats)
            entities = int(obs["group_mask"].sum()) if name == "ppo_group" else n
            rows.append([name, n, entities, f"{min(times) * 1e3:.3f}", f"{statistics.median(times) * 1e3:.3f}",
                         f"{max(times) * 1e3:.3f}"])
    print_table(f"one decision (ms), {args.repeats} decisions each", ["policy", "humans", "entities seen", "min",
                                                                     "median", "max"], rows)


if __name__ == "__main__":
    main()
