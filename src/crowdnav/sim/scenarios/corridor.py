"""A straight corridor between two walls; humans walk along it in both directions."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import PositiveFloat

from crowdnav.sim.robot import RobotConfig
from crowdnav.sim.scenarios.base import (
    SCENARIOS,
    CrowdConfig,
    Placement,
    episode,
    human_attributes,
    rejection_sample,
)
from crowdnav.sim.state import EpisodeStart

END_MARGIN = 1.0  # metres between a corridor end and the starts/goals near it


class CorridorConfig(CrowdConfig):
    """A corridor between two walls; humans walk along it both ways."""

    type: Literal["corridor"] = "corridor"
    corridor_length: PositiveFloat = 14.0
    corridor_width: PositiveFloat = 4.0


class Corridor:
    """Walls at y = ±width/2 for |x| <= length/2; the robot goes from the left end to the right."""

    max_walls = 2

    def __init__(self, config: CorridorConfig, robot: RobotConfig) -> None:
        half_width = config.corridor_width / 2
        if half_width <= max(config.human_radius, robot.radius) + 0.1:
            raise ValueError(f"scenario.corridor_width={config.corridor_width} m is too narrow for the agents")
        self.config, self.robot = config, robot
        self.max_humans = config.num_humans
        half_length = config.corridor_length / 2
        self.walls = np.array([[-half_length, -half_width, half_length, -half_width],
                               [half_length, half_width, -half_length, half_width]])

    def _lane(self, rng: np.random.Generator, radius: float) -> float:
        room = self.config.corridor_width / 2 - radius - 0.1
        return float((rng.random() * 2 - 1) * room)

    def sample(self, rng: np.random.Generator) -> EpisodeStart:
        """Initial state of one episode."""
        c = self.config
        end = c.corridor_length / 2 - END_MARGIN
        placement = Placement(np.array([-end, 0.0]), np.array([end, 0.0]), self.robot.radius, c.spawn_clearance)
        v_prefs = []
        for _ in range(c.num_humans):
            radius, v_pref = human_attributes(rng, c)
            position = rejection_sample(lambda: np.array([(rng.random() * 2 - 1) * end, self._lane(rng, radius)]),
                                        lambda p: placement.start_is_free(p, radius), "a corridor walker")
            heading = -1.0 if rng.random() < 0.5 else 1.0
            placement.add(position, np.array([heading * end, self._lane(rng, radius)]), radius)
            v_prefs.append(v_pref)
        return episode(placement, v_prefs, self.robot, 0.0, walls=self.walls)

    def new_goal(self, rng: np.random.Generator, position: np.ndarray) -> np.ndarray:
        """A point near the corridor's other end, in a random lane."""
        end = self.config.corridor_length / 2 - END_MARGIN
        return np.array([-np.sign(position[0]) * end or end, self._lane(rng, self.config.human_radius)])


SCENARIOS.register(CorridorConfig)(Corridor)
