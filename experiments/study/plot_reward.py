"""Plot the reward sweep (study part b): success, collisions, intrusions and time to goal for each
training reward, the mean over seeds with a 95% t-interval.

Run: python experiments/study/plot_reward.py runs/study_reward [--out FILE.png]
"""

from __future__ import annotations

import argparse
import ast
import csv
import math
from pathlib import Path

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from plot_scaling import seed_intervals

METRICS = (("success_rate", "success"), ("collision_rate", "collision"), ("intrusion_rate", "intrusion (any)"),
           ("time_to_goal", "time to goal (s)"))


def reward_label(text: str) -> str:
    """'{'type': 'smooth_avoid', 'c_avoid': 0.05}' -> 'smooth_, avoid, c_avoid=0.05' on three lines."""
    reward = ast.literal_eval(text)
    return "\n".join([reward.pop("type").replace("_", "_\n")] + [f"{k}={v}" for k, v in reward.items()])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sweep", type=Path)
    parser.add_argument("--out", type=Path, default=None, help="default: SWEEP/reward.png")
    args = parser.parse_args()
    rows = list(csv.DictReader((args.sweep / "results.csv").open()))
    rewards = list(dict.fromkeys(r["train.reward"] for r in rows))
    fig = Figure(figsize=(12, 7))
    FigureCanvasAgg(fig)
    axes = fig.subplots(2, 2).ravel()
    for ax, (key, label) in zip(axes, METRICS):
        means, errors = seed_intervals([[float(r[key]) for r in rows if r[key] and r["train.reward"] == reward]
                                        for reward in rewards])
        means = [0.0 if math.isnan(m) else m for m in means]  # no bar where no seed reached the goal
        ax.bar(range(len(rewards)), means, yerr=errors, capsize=3, color="tab:blue", alpha=0.8)
        ax.set_xticks(range(len(rewards)), [reward_label(r) for r in rewards], fontsize=7)
        ax.set_ylabel(label)
        ax.grid(axis="y", alpha=0.3)
    fig.suptitle("ppo_group in group_strict by training reward (mean over seeds, 95% t-interval)")
    fig.tight_layout()
    out = args.out or args.sweep / "reward.png"
    fig.savefig(out, dpi=100)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
