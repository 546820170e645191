"""Real pedestrians: episodes are windows of an ETH/UCY recording.

Each episode plays `window` seconds of the recording from an annotated frame drawn in its split's
stretch of time: the recording is cut into train (its first 60%), validation (the next 10%) and
test (the last 30%) stretches, and a window never leaves its stretch, so the three never share a
moment. Everyone whose track overlaps the window is a human of the episode, on that track
(`crowdnav.sim.tracks`: entering and leaving when the recording says), in the walking group
`groups.txt` gives them, among the walls of `map.xml`. With the `replay` human model they walk
their tracks; otherwise (reactive) the human model moves them from where they enter toward where
their track ends in the window, at their recorded mean speed.

The robot crosses the scene's main flow: the flow's axis is the principal direction of all the
scene's recorded velocities; the robot's path runs perpendicular to it, through the median of the
window's positions moved by up to 1 m each way, in a random direction, `crossing` metres long or
less where the walked area is narrower (the 1st to 99th percentile of the scene's positions
across the flow, less 0.5 m each side), its start at least 1 m from everyone present. Each episode
is then turned about the origin (unless `align` is off) so that the robot walks along +y, as in every simulated
scenario (policies trained there, such as PPO's, whose actions are in the world frame, meet the
frame they learned in; distances, and so every metric, are unchanged).
"""

from __future__ import annotations

from functools import lru_cache
from typing import Literal, get_args

import numpy as np
from pydantic import Field, PositiveFloat

from crowdnav.data.ethucy import SCENES, DataFileError, Recording, load_scene
from crowdnav.sim.registry import ComponentConfig
from crowdnav.sim.robot import RobotConfig
from crowdnav.sim.scenarios.base import SCENARIOS, rejection_sample
from crowdnav.sim.state import EpisodeStart

SceneName = Literal["eth", "hotel", "zara1", "zara2", "univ"]
STRETCHES = {"train": (0.0, 0.6), "val": (0.6, 0.7), "test": (0.7, 1.0)}  # fractions of the recording
AREA_MARGIN = 0.5  # metres kept from the edges of the walked area
START_CLEARANCE = 1.0  # metres from the robot's start to anyone present then
CENTRE_JITTER = 1.0  # metres the path's middle moves from the window's median position
MIN_V_PREF, MAX_V_PREF = 0.3, 2.0  # m/s, reactive humans' speeds (people standing still get the lowest)
assert set(get_args(SceneName)) == set(SCENES)


class RecordedConfig(ComponentConfig):
    """Windows of a recorded ETH/UCY scene. Times in seconds, sizes in metres."""

    type: Literal["recorded"] = "recorded"
    scene: SceneName = "zara1"
    path: str | None = None  # the data root (OpenTraj's datasets/ layout); default $CROWDNAV_DATA or the sample
    window: PositiveFloat = 20.0  # seconds of recording an episode plays (humans leave when it ends)
    human_radius: PositiveFloat = 0.3
    crossing: PositiveFloat = 8.0  # length of the robot's straight path from start to goal
    min_humans: int = Field(1, ge=0)  # a window with fewer people present at its start is drawn again
    align: bool = True  # turn each episode so that the robot walks along +y (False: the recording's frame)
    walls: bool = True  # the obstacle lines of the scene's map.xml


def upward(direction: np.ndarray) -> np.ndarray:
    """The rotation (2, 2) that turns `direction` to +y."""
    angle = np.pi / 2 - np.arctan2(direction[1], direction[0])
    cos, sin = np.cos(angle), np.sin(angle)
    return np.array([[cos, -sin], [sin, cos]])


@lru_cache(maxsize=8)
def cached_scene(scene: str, path: str | None) -> Recording:
    """The scene read once per process (evaluations and training build many simulators of it)."""
    return load_scene(scene, path)


