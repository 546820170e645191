"""The robot steered by ORCA against the observed humans (CrowdNav's ORCA baseline and expert)."""

from __future__ import annotations

import numpy as np
from numba import njit

from crowdnav.envs.observation import HUMAN, ROBOT
from crowdnav.policies.base import velocity_to_action
from crowdnav.sim.humans.orca import ORCAParams
from crowdnav.sim.humans.orca_kernel import GRID_MIN_AGENTS, AgentArrays, kernel_options, orca_kernel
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
        return self._obstacles

    def act(self, obs: dict[str, np.ndarray]) -> np.ndarray:
        robot, humans = obs["robot"], obs["humans"]
        # NumPy's hypot for the goal distance, as `preferred_velocity` does: on CPUs with AVX-512,
        # NumPy's vectorised hypot and the C library's (numba's) differ in the last bit.
        to_goal = robot[:, ROBOT.goal] - robot[:, ROBOT.position]
        goal_distance = np.hypot(to_goal[:, 0], to_goal[:, 1])
        agents = self._agents.get(humans.shape[0], humans.shape[1] + 1)
        _fill_agents(robot, humans, obs["human_mask"], to_goal, goal_distance,
                     float(self.params.radius_margin + self.safety_space), *agents)
        out = np.zeros_like(agents[0])
        o, p = self._obstacles_for(obs), self.params
        walls, use_grid = kernel_options(o.point, o.count, out.shape[1], GRID_MIN_AGENTS)
        orca_kernel(*agents, float(p.neighbor_dist), int(p.max_neighbors), float(p.time_horizon),
                    float(p.time_horizon_obst), float(self.time_step), walls, o.direction, o.next_index,
                    o.prev_index, o.convex, o.count, out, use_grid)
        return velocity_to_action(out[:, 0], robot[:, ROBOT.heading], self.kinematics)


PX, VX = ROBOT.position.start, ROBOT.velocity.start
HX, HVX = HUMAN.position.start, HUMAN.velocity.start
RADIUS, V_PREF, H_RADIUS = ROBOT.radius, ROBOT.v_pref, HUMAN.radius


@njit(cache=True)
def _fill_agents(robot, humans, human_mask, to_goal, goal_distance, inflate,
                 position, velocity, radius, max_speed, pref, compute, observable):
    """Write the kernel's agent arrays (E, 1 + N, ...) in one call instead of a dozen small array
    operations: the robot is agent 0, toward its goal at most at v_pref (`preferred_velocity`);
    every observed human is a neighbour that is not computed (max speed 1); all radii are
    inflated by `inflate`."""
    n_envs, n = humans.shape[0], humans.shape[1]
    for e in range(n_envs):
        v_pref, dist = robot[e, V_PREF], goal_distance[e]
        scale = v_pref / max(dist, 1e-12) if dist > v_pref else 1.0
        for k in range(2):
            position[e, 0, k] = robot[e, PX + k]
            velocity[e, 0, k] = robot[e, VX + k]
            pref[e, 0, k] = to_goal[e, k] * scale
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
