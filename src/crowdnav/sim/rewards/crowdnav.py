"""The CrowdNav reward (Chen et al. 2019)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
from pydantic import Field

from crowdnav.sim.outcome import COLLISION, SUCCESS
from crowdnav.sim.registry import ComponentConfig
from crowdnav.sim.rewards.base import REWARDS
from crowdnav.sim.step_context import StepContext


class CrowdNavRewardConfig(ComponentConfig):
    """CrowdNav's reward: +success at the goal, a collision penalty, a discomfort penalty near humans."""

    type: Literal["crowdnav"] = "crowdnav"
    success: float = 1.0
    collision: float = -0.25
    discomfort_dist: float = Field(0.2, ge=0.0)  # metres
    discomfort_factor: float = Field(0.5, ge=0.0)


@dataclass(frozen=True)
class CrowdNavReward:
    """+success on reaching the goal, collision penalty on contact, otherwise a discomfort
    penalty `(gap - discomfort_dist) * discomfort_factor * time_step` while the gap is small.

    Distances in metres.
    """

    success: float = 1.0
    collision: float = -0.25
    discomfort_dist: float = 0.2
    discomfort_factor: float = 0.5

    def __call__(self, ctx: StepContext, outcome: np.ndarray) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        success = (outcome == SUCCESS) * self.success
        collision = (outcome == COLLISION) * self.collision
        close = (outcome != SUCCESS) & (outcome != COLLISION) & (ctx.min_gap < self.discomfort_dist)
        # np.where, not a product: with no humans the gap is +inf and inf * 0 would be NaN.
        discomfort = np.where(close, (ctx.min_gap - self.discomfort_dist) * (self.discomfort_factor * ctx.time_step), 0.0)
        terms = {"success": success, "collision": collision, "discomfort": discomfort}
        return success + collision + discomfort, terms


@REWARDS.register(CrowdNavRewardConfig)
def _crowdnav(config: CrowdNavRewardConfig) -> CrowdNavReward:
    return CrowdNavReward(config.success, config.collision, config.discomfort_dist, config.discomfort_factor)
