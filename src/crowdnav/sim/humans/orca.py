"""Humans driven by ORCA, with CrowdNav's options (robot visibility, radius inflation)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from crowdnav.sim.humans.orca_kernel import GRID_MIN_AGENTS, AgentArrays, kernel_options, orca_kernel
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
        self._agents = AgentArrays()

    def velocities(self, state: WorldState, time_step: float, running: np.ndarray) -> np.ndarray:
        p, s, o = self.params, state, state.obstacles
        # NumPy's hypot for the goal distance, as `preferred_velocity` does: on CPUs with AVX-512,
        # NumPy's vectorised hypot and the C library's (numba's) differ in the last bit.
        to_goal = s.human_goal - s.human_position
        goal_distance = np.hypot(to_goal[..., 0], to_goal[..., 1])
        agents = self._agents.get(s.num_envs, s.max_humans + 1)
        _fill_agents(s.human_position, s.human_velocity, s.human_radius, s.human_v_pref, s.human_active,
                     s.robot_position, s.robot_velocity, s.robot_radius, s.robot_v_pref, s.robot_visible,
                     to_goal, goal_distance, running, float(p.radius_margin), *agents)
        out = np.zeros_like(agents[0])
        walls, use_grid = kernel_options(o.point, o.count, out.shape[1], GRID_MIN_AGENTS)
        orca_kernel(*agents, float(p.neighbor_dist), int(p.max_neighbors), float(p.time_horizon),
                    float(p.time_horizon_obst), float(time_step), walls, o.direction, o.next_index, o.prev_index,
                    o.convex, o.count, out, use_grid)
        return out[:, :-1]


@njit(cache=True)
def _fill_agents(human_position, human_velocity, human_radius, human_v_pref, human_active, robot_position,
                 robot_velocity, robot_radius, robot_v_pref, robot_visible, to_goal, goal_distance, running,
                 radius_margin, position, velocity, radius, max_speed, pref, compute, observable):
    """Write the kernel's agent arrays (E, N + 1, ...) in one call instead of a dozen small array
    operations: humans first, toward their goals at most at v_pref (`preferred_velocity`), computed
    where active and running; the robot last, never computed, observable when visible; radii
    inflated by `radius_margin`."""
    n_envs, n = human_position.shape[0], human_position.shape[1]
    for e in range(n_envs):
        for i in range(n):
            v_pref, dist = human_v_pref[e, i], goal_distance[e, i]
            scale = v_pref / max(dist, 1e-12) if dist > v_pref else 1.0
            for k in range(2):
                position[e, i, k] = human_position[e, i, k]
                velocity[e, i, k] = human_velocity[e, i, k]
                pref[e, i, k] = to_goal[e, i, k] * scale
            radius[e, i] = human_radius[e, i] + radius_margin
            max_speed[e, i] = v_pref
            compute[e, i] = human_active[e, i] and running[e]
            observable[e, i] = human_active[e, i]
        for k in range(2):
            position[e, n, k] = robot_position[e, k]
            velocity[e, n, k] = robot_velocity[e, k]
            pref[e, n, k] = 0.0
        radius[e, n] = robot_radius[e] + radius_margin
        max_speed[e, n] = robot_v_pref[e]
        compute[e, n] = False
        observable[e, n] = robot_visible[e]
