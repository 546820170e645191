"""Termination rules: which outcome each step ends in (see `crowdnav.sim.outcome` for the table)."""

from __future__ import annotations

from typing import Literal, Protocol

import numpy as np

from crowdnav.sim.jit import kernel
from crowdnav.sim.outcome import COLLISION, RUNNING, SUCCESS, TIMEOUT, register_outcome
from crowdnav.sim.registry import ComponentConfig, Registry
from crowdnav.sim.step_context import StepContext

TIME_EPS = 1e-9  # seconds; float slack when comparing elapsed time with the limit


class Termination(Protocol):
    """Which outcome each step has (goal, collision, timeout, group intrusion, ...)."""

    def __call__(self, ctx: StepContext) -> np.ndarray:
        """Outcome codes (B,) int8 of the step; a function of `ctx` alone (a lookahead planner calls
        it on candidate steps)."""
        ...


TERMINATIONS: Registry[Termination] = Registry("termination", default="crowdnav")


class CrowdNavTerminationConfig(ComponentConfig):
    """CrowdNav's rules: collision, then success, then the time limit."""

    type: Literal["crowdnav"] = "crowdnav"


class CrowdNavTermination:
    """Collision (a gap below zero along the step) first, then success (the robot ends the step
    within one robot radius of its goal), then the time limit (exactly: an episode lasts at most
    time_limit)."""

    def __call__(self, ctx: StepContext) -> np.ndarray:
        """CrowdNav's outcome of each step: collision, success, timeout or running."""
        outcome = np.empty(ctx.min_gap.shape, dtype=np.int8)
        timeout_at = np.full(outcome.shape, np.inf) if ctx.time_limit is None else ctx.time_limit - TIME_EPS
        crowdnav_outcomes(ctx.min_gap, ctx.next_goal_distance, ctx.robot_radius, ctx.elapsed, timeout_at, outcome)
        return outcome


@kernel
def crowdnav_outcomes(min_gap, next_goal_distance, robot_radius, elapsed, timeout_at, outcome):
    """CrowdNavTermination's rule, row by row into `outcome` (B,) int8, `timeout_at` (B,) (one pass instead of a
    dozen NumPy calls, which bound a small batch's step)."""
    for b in range(outcome.shape[0]):
        if min_gap[b] < 0:
            outcome[b] = COLLISION
        elif next_goal_distance[b] < robot_radius[b]:
            outcome[b] = SUCCESS
        elif elapsed[b] >= timeout_at[b]:
            outcome[b] = TIMEOUT
        else:
            outcome[b] = RUNNING


@TERMINATIONS.register(CrowdNavTerminationConfig)
def _crowdnav(config: CrowdNavTerminationConfig) -> Termination:
    return CrowdNavTermination()


INTRUSION = register_outcome("intrusion")  # the robot's disc entered a walking group's space


class GroupTerminationConfig(ComponentConfig):
    """CrowdNav's rules, plus what entering a group's space does: `end` (strict: the episode ends
    as a failure, outcome intrusion) or `ignore` (relaxed: it is only measured)."""

    type: Literal["groups"] = "groups"
    intrusion: Literal["end", "ignore"] = "end"


def intruding(ctx: StepContext) -> np.ndarray:
    """(B,) the robot's disc overlaps some group's space at the end of the step."""
    return np.asarray((ctx.group_gap < 0).any(axis=1)) if ctx.group_gap.shape[1] else np.zeros(ctx.min_gap.shape, dtype=bool)


class GroupTermination:
    """Collision first, then (strict) intrusion, then success, then the time limit."""

    def __init__(self, strict: bool) -> None:
        self.strict = strict
        self.base = CrowdNavTermination()

    def __call__(self, ctx: StepContext) -> np.ndarray:
        """The group rules' outcome of each step (an intrusion ends it in the strict setting)."""
        outcome = self.base(ctx)
        if self.strict:
            outcome = np.where((outcome != COLLISION) & intruding(ctx), INTRUSION, outcome).astype(np.int8)
        return outcome


@TERMINATIONS.register(GroupTerminationConfig)
def _groups(config: GroupTerminationConfig) -> Termination:
    return GroupTermination(config.intrusion == "end")
