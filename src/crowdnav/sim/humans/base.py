"""The HumanModel protocol and helpers shared by the human motion models."""

from __future__ import annotations

from typing import Protocol

import numpy as np

from crowdnav.sim.registry import Registry
from crowdnav.sim.state import WorldState


class HumanModel(Protocol):
    """Chooses the humans' velocities for one step from the state at the start of that step.

    A model may also have a `threads` attribute (ORCA's and social force's do): the simulator that
    builds it sets it to the threads its large batches may use (`crowdnav.sim.env_threads`).
    """

    def velocities(self, state: WorldState, time_step: float, running: np.ndarray) -> np.ndarray:
        """New human velocities (E, N, 2) in m/s; envs where `running` (E,) is False may hold anything."""
        ...


HUMAN_MODELS: Registry[HumanModel] = Registry("human model")


def preferred_velocity(position: np.ndarray, goal: np.ndarray, v_pref: np.ndarray) -> np.ndarray:
    """`goal - position` clipped to length `v_pref`. Shapes (..., 2), (..., 2), (...)."""
    delta = goal - position
    dist = np.hypot(delta[..., 0], delta[..., 1])
    scale = np.where(dist > v_pref, v_pref / np.maximum(dist, 1e-12), 1.0)
    return delta * scale[..., None]
