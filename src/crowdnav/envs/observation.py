"""The Dict observation: robot full state, padded human states with a mask, and walls."""

from __future__ import annotations

import numpy as np
from gymnasium import spaces

from crowdnav.sim.state import WorldState

ROBOT_FIELDS = ("px", "py", "vx", "vy", "radius", "gx", "gy", "v_pref", "heading")
HUMAN_FIELDS = ("px", "py", "vx", "vy", "radius")
BIG = 1e4  # bound of positions and velocities in the spaces; the simulator never gets near it


def observation_space(max_humans: int, max_walls: int) -> spaces.Dict:
    """Space of one env's observation."""
    items = {
        "robot": spaces.Box(-BIG, BIG, (len(ROBOT_FIELDS),), np.float64),
        "humans": spaces.Box(-BIG, BIG, (max_humans, len(HUMAN_FIELDS)), np.float64),
        "human_mask": spaces.MultiBinary(max_humans),
    }
    if max_walls:
        items["walls"] = spaces.Box(-BIG, BIG, (max_walls, 4), np.float64)
        items["wall_mask"] = spaces.MultiBinary(max_walls)
    return spaces.Dict(items)


def observe(state: WorldState) -> dict[str, np.ndarray]:
    """Batched observation (leading axis E) of every env; padded humans are all zeros."""
    mask = state.human_active
    robot = np.concatenate([
        state.robot_position, state.robot_velocity, state.robot_radius[:, None], state.robot_goal,
        state.robot_v_pref[:, None], state.robot_heading[:, None]], axis=1)
    humans = np.concatenate([state.human_position, state.human_velocity, state.human_radius[..., None]], axis=2)
    obs = {
        "robot": robot,
        "humans": np.where(mask[..., None], humans, 0.0),
        "human_mask": mask.astype(np.int8),
    }
    if state.walls.shape[1]:
        obs["walls"] = np.where(state.wall_active[..., None], state.walls, 0.0)
        obs["wall_mask"] = state.wall_active.astype(np.int8)
    return obs


def unbatch(obs: dict[str, np.ndarray], env: int) -> dict[str, np.ndarray]:
    return {k: v[env] for k, v in obs.items()}

