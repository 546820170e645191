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
        fill_agents(s.humans(), s.robot(), running, p.radius_margin, agents)
        if self._settings.time_step != time_step:
            self._settings = p.settings(time_step)
        out = solve(agents, o, self._settings, self.threads)
        return out[:, :-1]


@HUMAN_MODELS.register(ORCAConfig)
def _orca(config: ORCAConfig) -> ORCAHumans:
    return ORCAHumans(orca_params(config))


@kernel
def fill_agents(humans, robot, running, radius_margin, agents):
    """Write ORCA's agents (ORCAAgents, E x (N + 1)) from the world's HumanArrays and RobotArrays:
    humans first, toward their goals at most at v_pref, computed where active and `running`; the
    robot last, never computed, observable when visible; radii inflated by `radius_margin`."""
    n_envs, n = humans.position.shape[0], humans.position.shape[1]
    for e in range(n_envs):
        for i in range(n):
            gx = humans.goal[e, i, 0] - humans.position[e, i, 0]
            gy = humans.goal[e, i, 1] - humans.position[e, i, 1]
            v_pref, dist = humans.v_pref[e, i], np.hypot(gx, gy)
            scale = v_pref / max(dist, 1e-12) if dist > v_pref else 1.0
            agents.pref_velocity[e, i, 0], agents.pref_velocity[e, i, 1] = gx * scale, gy * scale
            for k in range(2):
                agents.position[e, i, k] = humans.position[e, i, k]
                agents.velocity[e, i, k] = humans.velocity[e, i, k]
            agents.radius[e, i] = humans.radius[e, i] + radius_margin
            agents.max_speed[e, i] = v_pref
            agents.compute[e, i] = humans.active[e, i] and running[e]
            agents.observable[e, i] = humans.active[e, i]
        for k in range(2):
            agents.position[e, n, k] = robot.position[e, k]
            agents.velocity[e, n, k] = robot.velocity[e, k]
            agents.pref_velocity[e, n, k] = 0.0
        agents.radius[e, n] = robot.radius[e] + radius_margin
        agents.max_speed[e, n] = robot.v_pref[e]
        agents.compute[e, n] = False
        agents.observable[e, n] = robot.visible[e]
