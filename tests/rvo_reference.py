"""Runs a scene in the RVO2 library (the `pyrvo` binding) and in our kernel, for parity tests."""

from __future__ import annotations

import numpy as np

from crowdnav.sim.humans.base import preferred_velocity
from crowdnav.sim.humans.orca_kernel import (
    BOUNDED_MIN_AGENTS,
    GRID_MIN_AGENTS,
    ORCAAgents,
    ORCASettings,
    orca_velocities,
)
from crowdnav.sim.obstacles import build_obstacles

PARAMS = dict(neighbor_dist=10.0, max_neighbors=10, time_horizon=5.0, time_horizon_obst=5.0)


def random_scene(rng: np.random.Generator, with_walls: bool) -> dict:
    """2–20 agents with random radii, speeds, starts and goals; optionally 1–4 wall segments."""
    n = int(rng.integers(2, 21))
    walls = np.zeros((0, 4))
    if with_walls:
        # Crossing walls split each other at one shared point, where RVO2's float32 rounding
        # alone decides the order of equally distant edges; keep walls disjoint.
        while True:
            walls = rng.uniform(-6, 6, size=(int(rng.integers(1, 5)), 4))
            if not any(_segments_cross(a, b) for k, a in enumerate(walls) for b in walls[k + 1:]):
                break
    radius = rng.uniform(0.2, 0.5, n)
    positions: list[np.ndarray] = []
    while len(positions) < n:
        p = rng.uniform(-6, 6, 2)
        r = radius[len(positions)]
        if all(np.linalg.norm(p - q) > r + 0.5 + 0.05 for q in positions) and all(
            _segment_distance(p, w) > r + 0.05 for w in walls
        ):
            positions.append(p)
    scene = dict(
        position=np.array(positions),
        goal=rng.uniform(-6, 6, size=(n, 2)),
        velocity=rng.uniform(-0.5, 0.5, size=(n, 2)),
        radius=radius,
        max_speed=rng.uniform(0.5, 1.5, n),
        walls=walls,
    )
    # RVO2 computes in float32: start both sides from the same float32-representable inputs.
    return {k: v.astype(np.float32).astype(np.float64) for k, v in scene.items()}


def crowd_scene(rng: np.random.Generator, n: int) -> dict:
    """n agents of radius 0.3 at 0.25 agents per square metre, random goals and speeds."""
    side = np.sqrt(n / 0.25)
    positions: list[np.ndarray] = []
    while len(positions) < n:
        p = rng.uniform(-side / 2, side / 2, 2)
        if all(np.linalg.norm(p - q) > 0.7 for q in positions[-200:]) and (
                not positions or np.min(np.linalg.norm(np.array(positions) - p, axis=1)) > 0.7):
            positions.append(p)
    scene = dict(position=np.array(positions), goal=rng.uniform(-side / 2, side / 2, (n, 2)),
                 velocity=rng.uniform(-0.5, 0.5, (n, 2)), radius=np.full(n, 0.3),
                 max_speed=rng.uniform(0.5, 1.5, n), walls=np.zeros((0, 4)))
    return {k: v.astype(np.float32).astype(np.float64) for k, v in scene.items()}


def _segments_cross(a: np.ndarray, b: np.ndarray) -> bool:
    def side(p, q, r):
        return np.sign((q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]))

    a1, a2, b1, b2 = a[:2], a[2:], b[:2], b[2:]
    return side(a1, a2, b1) != side(a1, a2, b2) and side(b1, b2, a1) != side(b1, b2, a2)


def _segment_distance(p: np.ndarray, wall: np.ndarray) -> float:
    a, b = wall[:2], wall[2:]
    t = np.clip(np.dot(p - a, b - a) / np.dot(b - a, b - a), 0.0, 1.0)
    return float(np.linalg.norm(p - a - t * (b - a)))


