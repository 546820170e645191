"""The RobotPolicy protocol and helpers shared by scripted policies."""

from __future__ import annotations

from typing import Protocol

import numpy as np


class RobotPolicy(Protocol):
    """Maps a batch of observations (leading axis E, see `crowdnav.envs.observation`) to
    kinematics actions (E, 2): (vx, vy) for holonomic robots, (speed, rotation) for unicycles."""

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
    return {"position": r[:, 0:2], "velocity": r[:, 2:4], "radius": r[:, 4], "goal": r[:, 5:7],
            "v_pref": r[:, 7], "heading": r[:, 8]}
