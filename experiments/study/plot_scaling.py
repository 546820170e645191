"""Plot a crowd-size sweep: success, collisions, intrusions and time to goal against the number of
humans, one line per policy; with several seeds per cell, the mean over seeds with a 95%
t-interval. Used for study parts (a) and (c).

Run: python experiments/study/plot_scaling.py runs/study_scaling [--out FILE.png]
"""

from __future__ import annotations

import argparse
import csv
import math
from pathlib import Path

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from crowdnav.sweeps.sweep import mean_interval

METRICS = (("success_rate", "success"), ("collision_rate", "collision"), ("intrusion_rate", "intrusion (any)"),
           ("time_to_goal", "time to goal (s)"))


def seed_intervals(values: list[list[float]]) -> tuple[list[float], list[list[float]]]:
    """Per point, the mean over seeds and its 95% t-interval as matplotlib's yerr (below, above)."""
    points = [mean_interval(v) for v in values]
    means = [m for m, _, _ in points]
    below = [0.0 if math.isnan(lo) else m - lo for m, lo, _ in points]
    above = [0.0 if math.isnan(hi) else hi - m for m, _, hi in points]
    return means, [below, above]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sweep", type=Path)
    parser.add_argument("--out", type=Path, default=None, help="default: SWEEP/scaling.png")
    args = parser.parse_args()
    rows = list(csv.DictReader((args.sweep / "results.csv").open()))
    fig = Figure(figsize=(10, 7))
    FigureCanvasAgg(fig)
    axes = fig.subplots(2, 2).ravel()
    for policy in dict.fromkeys(r["policy"] for r in rows):
        mine = [r for r in rows if r["policy"] == policy]
        sizes = sorted({int(r["env.scenario.num_humans"]) for r in mine})
        for ax, (key, label) in zip(axes, METRICS):
            means, errors = seed_intervals([[float(r[key]) for r in mine
                                             if r[key] and int(r["env.scenario.num_humans"]) == n] for n in sizes])
            ax.errorbar(sizes, means, yerr=errors, marker="o", capsize=3, label=policy)
            ax.set_xlabel("humans")
            ax.set_ylabel(label)
            ax.grid(alpha=0.3)
    axes[0].legend()
    fig.tight_layout()
    out = args.out or args.sweep / "scaling.png"
    fig.savefig(out, dpi=100)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
