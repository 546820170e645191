"""Gymnasium environment: one robot crossing a simulated crowd."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

from crowdnav.envs.actions import continuous_space, holonomic_lattice, unicycle_lattice
from crowdnav.envs.observation import observation_space, observe, unbatch
from crowdnav.presets import load_preset
from crowdnav.sim.config import SimConfig
from crowdnav.sim.outcome import Outcome
from crowdnav.sim.simulator import CrowdSimulator, StepResult
from crowdnav.sim.splits import case_seed, random_train_seed

ACTION_TYPES = ("discrete", "continuous")


def resolve_config(preset: str, config: SimConfig | None, overrides: dict[str, Any] | None) -> SimConfig:
    if config is not None:
        if overrides:
            raise ValueError("pass either config or overrides, not both")
        return config
    return load_preset(preset, overrides)


def action_table(config: SimConfig, action_type: str) -> np.ndarray | None:
    """The lattice behind a Discrete action space, or None for continuous actions."""
    if action_type not in ACTION_TYPES:
        raise ValueError(f"unknown action_type {action_type!r}; choose one of {list(ACTION_TYPES)}")
    if action_type == "continuous":
        return None
    robot = config.robot
    return holonomic_lattice(robot.v_pref) if robot.kinematics == "holonomic" else unicycle_lattice(robot.v_pref)


def step_info(result: StepResult, env: int, time: float) -> dict[str, Any]:
    info: dict[str, Any] = {
        "outcome": Outcome(int(result.outcome[env])).name.lower(),
        "min_gap": float(result.min_gap[env]),
        "time": float(time),
    }
    info.update({f"reward_{k}": float(v[env]) for k, v in result.reward_terms.items()})
    return info


class CrowdNavEnv(gym.Env):
    """A robot crosses a crowd to its goal.

    Action space: Discrete(81), CrowdNav's lattice (stop, then 16 headings x 5 speeds spaced
        exponentially up to v_pref), or with action_type="continuous" a Box of (vx, vy) in m/s
        (holonomic) or (speed, rotation) (unicycle).
    Observation space: Dict of "robot" (9: px, py, vx, vy, radius, gx, gy, v_pref, heading),
        "humans" (N, 5: px, py, vx, vy, radius) padded to the scenario's maximum with zeros,
        "human_mask" (N,) and, with walls, "walls" (W, 4) and "wall_mask" (W,). World frame; see
        `crowdnav.envs.robot_frame` for CrowdNav's robot-centric frame.
    Rewards: +1 on success, -0.25 on collision, (gap - 0.2) * 0.5 * dt while the closest gap is
        under 0.2 m; each term is in `info` as reward_success / reward_collision / reward_discomfort.
    Starting state: drawn by the preset's scenario from the episode seed; `reset(seed=s)` plays
        episode s, `reset(options={"split": "test", "case": k})` plays test case k, and a reset
        without either draws a training-split seed.
    Episode end: terminated on success (within one robot radius of the goal) or collision;
        truncated when the time limit is reached. `info["outcome"]` says which.
    """

    metadata = {"render_modes": []}

    def __init__(self, preset: str = "crowdnav", config: SimConfig | None = None,
                 overrides: dict[str, Any] | None = None, action_type: str = "discrete",
                 render_mode: str | None = None) -> None:
        if render_mode is not None:
            raise ValueError("CrowdNavEnv draws nothing itself; record episodes and use crowdnav.viz")
        self.config = resolve_config(preset, config, overrides)
        self.sim = CrowdSimulator(self.config, num_envs=1)
        self.actions = action_table(self.config, action_type)
        self.observation_space = observation_space(self.sim.scenario.max_humans, self.sim.scenario.max_walls)
        if self.actions is None:
            self.action_space = continuous_space(self.config.robot.kinematics, self.config.robot.v_pref)
        else:
            self.action_space = gym.spaces.Discrete(len(self.actions))
        self.render_mode = render_mode
        self.episode_seed: int | None = None

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        options = options or {}
        if "case" in options:
            episode_seed = case_seed(self.config.splits, options.get("split", "test"), int(options["case"]))
        elif seed is not None:
            episode_seed = int(seed)
        else:
            episode_seed = random_train_seed(self.np_random, self.config.splits)
        self.episode_seed = episode_seed
        self.sim.reset([episode_seed])
        return unbatch(observe(self.sim.state), 0), {"episode_seed": episode_seed}

    def robot_action(self, action: Any) -> np.ndarray:
        """The action as kinematics input (2,)."""
        if self.actions is not None:
            if not self.action_space.contains(np.int64(action)):
                raise ValueError(f"action {action!r} is not in {self.action_space}")
            return self.actions[int(action)]
        return np.clip(np.asarray(action, dtype=np.float64).reshape(2), self.action_space.low, self.action_space.high)

    def step(self, action: Any):
        result = self.sim.step(self.robot_action(action)[None])
        obs = unbatch(observe(self.sim.state), 0)
        info = step_info(result, 0, self.sim.state.time[0])
        return obs, float(result.reward[0]), bool(result.terminated[0]), bool(result.truncated[0]), info
