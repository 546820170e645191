"""Play a robot policy over seeded episodes, many envs in lockstep, and record every episode.

Episodes step through `CrowdNavVectorEnv` (autoreset disabled: each env plays one episode), so
the components, observation builder and rules of the env are those the policy meets. The policy
is anything with `act(batched observation) -> (E, 2)` kinematics actions (see
`crowdnav.policies.base.RobotPolicy`); one whose `privileged` attribute is true gets the humans'
next velocities in its observation, and one with an `observation` attribute the builder it
names. Training collects experience with this and evaluation measures with it.

A policy that can say why it acted offers `decide(obs) -> (actions, Decision)`; `run_batch` with
`record_decisions` calls it instead of `act` and keeps the decisions in the records (what the
viewer shows).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import NamedTuple, Protocol

import numpy as np
from gymnasium.vector import AutoresetMode
from tqdm import tqdm  # not tqdm.auto, which imports asyncio and ssl into every evaluation's start-up

from crowdnav.envs.observation import ObservationBuilder
from crowdnav.envs.vector_env import CrowdNavVectorEnv
from crowdnav.sim.config import SimConfig
from crowdnav.sim.groups import reduced_entry
from crowdnav.sim.outcome import TIMEOUT, outcome_kind
from crowdnav.sim.record import EpisodeRecord
from crowdnav.sim.simulator import Components
from crowdnav.sim.state import WorldState


class Actor(Protocol):
    """Anything that maps a batched observation to (E, 2) actions."""

    def act(self, obs: dict[str, np.ndarray]) -> np.ndarray:
        """Actions (E, 2) for a batched observation."""
        ...


class Decision(NamedTuple):
    """What a policy reports of one batched decision."""

    value: np.ndarray  # (E,) value of the chosen action (the planner's score; a critic's V(s))
    attention: np.ndarray | None  # (E, M) weight of each observed human (or group), or None
    attention_over: str = "humans"  # or "groups": the rows of the reduced group state


def per_human(decision: Decision, state: WorldState) -> np.ndarray | None:
    """The decision's attention as a weight per human: a group's weight is shown on each member."""
    if decision.attention is None or decision.attention_over == "humans":
        return decision.attention
    entry = reduced_entry(state.human_group, state.human_active)
    weights = np.take_along_axis(decision.attention, np.maximum(entry, 0), axis=1)
    return np.where(entry >= 0, weights, 0.0)


def decide(policy: Actor, obs: dict[str, np.ndarray], record: bool) -> tuple[np.ndarray, Decision | None]:
    """The policy's actions (E, 2) for `obs`, and what it reports of the decision when `record` asks and it can."""
    if record and hasattr(policy, "decide"):
        return policy.decide(obs)
    return policy.act(obs), None


def rollout_env(config: SimConfig, num_envs: int, policy: Actor, components: Components | None = None,
                observation: str | ObservationBuilder | None = None) -> CrowdNavVectorEnv:
    """A vector env for `run_batch`: continuous actions, no autoreset, privileged if the policy asks,
    and the observation the policy names in its `observation` attribute unless one is given."""
    observation = observation or getattr(policy, "observation", "humans")
    return CrowdNavVectorEnv(num_envs, config=config, action_type="continuous", components=components,
                             observation=observation, privileged=bool(getattr(policy, "privileged", False)),
                             autoreset_mode=AutoresetMode.DISABLED)


