"""Where ORCA's uniform-grid neighbour search starts to pay: the kernel's two neighbour searches
(grid, and a scan of all agents) on the same crowds, alternating in one run.

Crowds of N humans on CrowdNav's circle crossing, the radius grown with N so that the density
stays that of 50 humans on a 20 m circle (the crowd-size study's densest setting), 64 envs,
taken 20 steps into their episodes (the crossing under way). Each round times one ORCA step of
every env with each search; the table gives min / median / max over rounds (µs per env) and the
ratio of the medians (above 1: the grid is faster). The kernel switches to the grid from
`GRID_MIN_AGENTS` agents per env on.

    python benchmarks/bench_orca_grid.py [--rounds 15]
"""

from __future__ import annotations

import argparse
import math
import statistics
import time

import numpy as np
from common import machine

from crowdnav.presets import load_preset
from crowdnav.sim.humans.orca import _fill_agents
from crowdnav.sim.humans.orca_kernel import GRID_MIN_AGENTS, AgentArrays, orca_velocities
from crowdnav.sim.simulator import CrowdSimulator

ENVS = 64
HUMANS = (20, 35, 50, 75, 100, 150, 200)


def crowd(humans: int) -> tuple[CrowdSimulator, tuple[np.ndarray, ...]]:
    radius = 20.0 * math.sqrt(humans / 50)
    sim = CrowdSimulator(load_preset("crowdnav", {"scenario.num_humans": humans, "scenario.circle_radius": radius}),
                         ENVS)
    sim.reset(list(range(ENVS)))
    for _ in range(20):
        sim.step(np.zeros((ENVS, 2)))
    s, running = sim.state, np.ones(ENVS, dtype=bool)
    agents = AgentArrays().get(ENVS, humans + 1)
    _fill_agents(s.human_position, s.human_velocity, s.human_radius, s.human_v_pref, s.human_active, s.human_goal,
                 s.robot_position, s.robot_velocity, s.robot_radius, s.robot_v_pref, s.robot_visible, running, 0.01,
                 *agents)
    return sim, agents


def step_time(sim: CrowdSimulator, agents: tuple[np.ndarray, ...], grid_min_agents: int, calls: int) -> float:
    o, out = sim.state.obstacles, np.zeros_like(agents[0])
    start = time.perf_counter()
    for _ in range(calls):
        orca_velocities(*agents, 10.0, 10, 5.0, 5.0, 0.25, o.point, o.direction, o.next_index, o.prev_index,
                        o.convex, o.count, out, grid_min_agents)
    return (time.perf_counter() - start) / calls / ENVS * 1e6


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=15)
    args = parser.parse_args()
    print(f"{machine()}; GRID_MIN_AGENTS = {GRID_MIN_AGENTS}")
    print("| humans | circle radius (m) | grid, µs per env | scan, µs per env | scan / grid |")
    print("|---|---|---|---|---|")
    for humans in HUMANS:
        sim, agents = crowd(humans)
        calls = max(1, 400 // humans)
        times: dict[str, list[float]] = {"grid": [], "scan": []}
        for search, threshold in (("grid", 0), ("scan", 10**9)):
            step_time(sim, agents, threshold, 1)  # compiles
        for _ in range(args.rounds):
            for search, threshold in (("grid", 0), ("scan", 10**9)):
                times[search].append(step_time(sim, agents, threshold, calls))
        spread = {k: f"{min(v):.1f} / {statistics.median(v):.1f} / {max(v):.1f}" for k, v in times.items()}
        ratio = statistics.median(times["scan"]) / statistics.median(times["grid"])
        print(f"| {humans} | {20.0 * math.sqrt(humans / 50):.1f} | {spread['grid']} | {spread['scan']} | {ratio:.2f} |")


if __name__ == "__main__":
    main()
