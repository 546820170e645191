"""Replay one episode described by a scenario file."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from crowdnav.envs.rollout import rollout_env, run_batch
from crowdnav.policies import make_policy
from crowdnav.sim.scene_file import FixedScenario, ScenarioFile
from crowdnav.sim.simulator import Components, CrowdSimulator, make_human_model


class Replay(NamedTuple):
    """The trajectories of a replayed scenario file."""

    positions: np.ndarray  # (T+1, A, 2): humans in file order, then the robot if any
    velocities: np.ndarray  # (T+1, A, 2)
    outcome: str | None  # the robot's outcome, 'running' if it had not ended; None without robot


def replay(spec: ScenarioFile, steps: int) -> Replay:
    """Run the file's episode for at most `steps` steps (fewer if the robot's episode ends)."""
    if steps < 0:
        raise ValueError(f"steps must be non-negative, got {steps}")
    config = spec.sim_config()
    scenario = FixedScenario(spec.episode_start())
    if spec.robot is not None:
        policy = make_policy(spec.robot.policy, config)
        env = rollout_env(config, 1, policy, Components(scenario=scenario))
        record = run_batch(env, policy, [0], steps)[0]
        ended = record.steps < steps or (record.steps and record.step_outcome[-1] != 0)
        return Replay(np.concatenate([record.human_position, record.robot_position[:, None]], axis=1),
                      np.concatenate([record.human_velocity, record.robot_velocity[:, None]], axis=1),
                      record.outcome if ended else "running")
    # Humans only: no robot to move, check or reward.
    sim = CrowdSimulator(config, num_envs=1, components=Components(scenario=scenario))
    sim.reset([0])
    s, model = sim.state, make_human_model(config)
    running = np.ones(1, dtype=bool)
    limit = steps if config.time_limit is None else min(steps, int(np.ceil(config.time_limit / config.time_step - 1e-9)))
    positions, velocities = [s.human_position[0].copy()], [s.human_velocity[0].copy()]
    for _ in range(limit):
        s.human_velocity[:] = model.velocities(s, config.time_step, running)
        s.human_position += s.human_velocity * config.time_step
        positions.append(s.human_position[0].copy())
        velocities.append(s.human_velocity[0].copy())
    return Replay(np.array(positions), np.array(velocities), None)
