"""The CrowdNav reward, one definition for the environment and for lookahead planners."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from crowdnav.sim.outcome import COLLISION, RUNNING, SUCCESS, TIMEOUT


@dataclass(frozen=True)
class CrowdNavReward:
    """+success on reaching the goal, collision penalty on contact, otherwise a discomfort
    penalty `(gap - discomfort_dist) * discomfort_factor * time_step` while the gap is small.

    Distances in metres; time_step in seconds.
    """

    success: float = 1.0
    collision: float = -0.25
    discomfort_dist: float = 0.2
    discomfort_factor: float = 0.5

    def __call__(self, outcome: np.ndarray, min_gap: np.ndarray, time_step: float) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        """Reward (E,) and its terms, given step outcomes (E,) and closest gaps (E,)."""
        success = (outcome == SUCCESS) * self.success
        collision = (outcome == COLLISION) * self.collision
        close = ((outcome == RUNNING) | (outcome == TIMEOUT)) & (min_gap < self.discomfort_dist)
        discomfort = close * ((min_gap - self.discomfort_dist) * (self.discomfort_factor * time_step))
        terms = {"success": success, "collision": collision, "discomfort": discomfort}
        return success + collision + discomfort, terms
