"""The CrowdNav reward (Chen et al. 2019)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
from pydantic import Field

from crowdnav.sim.jit import kernel
from crowdnav.sim.outcome import COLLISION, SUCCESS, end_table
from crowdnav.sim.registry import ComponentConfig
from crowdnav.sim.rewards.base import REWARDS
from crowdnav.sim.step_context import StepContext


class CrowdNavRewardConfig(ComponentConfig):
    """CrowdNav's reward: +success at the goal, a collision penalty, a discomfort penalty near humans."""

    type: Literal["crowdnav"] = "crowdnav"
    success: float = 1.0
    collision: float = -0.25
    # Not CrowdNav's: paid when another rule of the setting ends the episode as a failure (the
    # strict group setting's intrusion into a walking group's space). 0 there leaves such an end
    # unpenalised, so a planner would walk into groups freely.
    failure: float = 0.0
    discomfort_dist: float = Field(0.2, ge=0.0)  # metres
    discomfort_factor: float = Field(0.5, ge=0.0)


@dataclass(frozen=True)
class CrowdNavReward:
    """+success on reaching the goal, collision penalty on contact, the failure penalty where
    another rule ends the episode, and a discomfort penalty `(gap - discomfort_dist) *
    discomfort_factor * time_step` while the gap is small (unless the step succeeded or collided).

    Distances in metres.
    """

    success: float = 1.0
    collision: float = -0.25
    failure: float = 0.0
    discomfort_dist: float = 0.2
    discomfort_factor: float = 0.5

    def __call__(self, ctx: StepContext, outcome: np.ndarray) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        """CrowdNav's reward and its terms."""
        terms = np.empty((5,) + outcome.shape)  # reward, success, collision, failure, discomfort
        crowdnav_rewards(outcome, ctx.min_gap, self.success, self.collision, self.failure, end_table()[0],
                         self.discomfort_dist, self.discomfort_factor * ctx.time_step, terms)
        return terms[0], {"success": terms[1], "collision": terms[2], "failure": terms[3], "discomfort": terms[4]}


@kernel
def crowdnav_rewards(outcome, min_gap, success_reward, collision_reward, failure_reward, terminates,
                     discomfort_dist, discomfort_scale, terms):
    """CrowdNavReward's rule, row by row: terms (5, B) the reward and its success, collision,
    failure and discomfort terms; `terminates` (codes,) whether each outcome ends the episode (not
    by the clock). The discomfort term only where the gap is under discomfort_dist (with no humans
    the gap is +inf, and inf * 0 would be NaN)."""
    for b in range(outcome.shape[0]):
        code = outcome[b]
        success = (1.0 if code == SUCCESS else 0.0) * success_reward
        collision = (1.0 if code == COLLISION else 0.0) * collision_reward
        other_end = terminates[code] and code != SUCCESS and code != COLLISION
        failure = failure_reward if other_end else 0.0
        close = code != SUCCESS and code != COLLISION and min_gap[b] < discomfort_dist
        discomfort = (min_gap[b] - discomfort_dist) * discomfort_scale if close else 0.0
        terms[0, b] = success + collision + failure + discomfort
        terms[1, b], terms[2, b], terms[3, b], terms[4, b] = success, collision, failure, discomfort


@REWARDS.register(CrowdNavRewardConfig)
def _crowdnav(config: CrowdNavRewardConfig) -> CrowdNavReward:
    return CrowdNavReward(config.success, config.collision, config.failure, config.discomfort_dist,
                          config.discomfort_factor)
