"""Colours and scene bounds shared by the pictures."""

from __future__ import annotations

import numpy as np
from matplotlib import colormaps
from matplotlib.patches import Polygon

from crowdnav.sim.groups import group_members, hull_outline
from crowdnav.sim.record import EpisodeRecord

ROBOT_COLOR = "#d62728"
GOAL_COLOR = "#d62728"
WALL_COLOR = "#333333"


def human_colors(record: EpisodeRecord) -> list:
    """One colour per human: members of a group share their group's colour (strong tab10 tones),
    lone walkers each get their own muted tone."""
    groups, lone = colormaps["tab10"], colormaps["Set2"]
    colors, lone_count = [], 0
    for gid in record.human_group:
        if gid >= 0:
            colors.append(groups(int(gid) % 10))
        else:
            colors.append(lone(lone_count % 8))
            lone_count += 1
    return colors


def scene_bounds(record: EpisodeRecord, margin: float = 1.0) -> tuple[float, float, float, float]:
    """The (xmin, xmax, ymin, ymax) metres that hold the robot, its goal, everyone present and the
    walls of an episode, with `margin`."""
    points = [record.robot_position, record.robot_goal[None]]
    if record.human_position.size:
        points.append(record.human_position[record.present()])
    if record.walls.size:
        points.append(record.walls.reshape(-1, 2))
    xy = np.concatenate(points)
    (x0, y0), (x1, y1) = xy.min(axis=0) - margin, xy.max(axis=0) + margin
    return float(x0), float(x1), float(y0), float(y1)


def draw_scene(ax, record: EpisodeRecord) -> None:
    """Axes limits and labels, walls and the robot's goal: what every picture of an episode shows."""
    x0, x1, y0, y1 = scene_bounds(record)
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    for wx1, wy1, wx2, wy2 in record.walls:
        ax.plot([wx1, wx2], [wy1, wy2], color=WALL_COLOR, linewidth=4, solid_capstyle="round")
    ax.plot(*record.robot_goal, marker="*", markersize=16, color=GOAL_COLOR, linestyle="none", label="goal")


def group_spaces(ax, record: EpisodeRecord, frame: int, alpha: float = 0.15) -> list[Polygon]:
    """Draw each walking group's space (the hull of its members' discs) at `frame`; returns the
    patches so that an animation can move them (`move_group_spaces`)."""
    colors = human_colors(record)
    patches = []
    for members in group_members(record.human_group):
        patch = ax.add_patch(Polygon(np.zeros((3, 2)), closed=True, color=colors[members[0]], alpha=alpha, linewidth=0))
        patches.append(patch)
    move_group_spaces(patches, record, frame)
    return patches


def move_group_spaces(patches: list[Polygon], record: EpisodeRecord, frame: int) -> None:
    """Each group's space at `frame`, over the members then in the scene (none: hidden)."""
    present = record.present()[frame]
    for patch, members in zip(patches, group_members(record.human_group)):
        members = members[present[members]]
        patch.set_visible(len(members) >= 2)
        if len(members) >= 2:
            patch.set_xy(hull_outline(record.human_position[frame, members], record.human_radius[members]))
