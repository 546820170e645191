"""The CrowdNav reward (Chen et al. 2019)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
from pydantic import Field

from crowdnav.sim.jit import kernel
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
        """CrowdNav's reward and its terms."""
        terms = np.empty((4,) + outcome.shape)  # reward, success, collision, discomfort
        crowdnav_rewards(outcome, ctx.min_gap, self.success, self.collision, self.discomfort_dist,
                         self.discomfort_factor * ctx.time_step, terms)
        return terms[0], {"success": terms[1], "collision": terms[2], "discomfort": terms[3]}


@kernel
def crowdnav_rewards(outcome, min_gap, success_reward, collision_reward, discomfort_dist, discomfort_scale, terms):
    """CrowdNavReward's rule, row by row: terms (4, B) the reward and its success, collision and
    discomfort terms. The discomfort term only where the gap is under discomfort_dist (with no
    humans the gap is +inf, and inf * 0 would be NaN)."""
    for b in range(outcome.shape[0]):
        code = outcome[b]
        success = (1.0 if code == SUCCESS else 0.0) * success_reward
        collision = (1.0 if code == COLLISION else 0.0) * collision_reward
        close = code != SUCCESS and code != COLLISION and min_gap[b] < discomfort_dist
        discomfort = (min_gap[b] - discomfort_dist) * discomfort_scale if close else 0.0
        terms[0, b] = success + collision + discomfort
        terms[1, b], terms[2, b], terms[3, b] = success, collision, discomfort


@REWARDS.register(CrowdNavRewardConfig)
def _crowdnav(config: CrowdNavRewardConfig) -> CrowdNavReward:
    return CrowdNavReward(config.success, config.collision, config.discomfort_dist, config.discomfort_factor)
