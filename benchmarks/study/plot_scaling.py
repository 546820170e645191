"""Plot study part (c) from its sweep: success, collisions, intrusions and time to goal against
crowd size, one line per policy. Run: python benchmarks/study/plot_scaling.py runs/study_scaling"""

from __future__ import annotations

import csv
import sys
from pathlib import Path

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

METRICS = (("success_rate", "success"), ("collision_rate", "collision"), ("intrusion_rate", "intrusion (any)"),
           ("time_to_goal", "time to goal (s)"))


def main(sweep: Path) -> None:
    rows = list(csv.DictReader((sweep / "results.csv").open()))
    fig = Figure(figsize=(10, 7))
    FigureCanvasAgg(fig)
    axes = fig.subplots(2, 2).ravel()
    for policy in dict.fromkeys(r["policy"] for r in rows):
        mine = sorted((r for r in rows if r["policy"] == policy), key=lambda r: int(r["env.scenario.num_humans"]))
        sizes = [int(r["env.scenario.num_humans"]) for r in mine]
        for ax, (key, label) in zip(axes, METRICS):
            values = [float(r[key]) if r[key] else float("nan") for r in mine]
            ax.plot(sizes, values, marker="o", label=policy)
            ax.set_xlabel("humans")
            ax.set_ylabel(label)
            ax.grid(alpha=0.3)
    axes[0].legend()
    fig.tight_layout()
    fig.savefig(sweep / "scaling.png", dpi=100)
    print(f"wrote {sweep / 'scaling.png'}")


if __name__ == "__main__":
    main(Path(sys.argv[1]))