class Recorded:
    """Episodes cut from one recording."""

    def __init__(self, config: RecordedConfig, robot: RobotConfig) -> None:
        self.config, self.robot = config, robot
        self.recording = cached_scene(config.scene, config.path)
        r = self.recording
        self.window_points = int(np.floor(config.window / r.step + 1e-9)) + 1
        self.track_duration = (self.window_points - 1) * r.step
        self.ranges = {split: self._starts(split) for split in STRETCHES}
        present = r.present  # (everyone in a recording is in it at least once)
        first, last = present.argmax(axis=0), present.shape[0] - 1 - present[::-1].argmax(axis=0)
        starts = np.arange(present.shape[0])[:, None]
        self.max_humans = int(((first <= starts + self.window_points - 1) & (last >= starts)).sum(axis=1).max())
        self.walls = r.walls if config.walls else np.zeros((0, 4))
        self.max_walls = int(self.walls.shape[0])
        points, moving = r.position[present], r.velocity[present]
        flow = np.linalg.eigh(moving.T @ moving)[1][:, -1]
        self.across = np.array([-flow[1], flow[0]])
        low, high = np.percentile(points @ self.across, [1, 99])
        self.across_range = (low + AREA_MARGIN, high - AREA_MARGIN)
        self.half_crossing = min(config.crossing, self.across_range[1] - self.across_range[0]) / 2

    def _starts(self, split: str) -> tuple[int, int]:
        """First and last annotated frame a window of `split` may start on."""
        k = self.recording.position.shape[0]
        low, high = STRETCHES[split]
        first, end = int(np.ceil(low * (k - 1))), int(np.floor(high * (k - 1)))
        last = end - (self.window_points - 1)
        if last < first:
            raise DataFileError(
                f"scene {self.config.scene!r}: its {split} stretch ({(end - first) * self.recording.step:.1f} s) is "
                f"shorter than scenario.window={self.config.window} s: pick a shorter window")
        if not (self.recording.present[first:last + 1].sum(axis=1) >= self.config.min_humans).any():
            raise DataFileError(f"scene {self.config.scene!r}: no window of its {split} stretch starts with "
                                f"{self.config.min_humans} people in the scene (scenario.min_humans)")
        return first, last

    def sample(self, rng: np.random.Generator) -> EpisodeStart:
        """An episode of the train stretch."""
        return self.sample_in_split(rng, "train")

    def draw_window(self, rng: np.random.Generator, split: str) -> tuple[int, np.ndarray]:
        """The first grid point of a window of `split` and the people (indices into the recording)
        whose tracks overlap it."""
        c, r = self.config, self.recording
        first, last = self.ranges[split]

        def window() -> int:
            return int(rng.integers(first, last + 1))

        def populated(k0: int) -> bool:
            return int(r.present[k0].sum()) >= c.min_humans

        k0 = rejection_sample(window, populated, f"a window of scene {c.scene!r} with {c.min_humans} people")
        return k0, np.flatnonzero(r.present[k0:k0 + self.window_points].any(axis=0))

    def sample_in_split(self, rng: np.random.Generator, split: str) -> EpisodeStart:
        """An episode of `split`'s stretch: a window, its people on their tracks, the robot's crossing."""
        c, r = self.config, self.recording
        k0, people = self.draw_window(rng, split)
        span = slice(k0, k0 + self.window_points)
        track = np.transpose(r.position[span][:, people], (1, 0, 2))  # (N, K, 2)
        velocity = np.transpose(r.velocity[span][:, people], (1, 0, 2))
        on = np.isfinite(track[..., 0])
        entry, leave = on.argmax(axis=1), on.shape[1] - 1 - on[:, ::-1].argmax(axis=1)
        rows = np.arange(people.size)
        speed = np.nanmean(np.hypot(velocity[..., 0], velocity[..., 1]), axis=1)
        robot_start, robot_goal = self._robot_path(rng, track, on)
        turn = upward(robot_goal - robot_start) if c.align else np.eye(2)
        track, velocity = track @ turn.T, velocity @ turn.T
        walls = (self.walls.reshape(-1, 2, 2) @ turn.T).reshape(-1, 4)
        return EpisodeStart(
            human_position=track[rows, entry], human_goal=track[rows, leave],
            human_velocity=np.where(on[:, :1], np.nan_to_num(velocity[:, 0]), 0.0),
            human_radius=np.full(people.size, c.human_radius),
            human_v_pref=np.clip(speed, MIN_V_PREF, MAX_V_PREF),
            human_group=r.group[people].copy(),
            robot_position=turn @ robot_start, robot_goal=turn @ robot_goal, robot_radius=self.robot.radius,
            robot_v_pref=self.robot.v_pref, robot_heading=float(np.arctan2(*(turn @ (robot_goal - robot_start))[::-1])),
            walls=walls,
            human_track=track, track_step=r.step,
        )

    def _robot_path(self, rng: np.random.Generator, track: np.ndarray, on: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Start and goal across the scene's main flow (see the module's text)."""
        centre = np.median(track[on], axis=0)
        low, high = self.across_range
        offset = np.clip(centre @ self.across, low + self.half_crossing, high - self.half_crossing) - centre @ self.across
        centre = centre + offset * self.across  # the whole path inside the walked width
        present = track[on[:, 0], 0]
        clearance = START_CLEARANCE + self.robot.radius + self.config.human_radius

        def draw() -> tuple[np.ndarray, np.ndarray]:
            middle = centre + (rng.random(2) * 2 - 1) * CENTRE_JITTER
            direction = self.across if rng.random() < 0.5 else -self.across
            return middle - direction * self.half_crossing, middle + direction * self.half_crossing

        def fits(path: tuple[np.ndarray, np.ndarray]) -> bool:
            return not len(present) or float(np.hypot(*(present - path[0]).T).min()) >= clearance

        return rejection_sample(draw, fits, "the robot's crossing of the scene")

    def new_goal(self, rng: np.random.Generator, position: np.ndarray) -> np.ndarray:
        """Where the person stands (recorded people leave at the end of their track instead)."""
        return position.copy()  # recorded people leave at the end of their track instead


SCENARIOS.register(RecordedConfig)(Recorded)
