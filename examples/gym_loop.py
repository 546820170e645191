"""A Gymnasium loop: one crowdnav env, a robot that walks straight at its goal, the outcome.

Run: python examples/gym_loop.py [--episodes 3]
"""

from __future__ import annotations

import argparse

import gymnasium as gym
import numpy as np

import crowdnav  # noqa: F401  (registers crowdnav/CrowdNav-v0 and the other ids)


def main(episodes: int) -> list[str]:
    env = gym.make("crowdnav/CrowdNav-v0", action_type="continuous")  # (vx, vy) actions
    outcomes = []
    for case in range(episodes):
        obs, info = env.reset(options={"split": "test", "case": case})
        done = False
        while not done:
            robot = obs["robot"]  # px, py, vx, vy, radius, gx, gy, v_pref, heading
            to_goal = robot[5:7] - robot[0:2]
            action = to_goal / max(np.linalg.norm(to_goal), 1e-9) * robot[7]
            obs, reward, terminated, truncated, info = env.step(action.astype(np.float32))
            done = terminated or truncated
        outcomes.append(info["outcome"])
        print(f"test case {case}: {info['outcome']}")
    env.close()
    return outcomes


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--episodes", type=int, default=3)
    main(parser.parse_args().episodes)
