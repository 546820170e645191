"""Gymnasium environment: one robot crossing a simulated crowd."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode

from crowdnav.envs.observation import ObservationBuilder, OneCallObservation, unbatch
from crowdnav.envs.one_call_step import one_call_step_for
from crowdnav.envs.render import render_frame
from crowdnav.envs.vector_env import CrowdNavVectorEnv, env_info
from crowdnav.sim.config import SimConfig
from crowdnav.sim.fused_step import motion_heading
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

    The env holds a one-env `CrowdNavVectorEnv`, crowdnav's one stepping path, which it asks for its
    one-call kernels (ORCA humans planned inside the step's kernel, `OneCallObservation`): a lone
    env's step is bound by calls, not arithmetic. With ORCA humans and the default robot components
    a step is one kernel call (`crowdnav.envs.one_call_step`, the same numbers as the VectorEnv's
    step); otherwise it goes through the VectorEnv.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 4}

    def __init__(self, preset: str = "crowdnav", config: SimConfig | None = None,
                 overrides: dict[str, Any] | None = None, action_type: str = "discrete",
                 render_mode: str | None = None, components: Components | None = None,
                 observation: str | ObservationBuilder = "humans", privileged: bool = False) -> None:
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        if observation == "humans":  # the same observation, built in one call
            observation = OneCallObservation()
        self.vector = CrowdNavVectorEnv(1, preset, config, overrides, action_type, components, observation,
                                        privileged, AutoresetMode.DISABLED, fuse_humans=True)
        self.config = self.vector.config
        self.sim = self.vector.sim
        self.observation_space = self.vector.single_observation_space
        self.action_space = self.vector.single_action_space
        self.render_mode = render_mode
        self.episode_seed: int | None = None
        actions = self.vector.actions  # each lattice action as the (1, 2) robot actions of a vector step
        self._velocities = None if actions is None else [actions[i : i + 1].copy() for i in range(len(actions))]
        self._headings = None if actions is None else [motion_heading(v) for v in self._velocities]
        self._one_call = one_call_step_for(self.vector)

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        options = dict(options or {})
        if "episode_seed" in options:
            options["episode_seeds"] = [options.pop("episode_seed")]
        elif "case" not in options:
            options["episode_seeds"] = [self.vector.episode_seed_from(self.np_random)]
        self.vector.start_episodes(options=options)
        self.episode_seed = int(self.vector.episode_seeds[0])
        obs = unbatch(self.vector.observe(), 0) if self._one_call is None else self._one_call.observe()
        return obs, {"episode_seed": self.episode_seed}

    def step(self, action: Any):
        velocity, heading = self._robot_action(action)
        if self._one_call is not None:
            return self._one_call(velocity, heading)
        # (the vector's step would build batched infos for this one env: its own are built here)
        result, _ = self.vector.advance(velocity)
        info = env_info(result, 0, self.episode_seed)
        info["time"] = self.sim.state.time.item()
        return (unbatch(self.vector.observe(), 0), result.reward.item(), result.terminated.item(),
                result.truncated.item(), info)

    def _robot_action(self, action: Any) -> tuple[np.ndarray, np.ndarray]:
        """The (1, 2) robot action of a Gymnasium action and the (1,) heading of its motion (for a
        lattice action both looked up here: the vector's lookup costs more for one env)."""
        if self._velocities is None:
            velocity = self.vector.robot_actions(np.asarray(action)[None])
            return velocity, motion_heading(velocity)
        try:
            index = int(action)
        except (TypeError, ValueError):
            index = -1
        if not 0 <= index < len(self._velocities):  # Discrete.contains
            raise ValueError(f"action {action!r} is not in {self.action_space}")
        return self._velocities[index], self._headings[index]

    def render(self) -> np.ndarray | None:
        return render_frame(self.sim.state, 0) if self.render_mode == "rgb_array" else None
