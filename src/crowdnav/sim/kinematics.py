"""Robot kinematics: how an action becomes a velocity and a heading."""

from __future__ import annotations

from typing import Protocol

import numpy as np

from crowdnav.sim.registry import Registry, plain_config


class Kinematics(Protocol):
    def apply(self, action: np.ndarray, heading: np.ndarray, v_pref: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Velocity (E, 2) m/s and heading (E,) rad after taking `action` (E, 2); a function of its
        arguments alone (see `crowdnav.sim.termination.Termination.__call__`)."""
        ...


class Holonomic:
    """Action (vx, vy) in m/s, speed capped at v_pref; heading follows the motion."""

    def apply(self, action: np.ndarray, heading: np.ndarray, v_pref: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        speed = np.hypot(action[:, 0], action[:, 1])
        scale = np.where(speed > v_pref, v_pref / np.maximum(speed, 1e-12), 1.0)
        velocity = action * scale[:, None]
        moving = speed > 1e-9
        new_heading = np.where(moving, np.arctan2(action[:, 1], action[:, 0]), heading)
        return velocity, new_heading


class Unicycle:
    """Action (speed in m/s, rotation in rad): turn first, then drive along the new heading."""

    def apply(self, action: np.ndarray, heading: np.ndarray, v_pref: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        speed = np.clip(action[:, 0], 0.0, v_pref)
        new_heading = np.mod(heading + action[:, 1], 2 * np.pi)
        velocity = np.stack([speed * np.cos(new_heading), speed * np.sin(new_heading)], axis=-1)
        return velocity, new_heading


KINEMATICS: Registry[Kinematics] = Registry("kinematics", default="holonomic")
HolonomicConfig = plain_config("holonomic", Holonomic.__doc__)
UnicycleConfig = plain_config("unicycle", Unicycle.__doc__)
KINEMATICS.register(HolonomicConfig)(lambda config: Holonomic())
KINEMATICS.register(UnicycleConfig)(lambda config: Unicycle())
