"""An animation of an episode: MP4 through ffmpeg, GIF where no ffmpeg can be found."""

from __future__ import annotations

import shutil
from pathlib import Path

import matplotlib
import numpy as np
from matplotlib import animation
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import Circle

from crowdnav.sim.record import EpisodeRecord
from crowdnav.viz.style import ROBOT_COLOR, draw_scene, group_spaces, human_colors, move_group_spaces


def find_ffmpeg() -> str | None:
    """An ffmpeg executable: the one imageio-ffmpeg ships, else one on PATH."""
    try:
        import imageio_ffmpeg

        return imageio_ffmpeg.get_ffmpeg_exe()
    except (ImportError, RuntimeError):
        return shutil.which("ffmpeg")


def animate(record: EpisodeRecord, path: str | Path, fps: float | None = None,
            attention: np.ndarray | None = None, action_scores: np.ndarray | None = None,
            actions: np.ndarray | None = None) -> Path:
    """Save an animation of the episode. `path` ending in .mp4 falls back to .gif without ffmpeg.

    Args:
        attention: (T, N) optional weight of each human, written on it and shading it.
        action_scores, actions: (T, A) optional planner scores of the (A, 2) lattice velocities,
            drawn as an inset around the robot's velocity space with the chosen one marked.

    Returns the path written (its suffix tells which format was used).
    """
    path = Path(path)
    ffmpeg = find_ffmpeg()
    if path.suffix == ".mp4" and ffmpeg is None:
        path = path.with_suffix(".gif")
    fps = fps or 1.0 / record.time_step
    fig = Figure(figsize=(6, 6))  # no pyplot: the caller's backend stays as it is
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    draw_scene(ax, record)
    colors = human_colors(record)
    spaces = group_spaces(ax, record, 0)
    humans = [Circle(record.human_position[0, i], record.human_radius[i], color=c, alpha=0.8) for i, c in enumerate(colors)]
    for disc in humans:
        ax.add_patch(disc)
    labels = [ax.text(record.human_position[0, i, 0], record.human_position[0, i, 1], str(i), fontsize=7, ha="center",
                      va="center", color="white") for i in range(len(colors))]
    robot = Circle(record.robot_position[0], record.robot_radius, color=ROBOT_COLOR)
    ax.add_patch(robot)
    clock = ax.text(0.02, 0.97, "", transform=ax.transAxes, va="top")
    inset = dots = chosen = None
    if action_scores is not None and actions is not None:
        inset = ax.inset_axes((0.72, 0.72, 0.27, 0.27))
        inset.set_xticks([])
        inset.set_yticks([])
        inset.set_title("action values", fontsize=7)
        inset.set_aspect("equal")
        dots = inset.scatter(actions[:, 0], actions[:, 1], c=action_scores[0], cmap="viridis", s=12)
        (chosen,) = inset.plot([], [], marker="o", markersize=9, markerfacecolor="none", color=ROBOT_COLOR)
    last = record.steps - 1
    ax.set_title(f"episode {record.seed}: {record.outcome}")

    def draw(t: int):
        k = min(t, last)  # the last frame shows the end state, annotated by the last decision
        present = record.present()[t]
        for i, disc in enumerate(humans):
            disc.center = record.human_position[t, i]
            labels[i].set_position(record.human_position[t, i])
            disc.set_visible(bool(present[i]))
            labels[i].set_visible(bool(present[i]))
            if attention is not None and last >= 0:
                labels[i].set_text(f"{attention[k, i]:.2f}")
                disc.set_alpha(0.3 + 0.7 * attention[k, i] / max(attention[k].max(), 1e-9))
        robot.center = record.robot_position[t]
        move_group_spaces(spaces, record, t)
        clock.set_text(f"t = {t * record.time_step:.2f} s")
        artists = [*spaces, *humans, *labels, robot, clock]
        if dots is not None and chosen is not None and action_scores is not None and actions is not None and last >= 0:
            dots.set_array(action_scores[k])
            dots.set_clim(action_scores[k].min(), action_scores[k].max())
            best = actions[int(np.argmax(action_scores[k]))]
            chosen.set_data([best[0]], [best[1]])
            artists += [dots, chosen]
        return artists

    frames = record.robot_position.shape[0]
    anim = animation.FuncAnimation(fig, draw, frames=frames, interval=1000 / fps, blit=True)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.stem + ".tmp" + path.suffix)
    if path.suffix == ".mp4":
        with matplotlib.rc_context({"animation.ffmpeg_path": ffmpeg}):
            anim.save(tmp, writer=animation.FFMpegWriter(fps=fps))  # type: ignore[arg-type]  # (any rate; the stub says int)
    else:
        anim.save(tmp, writer=animation.PillowWriter(fps=fps))  # type: ignore[arg-type]  # (any rate; the stub says int)
    tmp.replace(path)
    return path
