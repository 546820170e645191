"""CrowdNav's square crossing: humans start on one half of a square and cross to the other."""

from __future__ import annotations

import numpy as np

from crowdnav.sim.scenarios.base import Placement, rejection_sample
from crowdnav.sim.scenarios.circle_crossing import CircleCrossing


def place_square_crosser(rng: np.random.Generator, placement: Placement, radius: float, width: float) -> None:
    """Add one human starting in a random half of the square, with a goal in the other half."""
    sign = -1.0 if rng.random() > 0.5 else 1.0
    def draw(side: float) -> np.ndarray:
        return np.array([rng.random() * width * 0.5 * side, (rng.random() - 0.5) * width])

    position = rejection_sample(lambda: draw(sign), lambda p: placement.start_is_free(p, radius), "a square crosser")
    goal = rejection_sample(lambda: draw(-sign), lambda g: placement.goal_is_free(g, radius), "a square crosser's goal")
    placement.add(position, goal, radius)


class SquareCrossing(CircleCrossing):
    """Robot from (0, -R) to (0, R) (R = circle_radius); humans cross a square of side `square_width`."""

    sample_batch = None  # the batched kernel places circle crossers only

    def place_human(self, rng: np.random.Generator, placement: Placement, radius: float, v_pref: float) -> None:
        place_square_crosser(rng, placement, radius, self.config.square_width)

    def new_goal(self, rng: np.random.Generator, position: np.ndarray) -> np.ndarray:
        width = self.config.square_width
        sign = -np.sign(position[0]) or 1.0
        return np.array([rng.random() * width * 0.5 * sign, (rng.random() - 0.5) * width])
