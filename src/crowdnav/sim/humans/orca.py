"""Humans driven by ORCA, with CrowdNav's options (robot visibility, radius inflation)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
from pydantic import Field, PositiveFloat, PositiveInt

from crowdnav.sim.humans.base import HUMAN_MODELS
from crowdnav.sim.humans.orca_kernel import AgentArrays, ORCASettings, solve
from crowdnav.sim.jit import kernel
from crowdnav.sim.registry import ComponentConfig
from crowdnav.sim.state import WorldState


class ORCAConfig(ComponentConfig):
    """ORCA humans (RVO2 parameters; distances in metres, horizons in seconds)."""

    type: Literal["orca"] = "orca"
    neighbor_dist: PositiveFloat = 10.0
    max_neighbors: PositiveInt = 10
    time_horizon: PositiveFloat = 5.0
    time_horizon_obst: PositiveFloat = 5.0
    radius_margin: float = Field(0.01, ge=0.0)


@dataclass(frozen=True)
class ORCAParams:
    """RVO2 agent parameters. Distances in metres, horizons in seconds."""

    neighbor_dist: float = 10.0
    max_neighbors: int = 10
    time_horizon: float = 5.0
    time_horizon_obst: float = 5.0
    radius_margin: float = 0.01  # CrowdNav inflates every radius by this much inside ORCA

    def settings(self, time_step: float) -> ORCASettings:
        """The kernel's ORCASettings for steps of `time_step` seconds (floats and an int, whatever
        the caller passed: one compiled kernel)."""
        return ORCASettings(float(self.neighbor_dist), int(self.max_neighbors), float(self.time_horizon),
                            float(self.time_horizon_obst), float(time_step))


def orca_params(config: ORCAConfig) -> ORCAParams:
    """The ORCA kernel's parameters from an ORCA config section."""
    return ORCAParams(config.neighbor_dist, config.max_neighbors, config.time_horizon, config.time_horizon_obst,
                      config.radius_margin)


class ORCAHumans:
    """Each human runs ORCA against the other humans, and the robot when it is visible.

    The robot is agent N (after the humans) in the kernel's arrays; it is never computed here.
    `threads`: how many threads a large batch's kernel may use (the same velocities for any).
    """

    def __init__(self, params: ORCAParams = ORCAParams(), threads: int = 1) -> None:
        self.params = params
        self.threads = threads
        self._agents = AgentArrays()
        self._settings = params.settings(0.25)

    def velocities(self, state: WorldState, time_step: float, running: np.ndarray) -> np.ndarray:
        """ORCA's new velocities of the running envs' humans."""
        p, s, o = self.params, state, state.obstacles
        agents = self._agents.get(s.num_envs, s.max_humans + 1)
        fill_agents(s.human_position, s.human_velocity, s.human_radius, s.human_v_pref, s.human_active, s.human_goal,
                    s.robot_position, s.robot_velocity, s.robot_radius, s.robot_v_pref, s.robot_visible, running,
                    p.radius_margin, *agents)
        if self._settings.time_step != time_step:
            self._settings = p.settings(time_step)
        out = solve(agents, o, self._settings, self.threads)
        return out[:, :-1]


@HUMAN_MODELS.register(ORCAConfig)
def _orca(config: ORCAConfig) -> ORCAHumans:
    return ORCAHumans(orca_params(config))


@kernel
def fill_agents(human_position, human_velocity, human_radius, human_v_pref, human_active, human_goal,
                 robot_position, robot_velocity, robot_radius, robot_v_pref, robot_visible, running,
                 radius_margin, position, velocity, radius, max_speed, pref, compute, observable):
    """Write ORCA's agent arrays (E, N + 1, ...; an `AgentArrays`' position ... observable) from
    the world's: humans first, toward their goals at most at v_pref, computed where active and running; the robot last, never computed,
    observable when visible; radii inflated by `radius_margin`."""
    n_envs, n = human_position.shape[0], human_position.shape[1]
    for e in range(n_envs):
        for i in range(n):
            gx = human_goal[e, i, 0] - human_position[e, i, 0]
            gy = human_goal[e, i, 1] - human_position[e, i, 1]
            v_pref, dist = human_v_pref[e, i], np.hypot(gx, gy)
            scale = v_pref / max(dist, 1e-12) if dist > v_pref else 1.0
            pref[e, i, 0], pref[e, i, 1] = gx * scale, gy * scale
            for k in range(2):
                position[e, i, k] = human_position[e, i, k]
                velocity[e, i, k] = human_velocity[e, i, k]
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
