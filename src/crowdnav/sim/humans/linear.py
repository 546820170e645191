"""Humans that ignore everyone: straight to the goal at v_pref, or standing still."""

from __future__ import annotations

import numpy as np

from crowdnav.sim.humans.base import HUMAN_MODELS, preferred_velocity
from crowdnav.sim.registry import plain_config
from crowdnav.sim.state import WorldState

LinearConfig = plain_config("linear", "Humans keep walking at v_pref straight toward their goals, ignoring everyone.")
StaticConfig = plain_config("static", "Humans stand still.")


class LinearHumans:
    """Walk straight at the preferred velocity (goal - position, clipped to v_pref)."""

    def velocities(self, state: WorldState, time_step: float, running: np.ndarray) -> np.ndarray:
        """goal - position, clipped to v_pref (zero for the inactive)."""
        velocity = preferred_velocity(state.human_position, state.human_goal, state.human_v_pref)
        return np.where(state.human_active[..., None], velocity, 0.0)


class StaticHumans:
    """Stand still."""

    def velocities(self, state: WorldState, time_step: float, running: np.ndarray) -> np.ndarray:
        """Zero for everyone."""
        return np.zeros_like(state.human_position)


HUMAN_MODELS.register(LinearConfig)(lambda config: LinearHumans())
HUMAN_MODELS.register(StaticConfig)(lambda config: StaticHumans())
