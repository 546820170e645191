"""The batched env under Stable-Baselines3: PPO on 16 envs stepped together, then one evaluation.

crowdnav's own `crowdnav train --policy ppo_group` adds the attention extractor, validation,
checkpoints and curricula; this is the bare loop, for your own SB3 experiments.
Run: python examples/sb3_ppo.py [--steps 20000]
"""

from __future__ import annotations

import argparse

import numpy as np
from stable_baselines3 import PPO

from crowdnav.envs.sb3 import SB3VecEnv


def main(steps: int) -> float:
    venv = SB3VecEnv.make(16, preset="crowdnav", action_type="discrete")  # CrowdNav's 81-action lattice
    model = PPO("MultiInputPolicy", venv, n_steps=64, batch_size=256, seed=0, verbose=0)
    model.learn(steps)
    obs = venv.reset()
    returns = np.zeros(venv.num_envs)
    for _ in range(100):
        action, _ = model.predict(obs, deterministic=True)
        obs, reward, done, _ = venv.step(action)
        returns += reward
    print(f"mean reward over 100 steps of 16 envs after {steps} training steps: {returns.mean():.3f}")
    return float(returns.mean())


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--steps", type=int, default=20_000)
    main(parser.parse_args().steps)
