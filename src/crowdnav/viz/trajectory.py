"""A still picture of a whole episode: everyone's path, with time stamps."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import Circle

from crowdnav.sim.record import EpisodeRecord
from crowdnav.viz.style import ROBOT_COLOR, draw_scene, group_spaces, human_colors


def plot_trajectories(record: EpisodeRecord, path: str | Path, stamp_every: float = 2.0) -> Path:
    """Save a PNG of the episode; discs mark positions every `stamp_every` seconds, labelled with the time."""
    path = Path(path)
    fig = Figure(figsize=(7, 7))  # no pyplot: the caller's backend stays as it is
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    draw_scene(ax, record)
    every = max(1, round(stamp_every / record.time_step))
    stamps = range(0, record.robot_position.shape[0], every)
    for t in stamps:  # the walking groups' spaces at the stamped times
        group_spaces(ax, record, t, alpha=0.08)
    present = record.present()
    for i, color in enumerate(human_colors(record)):
        track = np.where(present[:, i, None], record.human_position[:, i], np.nan)  # (a gap where they are away)
        ax.plot(track[:, 0], track[:, 1], color=color, linewidth=1, alpha=0.8)
        for t in stamps:
            if present[t, i]:
                ax.add_patch(Circle(track[t], record.human_radius[i], fill=False, color=color, alpha=0.6))
        last = np.flatnonzero(present[:, i])[-1]
        ax.add_patch(Circle(track[last], record.human_radius[i], color=color, alpha=0.8 if last == len(track) - 1 else 0.3))
    robot = record.robot_position
    ax.plot(robot[:, 0], robot[:, 1], color=ROBOT_COLOR, linewidth=2, label="robot")
    for t in stamps:
        ax.add_patch(Circle(robot[t], record.robot_radius, color=ROBOT_COLOR, alpha=0.35))
        ax.text(robot[t, 0], robot[t, 1], f"{t * record.time_step:.0f}s", fontsize=7, ha="center", va="center")
    ax.add_patch(Circle(robot[-1], record.robot_radius, color=ROBOT_COLOR, alpha=0.9))
    if record.outcome == "collision":
        ax.plot(*robot[-1], marker="x", markersize=14, color="black", linestyle="none", label="collision")
    ax.set_title(f"episode {record.seed}: {record.outcome} after {record.duration:.2f} s")
    ax.legend(loc="upper right")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    return path
