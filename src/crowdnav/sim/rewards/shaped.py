"""Shaped rewards of the group-navigation study (GroupNav, Katyal et al. 2022, and its follow-up).

`progress` (eq. 4): R = C_prog (d_goal(t-1) - d_goal(t)) + C_goal 1[success]
    - C_disc sum_i (d_disc - d_i) 1[d_coll <= d_i <= d_disc] - C_coll sum_i 1[d_i < d_coll]
`smooth_avoid` (eq. 8): the discomfort term without its indicator, over every human:
    - C_avoid sum_i (d_disc - d_i); read as written it pays a bonus for every human farther than
    d_disc, so `bounded` reads it as a penalty only: - C_avoid sum_i max(0, d_disc - d_i).
Both add - C_group sum_g 1[inside group g's space] and a cost of time (0 by default) that makes
waiting and detours expensive: - C_time dt per step of dt seconds, and - C_time_limit dt / T, with T
the episode's time limit (lasting a whole limit costs C_time_limit at every crowd size, so a large
crowd's longer limit buys the robot patience in proportion; a planner's lookahead, with no clock,
pays no share). d_i is the gap between the robot's and human i's discs along the step (as the
collision check measures it), d_goal the distance to the goal.
"""

from __future__ import annotations

from typing import Literal, cast

import numpy as np
from pydantic import Field

from crowdnav.sim.outcome import SUCCESS
from crowdnav.sim.registry import ComponentConfig
from crowdnav.sim.rewards.base import REWARDS
from crowdnav.sim.step_context import StepContext


class ShapedRewardConfig(ComponentConfig):
    """The fields the group-navigation study's shaped rewards share."""

    c_prog: float = Field(1.0, ge=0.0)  # per metre of progress toward the goal
    c_goal: float = Field(5.0, ge=0.0)
    c_coll: float = Field(5.0, ge=0.0)  # per human in contact
    c_group: float = Field(5.0, ge=0.0)  # per group whose space the robot's disc overlaps
    d_disc: float = Field(0.2, ge=0.0)  # metres: the discomfort distance
    d_coll: float = Field(0.0, ge=0.0)  # metres: gaps below this count as contact
    c_time: float = Field(0.0, ge=0.0)  # per second the episode lasts
    c_time_limit: float = Field(0.0, ge=0.0)  # per whole time limit the episode lasts, paid in proportion


class ProgressRewardConfig(ShapedRewardConfig):
    """GroupNav's shaped reward: progress, goal, collision and group penalties, a discomfort term."""

    type: Literal["progress"] = "progress"
    c_disc: float = Field(1.0, ge=0.0)  # per metre inside the discomfort distance, per human


class SmoothAvoidRewardConfig(ShapedRewardConfig):
    """The shaped reward with GroupNav's eq. 8 avoidance term instead of the discomfort term."""

    type: Literal["smooth_avoid"] = "smooth_avoid"
    c_avoid: float = Field(0.05, ge=0.0)  # per metre of (d_disc - gap), per human
    bounded: bool = False  # True: only humans closer than d_disc count (no bonus for distance)


def common_terms(config: ShapedRewardConfig, ctx: StepContext, outcome: np.ndarray) -> dict[str, np.ndarray]:
    """The progress, goal, collision, group and time terms (B,) every shaped reward pays."""
    gap, active = ctx.human_gap, ctx.human_active
    groups = (ctx.group_gap < 0).sum(axis=1) if ctx.group_gap.shape[1] else np.zeros(outcome.shape)
    return {
        "progress": config.c_prog * (ctx.goal_distance - ctx.next_goal_distance),
        "goal": config.c_goal * (outcome == SUCCESS),
        "collision": -config.c_coll * ((gap < config.d_coll) & active).sum(axis=1),
        "group": -config.c_group * groups,
        "time": -time_cost(config, ctx, outcome.shape),
    }


def time_cost(config: ShapedRewardConfig, ctx: StepContext, shape: tuple[int, ...]) -> np.ndarray:
    """The step's cost of time (B,): per second, and per share of each row's time limit."""
    cost = np.full(shape, config.c_time * ctx.time_step)
    if config.c_time_limit and ctx.time_limit is not None:
        cost += config.c_time_limit * ctx.time_step / ctx.time_limit  # an unlimited row (inf) pays no share
    return cost


def total(terms: dict[str, np.ndarray]) -> np.ndarray:
    """The reward: its terms added in order (Python's sum, as the shipped results were computed)."""
    return cast(np.ndarray, sum(terms.values()))


class ProgressReward:
    """GroupNav's eq. 4: progress, goal, collision, group and discomfort terms."""

    def __init__(self, config: ProgressRewardConfig) -> None:
        self.config = config

    def __call__(self, ctx: StepContext, outcome: np.ndarray) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        """The reward and its terms."""
        c, gap = self.config, ctx.human_gap
        close = ctx.human_active & (gap >= c.d_coll) & (gap <= c.d_disc)
        terms = common_terms(c, ctx, outcome)
        terms["discomfort"] = -c.c_disc * np.where(close, c.d_disc - gap, 0.0).sum(axis=1)
        return total(terms), terms


class SmoothAvoidReward:
    """GroupNav's eq. 8: the discomfort term replaced by a penalty over every human."""

    def __init__(self, config: SmoothAvoidRewardConfig) -> None:
        self.config = config

    def __call__(self, ctx: StepContext, outcome: np.ndarray) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        """The reward and its terms."""
        c = self.config
        terms = common_terms(c, ctx, outcome)
        closeness = c.d_disc - ctx.human_gap
        if c.bounded:
            closeness = np.maximum(closeness, 0.0)
        terms["avoid"] = -c.c_avoid * np.where(ctx.human_active, closeness, 0.0).sum(axis=1)
        return total(terms), terms


REWARDS.register(ProgressRewardConfig)(ProgressReward)
REWARDS.register(SmoothAvoidRewardConfig)(SmoothAvoidReward)
