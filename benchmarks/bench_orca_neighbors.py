"""Where each of ORCA's three neighbour searches pays: the plain scan of all agents, the
bounded scan and the uniform grid on the same crowds, alternating in one run.

Crowds of N humans on CrowdNav's circle crossing, the radius grown with N so that the density
stays that of 50 humans on a 20 m circle (the benchmarks' 50-human setting), 64 envs, the
robot standing still; beyond what a circle can place, square crossings of the same mean density
(50 humans per 40 m square). The crowd's density changes as it crosses (sparse on the circle,
dense in the middle), so each round times one ORCA step of every env at each of the phases
`PHASES` (steps into the episode; the humans reach the middle near step 4 * radius) with each
search, and sums them; the table gives min / median / max over rounds (µs per env and phase).
The kernel takes the bounded scan from `BOUNDED_MIN_AGENTS` agents per env on and the grid from
`GRID_MIN_AGENTS` on.

    python benchmarks/bench_orca_neighbors.py [--rounds 15]
"""

from __future__ import annotations

import argparse
import math
import statistics
import time

import numpy as np

from common import machine
from crowdnav.presets import load_preset
from crowdnav.sim.humans.orca import fill_agents
from crowdnav.sim.humans.orca_kernel import (
    BOUNDED_MIN_AGENTS,
    GRID_MIN_AGENTS,
    AgentArrays,
    ORCAAgents,
    ORCASettings,
    orca_velocities,
)
from crowdnav.sim.simulator import CrowdSimulator

ENVS = 64
HUMANS = (5, 10, 15, 20, 35, 50, 100, 200)  # circle crossings
SQUARE_HUMANS = (200, 300, 400)  # square crossings
NEVER = 10**9
SEARCHES = {"plain scan": (NEVER, NEVER), "bounded scan": (NEVER, 0), "grid": (0, NEVER)}  # (grid, bounded) from
PHASES = (0.1, 0.5, 1.0, 1.5)  # times 4 * radius steps: on the way in, approaching, the middle, leaving


def crowd_phases(humans: int, square: bool) -> list[tuple[np.ndarray, ...]]:
    """The ORCA kernel's agent arrays of 64 crowds of `humans` at each phase of the crossing."""
    radius = 20.0 * math.sqrt(humans / 50)  # a square crossing's half width
    overrides = {"scenario.num_humans": humans, "scenario.circle_radius": radius, "time_limit": None}
    if square:
        overrides.update({"scenario.type": "square_crossing", "scenario.square_width": 2 * radius})
    config = load_preset("crowdnav", overrides)
    sim = CrowdSimulator(config, ENVS)
    sim.reset(list(range(ENVS)))
    s, running, phases, step = sim.state, np.ones(ENVS, dtype=bool), [], 0
    for phase in PHASES:
        while step < round(phase * 4 * radius):
            sim.step(np.zeros((ENVS, 2)))
            step += 1
        agents = ORCAAgents(*(a.copy() for a in AgentArrays().get(ENVS, humans + 1)))
        fill_agents(s.human_position, s.human_velocity, s.human_radius, s.human_v_pref, s.human_active, s.human_goal,
                    s.robot_position, s.robot_velocity, s.robot_radius, s.robot_v_pref, s.robot_visible, running, 0.01,
                    *agents)
        phases.append(agents)
    return phases


def step_time(phases: list[tuple[np.ndarray, ...]], search: tuple[int, int], calls: int) -> float:
    """µs per env and phase of one ORCA step with `search` (the grid's and the bounded scan's
    thresholds)."""
    o = CrowdSimulator(load_preset("crowdnav"), ENVS).state.obstacles  # no walls
    out = np.zeros_like(phases[0][0])
    start = time.perf_counter()
    for _ in range(calls):
        for agents in phases:
            orca_velocities(agents, ORCASettings(10.0, 10, 5.0, 5.0, 0.25), o, out, *search)
    return (time.perf_counter() - start) / calls / ENVS / len(phases) * 1e6


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=15)
    args = parser.parse_args()
    print(f"{machine()}; BOUNDED_MIN_AGENTS = {BOUNDED_MIN_AGENTS}, GRID_MIN_AGENTS = {GRID_MIN_AGENTS}")
    print("| humans | crossing | radius or half width (m) | " + " | ".join(f"{k}, µs per env" for k in SEARCHES)
          + " | fastest |")
    print("|---|---|---|" + "---|" * len(SEARCHES) + "---|")
    for humans, square in [(h, False) for h in HUMANS] + [(h, True) for h in SQUARE_HUMANS]:
        phases = crowd_phases(humans, square)
        calls = max(1, 200 // humans)
        times: dict[str, list[float]] = {k: [] for k in SEARCHES}
        for search in SEARCHES.values():
            step_time(phases, search, 1)  # compiles
        for _ in range(args.rounds):
            for name, search in SEARCHES.items():
                times[name].append(step_time(phases, search, calls))
        spread = [f"{min(v):.2f} / {statistics.median(v):.2f} / {max(v):.2f}" for v in times.values()]
        fastest = min(times, key=lambda k: statistics.median(times[k]))
        crossing = "square" if square else "circle"
        print(f"| {humans} | {crossing} | {20.0 * math.sqrt(humans / 50):.1f} | {' | '.join(spread)} | {fastest} |")


if __name__ == "__main__":
    main()
