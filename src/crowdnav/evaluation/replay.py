"""Replay one episode described by a scenario file."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from crowdnav.envs.observation import observe
from crowdnav.policies import make_policy
from crowdnav.sim.humans import make_human_model
from crowdnav.sim.outcome import Outcome
from crowdnav.sim.scenarios.file_scenario import FixedScenario, ScenarioFile
from crowdnav.sim.simulator import CrowdSimulator


class Replay(NamedTuple):
    positions: np.ndarray  # (T+1, A, 2): humans in file order, then the robot if any
    velocities: np.ndarray  # (T+1, A, 2)
    outcome: str | None  # success / collision / timeout, 'running' if it had not ended; None without robot


def replay(spec: ScenarioFile, steps: int) -> Replay:
    """Run the file's episode for at most `steps` steps (fewer if the robot's episode ends)."""
    if steps < 0:
        raise ValueError(f"steps must be non-negative, got {steps}")
    config = spec.sim_config()
    sim = CrowdSimulator(config, num_envs=1, scenario=FixedScenario(spec.episode_start()))
    sim.reset([0])
    s = sim.state
    with_robot = spec.robot is not None

    def frame() -> tuple[np.ndarray, np.ndarray]:
        if with_robot:
            return (np.concatenate([s.human_position[0], s.robot_position]),
                    np.concatenate([s.human_velocity[0], s.robot_velocity]))
        return s.human_position[0].copy(), s.human_velocity[0].copy()

    positions, velocities = zip(frame())
    positions, velocities = list(positions), list(velocities)
    outcome = Outcome.RUNNING
    if with_robot:
        policy = make_policy(spec.robot.policy, config)
        for _ in range(steps):
            result = sim.step(policy.act(observe(s)))
            p, v = frame()
            positions.append(p)
            velocities.append(v)
            if result.terminated[0] or result.truncated[0]:
                outcome = Outcome(int(result.outcome[0]))
                break
    else:
        # Humans only: no robot to move, check or reward.
        model = make_human_model(config.human_model)
        running = np.ones(1, dtype=bool)
        limit = steps if config.time_limit is None else min(steps, int(np.ceil(config.time_limit / config.time_step - 1e-9)))
        for _ in range(limit):
            s.human_velocity[:] = model.velocities(s, config.time_step, running)
            s.human_position += s.human_velocity * config.time_step
            p, v = frame()
            positions.append(p)
            velocities.append(v)
    return Replay(np.array(positions), np.array(velocities), outcome.name.lower() if with_robot else None)
