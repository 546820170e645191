"""The robot walks straight to its goal at v_pref, ignoring everyone."""

from __future__ import annotations

import numpy as np

from crowdnav.policies.base import robot_fields, velocity_to_action
from crowdnav.sim.humans.base import preferred_velocity


class StraightLineRobot:
    """Walks straight at its goal at its preferred speed, whoever is in the way."""

    def __init__(self, kinematics: str = "holonomic") -> None:
        self.kinematics = kinematics

    def act(self, obs: dict[str, np.ndarray]) -> np.ndarray:
        """Straight at the goal: goal - position, clipped to the preferred speed."""
        robot = robot_fields(obs)
        velocity = preferred_velocity(robot["position"], robot["goal"], robot["v_pref"])
        return velocity_to_action(velocity, robot["heading"], self.kinematics)
