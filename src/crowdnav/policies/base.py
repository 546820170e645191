"""The RobotPolicy protocol and helpers shared by scripted policies."""

from __future__ import annotations

from typing import Protocol

import numpy as np

from crowdnav.envs.observation import ROBOT


class RobotPolicy(Protocol):
    """Maps a batch of observations (leading axis E, see `crowdnav.envs.observation`) to
    kinematics actions (E, 2): (vx, vy) for holonomic robots, (speed, rotation) for unicycles.

    A policy whose `privileged` attribute is true reads the humans' next velocities, which an env
    made with `privileged=True` adds to the observation."""

    def act(self, obs: dict[str, np.ndarray]) -> np.ndarray:
        ...


def velocity_to_action(velocity: np.ndarray, heading: np.ndarray, kinematics: str) -> np.ndarray:
    """Express desired velocities (E, 2) as actions of the given kinematics."""
    if kinematics == "holonomic":
        return velocity
    speed = np.hypot(velocity[:, 0], velocity[:, 1])
    target = np.where(speed > 1e-9, np.arctan2(velocity[:, 1], velocity[:, 0]), heading)
    rotation = np.mod(target - heading + np.pi, 2 * np.pi) - np.pi
    return np.stack([speed, rotation], axis=1)


def robot_fields(obs: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Named columns of the batched robot observation."""
    r = obs["robot"]
    return {name: r[:, column] for name, column in ROBOT._asdict().items()}
