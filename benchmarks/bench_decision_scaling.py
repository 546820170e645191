"""Cost of one decision against crowd size, for every robot policy (study part d).

One env; the crowd is the group setting's (walking groups of 2-4 and lone walkers, 3 groups per 10
humans) on a circle whose radius grows with the crowd (group_strict's 5 m for 10 humans, so the
humans keep their spacing along it). Learned
policies use the shipped models, or untrained networks of the same shape where none ships (the
weights do not change the cost). `ppo` attends over every human, `ppo_group` over the reduced
group state. Run: python benchmarks/bench_decision_scaling.py [--sizes 5 10 20 50 100 200] [--plot FILE.png]
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

import numpy as np
import torch

from common import machine, print_table
from crowdnav.envs.vector_env import CrowdNavVectorEnv
from crowdnav.policies import make_policy
from crowdnav.policies.model_files import ModelFileError
from crowdnav.presets import load_preset

POLICIES = ("orca", "social_force", "sarl", "lm_sarl", "ppo", "ppo_group")


def untrained_ppo(name: str, env: CrowdNavVectorEnv):
    from crowdnav.policies.ppo_policy import PPO_POLICIES, PPORobot, actor_critic

    policy = actor_critic(env.single_observation_space, env.single_action_space, PPO_POLICIES[name], [64, 64])
    return PPORobot(policy, PPO_POLICIES[name], env.config.robot.v_pref, discrete=True)


def decision_times(robot, obs: dict[str, np.ndarray], repeats: int) -> list[float]:
    robot.act(obs)  # warm-up
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        robot.act(obs)
        times.append(time.perf_counter() - start)
    return times


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--sizes", nargs="+", type=int, default=[5, 10, 20, 50, 100, 200])
    parser.add_argument("--policies", nargs="+", default=list(POLICIES), choices=POLICIES)
    parser.add_argument("--repeats", type=int, default=50)
    parser.add_argument("--plot", type=Path, default=None, help="also draw the medians against crowd size (PNG)")
    args = parser.parse_args()
    torch.set_num_threads(1)
    print(f"machine: {machine()}, torch {torch.__version__}, 1 thread")
    rows = []
    for n in args.sizes:
        radius = max(5.0, 0.5 * n)  # humans start on the circle: its length grows with the crowd
        config = load_preset("group_strict", {"scenario.num_humans": n, "scenario.num_groups": max(1, n * 3 // 10),
                                              "scenario.circle_radius": float(radius)})
        for name in args.policies:
            observation = "groups" if name == "ppo_group" else "humans"
            env = CrowdNavVectorEnv(1, config=config, action_type="continuous", observation=observation,
                                    privileged=name in ("sarl", "lm_sarl"))
            obs, _ = env.reset(options={"split": "test", "cases": [0]})
            for _ in range(8):  # into the crossing
                obs, *_ = env.step(np.array([[0.0, 0.5]]))
            try:
                robot = make_policy(name, config)
            except ModelFileError:
                robot = untrained_ppo(name, env)
            times = decision_times(robot, obs, args.repeats)
            entities = int(obs["group_mask"].sum()) if name == "ppo_group" else n
            rows.append([name, n, entities, f"{min(times) * 1e3:.3f}", f"{statistics.median(times) * 1e3:.3f}",
                         f"{max(times) * 1e3:.3f}"])
    print_table(f"one decision (ms), {args.repeats} decisions each", ["policy", "humans", "entities seen", "min",
                                                                     "median", "max"], rows)
    if args.plot:
        plot(rows, args.plot)


def plot(rows: list[list], out: Path) -> None:
    """Median decision time against crowd size, one line per policy (log-log)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(7, 4.5))
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    for name in dict.fromkeys(r[0] for r in rows):
        mine = [r for r in rows if r[0] == name]
        ax.plot([r[1] for r in mine], [float(r[4]) for r in mine], marker="o", label=name)
    sizes = sorted({r[1] for r in rows})
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xticks(sizes, [str(n) for n in sizes])
    ax.minorticks_off()
    ax.set_xlabel("humans")
    ax.set_ylabel("one decision (ms, median)")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
