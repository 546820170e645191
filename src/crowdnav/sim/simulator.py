"""E crowd-navigation episodes stepped together, with CrowdNav's step semantics.

One step: humans choose velocities from the state at the start of the step (so they see the
robot's previous motion, never the action being chosen); the robot's action becomes a velocity;
the step's context (gaps along the straight relative motion, using each human's velocity from
before the step, as CrowdNav does; goal distances; the clock) is computed once; the termination
rule turns it into an outcome and the reward function into a reward; then every agent moves, also
on the step that ends the episode.

Because the humans decide before the robot acts, their next velocities are known between steps:
`planned_human_velocity()` gives them (a lookahead planner's privileged view) and the next
`step` uses exactly those.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from crowdnav.sim.config import SimConfig
from crowdnav.sim.env_threads import resolve_threads
from crowdnav.sim.humans import HUMAN_MODELS, HumanModel
from crowdnav.sim.jit import kernel
from crowdnav.sim.kinematics import KINEMATICS, Kinematics
from crowdnav.sim.outcome import episode_end
from crowdnav.sim.rewards import REWARDS, RewardFn
from crowdnav.sim.scenarios import Scenario, make_scenario
from crowdnav.sim.scenarios.base import sample_episode
from crowdnav.sim.splits import split_of
from crowdnav.sim.state import (
    WorldState,
    empty_state,
    load_episode,
    load_episodes,
    rebuild_obstacles,
)
from crowdnav.sim.step_context import StepContext, step_context
from crowdnav.sim.termination import TERMINATIONS, Termination
from crowdnav.sim.tracks import follow_tracks

NONFINITE_ACTION = "robot action contains NaN or inf"


class StepResult(NamedTuple):
    """What one step did in each env. All arrays (E,)."""

    reward: np.ndarray
    outcome: np.ndarray  # outcome codes (crowdnav.sim.outcome); frozen envs report running
    terminated: np.ndarray  # an outcome that ends the episode other than by the clock
    truncated: np.ndarray  # the time limit
    min_gap: np.ndarray  # metres, closest robot-human surface gap along the step
    reward_terms: dict[str, np.ndarray]


@dataclass(frozen=True)
class Components:
    """Components passed in from Python; each one left None is built from the config's registries."""

    scenario: Scenario | None = None
    human_model: HumanModel | None = None
    kinematics: Kinematics | None = None
    reward: RewardFn | None = None
    termination: Termination | None = None


def make_reward(config: SimConfig) -> RewardFn:
    """The reward the setting names."""
    return REWARDS.build(config.reward)


def make_termination(config: SimConfig) -> Termination:
    """The termination rule the setting names."""
    return TERMINATIONS.build(config.termination)


def make_human_model(config: SimConfig) -> HumanModel:
    """The human model the setting names."""
    return HUMAN_MODELS.build(config.human_model)


STATE_COPIES = 3  # the state, the humans' planned step and a step's temporaries, roughly


def available_memory() -> int | None:
    """Bytes of memory free for this process now (None where the system does not say)."""
    try:
        return os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):
        return None


def check_memory(num_envs: int, max_humans: int, max_walls: int, track_points: int) -> None:
    """Refuse a batch whose world state cannot fit in this machine's free memory, before any of
    it is allocated (numpy would fail late, or the system would swap for minutes)."""
    per_env = sum(getattr(a, "nbytes", 0) for a in vars(empty_state(1, max_humans, max_walls, track_points)).values())
    needed, free = STATE_COPIES * per_env * num_envs, available_memory()
    if free is not None and needed > free:
        raise ValueError(f"{num_envs} envs of {max_humans} humans need about {needed / 1e9:.1f} GB for their state; "
                         f"this machine has {free / 1e9:.1f} GB free: use fewer envs")


