"""CrowdNav's square crossing: humans start on one half of a square and cross to the other."""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import PositiveFloat

from crowdnav.sim.pcg64 import read_state
from crowdnav.sim.scenarios.base import SCENARIOS, CrowdConfig, crowd_draw
from crowdnav.sim.scenarios.circle_crossing import CircleCrossing
from crowdnav.sim.scenarios.scene_kernel import empty_placed, empty_scenes
from crowdnav.sim.scenarios.square_crossing_kernel import sample_square_crossings
from crowdnav.sim.state import EpisodeStarts


class SquareCrossingConfig(CrowdConfig):
    """CrowdNav's square crossing: humans cross a square of side square_width; the robot as in circle crossing."""

    type: Literal["square_crossing"] = "square_crossing"
    circle_radius: PositiveFloat = 4.0  # the robot goes from (0, -R) to (0, R)
    square_width: PositiveFloat = 10.0


class SquareCrossing(CircleCrossing):
    """Robot from (0, -R) to (0, R) (R = circle_radius); humans cross a square of side `square_width`."""

    config: SquareCrossingConfig  # type: ignore[assignment]  # (its own section, beside circle crossing's)

    def sample_batch(self, rngs: list[np.random.Generator]) -> EpisodeStarts:
        """One episode for each generator, in one kernel call."""
        c = self.config
        words = np.stack([read_state(rng) for rng in rngs])
        scenes = empty_scenes(len(rngs), c.num_humans)
        sample_square_crossings(words, crowd_draw(c, self.robot, c.circle_radius), float(c.square_width),
                                empty_placed(c.num_humans), scenes)
        return self._batch_starts(rngs, words, scenes, "a square crosser")

    def new_goal(self, rng: np.random.Generator, position: np.ndarray) -> np.ndarray:
        """A random point in the other half of the square."""
        width = self.config.square_width
        sign = -np.sign(position[0]) or 1.0
        return np.array([rng.random() * width * 0.5 * sign, (rng.random() - 0.5) * width])


SCENARIOS.register(SquareCrossingConfig)(SquareCrossing)
