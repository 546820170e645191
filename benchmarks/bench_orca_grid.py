"""Where ORCA's uniform-grid neighbour search starts to pay: the kernel's two neighbour searches
(grid, and a scan of all agents) on the same crowds, alternating in one run.

Crowds of N humans on CrowdNav's circle crossing, the radius grown with N so that the density
stays that of 50 humans on a 20 m circle (the benchmarks' 50-human setting), 64 envs, the
robot standing still. The crowd's density changes as it crosses (sparse on the circle, dense in
the middle), so each round times one ORCA step of every env at each of the phases `PHASES`
(steps into the episode; the humans reach the middle near step 4 * radius) with each search,
and sums them; the table gives min / median / max over rounds (µs per env and phase) and the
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
PHASES = (0.1, 0.5, 1.0, 1.5)  # times 4 * radius steps: on the way in, approaching, the middle, leaving


def crowd_phases(humans: int) -> list[tuple[np.ndarray, ...]]:
    """The ORCA kernel's agent arrays of 64 crowds of `humans` at each phase of the crossing."""
    radius = 20.0 * math.sqrt(humans / 50)
    config = load_preset("crowdnav", {"scenario.num_humans": humans, "scenario.circle_radius": radius,
                                      "time_limit": None})
    sim = CrowdSimulator(config, ENVS)
    sim.reset(list(range(ENVS)))
    s, running, phases, step = sim.state, np.ones(ENVS, dtype=bool), [], 0
    for phase in PHASES:
        while step < round(phase * 4 * radius):
            sim.step(np.zeros((ENVS, 2)))
            step += 1
        agents = tuple(a.copy() for a in AgentArrays().get(ENVS, humans + 1))
        _fill_agents(s.human_position, s.human_velocity, s.human_radius, s.human_v_pref, s.human_active,
                     s.human_goal, s.robot_position, s.robot_velocity, s.robot_radius, s.robot_v_pref,
                     s.robot_visible, running, 0.01, *agents)
        phases.append(agents)
    return phases


def step_time(phases: list[tuple[np.ndarray, ...]], grid_min_agents: int, calls: int) -> float:
    """µs per env and phase of one ORCA step."""
    o = CrowdSimulator(load_preset("crowdnav"), ENVS).state.obstacles  # no walls
    out = np.zeros_like(phases[0][0])
    start = time.perf_counter()
    for _ in range(calls):
        for agents in phases:
            orca_velocities(*agents, 10.0, 10, 5.0, 5.0, 0.25, o.point, o.direction, o.next_index, o.prev_index,
                            o.convex, o.count, out, grid_min_agents)
    return (time.perf_counter() - start) / calls / ENVS / len(phases) * 1e6


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=15)
    args = parser.parse_args()
    print(f"{machine()}; GRID_MIN_AGENTS = {GRID_MIN_AGENTS}")
    print("| humans | circle radius (m) | grid, µs per env | scan, µs per env | scan / grid |")
    print("|---|---|---|---|---|")
    for humans in HUMANS:
        phases = crowd_phases(humans)
        calls = max(1, 100 // humans)
        times: dict[str, list[float]] = {"grid": [], "scan": []}
        for search, threshold in (("grid", 0), ("scan", 10**9)):
            step_time(phases, threshold, 1)  # compiles
        for _ in range(args.rounds):
            for search, threshold in (("grid", 0), ("scan", 10**9)):
                times[search].append(step_time(phases, threshold, calls))
        spread = {k: f"{min(v):.1f} / {statistics.median(v):.1f} / {max(v):.1f}" for k, v in times.items()}
        ratio = statistics.median(times["scan"]) / statistics.median(times["grid"])
        print(f"| {humans} | {20.0 * math.sqrt(humans / 50):.1f} | {spread['grid']} | {spread['scan']} | {ratio:.2f} |")


if __name__ == "__main__":
    main()
