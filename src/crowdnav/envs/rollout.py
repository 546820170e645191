"""Play a robot policy over seeded episodes, many envs in lockstep, and record every episode.

The policy is anything with `act(batched observation) -> (E, 2) actions` (see
`crowdnav.policies.base.RobotPolicy`); one with an `attach(simulator)` method (a planner that
looks ahead with the true simulator step) is attached to the simulator of its batch. Training
collects experience with it and evaluation measures with it.
"""

from __future__ import annotations

import math
from typing import Callable, Protocol, Sequence

import numpy as np
from tqdm.auto import tqdm

from crowdnav.envs.observation import observe
from crowdnav.sim.config import SimConfig
from crowdnav.sim.outcome import Outcome
from crowdnav.sim.record import EpisodeRecord
from crowdnav.sim.simulator import CrowdSimulator


class Actor(Protocol):
    def act(self, obs: dict[str, np.ndarray]) -> np.ndarray: ...


def run_batch(sim: CrowdSimulator, policy: Actor, seeds: Sequence[int], max_steps: int) -> list[EpisodeRecord]:
    """Play len(seeds) == sim.num_envs episodes to their end (or max_steps) and record them."""
    sim.reset(list(seeds))
    if hasattr(policy, "attach"):
        policy.attach(sim)
    s = sim.state
    running = np.ones(sim.num_envs, dtype=bool)
    end_step = np.full(sim.num_envs, max_steps)
    final = np.full(sim.num_envs, Outcome.TIMEOUT, dtype=np.int8)
    robot_pos, robot_vel, robot_heading = [s.robot_position.copy()], [s.robot_velocity.copy()], [s.robot_heading.copy()]
    human_pos, human_vel = [s.human_position.copy()], [s.human_velocity.copy()]
    rewards, gaps, outcomes = [], [], []
    for step in range(max_steps):
        if not running.any():
            break
        result = sim.step(policy.act(observe(s)), running=running)
        robot_pos.append(s.robot_position.copy())
        robot_vel.append(s.robot_velocity.copy())
        robot_heading.append(s.robot_heading.copy())
        human_pos.append(s.human_position.copy())
        human_vel.append(s.human_velocity.copy())
        rewards.append(result.reward)
        gaps.append(result.min_gap)
        outcomes.append(result.outcome)
        done = running & (result.terminated | result.truncated)
        end_step[done] = step + 1
        final[done] = result.outcome[done]
        running &= ~done
    records = []
    robot_pos, robot_vel, robot_heading = np.array(robot_pos), np.array(robot_vel), np.array(robot_heading)
    human_pos, human_vel = np.array(human_pos), np.array(human_vel)
    rewards, gaps, outcomes = np.array(rewards), np.array(gaps), np.array(outcomes)
    for env, seed in enumerate(seeds):
        t, active = int(end_step[env]), s.human_active[env]
        records.append(EpisodeRecord(
            seed=int(seed), time_step=sim.time_step, outcome=Outcome(int(final[env])),
            robot_position=robot_pos[: t + 1, env], robot_velocity=robot_vel[: t + 1, env],
            robot_heading=robot_heading[: t + 1, env],
            robot_goal=s.robot_goal[env].copy(), robot_radius=float(s.robot_radius[env]),
            robot_v_pref=float(s.robot_v_pref[env]),
            human_position=human_pos[: t + 1, env][:, active], human_velocity=human_vel[: t + 1, env][:, active],
            human_radius=s.human_radius[env, active].copy(), human_group=s.human_group[env, active].copy(),
            walls=s.walls[env, s.wall_active[env]].copy(),
            reward=rewards[:t, env], min_gap=gaps[:t, env], step_outcome=outcomes[:t, env],
        ))
    return records


def run_episodes(config: SimConfig, make_policy: Callable[[], Actor], seeds: Sequence[int],
                 batch_size: int = 100, max_steps: int | None = None, progress: bool = True) -> list[EpisodeRecord]:
    """Record one episode per seed, `batch_size` envs at a time.

    Args:
        make_policy: builds a fresh policy for each batch.
        max_steps: cap on steps; required when the config has no time limit.
    """
    if max_steps is None:
        if config.time_limit is None:
            raise ValueError("the config has no time_limit: pass max_steps")
        max_steps = math.ceil(config.time_limit / config.time_step - 1e-9)
    seeds = list(seeds)
    records: list[EpisodeRecord] = []
    with tqdm(total=len(seeds), desc="episodes", unit="ep", disable=not progress) as bar:
        for start in range(0, len(seeds), batch_size):
            chunk = seeds[start : start + batch_size]
            sim = CrowdSimulator(config, num_envs=len(chunk))
            records += run_batch(sim, make_policy(), chunk, max_steps)
            bar.update(len(chunk))
    return records
