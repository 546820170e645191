"""An animation of an episode: MP4 through ffmpeg, GIF where no ffmpeg can be found."""

from __future__ import annotations

import shutil
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib import animation  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402

from crowdnav.sim.record import EpisodeRecord  # noqa: E402
from crowdnav.viz.style import ROBOT_COLOR, draw_scene, human_colors  # noqa: E402


def find_ffmpeg() -> str | None:
    """An ffmpeg executable: the one imageio-ffmpeg ships, else one on PATH."""
    try:
        import imageio_ffmpeg

        return imageio_ffmpeg.get_ffmpeg_exe()
    except (ImportError, RuntimeError):
        return shutil.which("ffmpeg")


def animate(record: EpisodeRecord, path: str | Path, fps: float | None = None) -> Path:
    """Save an animation of the episode. `path` ending in .mp4 falls back to .gif without ffmpeg.

    Returns the path written (its suffix tells which format was used).
    """
    path = Path(path)
    ffmpeg = find_ffmpeg()
    if path.suffix == ".mp4" and ffmpeg is None:
        path = path.with_suffix(".gif")
    fps = fps or 1.0 / record.time_step
    fig, ax = plt.subplots(figsize=(6, 6))
    draw_scene(ax, record)
    colors = human_colors(record)
    humans = [ax.add_patch(Circle(record.human_position[0, i], record.human_radius[i], color=c, alpha=0.8))
              for i, c in enumerate(colors)]
    labels = [ax.text(*record.human_position[0, i], str(i), fontsize=7, ha="center", va="center", color="white")
              for i in range(len(colors))]
    robot = ax.add_patch(Circle(record.robot_position[0], record.robot_radius, color=ROBOT_COLOR))
    clock = ax.text(0.02, 0.97, "", transform=ax.transAxes, va="top")
    ax.set_title(f"episode {record.seed}: {record.outcome.name.lower()}")

    def draw(t: int):
        for i, disc in enumerate(humans):
            disc.center = record.human_position[t, i]
            labels[i].set_position(record.human_position[t, i])
        robot.center = record.robot_position[t]
        clock.set_text(f"t = {t * record.time_step:.2f} s")
        return [*humans, *labels, robot, clock]

    frames = record.robot_position.shape[0]
    anim = animation.FuncAnimation(fig, draw, frames=frames, interval=1000 / fps, blit=True)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.stem + ".tmp" + path.suffix)
    if path.suffix == ".mp4":
        matplotlib.rcParams["animation.ffmpeg_path"] = ffmpeg
        anim.save(tmp, writer=animation.FFMpegWriter(fps=fps))
    else:
        anim.save(tmp, writer=animation.PillowWriter(fps=fps))
    plt.close(fig)
    tmp.replace(path)
    return path
