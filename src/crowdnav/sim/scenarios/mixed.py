"""CrowdNav's mixed training scenario: sometimes a few standing humans, mostly a few walkers."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import PositiveFloat

from crowdnav.sim.robot import RobotConfig
from crowdnav.sim.scenarios.base import SCENARIOS, CrowdConfig, Placement, episode, human_attributes
from crowdnav.sim.scenarios.scene_kernel import place_circle_walker, place_square_walker, place_standing
from crowdnav.sim.state import EpisodeStart

# CrowdNav's distributions of the human count (crowd_sim.py, rule 'mixed').
STATIC_COUNTS = {0: 0.05, 1: 0.2, 2: 0.2, 3: 0.3, 4: 0.1, 5: 0.15}
DYNAMIC_COUNTS = {1: 0.3, 2: 0.3, 3: 0.2, 4: 0.1, 5: 0.1}
STATIC_SHARE = 0.2
STATIC_AREA = (4.0, 8.0)  # width, height in metres


CROWDNAV_HUMANS = 5  # the crowd size CrowdNav's distributions are written for


class MixedConfig(CrowdConfig):
    """CrowdNav's mixed training scenario: sometimes standing humans, mostly circle and square crossers."""

    type: Literal["mixed"] = "mixed"
    circle_radius: PositiveFloat = 4.0
    square_width: PositiveFloat = 10.0


class Mixed:
    """With probability 0.2, up to `num_humans` stand in a 4 x 8 m area; else up to `num_humans`
    walk (2 circle crossers, the rest square crossers).

    The counts follow CrowdNav's distributions over 0-5 (static) and 1-5 (walking) humans, scaled by
    num_humans / 5 and rounded, so that the default 5 humans draw exactly CrowdNav's episodes.
    """

    max_walls = 0

    def __init__(self, config: MixedConfig, robot: RobotConfig) -> None:
        self.config, self.robot = config, robot
        self.max_humans = config.num_humans

    def sample(self, rng: np.random.Generator) -> EpisodeStart:
        """Initial state of one episode."""
        c, r = self.config, self.config.circle_radius
        placement = Placement(np.array([0.0, -r]), np.array([0.0, r]), self.robot.radius, c.spawn_clearance)
        static = rng.random() < STATIC_SHARE
        counts = STATIC_COUNTS if static else DYNAMIC_COUNTS
        num = int(rng.choice(list(counts), p=list(counts.values())))
        num = round(num * c.num_humans / CROWDNAV_HUMANS)
        v_prefs = []
        for i in range(num):
            radius, v_pref = human_attributes(rng, c)
            if static:
                placement.place(rng, "a standing human", place_standing, radius, *STATIC_AREA)
            elif i < 2:
                placement.place(rng, "a circle crosser", place_circle_walker, radius, v_pref, r)
            else:
                placement.place(rng, "a square crosser", place_square_walker, radius, c.square_width)
            v_prefs.append(v_pref)
        return episode(placement, v_prefs, self.robot, np.pi / 2)

    def new_goal(self, rng: np.random.Generator, position: np.ndarray) -> np.ndarray:
        """The current position: mixed crossers stop at their goal."""
        return position.copy()


SCENARIOS.register(MixedConfig)(Mixed)
