"""The robot steered by ORCA against the observed humans (CrowdNav's ORCA baseline and expert)."""

from __future__ import annotations

import numpy as np

from crowdnav.envs.observation import HUMAN, ROBOT
from crowdnav.policies.base import velocity_to_action
from crowdnav.sim.humans.orca import ORCAParams
from crowdnav.sim.humans.orca_kernel import AgentArrays, solve
from crowdnav.sim.jit import kernel
from crowdnav.sim.obstacles import ObstacleArrays, build_obstacles, no_obstacles


class ORCARobot:
    """Runs ORCA for the robot (agent 0) with every observed human as a neighbour.

    As CrowdNav, each radius (robot's and humans') is inflated by `radius_margin + safety_space`
    inside ORCA only; CrowdNav's demonstrations use safety_space = 0.15 m, its baseline 0.

    Args:
        time_step: seconds, the env's step. params: ORCA parameters. safety_space: metres.
        kinematics: 'holonomic' or 'unicycle', the robot's.
    """

    def __init__(self, time_step: float, params: ORCAParams = ORCAParams(), safety_space: float = 0.0,
                 kinematics: str = "holonomic") -> None:
        self.time_step = time_step
        self.params = params
        self._settings = params.settings(time_step)
        self.safety_space = safety_space
        self.kinematics = kinematics
        self._walls_key: bytes | None = None
        self._obstacles: ObstacleArrays | None = None
        self._agents = AgentArrays()

    def _obstacles_for(self, obs: dict[str, np.ndarray]) -> ObstacleArrays:
        num_envs = obs["robot"].shape[0]
        if "walls" not in obs:
            key = b"none%d" % num_envs
            if key != self._walls_key:
                self._walls_key, self._obstacles = key, no_obstacles(num_envs)
        else:
            walls, mask = obs["walls"], obs["wall_mask"].astype(bool)
            key = walls.tobytes() + mask.tobytes()
            if key != self._walls_key:  # walls are static within episodes: rebuild rarely
                self._walls_key, self._obstacles = key, build_obstacles(walls, mask)
        assert self._obstacles is not None
        return self._obstacles

    def act(self, obs: dict[str, np.ndarray]) -> np.ndarray:
        """The robot's ORCA velocity among the observed humans (and walls)."""
        robot, humans, p = obs["robot"], obs["humans"], self.params
        agents = self._agents.get(humans.shape[0], humans.shape[1] + 1)
        _fill_agents(robot, humans, obs["human_mask"], float(p.radius_margin + self.safety_space), *agents)
        out = solve(agents, self._obstacles_for(obs), self._settings)
        return velocity_to_action(out[:, 0], robot[:, ROBOT.heading], self.kinematics)


PX, VX, GX = ROBOT.position.start, ROBOT.velocity.start, ROBOT.goal.start
HX, HVX = HUMAN.position.start, HUMAN.velocity.start
RADIUS, V_PREF, H_RADIUS = ROBOT.radius, ROBOT.v_pref, HUMAN.radius


@kernel
def _fill_agents(robot, humans, human_mask, inflate, position, velocity, radius, max_speed, pref, compute,
                 observable):
    """Write the kernel's agent arrays (E, 1 + N, ...) in one call instead of a dozen small array
    operations: the robot is agent 0, toward its goal at most at v_pref (`preferred_velocity`);
    every observed human is a neighbour that is not computed (max speed 1); all radii are
    inflated by `inflate`."""
    n_envs, n = humans.shape[0], humans.shape[1]
    for e in range(n_envs):
        gx, gy = robot[e, GX] - robot[e, PX], robot[e, GX + 1] - robot[e, PX + 1]
        v_pref, dist = robot[e, V_PREF], np.hypot(gx, gy)
        scale = v_pref / max(dist, 1e-12) if dist > v_pref else 1.0
        pref[e, 0, 0], pref[e, 0, 1] = gx * scale, gy * scale
        for k in range(2):
            position[e, 0, k] = robot[e, PX + k]
            velocity[e, 0, k] = robot[e, VX + k]
        radius[e, 0] = robot[e, RADIUS] + inflate
        max_speed[e, 0] = v_pref
        compute[e, 0] = True
        observable[e, 0] = False
        for i in range(n):
            for k in range(2):
                position[e, i + 1, k] = humans[e, i, HX + k]
                velocity[e, i + 1, k] = humans[e, i, HVX + k]
                pref[e, i + 1, k] = 0.0
            radius[e, i + 1] = humans[e, i, H_RADIUS] + inflate
            max_speed[e, i + 1] = 1.0
            compute[e, i + 1] = False
            observable[e, i + 1] = human_mask[e, i] != 0