def run_batch(env: CrowdNavVectorEnv, policy: Actor, seeds: Sequence[int], max_steps: int,
              record_decisions: bool = False) -> list[EpisodeRecord]:
    """Play len(seeds) == env.num_envs episodes to their end (or max_steps) and record them (with
    the policy's decisions if `record_decisions` and it offers `decide`)."""
    obs, _ = env.reset(options={"episode_seeds": list(seeds)})
    s = env.state
    num_envs = env.num_envs
    running = np.ones(num_envs, dtype=bool)
    end_step = np.full(num_envs, max_steps)
    final = np.full(num_envs, TIMEOUT, dtype=np.int8)
    # Per step, stacked into (T + 1, E, ...) arrays once the batch has ended.
    robot_pos_steps, robot_vel_steps = [s.robot_position.copy()], [s.robot_velocity.copy()]
    robot_heading_steps = [s.robot_heading.copy()]
    human_pos_steps, human_vel_steps, present_steps = [s.human_position.copy()], [s.human_velocity.copy()], [s.human_active.copy()]
    tracked = s.human_track.shape[2] > 0  # humans enter and leave: the records say who is there
    reward_steps: list[np.ndarray] = []
    gap_steps: list[np.ndarray] = []
    outcome_steps: list[np.ndarray] = []
    value_steps: list[np.ndarray] = []
    attention_steps: list[np.ndarray | None] = []
    for step in range(max_steps):
        if not running.any():
            break
        action, decision = decide(policy, obs, record_decisions)
        if decision is not None:
            value_steps.append(decision.value)
            attention_steps.append(per_human(decision, s))
        obs, reward, terminated, truncated, _ = env.step(action)
        result = env.last_step
        assert result is not None
        robot_pos_steps.append(s.robot_position.copy())
        robot_vel_steps.append(s.robot_velocity.copy())
        robot_heading_steps.append(s.robot_heading.copy())
        human_pos_steps.append(s.human_position.copy())
        human_vel_steps.append(s.human_velocity.copy())
        present_steps.append(s.human_active.copy())
        reward_steps.append(reward)
        gap_steps.append(result.min_gap)
        outcome_steps.append(result.outcome)
        done = running & (terminated | truncated)
        end_step[done] = step + 1
        final[done] = result.outcome[done]
        running &= ~done
    records = []
    robot_pos, robot_vel, robot_heading = np.array(robot_pos_steps), np.array(robot_vel_steps), np.array(robot_heading_steps)
    human_pos, human_vel, present = np.array(human_pos_steps), np.array(human_vel_steps), np.array(present_steps)
    rewards = np.array(reward_steps, dtype=np.float64).reshape(-1, num_envs)  # (T, E), also for T = 0
    gaps = np.array(gap_steps, dtype=np.float64).reshape(-1, num_envs)
    outcomes = np.array(outcome_steps, dtype=np.int8).reshape(-1, num_envs)
    values = np.array(value_steps, dtype=np.float32) if value_steps else None  # (T, E)
    attention = (np.array(attention_steps, dtype=np.float32) if attention_steps and attention_steps[0] is not None
                 else None)  # (T, E, N)
    for env_id, seed in enumerate(seeds):
        t = int(end_step[env_id])
        active = present[: t + 1, env_id].any(axis=0) if tracked else s.human_active[env_id]
        records.append(EpisodeRecord(
            seed=int(seed), time_step=env.sim.time_step, outcome=outcome_kind(int(final[env_id])).name,
            robot_position=robot_pos[: t + 1, env_id], robot_velocity=robot_vel[: t + 1, env_id],
            robot_heading=robot_heading[: t + 1, env_id],
            robot_goal=s.robot_goal[env_id].copy(), robot_radius=float(s.robot_radius[env_id]),
            robot_v_pref=float(s.robot_v_pref[env_id]),
            human_position=human_pos[: t + 1, env_id][:, active], human_velocity=human_vel[: t + 1, env_id][:, active],
            human_radius=s.human_radius[env_id, active].copy(), human_group=s.human_group[env_id, active].copy(),
            walls=s.walls[env_id, s.wall_active[env_id]].copy(),
            reward=rewards[:t, env_id], min_gap=gaps[:t, env_id], step_outcome=outcomes[:t, env_id],
            value=None if values is None else values[:t, env_id],
            attention=None if attention is None else attention[:t, env_id][:, active],
            human_present=present[: t + 1, env_id][:, active] if tracked else None,
        ))
    return records


def episode_steps(config: SimConfig, max_steps: int | None = None) -> int:
    """Steps an episode may last: `max_steps`, else the config's time limit in steps."""
    if max_steps is not None:
        return max_steps
    if config.time_limit is None:
        raise ValueError("the config has no time_limit: pass max_steps")
    return math.ceil(config.time_limit / config.time_step - 1e-9)


def run_episodes(config: SimConfig, make_policy: Callable[[], Actor], seeds: Sequence[int],
                 batch_size: int = 100, max_steps: int | None = None, progress: bool = True,
                 components: Components | None = None, observation: str | ObservationBuilder | None = None,
                 record_decisions: bool = False) -> list[EpisodeRecord]:
    """Record one episode per seed, `batch_size` envs at a time.

    Args:
        make_policy: builds a fresh policy for each batch.
        max_steps: cap on steps; required when the config has no time limit.
        components, observation: passed to every env (see `CrowdNavVectorEnv`).
        record_decisions: keep what the policy reports of its decisions (see `Decision`).
    """
    max_steps = episode_steps(config, max_steps)
    seeds = list(seeds)
    records: list[EpisodeRecord] = []
    with tqdm(total=len(seeds), desc="episodes", unit="ep", disable=not progress) as bar:
        for start in range(0, len(seeds), batch_size):
            chunk = seeds[start : start + batch_size]
            policy = make_policy()
            env = rollout_env(config, len(chunk), policy, components, observation)
            records += run_batch(env, policy, chunk, max_steps, record_decisions)
            bar.update(len(chunk))
    return records
