"""Our ORCA kernel against the RVO2 C++ library (pyrvo) on the same crowds, in one run.

Both play the same 20-step rollout from the same start (preferred velocities fixed), so that
neither times a crowd that has already reached its goals; RVO2's time to reset its agents from
Python is measured on its own and subtracted. Needs `pip install --no-deps pyrvo`. Run: python benchmarks/bench_orca_vs_rvo2.py
"""

from __future__ import annotations

import numpy as np

from bench_human_models import crowd_state
from common import best_time, machine, print_table
from crowdnav.sim.humans.base import preferred_velocity
from crowdnav.sim.humans.orca_kernel import GRID_MIN_AGENTS, orca_velocities
from crowdnav.sim.obstacles import no_obstacles


STEPS = 20


def main() -> None:
    import pyrvo

    print(f"machine: {machine()}")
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
                orca_velocities(pos, vel, radius, speed, pref, everyone, everyone, 10.0, 10, 5.0, 5.0, 0.25,
                                o.point, o.direction, o.next_index, o.prev_index, o.convex, o.count, out,
                                GRID_MIN_AGENTS)
                vel[:] = out
                pos += vel * 0.25

        t_rvo = (best_time(rollout_rvo2) - best_time(reset_rvo2)) / STEPS
        t_ours = best_time(rollout_ours) / STEPS
        rows.append([n, f"{t_rvo * 1e6:.1f}", f"{t_ours * 1e6:.1f}", f"{t_rvo / t_ours:.2f}"])
    print_table("one ORCA step, one crowd", ["humans", "RVO2 us", "crowdnav us", "RVO2 / crowdnav"], rows)


if __name__ == "__main__":
    main()
