"""Robot kinematics: how an action becomes a velocity and a heading."""

from __future__ import annotations

from typing import Protocol

import numpy as np

from crowdnav.sim.jit import kernel
from crowdnav.sim.registry import Registry, plain_config


class Kinematics(Protocol):
    """Turns a robot action into a velocity and a heading."""

    def apply(self, action: np.ndarray, heading: np.ndarray, v_pref: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Velocity (E, 2) m/s and heading (E,) rad after taking `action` (E, 2); a function of its
        arguments alone (see `crowdnav.sim.termination.Termination.__call__`)."""
        ...


class Holonomic:
    """Action (vx, vy) in m/s, speed capped at v_pref; heading follows the motion."""

    def apply(self, action: np.ndarray, heading: np.ndarray, v_pref: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The action's velocity capped at v_pref, and the heading of the motion (kept when standing)."""
        velocity, new_heading = np.empty(action.shape), np.empty(heading.shape)
        # (NumPy's arctan2: numba's differs from it by 1 ulp on some inputs, and headings are observed)
        holonomic_motion(action, heading, v_pref, np.arctan2(action[:, 1], action[:, 0]), velocity, new_heading)
        return velocity, new_heading


@kernel
def holonomic_motion(action, heading, v_pref, motion_heading, velocity, new_heading):
    """Holonomic's rule, row by row: the action's speed capped at v_pref into `velocity` (E, 2);
    a moving robot turns to `motion_heading` (E,), the action's direction."""
    for e in range(action.shape[0]):
        speed = np.hypot(action[e, 0], action[e, 1])
        scale = v_pref[e] / max(speed, 1e-12) if speed > v_pref[e] else 1.0
        velocity[e, 0], velocity[e, 1] = action[e, 0] * scale, action[e, 1] * scale
        new_heading[e] = motion_heading[e] if speed > 1e-9 else heading[e]


class Unicycle:
    """Action (speed in m/s, rotation in rad): turn first, then drive along the new heading."""

    def apply(self, action: np.ndarray, heading: np.ndarray, v_pref: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The velocity of a (speed, turn) action from the current heading, and the new heading."""
        speed = np.clip(action[:, 0], 0.0, v_pref)
        new_heading = np.mod(heading + action[:, 1], 2 * np.pi)
        velocity = np.stack([speed * np.cos(new_heading), speed * np.sin(new_heading)], axis=-1)
        return velocity, new_heading


KINEMATICS: Registry[Kinematics] = Registry("kinematics", default="holonomic")
HolonomicConfig = plain_config("holonomic", Holonomic.__doc__)
UnicycleConfig = plain_config("unicycle", Unicycle.__doc__)
KINEMATICS.register(HolonomicConfig)(lambda config: Holonomic())
KINEMATICS.register(UnicycleConfig)(lambda config: Unicycle())
