"""Stable-Baselines3's VecEnv contract over `CrowdNavVectorEnv`, keeping its batched step.

SB3 steps every env at once and expects the same-step autoreset of its `DummyVecEnv`: an env whose
episode ended is reset inside that step, and its last observation travels in
`infos[i]["terminal_observation"]` with `infos[i]["TimeLimit.truncated"]`. `CrowdNavVectorEnv`
does that natively (SAME_STEP autoreset), so this adapter only converts layouts.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from gymnasium.vector import AutoresetMode
from stable_baselines3.common.vec_env import VecEnv

from crowdnav.envs.vector_env import CrowdNavVectorEnv


class SB3VecEnv(VecEnv):
    """Wrap a SAME_STEP `CrowdNavVectorEnv` (make one with `SB3VecEnv.make(...)`)."""

    def __init__(self, env: CrowdNavVectorEnv) -> None:
        if env.autoreset_mode != AutoresetMode.SAME_STEP:
            raise ValueError("SB3VecEnv needs a CrowdNavVectorEnv with autoreset_mode=SAME_STEP")
        self.env = env
        super().__init__(env.num_envs, env.single_observation_space, env.single_action_space)
        self._actions: np.ndarray | None = None
        self._seed: int | None = None

    @classmethod
    def make(cls, num_envs: int, **kwargs: Any) -> SB3VecEnv:
        """A wrapped `CrowdNavVectorEnv(num_envs, **kwargs)` with same-step autoreset."""
        return cls(CrowdNavVectorEnv(num_envs, autoreset_mode=AutoresetMode.SAME_STEP, **kwargs))

    def reset(self) -> dict[str, np.ndarray]:
        """Reset every env (seeded by the last `seed` call) and return the batched observation."""
        obs, info = self.env.reset(seed=self._seed, options=self._options_for_reset())
        self._seed = None
        self.reset_infos = [{"episode_seed": int(s)} for s in info["episode_seed"]]
        return obs

    def _options_for_reset(self) -> dict[str, Any] | None:
        options = self._options[0] if self._options and self._options[0] else None
        self._reset_options()
        return options

    def seed(self, seed: int | None = None) -> Sequence[None]:
        """Seed the next reset's episodes."""
        self._seed = seed  # used by the next reset: seeds the generator of training episodes
        return [None] * self.num_envs

    def step_async(self, actions: np.ndarray) -> None:
        """Keep the actions for `step_wait`."""
        self._actions = actions

    def step_wait(self):
        """Step every env with the kept actions, resetting ended ones in the same step (SB3's contract)."""
        obs, reward, terminated, truncated, infos = self.env.step(self._actions)
        done = terminated | truncated
        per_env = [{"outcome": str(o)} for o in infos["outcome"]]
        if "final_obs" in infos:
            for i in np.flatnonzero(infos["_final_obs"]):
                per_env[i]["terminal_observation"] = infos["final_obs"][i]
                per_env[i]["TimeLimit.truncated"] = bool(truncated[i] and not terminated[i])
        for key, value in infos.items():
            if key.startswith("reward_"):
                for i in range(self.num_envs):
                    per_env[i][key] = float(value[i])
        return obs, reward.astype(np.float32), done, per_env

    def close(self) -> None:
        """Nothing to release."""
        pass

    def get_attr(self, attr_name: str, indices: Any = None) -> list[Any]:
        """The batched env's attribute, once per index asked for."""
        return [getattr(self.env, attr_name)] * len(list(self._get_indices(indices)))

    def set_attr(self, attr_name: str, value: Any, indices: Any = None) -> None:
        """Set the attribute on the batched env (it holds every env)."""
        setattr(self.env, attr_name, value)

    def env_method(self, method_name: str, *method_args: Any, indices: Any = None, **method_kwargs: Any) -> list[Any]:
        """Call the method on the batched env; its result once per index asked for."""
        return [getattr(self.env, method_name)(*method_args, **method_kwargs)] * len(list(self._get_indices(indices)))

    def env_is_wrapped(self, wrapper_class: type, indices: Any = None) -> list[bool]:
        """No env is wrapped."""
        return [False] * len(list(self._get_indices(indices)))