def rvo2_simulator(scene: dict, time_step: float):
    """An RVO2 simulator holding the scene's agents and walls."""
    import pyrvo

    p = PARAMS
    sim = pyrvo.RVOSimulator(time_step, p["neighbor_dist"], p["max_neighbors"], p["time_horizon"],
                             p["time_horizon_obst"], 0.3, 1.0)
    for pos, vel, r, s in zip(scene["position"], scene["velocity"], scene["radius"], scene["max_speed"]):
        sim.add_agent(tuple(pos), p["neighbor_dist"], p["max_neighbors"], p["time_horizon"],
                      p["time_horizon_obst"], float(r), float(s), (float(vel[0]), float(vel[1])))
    for x1, y1, x2, y2 in scene["walls"]:
        sim.add_obstacle([(x1, y1), (x2, y2)])
    sim.process_obstacles()
    return sim


def run_rvo2(scene: dict, steps: int, time_step: float) -> np.ndarray:
    """Positions (steps + 1, A, 2) from RVO2."""
    sim = rvo2_simulator(scene, time_step)
    n = len(scene["radius"])
    out = [scene["position"].copy()]
    for _ in range(steps):
        pos = np.array([sim.get_agent_position(i).to_tuple() for i in range(n)])
        pref = preferred_velocity(pos, scene["goal"], scene["max_speed"])
        for i in range(n):
            sim.set_agent_pref_velocity(i, (float(pref[i, 0]), float(pref[i, 1])))
        sim.do_step()
        out.append(np.array([sim.get_agent_position(i).to_tuple() for i in range(n)]))
    return np.array(out)


def one_step_errors(scene: dict, steps: int, time_step: float,
                    grid_min_agents: int = GRID_MIN_AGENTS) -> np.ndarray:
    """Along RVO2's own trajectory, |our new velocity - RVO2's| per step, max over agents (steps,)."""
    sim = rvo2_simulator(scene, time_step)
    n = len(scene["radius"])
    o = build_obstacles(scene["walls"][None])
    everyone = np.ones((1, n), dtype=bool)
    errors = []
    for _ in range(steps):
        pos = np.array([sim.get_agent_position(i).to_tuple() for i in range(n)])
        vel = np.array([sim.get_agent_velocity(i).to_tuple() for i in range(n)])
        pref = preferred_velocity(pos, scene["goal"], scene["max_speed"])
        for i in range(n):
            sim.set_agent_pref_velocity(i, (float(pref[i, 0]), float(pref[i, 1])))
        pref = np.array([sim.get_agent_pref_velocity(i).to_tuple() for i in range(n)])
        sim.do_step()
        theirs = np.array([sim.get_agent_velocity(i).to_tuple() for i in range(n)])
        ours = np.zeros((1, n, 2))
        orca_velocities(ORCAAgents(pos[None], vel[None], scene["radius"][None], scene["max_speed"][None], pref[None],
                                   everyone, everyone), settings(time_step), o, ours, grid_min_agents)
        errors.append(np.abs(ours[0] - theirs).max())
    return np.array(errors)


def settings(time_step: float) -> ORCASettings:
    p = PARAMS
    return ORCASettings(p["neighbor_dist"], p["max_neighbors"], p["time_horizon"], p["time_horizon_obst"], time_step)


def run_kernel(scene: dict, steps: int, time_step: float, grid_min_agents: int = GRID_MIN_AGENTS,
               bounded_min_agents: int = BOUNDED_MIN_AGENTS) -> np.ndarray:
    """Positions (steps + 1, A, 2) from our kernel, every agent seeing every other."""
    pos = scene["position"][None].astype(np.float64).copy()
    vel = scene["velocity"][None].astype(np.float64).copy()
    radius = scene["radius"][None]
    speed = scene["max_speed"][None]
    all_agents = np.ones(radius.shape, dtype=bool)
    o = build_obstacles(scene["walls"][None])
    out = [pos[0].copy()]
    new_vel = np.zeros_like(vel)
    for _ in range(steps):
        pref = preferred_velocity(pos, scene["goal"][None], speed)
        orca_velocities(ORCAAgents(pos, vel, radius, speed, pref, all_agents, all_agents), settings(time_step), o,
                        new_vel, grid_min_agents, bounded_min_agents)
        # RVO2 stores state in float32; round ours the same way so that only the algorithm differs.
        vel = new_vel.astype(np.float32).astype(np.float64)
        pos = (pos.astype(np.float32) + vel.astype(np.float32) * np.float32(time_step)).astype(np.float64)
        out.append(pos[0].copy())
    return np.array(out)
