"""Termination rules: which outcome each step ends in (see `crowdnav.sim.outcome` for the table)."""

from __future__ import annotations

from typing import Literal, Protocol

import numpy as np

from crowdnav.sim.outcome import COLLISION, RUNNING, SUCCESS, TIMEOUT
from crowdnav.sim.registry import ComponentConfig, Registry
from crowdnav.sim.step_context import StepContext

TIME_EPS = 1e-9  # seconds; float slack when comparing elapsed time with the limit


class Termination(Protocol):
    def __call__(self, ctx: StepContext) -> np.ndarray:
        """Outcome codes (B,) int8 of the step."""
        ...


TERMINATIONS: Registry[Termination] = Registry("termination")


class CrowdNavTerminationConfig(ComponentConfig):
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


@TERMINATIONS.register("crowdnav", CrowdNavTerminationConfig)
def _crowdnav(config: CrowdNavTerminationConfig) -> Termination:
    return CrowdNavTermination()
