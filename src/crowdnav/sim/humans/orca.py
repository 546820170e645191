"""Humans driven by ORCA, with CrowdNav's options (robot visibility, radius inflation)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from crowdnav.sim.humans.base import preferred_velocity
from crowdnav.sim.humans.orca_kernel import GRID_MIN_AGENTS, orca_velocities
from crowdnav.sim.state import WorldState


@dataclass(frozen=True)
class ORCAParams:
    """RVO2 agent parameters. Distances in metres, horizons in seconds."""

    neighbor_dist: float = 10.0
    max_neighbors: int = 10
    time_horizon: float = 5.0
    time_horizon_obst: float = 5.0
    radius_margin: float = 0.01  # CrowdNav inflates every radius by this much inside ORCA


class ORCAHumans:
    """Each human runs ORCA against the other humans, and the robot when it is visible.

    The robot is agent N (after the humans) in the kernel's arrays; it is never computed here.
    """

    def __init__(self, params: ORCAParams = ORCAParams()) -> None:
        self.params = params

    def velocities(self, state: WorldState, time_step: float, running: np.ndarray) -> np.ndarray:
        p = self.params
        position = np.concatenate([state.human_position, state.robot_position[:, None]], axis=1)
        velocity = np.concatenate([state.human_velocity, state.robot_velocity[:, None]], axis=1)
        radius = np.concatenate([state.human_radius, state.robot_radius[:, None]], axis=1) + p.radius_margin
        max_speed = np.concatenate([state.human_v_pref, state.robot_v_pref[:, None]], axis=1)
        pref = np.zeros_like(position)
        pref[:, :-1] = preferred_velocity(state.human_position, state.human_goal, state.human_v_pref)
        compute = np.zeros(position.shape[:2], dtype=np.bool_)
        compute[:, :-1] = state.human_active & running[:, None]
        observable = np.concatenate([state.human_active, state.robot_visible[:, None]], axis=1)
        out = np.zeros_like(position)
        o = state.obstacles
        orca_velocities(position, velocity, radius, max_speed, pref, compute, observable,
                        float(p.neighbor_dist), int(p.max_neighbors), float(p.time_horizon),
                        float(p.time_horizon_obst), float(time_step),
                        o.point, o.direction, o.next_index, o.prev_index, o.convex, o.count, out,
                        GRID_MIN_AGENTS)
        return out[:, :-1]
