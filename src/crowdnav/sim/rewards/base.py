"""The RewardFn protocol: one definition used by the environment and by lookahead planners."""

from __future__ import annotations

from typing import Protocol

import numpy as np

from crowdnav.sim.registry import Registry
from crowdnav.sim.step_context import StepContext


class RewardFn(Protocol):
    """A step's reward (and its named terms) from the step context and outcome."""

    def __call__(self, ctx: StepContext, outcome: np.ndarray) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        """Reward (B,) of each step given its context and outcome codes (B,), and its named terms (B,);
        a function of its arguments alone (see `Termination.__call__`)."""
        ...


REWARDS: Registry[RewardFn] = Registry("reward", default="crowdnav")
