"""A batched Gymnasium VectorEnv: all envs step through the simulator's kernels in one call."""

from __future__ import annotations

from typing import Any, Sequence

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode
from gymnasium.vector.utils import batch_space

from crowdnav.envs.actions import continuous_space
from crowdnav.envs.crowd_env import action_table, resolve_config
from crowdnav.envs.observation import observation_space, observe
from crowdnav.sim.config import SimConfig
from crowdnav.sim.outcome import Outcome
from crowdnav.sim.simulator import CrowdSimulator
from crowdnav.sim.splits import random_train_seed

OUTCOME_NAMES = np.array([o.name.lower() for o in Outcome])


class CrowdNavVectorEnv(gym.vector.VectorEnv):
    """`num_envs` CrowdNavEnv episodes in lockstep, with next-step autoreset.

    Spaces and rewards are those of `CrowdNavEnv`, batched. After an env's episode ends, its next
    `step` ignores the action and starts a new episode (Gymnasium's NEXT_STEP autoreset).
    `reset(seed=s)` gives env i the episode seed s + i (or pass a list of seeds); later episodes
    draw training-split seeds from a generator seeded by `seed`.
    """

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP, "render_modes": []}

    def __init__(self, num_envs: int = 8, preset: str = "crowdnav", config: SimConfig | None = None,
                 overrides: dict[str, Any] | None = None, action_type: str = "discrete") -> None:
        self.config = resolve_config(preset, config, overrides)
        self.num_envs = num_envs
        self.sim = CrowdSimulator(self.config, num_envs=num_envs)
        self.actions = action_table(self.config, action_type)
        self.single_observation_space = observation_space(self.sim.scenario.max_humans, self.sim.scenario.max_walls)
        if self.actions is None:
            self.single_action_space = continuous_space(self.config.robot.kinematics, self.config.robot.v_pref)
        else:
            self.single_action_space = gym.spaces.Discrete(len(self.actions))
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_space = batch_space(self.single_action_space, num_envs)
        self._seed_rng = np.random.default_rng()
        self._needs_reset = np.zeros(num_envs, dtype=bool)
        self.episode_seeds = np.zeros(num_envs, dtype=np.int64)

    def reset(self, *, seed: int | Sequence[int] | None = None, options: dict[str, Any] | None = None):
        if seed is None:
            self._seed_rng = np.random.default_rng()
            seeds = [random_train_seed(self._seed_rng, self.config.splits) for _ in range(self.num_envs)]
        elif isinstance(seed, (int, np.integer)):
            self._seed_rng = np.random.default_rng(int(seed))
            seeds = [int(seed) + i for i in range(self.num_envs)]
        else:
            seeds = [int(s) for s in seed]
            if len(seeds) != self.num_envs:
                raise ValueError(f"got {len(seeds)} seeds for {self.num_envs} envs")
            self._seed_rng = np.random.default_rng(seeds)
        self.sim.reset(seeds)
        self.episode_seeds[:] = seeds
        self._needs_reset[:] = False
        return observe(self.sim.state), {"episode_seed": self.episode_seeds.copy()}

    def _robot_actions(self, actions: np.ndarray) -> np.ndarray:
        if self.actions is not None:
            index = np.asarray(actions, dtype=np.int64).reshape(self.num_envs)
            if (index < 0).any() or (index >= len(self.actions)).any():
                raise ValueError(f"actions must lie in [0, {len(self.actions)})")
            return self.actions[index]
        space = self.single_action_space
        return np.clip(np.asarray(actions, dtype=np.float64).reshape(self.num_envs, 2), space.low, space.high)

    def step(self, actions: np.ndarray):
        restart = np.flatnonzero(self._needs_reset)
        running = ~self._needs_reset
        result = self.sim.step(self._robot_actions(actions), running=running)
        if restart.size:
            seeds = [random_train_seed(self._seed_rng, self.config.splits) for _ in restart]
            self.sim.reset(seeds, restart)
            self.episode_seeds[restart] = seeds
        done = result.terminated | result.truncated
        self._needs_reset = done & running
        infos: dict[str, Any] = {
            "outcome": OUTCOME_NAMES[result.outcome],
            "min_gap": result.min_gap,
            "episode_seed": self.episode_seeds.copy(),
        }
        infos.update({f"reward_{k}": v for k, v in result.reward_terms.items()})
        return observe(self.sim.state), result.reward, result.terminated, result.truncated, infos