class CrowdSimulator:
    """Holds the WorldState of E envs and advances them in lockstep.

    Args:
        config: the simulation setting.
        num_envs: E.
        components: overrides of the components the config names.
        max_humans: pad the state to this many humans (default: the scenario's maximum), e.g. so
            that later settings with larger crowds fit the same arrays.
        threads: how many threads the human model may use on a large batch (ORCA's and social
            force's; default: one per CPU this process may use, `crowdnav.sim.env_threads.
            default_threads`); the same episodes for any. A human model passed in `components`
            keeps its own.
    """

    def __init__(self, config: SimConfig, num_envs: int = 1, components: Components | None = None,
                 max_humans: int | None = None, threads: int | None = None) -> None:
        if num_envs < 1:
            raise ValueError(f"num_envs must be at least 1, got {num_envs}")
        c = components or Components()
        self.config = config
        self.num_envs = num_envs
        self.scenario = c.scenario or make_scenario(config.scenario, config.robot)
        self.threads = resolve_threads(threads)
        self.human_model = c.human_model or make_human_model(config)
        if c.human_model is None and hasattr(self.human_model, "threads"):  # (HumanModel's optional attribute)
            self.human_model.threads = self.threads
        self.kinematics = c.kinematics or KINEMATICS.build(config.robot.kinematics)
        self.reward_fn = c.reward or make_reward(config)
        self.termination = c.termination or make_termination(config)
        self.time_step = config.time_step
        if max_humans is not None and max_humans < self.scenario.max_humans:
            raise ValueError(f"max_humans={max_humans} is below the scenario's {self.scenario.max_humans} humans")
        track_duration = getattr(self.scenario, "track_duration", 0.0)  # (Scenario's optional attribute)
        track_points = int(np.floor(track_duration / self.time_step + 1e-9)) + 1 if track_duration else 0
        humans = max_humans or self.scenario.max_humans
        check_memory(num_envs, humans, self.scenario.max_walls, track_points)
        self.state: WorldState = empty_state(num_envs, humans, self.scenario.max_walls, track_points)
        self.rngs = [np.random.default_rng(0) for _ in range(num_envs)]
        self._planned = np.zeros_like(self.state.human_velocity)  # humans' velocities for the next step
        self._stale = np.ones(num_envs, dtype=bool)  # envs whose _planned is out of date

    def reset(self, seeds: Sequence[int], env_ids: Sequence[int] | np.ndarray | None = None) -> None:
        """Start a new episode in each of `env_ids` (all envs by default), drawn from its seed."""
        env_ids = list(range(self.num_envs)) if env_ids is None else list(env_ids)
        if len(seeds) != len(env_ids):
            raise ValueError(f"got {len(seeds)} seeds for {len(env_ids)} envs")
        walled = [env for env in env_ids if self.state.wall_active[env].any()]  # walls to clear
        batched = getattr(self.scenario, "sample_batch", None)
        if batched is not None and env_ids:
            rngs = [np.random.default_rng(seed) for seed in seeds]
            load_episodes(self.state, np.array(env_ids), batched(rngs), self.config.robot.visible,
                          self.config.time_limit)
            for env, rng in zip(env_ids, rngs):
                self.rngs[env] = rng
        else:
            for env, seed in zip(env_ids, seeds):
                self.rngs[env] = np.random.default_rng(seed)
                start = sample_episode(self.scenario, self.rngs[env], split_of(self.config.splits, seed))
                if start.walls.size and env not in walled:
                    walled.append(env)
                load_episode(self.state, env, start, self.config.robot.visible, self.time_step, self.config.time_limit)
        if walled:
            rebuild_obstacles(self.state, walled)
        reset = np.zeros(self.num_envs, dtype=bool)
        reset[env_ids] = True
        self.follow_tracks(reset)
        self._stale[env_ids] = True

    def forget_planned(self) -> None:
        """The humans' next velocities are planned afresh (after the state was changed from outside)."""
        self._stale[:] = True

    def planned_human_velocity(self, envs: np.ndarray | None = None) -> np.ndarray:
        """The velocities (E, N, 2) the humans take on the next step (zeros for padding), computed
        once from the current state for the `envs` mask (all by default) and reused by `step`."""
        envs = np.ones(self.num_envs, dtype=bool) if envs is None else envs
        need = self._stale & envs
        if need.all():
            self._planned = self.human_model.velocities(self.state, self.time_step, need) * self.state.human_active[..., None]
        elif need.any():
            velocity = self.human_model.velocities(self.state, self.time_step, need)
            np.copyto(self._planned, velocity * self.state.human_active[..., None], where=need[:, None, None])
        self._stale &= ~need
        return self._planned

    def step(self, action: np.ndarray, running: np.ndarray | None = None) -> StepResult:
        """Advance every env where `running` (E,) is set (all by default) by one time step.

        Args:
            action: (E, 2) robot actions in the kinematics' units.
        """
        running = np.ones(self.num_envs, dtype=bool) if running is None else np.asarray(running, dtype=bool)
        action = np.asarray(action, dtype=np.float64).reshape(self.num_envs, 2)
        s = self.state
        everyone = bool(running.all())  # the common case, with fewer array operations
        if not np.isfinite(action if everyone else action[running]).all():
            raise ValueError(NONFINITE_ACTION)
        human_velocity = self.planned_human_velocity(running)
        robot_velocity, robot_heading = self.kinematics.apply(action, s.robot_heading, s.robot_v_pref)
        ctx = self._context(robot_velocity)
        outcome = np.asarray(self.termination(ctx), dtype=np.int8)
        if not everyone:
            outcome = (outcome * running).astype(np.int8)  # frozen envs report running
        reward, terms = self.reward_fn(ctx, outcome)
        if not everyone:
            reward = reward * running
        move_agents(s.human_position, s.human_velocity, s.robot_position, s.robot_velocity, s.robot_heading, s.time,
                    human_velocity, robot_velocity, robot_heading, running, self.time_step)
        self._stale |= running  # (the planned velocities of the envs that did not run stay valid)
        self.follow_tracks(running)
        self.regoal(running)
        return StepResult(reward, outcome, *episode_end(outcome), ctx.min_gap, terms)

    def _context(self, robot_velocity: np.ndarray) -> StepContext:
        """The step's geometry from the current state, the robot at `robot_velocity` (E, 2)."""
        s, dt = self.state, self.time_step
        return step_context(dt, s.robot_position, robot_velocity, s.robot_radius, s.robot_goal, s.human_position,
                            s.human_velocity, s.human_radius, s.human_active, s.human_group, s.time + dt,
                            s.time_limit)

    def follow_tracks(self, envs: np.ndarray) -> None:
        """Humans on recorded tracks enter and leave the `envs` (E,) as `crowdnav.sim.tracks` says."""
        s = self.state
        if not s.human_track.shape[2]:
            return
        follow_tracks(s.human_track, s.human_position, s.human_velocity, s.human_goal, s.human_radius, s.human_active,
                      s.time, envs, self.time_step)

    def regoal(self, running: np.ndarray) -> None:
        """After a step of the `running` envs (E,): where the config has humans take new goals
        (`humans_regoal`), a human who reached its goal gets one from the scenario."""
        if not self.config.humans_regoal:
            return
        s = self.state
        arrived = s.human_active & running[:, None] & (
            np.hypot(*np.moveaxis(s.human_position - s.human_goal, -1, 0)) < s.human_radius)
        for env, human in zip(*np.nonzero(arrived)):
            s.human_goal[env, human] = self.scenario.new_goal(self.rngs[env], s.human_position[env, human])


@kernel
def move_agents(human_position, human_velocity, robot_position, robot_velocity, robot_heading, time,
                new_human_velocity, new_robot_velocity, new_heading, running, time_step):
    """Every agent of the `running` envs (E,) takes its new velocity and moves along it for one
    step, in place; the clocks advance."""
    for e in range(running.shape[0]):
        if not running[e]:
            continue
        for i in range(human_position.shape[1]):
            for k in range(2):
                human_velocity[e, i, k] = new_human_velocity[e, i, k]
                human_position[e, i, k] += new_human_velocity[e, i, k] * time_step
        for k in range(2):
            robot_velocity[e, k] = new_robot_velocity[e, k]
            robot_position[e, k] += new_robot_velocity[e, k] * time_step
        robot_heading[e] = new_heading[e]
        time[e] += time_step
