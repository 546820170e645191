"""Our ORCA kernel against the RVO2 C++ library (pyrvo) on the same crowds, in one run.

1. A crowd's ORCA step: both play the same 20-step rollout from the same start (preferred
   velocities fixed), so that neither times a crowd that has already reached its goals; RVO2's
   time to reset its agents from Python is measured on its own and subtracted.
2. One ORCA robot decision among 5 humans, as CrowdNav's ORCA policy makes it with RVO2 (move
   the robot and humans to the observed state, set the preferred velocities, step, read the
   robot's velocity) against `ORCARobot.act` on the same observation, alternating in rounds
   (min / median / max over rounds).

Needs `pip install --no-deps pyrvo`. Run: python benchmarks/bench_orca_vs_rvo2.py [--rounds 15]
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np
from bench_human_models import crowd_state
from gymnasium.vector import AutoresetMode

from common import best_time, machine, print_table
from crowdnav.envs import CrowdNavVectorEnv
from crowdnav.policies.orca_robot import ORCARobot
from crowdnav.sim.humans.base import preferred_velocity
from crowdnav.sim.humans.orca_kernel import GRID_MIN_AGENTS, ORCAAgents, ORCASettings, orca_velocities
from crowdnav.sim.obstacles import no_obstacles

STEPS = 20


def decision_rounds(rounds: int, calls: int = 5000) -> list[list[str]]:
    """Microseconds per robot decision (5 humans), RVO2 the way CrowdNav's ORCA policy uses it
    against ours, over `rounds` alternating rounds of `calls` decisions on test case 0's start."""
    import pyrvo

    env = CrowdNavVectorEnv(1, action_type="continuous", autoreset_mode=AutoresetMode.DISABLED)
    obs, _ = env.reset(options={"split": "test", "cases": [0]})
    robot, humans = obs["robot"][0], obs["humans"][0]
    ours = ORCARobot(env.config.time_step)
    margin = 0.01  # CrowdNav's radius inflation
    sim = pyrvo.RVOSimulator(env.config.time_step, 10.0, 10, 5.0, 5.0, 0.3, 1.0)
    sim.add_agent((robot[0], robot[1]), 10.0, 10, 5.0, 5.0, robot[4] + margin, robot[7], (robot[2], robot[3]))
    for h in humans:
        sim.add_agent((h[0], h[1]), 10.0, 10, 5.0, 5.0, h[4] + margin, 1.0, (h[2], h[3]))

    def rvo2_decision():
        sim.set_agent_position(0, (float(robot[0]), float(robot[1])))
        sim.set_agent_velocity(0, (float(robot[2]), float(robot[3])))
        for i, h in enumerate(humans.tolist()):
            sim.set_agent_position(i + 1, (h[0], h[1]))
            sim.set_agent_velocity(i + 1, (h[2], h[3]))
            sim.set_agent_pref_velocity(i + 1, (0.0, 0.0))
        to_goal = np.array((robot[5] - robot[0], robot[6] - robot[1]))
        speed = np.linalg.norm(to_goal)
        pref = to_goal / speed if speed > 1 else to_goal
        sim.set_agent_pref_velocity(0, (float(pref[0]), float(pref[1])))
        sim.do_step()
        return sim.get_agent_velocity(0)

    times: dict[str, list[float]] = {"RVO2 (CrowdNav's ORCA policy)": [], "crowdnav ORCARobot.act": []}
    runs = dict(zip(times, (rvo2_decision, lambda: ours.act(obs))))
    for run in runs.values():
        run()
    for _ in range(rounds):
        for name, run in runs.items():
            start = time.perf_counter()
            for _ in range(calls):
                run()
            times[name].append((time.perf_counter() - start) / calls * 1e6)
    rows = [[name, f"{min(t):.1f}", f"{statistics.median(t):.1f}", f"{max(t):.1f}"] for name, t in times.items()]
    rvo2, ours_t = (statistics.median(t) for t in times.values())
    rows.append(["RVO2 / crowdnav (medians)", "", f"{rvo2 / ours_t:.2f}", ""])
    return rows


def main() -> None:
    import pyrvo

    parser = argparse.ArgumentParser()
    parser.add_argument("--rounds", type=int, default=15)
    args = parser.parse_args()
    print(f"machine: {machine()}")
    print_table("one ORCA robot decision, 5 humans (us)", ["decision", "min", "median", "max"],
                decision_rounds(args.rounds))
    rows = []
    for n in (5, 20, 100, 1000):
        s = crowd_state(1, n)
        radius, speed = np.full((1, n), 0.31), np.ones((1, n))
        pref = preferred_velocity(s.human_position, s.human_goal, speed)
        sim = pyrvo.RVOSimulator(0.25, 10.0, 10, 5.0, 5.0, 0.31, 1.0)
        for i in range(n):
            sim.add_agent(tuple(s.human_position[0, i]), 10.0, 10, 5.0, 5.0, 0.31, 1.0, tuple(s.human_velocity[0, i]))
            sim.set_agent_pref_velocity(i, tuple(pref[0, i]))
        everyone = np.ones((1, n), dtype=bool)
        o = no_obstacles(1)
        out = np.zeros_like(s.human_position)

        start_pos, start_vel = [tuple(p) for p in s.human_position[0]], [tuple(v) for v in s.human_velocity[0]]

        def reset_rvo2():
            for i in range(n):
                sim.set_agent_position(i, start_pos[i])
                sim.set_agent_velocity(i, start_vel[i])

        def rollout_rvo2():
            reset_rvo2()
            for _ in range(STEPS):
                sim.do_step()

        def rollout_ours():
            pos, vel = s.human_position.copy(), s.human_velocity.copy()
            for _ in range(STEPS):
                orca_velocities(ORCAAgents(pos, vel, radius, speed, pref, everyone, everyone),
                                ORCASettings(10.0, 10, 5.0, 5.0, 0.25), o, out, GRID_MIN_AGENTS)
                vel[:] = out
                pos += vel * 0.25

        t_rvo = (best_time(rollout_rvo2) - best_time(reset_rvo2)) / STEPS
        t_ours = best_time(rollout_ours) / STEPS
        rows.append([n, f"{t_rvo * 1e6:.1f}", f"{t_ours * 1e6:.1f}", f"{t_rvo / t_ours:.2f}"])
    print_table("one ORCA step, one crowd", ["humans", "RVO2 us", "crowdnav us", "RVO2 / crowdnav"], rows)


if __name__ == "__main__":
    main()
