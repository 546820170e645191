"""CrowdNav's circle crossing: humans start near a circle and walk to the antipodal point."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import PositiveFloat

from crowdnav.sim.pcg64 import read_state, write_state
from crowdnav.sim.robot import RobotConfig
from crowdnav.sim.scenarios.base import SCENARIOS, CrowdConfig, crowd_draw, crowded_error, one_episode
from crowdnav.sim.scenarios.circle_crossing_kernel import sample_circle_crossings
from crowdnav.sim.scenarios.scene_kernel import Scenes, empty_placed, empty_scenes
from crowdnav.sim.state import EpisodeStart, EpisodeStarts


class CircleCrossingConfig(CrowdConfig):
    """CrowdNav's circle crossing: humans cross a circle to the antipodes; the robot from (0, -R) to (0, R)."""

    type: Literal["circle_crossing"] = "circle_crossing"
    circle_radius: PositiveFloat = 4.0


class CircleCrossing:
    """Robot from (0, -R) to (0, R); humans cross the circle of radius R (CrowdNav default 4 m)."""

    max_walls = 0

    def __init__(self, config: CircleCrossingConfig, robot: RobotConfig) -> None:
        self.config, self.robot = config, robot
        self.max_humans = config.num_humans

    def sample(self, rng: np.random.Generator) -> EpisodeStart:
        """Initial state of one episode."""
        return one_episode(self.sample_batch([rng]))

    def sample_batch(self, rngs: list[np.random.Generator]) -> EpisodeStarts:
        """One episode for each generator, in one kernel call."""
        words = np.stack([read_state(rng) for rng in rngs])
        scenes = empty_scenes(len(rngs), self.config.num_humans)
        sample_circle_crossings(words, crowd_draw(self.config, self.robot, self.config.circle_radius),
                                empty_placed(self.config.num_humans), scenes)
        return self._batch_starts(rngs, words, scenes, "a circle crosser")

    def _batch_starts(self, rngs: list[np.random.Generator], words: np.ndarray, scenes: Scenes,
                      what: str) -> EpisodeStarts:
        """A batch kernel's scenes as EpisodeStarts, each generator put at its advanced state `words`
        (K, 4); raises, leaving the generators as they were, where a crowd did not fit."""
        if not scenes.ok.all():
            raise crowded_error(what, redrawn=True)
        for rng, w in zip(rngs, words):
            write_state(rng, w)
        r = self.config.circle_radius
        return EpisodeStarts(scenes.position, scenes.goal, scenes.radius, scenes.v_pref, robot_position=np.array([0.0, -r]),
                             robot_goal=np.array([0.0, r]), robot_radius=self.robot.radius,
                             robot_v_pref=self.robot.v_pref, robot_heading=np.pi / 2)

    def new_goal(self, rng: np.random.Generator, position: np.ndarray) -> np.ndarray:
        """A random point on the circle."""
        angle = rng.random() * 2 * np.pi
        return self.config.circle_radius * np.array([np.cos(angle), np.sin(angle)])


SCENARIOS.register(CircleCrossingConfig)(CircleCrossing)
