"""Termination rules: which outcome each step ends in (see `crowdnav.sim.outcome` for the table)."""

from __future__ import annotations

from typing import Literal, Protocol

import numpy as np

from crowdnav.sim.outcome import COLLISION, RUNNING, SUCCESS, TIMEOUT, register_outcome
from crowdnav.sim.registry import ComponentConfig, Registry
from crowdnav.sim.step_context import StepContext

TIME_EPS = 1e-9  # seconds; float slack when comparing elapsed time with the limit


class Termination(Protocol):
    def __call__(self, ctx: StepContext) -> np.ndarray:
        """Outcome codes (B,) int8 of the step; a function of `ctx` alone (a lookahead planner calls
        it on candidate steps)."""
        ...


TERMINATIONS: Registry[Termination] = Registry("termination", default="crowdnav")


class CrowdNavTerminationConfig(ComponentConfig):
    """CrowdNav's rules: collision, then success, then the time limit."""

    type: Literal["crowdnav"] = "crowdnav"


def out_of_time(ctx: StepContext) -> np.ndarray:
    """(B,) the step reaches the time limit (exactly: an episode lasts at most time_limit)."""
    if ctx.time_limit is None:
        return np.zeros(ctx.elapsed.shape, dtype=bool)
    return ctx.elapsed >= ctx.time_limit - TIME_EPS


def reached_goal(ctx: StepContext) -> np.ndarray:
    """(B,) the robot ends the step within one robot radius of its goal."""
    return ctx.next_goal_distance < ctx.robot_radius


class CrowdNavTermination:
    """Collision (a gap below zero along the step) first, then success, then the time limit."""

    def __call__(self, ctx: StepContext) -> np.ndarray:
        outcome = np.where(ctx.min_gap < 0, COLLISION,
                           np.where(reached_goal(ctx), SUCCESS, np.where(out_of_time(ctx), TIMEOUT, RUNNING)))
        return outcome.astype(np.int8)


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
    return (ctx.group_gap < 0).any(axis=1) if ctx.group_gap.shape[1] else np.zeros(ctx.min_gap.shape, dtype=bool)


class GroupTermination:
    """Collision first, then (strict) intrusion, then success, then the time limit."""

    def __init__(self, strict: bool) -> None:
        self.strict = strict
        self.base = CrowdNavTermination()

    def __call__(self, ctx: StepContext) -> np.ndarray:
        outcome = self.base(ctx)
        if self.strict:
            outcome = np.where((outcome != COLLISION) & intruding(ctx), INTRUSION, outcome).astype(np.int8)
        return outcome


@TERMINATIONS.register(GroupTerminationConfig)
def _groups(config: GroupTerminationConfig) -> Termination:
    return GroupTermination(config.intrusion == "end")
