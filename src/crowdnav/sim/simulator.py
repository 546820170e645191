"""E crowd-navigation episodes stepped together, with CrowdNav's step semantics.

One step: humans choose velocities from the state at the start of the step (so they see the
robot's previous motion, never the action being chosen); the robot's action becomes a velocity;
the robot-human gap is measured along the straight relative motion of the step using each
human's velocity from before the step (as CrowdNav does); then every agent moves, also on the
step that ends the episode.
"""

from __future__ import annotations

from typing import NamedTuple, Sequence

import numpy as np

from crowdnav.sim.collision import min_step_gap
from crowdnav.sim.config import SimConfig
from crowdnav.sim.humans import HumanModel, make_human_model
from crowdnav.sim.kinematics import Kinematics, make_kinematics
from crowdnav.sim.outcome import COLLISION, RUNNING, SUCCESS, TIMEOUT
from crowdnav.sim.reward import CrowdNavReward
from crowdnav.sim.scenarios import Scenario, make_scenario
from crowdnav.sim.state import WorldState, empty_state, load_episode, rebuild_obstacles

TIME_EPS = 1e-9  # seconds; float slack when comparing elapsed time with the limit


class StepResult(NamedTuple):
    """What one step did in each env. All arrays (E,)."""

    reward: np.ndarray
    outcome: np.ndarray  # Outcome codes
    terminated: np.ndarray  # success or collision
    truncated: np.ndarray  # time limit
    min_gap: np.ndarray  # metres, closest robot-human surface gap along the step
    reward_terms: dict[str, np.ndarray]


def make_reward(config: SimConfig) -> CrowdNavReward:
    r = config.reward
    return CrowdNavReward(r.success, r.collision, r.discomfort_dist, r.discomfort_factor)


class CrowdSimulator:
    """Holds the WorldState of E envs and advances them in lockstep.

    Args:
        config: the simulation setting.
        num_envs: E.
        scenario, human_model, kinematics, reward_fn: defaults built from `config`.
    """

    def __init__(self, config: SimConfig, num_envs: int = 1, scenario: Scenario | None = None,
                 human_model: HumanModel | None = None, kinematics: Kinematics | None = None,
                 reward_fn: CrowdNavReward | None = None) -> None:
        if num_envs < 1:
            raise ValueError(f"num_envs must be at least 1, got {num_envs}")
        self.config = config
        self.num_envs = num_envs
        self.scenario = scenario or make_scenario(config.scenario, config.robot)
        self.human_model = human_model or make_human_model(config.human_model)
        self.kinematics = kinematics or make_kinematics(config.robot.kinematics)
        self.reward_fn = reward_fn or make_reward(config)
        self.time_step = config.time_step
        self.state: WorldState = empty_state(num_envs, self.scenario.max_humans, self.scenario.max_walls)
        self.rngs = [np.random.default_rng(0) for _ in range(num_envs)]

    def reset(self, seeds: Sequence[int], env_ids: Sequence[int] | None = None) -> None:
        """Start a new episode in each of `env_ids` (all envs by default), drawn from its seed."""
        env_ids = list(range(self.num_envs)) if env_ids is None else list(env_ids)
        if len(seeds) != len(env_ids):
            raise ValueError(f"got {len(seeds)} seeds for {len(env_ids)} envs")
        walled = []
        for env, seed in zip(env_ids, seeds):
            self.rngs[env] = np.random.default_rng(seed)
            start = self.scenario.sample(self.rngs[env])
            if start.walls.size or self.state.wall_active[env].any():
                walled.append(env)
            load_episode(self.state, env, start, self.config.robot.visible)
        if walled:
            rebuild_obstacles(self.state, walled)

    def step(self, action: np.ndarray, running: np.ndarray | None = None) -> StepResult:
        """Advance every env where `running` (E,) is set (all by default) by one time step.

        Args:
            action: (E, 2) robot actions in the kinematics' units.
        """
        s, dt = self.state, self.time_step
        running = np.ones(self.num_envs, dtype=bool) if running is None else np.asarray(running, dtype=bool)
        action = np.asarray(action, dtype=np.float64).reshape(self.num_envs, 2)
        if not np.isfinite(action[running]).all():
            raise ValueError("robot action contains NaN or inf")

        human_velocity = self.human_model.velocities(s, dt, running)
        robot_velocity, robot_heading = self.kinematics.apply(action, s.robot_heading, s.robot_v_pref)

        min_gap = min_step_gap(s.robot_position, robot_velocity, s.robot_radius, s.human_position,
                               s.human_velocity, s.human_radius, s.human_active, dt)
        end_position = s.robot_position + robot_velocity * dt
        reached = np.hypot(*(end_position - s.robot_goal).T) < s.robot_radius
        out_of_time = np.zeros(self.num_envs, dtype=bool)
        if self.config.time_limit is not None:
            out_of_time = s.time + dt >= self.config.time_limit - TIME_EPS

        outcome = np.where(min_gap < 0, COLLISION, np.where(reached, SUCCESS, np.where(out_of_time, TIMEOUT, RUNNING)))
        outcome = (outcome * running).astype(np.int8)  # frozen envs report RUNNING
        reward, terms = self.reward_fn(outcome, min_gap, dt)
        reward = reward * running

        human_velocity *= s.human_active[..., None]
        if running.all():
            s.human_velocity[:] = human_velocity
            s.robot_velocity[:] = robot_velocity
            s.robot_heading[:] = robot_heading
        else:
            s.human_velocity[running] = human_velocity[running]
            s.robot_velocity[running] = robot_velocity[running]
            s.robot_heading[running] = robot_heading[running]
        step_time = dt * running
        s.human_position += human_velocity * step_time[:, None, None]
        s.robot_position += robot_velocity * step_time[:, None]
        s.time += step_time
        if self.config.humans_regoal:
            self._regoal(running)

        terminated = (outcome == SUCCESS) | (outcome == COLLISION)
        truncated = outcome == TIMEOUT
        return StepResult(reward, outcome, terminated, truncated, min_gap, terms)

    def _regoal(self, running: np.ndarray) -> None:
        s = self.state
        arrived = s.human_active & running[:, None] & (
            np.hypot(*np.moveaxis(s.human_position - s.human_goal, -1, 0)) < s.human_radius)
        for env, human in zip(*np.nonzero(arrived)):
            s.human_goal[env, human] = self.scenario.new_goal(self.rngs[env], s.human_position[env, human])
