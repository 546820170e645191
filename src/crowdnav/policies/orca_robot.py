"""The robot steered by ORCA against the observed humans (CrowdNav's ORCA baseline and expert)."""

from __future__ import annotations

import numpy as np

from crowdnav.envs.observation import HUMAN
from crowdnav.policies.base import robot_fields, velocity_to_action
from crowdnav.sim.humans.base import preferred_velocity
from crowdnav.sim.humans.orca import ORCAParams
from crowdnav.sim.humans.orca_kernel import GRID_MIN_AGENTS, orca_velocities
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
        robot = robot_fields(obs)
        humans, mask = obs["humans"], obs["human_mask"].astype(bool)
        num_envs = humans.shape[0]
        inflate = self.params.radius_margin + self.safety_space
        position = np.concatenate([robot["position"][:, None], humans[..., HUMAN.position]], axis=1)
        velocity = np.concatenate([robot["velocity"][:, None], humans[..., HUMAN.velocity]], axis=1)
        radius = np.concatenate([robot["radius"][:, None], humans[..., HUMAN.radius]], axis=1) + inflate
        max_speed = np.concatenate([robot["v_pref"][:, None], np.ones_like(humans[..., HUMAN.radius])], axis=1)
        pref = np.zeros_like(position)
        pref[:, 0] = preferred_velocity(robot["position"], robot["goal"], robot["v_pref"])
        compute = np.zeros(position.shape[:2], dtype=np.bool_)
        compute[:, 0] = True
        observable = np.concatenate([np.zeros((num_envs, 1), dtype=bool), mask], axis=1)
        out = np.zeros_like(position)
        o = self._obstacles_for(obs)
        p = self.params
        orca_velocities(position, velocity, radius, max_speed, pref, compute, observable,
                        float(p.neighbor_dist), int(p.max_neighbors), float(p.time_horizon),
                        float(p.time_horizon_obst), float(self.time_step),
                        o.point, o.direction, o.next_index, o.prev_index, o.convex, o.count, out,
                        GRID_MIN_AGENTS)
        return velocity_to_action(out[:, 0], robot["heading"], self.kinematics)
