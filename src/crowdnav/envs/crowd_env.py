"""Gymnasium environment: one robot crossing a simulated crowd."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode

from crowdnav.envs.observation import ObservationBuilder, unbatch
from crowdnav.envs.render import render_frame
from crowdnav.envs.vector_env import CrowdNavVectorEnv
from crowdnav.sim.config import SimConfig
from crowdnav.sim.simulator import Components


class CrowdNavEnv(gym.Env):
    """A robot crosses a crowd to its goal.

    Action space: Discrete(81), CrowdNav's lattice (stop, then 16 headings x 5 speeds spaced
        exponentially up to v_pref), or with action_type="continuous" a Box of (vx, vy) in m/s
        (holonomic) or (speed, rotation) (unicycle).
    Observation space: Dict of "robot" (9: px, py, vx, vy, radius, gx, gy, v_pref, heading),
        "humans" (N, 5: px, py, vx, vy, radius) padded to the scenario's maximum with zeros,
        "human_mask" (N,), "human_group" (N,) and, with walls, "walls" (W, 4) and "wall_mask" (W,);
        see `crowdnav.envs.observation` (other builders by `observation=`). World frame; see
        `crowdnav.envs.robot_frame` for CrowdNav's robot-centric frame.
    Rewards: the config's reward (CrowdNav's by default: +1 on success, -0.25 on collision,
        (gap - 0.2) * 0.5 * dt while the closest gap is under 0.2 m); each term is in `info` as
        reward_<term>.
    Starting state: drawn by the preset's scenario from the episode seed. `reset(seed=s)` seeds the
        generator of training-split episodes (a plain seed never plays a validation or test case);
        `reset(options={"split": "test", "case": k})` plays test case k, and
        `options={"episode_seed": s}` the raw episode seed s.
    Episode end: terminated on success (within one robot radius of the goal), collision or any
        other ending outcome of the termination rule; truncated at the time limit.
        `info["outcome"]` names it.

    Rendering: render_mode="rgb_array" gives top-down frames (`crowdnav.envs.render`).

    The env is a one-env `CrowdNavVectorEnv` (autoreset disabled), crowdnav's one stepping path:
    its step is the vector's step, unbatched.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 4}

    def __init__(self, preset: str = "crowdnav", config: SimConfig | None = None,
                 overrides: dict[str, Any] | None = None, action_type: str = "discrete",
                 render_mode: str | None = None, components: Components | None = None,
                 observation: str | ObservationBuilder = "humans", privileged: bool = False) -> None:
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        self.vector = CrowdNavVectorEnv(1, preset, config, overrides, action_type, components, observation,
                                        privileged, AutoresetMode.DISABLED)
        self.config = self.vector.config
        self.sim = self.vector.sim
        self.observation_space = self.vector.single_observation_space
        self.action_space = self.vector.single_action_space
        self.render_mode = render_mode
        self.episode_seed: int | None = None

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        """Start an episode (seeded like Gymnasium's envs); returns its observation and info."""
        super().reset(seed=seed)
        options = dict(options or {})
        if "episode_seed" in options:
            options["episode_seeds"] = [options.pop("episode_seed")]
        elif "case" not in options:
            options["episode_seeds"] = [self.vector.episode_seed_from(self.np_random)]
        obs, _ = self.vector.reset(options=options)
        self.episode_seed = int(self.vector.episode_seeds[0])
        return unbatch(obs, 0), {"episode_seed": self.episode_seed}

    def step(self, action: Any):
        """One step of the episode: observation, reward, terminated, truncated, info."""
        obs, reward, terminated, truncated, infos = self.vector.step(np.asarray(action)[None])
        info = {key: value[0].item() if isinstance(value[0], np.generic) else value[0] for key, value in infos.items()}
        info["time"] = self.sim.state.time.item()
        return unbatch(obs, 0), reward.item(), terminated.item(), truncated.item(), info

    def render(self) -> np.ndarray | None:
        """The current frame as an RGB array (render_mode 'rgb_array'), else None."""
        return render_frame(self.sim.state, 0) if self.render_mode == "rgb_array" else None
