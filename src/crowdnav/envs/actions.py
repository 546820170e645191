"""CrowdNav's discrete action lattice and the continuous alternative."""

from __future__ import annotations

import numpy as np
from gymnasium import spaces

from crowdnav.sim.config import SimConfig


def lattice_speeds(v_pref: float, num_speeds: int = 5) -> np.ndarray:
    """Speeds spaced exponentially in (0, v_pref]: (e^((i+1)/n) - 1) / (e - 1) * v_pref."""
    return (np.exp((np.arange(num_speeds) + 1) / num_speeds) - 1) / (np.e - 1) * v_pref


def holonomic_lattice(v_pref: float, num_speeds: int = 5, num_headings: int = 16) -> np.ndarray:
    """(1 + speeds * headings, 2) velocities: stop first, then each heading with each speed (CrowdNav's order)."""
    speeds = lattice_speeds(v_pref, num_speeds)
    headings = np.linspace(0, 2 * np.pi, num_headings, endpoint=False)
    moves = [(s * np.cos(h), s * np.sin(h)) for h in headings for s in speeds]
    return np.array([(0.0, 0.0), *moves])


def unicycle_lattice(v_pref: float, num_speeds: int = 5, num_rotations: int = 16,
                     max_rotation: float = np.pi / 4) -> np.ndarray:
    """(1 + speeds * rotations, 2) actions (speed, rotation) with rotations evenly in [-max, max]."""
    speeds = lattice_speeds(v_pref, num_speeds)
    rotations = np.linspace(-max_rotation, max_rotation, num_rotations)
    return np.array([(0.0, 0.0), *[(s, r) for r in rotations for s in speeds]])


def continuous_space(kinematics: str, v_pref: float) -> spaces.Box:
    """Box of (vx, vy) for holonomic robots or (speed, rotation) for unicycles."""
    if kinematics == "holonomic":
        return spaces.Box(-v_pref, v_pref, (2,), np.float64)
    return spaces.Box(np.array([0.0, -np.pi]), np.array([v_pref, np.pi]), dtype=np.float64)


ACTION_TYPES = ("discrete", "continuous")


def action_table(config: SimConfig, action_type: str) -> np.ndarray | None:
    """The lattice behind a Discrete action space, or None for continuous actions."""
    if action_type not in ACTION_TYPES:
        raise ValueError(f"unknown action_type {action_type!r}; choose one of {list(ACTION_TYPES)}")
    if action_type == "continuous":
        return None
    robot = config.robot
    return holonomic_lattice(robot.v_pref) if robot.kinematics.type == "holonomic" else unicycle_lattice(robot.v_pref)
