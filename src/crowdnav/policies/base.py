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
        """Actions (E, 2) in the kinematics' units for a batched observation."""
        ...


def velocity_to_action(velocity: np.ndarray, heading: np.ndarray, kinematics: str) -> np.ndarray:
    """Express desired velocities (E, 2) as actions of the given kinematics."""
    if kinematics == "holonomic":
        return velocity
    speed = np.hypot(velocity[:, 0], velocity[:, 1])
    target = np.where(speed > 1e-9, np.arctan2(velocity[:, 1], velocity[:, 0]), heading)
    rotation = np.mod(target - heading + np.pi, 2 * np.pi) - np.pi
    return np.stack([speed, rotation], axis=1)


def toward_goal(robot: np.ndarray) -> np.ndarray:
    """Velocities (E, 2) straight to each robot's goal at its preferred speed, slowing to arrive
    within one step of a second (the batched robot observation (E, 9))."""
    to_goal = robot[:, ROBOT.goal] - robot[:, ROBOT.position]
    distance = np.hypot(to_goal[:, 0], to_goal[:, 1])
    speed = np.minimum(robot[:, ROBOT.v_pref], distance)
    return to_goal * (speed / np.maximum(distance, 1e-12))[:, None]


def nobody_observed(obs: dict[str, np.ndarray]) -> np.ndarray:
    """(E,) envs whose observation holds no human (nor group) at all."""
    mask = obs["human_mask"] if "human_mask" in obs else obs["group_mask"]
    return np.asarray(~mask.astype(bool).any(axis=1))


def robot_fields(obs: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Named columns of the batched robot observation."""
    r = obs["robot"]
    return {name: r[:, column] for name, column in ROBOT._asdict().items()}


def alone_to_goal(obs: dict[str, np.ndarray], actions: np.ndarray) -> np.ndarray:
    """`actions`, except where nobody is observed: there straight to the goal. The learned
    policies never met an empty world in training, and their attention over no one says nothing."""
    alone = nobody_observed(obs)
    if alone.any():
        actions = actions.copy()
        actions[alone] = toward_goal(obs["robot"][alone])
    return actions
