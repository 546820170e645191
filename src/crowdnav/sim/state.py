"""World state of E environments as structure-of-arrays, and one episode's initial state."""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from crowdnav.sim.obstacles import ObstacleArrays, build_obstacles
from crowdnav.sim.tracks import resample_track


@dataclass(frozen=True)
class EpisodeStart:
    """Initial state of one episode, as a scenario draws it. N humans, W walls.

    Shapes: human_position, human_goal, human_velocity (N, 2); human_radius, human_v_pref,
    human_group (N,); robot_* are (2,) vectors or floats; walls (W, 4) segments [x1, y1, x2, y2].
    Humans on recorded tracks (`crowdnav.sim.tracks`) have human_track (N, K, 2), a position every
    track_step seconds from the episode's start, NaN while the person is not in the scene.
    time_limit: the episode's own limit in seconds (None: the setting's; the shorter one holds).
    """

    human_position: np.ndarray
    human_goal: np.ndarray
    human_velocity: np.ndarray
    human_radius: np.ndarray
    human_v_pref: np.ndarray
    human_group: np.ndarray
    robot_position: np.ndarray
    robot_goal: np.ndarray
    robot_radius: float
    robot_v_pref: float
    robot_heading: float
    walls: np.ndarray
    human_track: np.ndarray | None = None
    track_step: float = 0.0
    time_limit: float | None = None

    @property
    def num_humans(self) -> int:
        """Humans in the episode."""
        return int(self.human_position.shape[0])


@dataclass
class WorldState:
    """Mutable state of E envs; humans padded to N with `human_active`, walls padded to W."""

    human_position: np.ndarray  # (E, N, 2) metres
    human_velocity: np.ndarray  # (E, N, 2) m/s
    human_goal: np.ndarray  # (E, N, 2) metres
    human_radius: np.ndarray  # (E, N) metres
    human_v_pref: np.ndarray  # (E, N) m/s
    human_group: np.ndarray  # (E, N) int, -1 for a lone walker
    human_active: np.ndarray  # (E, N) bool
    robot_position: np.ndarray  # (E, 2)
    robot_velocity: np.ndarray  # (E, 2)
    robot_goal: np.ndarray  # (E, 2)
    robot_radius: np.ndarray  # (E,)
    robot_v_pref: np.ndarray  # (E,)
    robot_heading: np.ndarray  # (E,) radians
    robot_visible: np.ndarray  # (E,) bool: do humans react to the robot
    walls: np.ndarray  # (E, W, 4)
    wall_active: np.ndarray  # (E, W) bool
    obstacles: ObstacleArrays  # RVO2 vertices of the walls, rebuilt when walls change
    time: np.ndarray  # (E,) seconds since the episode began
    time_limit: np.ndarray  # (E,) seconds the episode may last, inf without a clock
    human_track: np.ndarray  # (E, N, K, 2) tracked positions at each step, NaN off track; K = 0 without tracks

    @property
    def num_envs(self) -> int:
        """E."""
        return int(self.human_position.shape[0])

    @property
    def max_humans(self) -> int:
        """N, the humans each env has room for."""
        return int(self.human_position.shape[1])

    def copy(self) -> WorldState:
        """A deep copy."""
        values: dict[str, Any] = {}
        for f in fields(self):
            value = getattr(self, f.name)
            values[f.name] = ObstacleArrays(*(a.copy() for a in value)) if f.name == "obstacles" else value.copy()
        return WorldState(**values)


def empty_state(num_envs: int, max_humans: int, max_walls: int, track_points: int = 0) -> WorldState:
    """A state of E envs with no humans, no walls and the robot at the origin (and room for
    `track_points` steps of recorded tracks)."""
    e, n, w = num_envs, max_humans, max_walls
    return WorldState(
        human_position=np.zeros((e, n, 2)),
        human_velocity=np.zeros((e, n, 2)),
        human_goal=np.zeros((e, n, 2)),
        human_radius=np.full((e, n), 0.3),
        human_v_pref=np.ones((e, n)),
        human_group=np.full((e, n), -1, dtype=np.int64),
        human_active=np.zeros((e, n), dtype=bool),
        robot_position=np.zeros((e, 2)),
        robot_velocity=np.zeros((e, 2)),
        robot_goal=np.zeros((e, 2)),
        robot_radius=np.full(e, 0.3),
        robot_v_pref=np.ones(e),
        robot_heading=np.zeros(e),
        robot_visible=np.zeros(e, dtype=bool),
        walls=np.zeros((e, w, 4)),
        wall_active=np.zeros((e, w), dtype=bool),
        obstacles=build_obstacles(np.zeros((e, 0, 4))),
        time=np.zeros(e),
        time_limit=np.full(e, np.inf),
        human_track=np.full((e, n, track_points, 2), np.nan),
    )


@dataclass(frozen=True)
class EpisodeStarts:
    """Initial states of K episodes of up to N humans, no walls and one robot setting, as a
    batched scenario draws them: human_position, human_goal (K, N, 2); human_radius,
    human_v_pref (K, N); the humans start at rest, in the groups of human_group (K, N; -1 for a
    lone walker) or, without it, all alone; the first human_count (K,) of each episode are real
    (all N without it). The robot's start and goal are (2,) for every episode or (K, 2).
    time_limit (K,): each episode's own limit in seconds (None: the setting's; the shorter holds)."""

    human_position: np.ndarray
    human_goal: np.ndarray
    human_radius: np.ndarray
    human_v_pref: np.ndarray
    robot_position: np.ndarray  # (2,)
    robot_goal: np.ndarray  # (2,)
    robot_radius: float
    robot_v_pref: float
    robot_heading: float
    human_group: np.ndarray | None = None
    human_count: np.ndarray | None = None  # (K,) humans of each episode (the rest padding); None: all N
    time_limit: np.ndarray | None = None


def load_episodes(state: WorldState, envs: np.ndarray, starts: EpisodeStarts, robot_visible: bool,
                  time_limit: float | None) -> None:
    """`load_episode` for envs (K,) at once (obstacles not rebuilt)."""
    n = starts.human_position.shape[1]
    if n > state.max_humans:
        raise ValueError(f"episode has {n} humans but the state holds at most {state.max_humans}")
    for name in ("human_active", "human_position", "human_goal", "human_velocity", "walls", "wall_active"):
        getattr(state, name)[envs] = 0
    state.human_track[envs] = np.nan
    state.human_active[envs, :n] = True if starts.human_count is None else np.arange(n) < starts.human_count[:, None]
    state.human_position[envs, :n] = starts.human_position
    state.human_goal[envs, :n] = starts.human_goal
    state.human_radius[envs, :n] = starts.human_radius
    state.human_v_pref[envs, :n] = starts.human_v_pref
    state.human_group[envs] = -1
    if starts.human_group is not None:
        state.human_group[envs, :n] = starts.human_group
    _load_robot(state, envs, starts, robot_visible, time_limit)


def _load_robot(state: WorldState, envs: int | np.ndarray, start: EpisodeStart | EpisodeStarts,
                robot_visible: bool, time_limit: float | None) -> None:
    """The robot's start (at rest) and the episode clock, in env(s) `envs`; the episode's limit is
    the setting's `time_limit` or the start's own, whichever is shorter."""
    state.robot_position[envs] = start.robot_position
    state.robot_goal[envs] = start.robot_goal
    state.robot_velocity[envs] = 0.0
    state.robot_radius[envs] = start.robot_radius
    state.robot_v_pref[envs] = start.robot_v_pref
    state.robot_heading[envs] = start.robot_heading
    state.robot_visible[envs] = robot_visible
    state.time[envs] = 0.0
    setting = np.inf if time_limit is None else time_limit
    state.time_limit[envs] = setting if start.time_limit is None else np.minimum(setting, start.time_limit)


def load_episode(state: WorldState, env: int, start: EpisodeStart, robot_visible: bool, time_step: float,
                 time_limit: float | None) -> None:
    """Write one episode's initial state into env `env` of `state` (obstacles not rebuilt; tracks
    resampled to `time_step`; `time_limit` the setting's)."""
    n, w = start.num_humans, start.walls.shape[0]
    if n > state.max_humans:
        raise ValueError(f"episode has {n} humans but the state holds at most {state.max_humans}")
    if w > state.walls.shape[1]:
        raise ValueError(f"episode has {w} walls but the state holds at most {state.walls.shape[1]}")
    state.human_active[env] = False
    state.human_active[env, :n] = True
    state.human_position[env] = 0.0
    state.human_position[env, :n] = start.human_position
    state.human_goal[env] = 0.0
    state.human_goal[env, :n] = start.human_goal
    state.human_velocity[env] = 0.0
    state.human_velocity[env, :n] = start.human_velocity
    state.human_radius[env, :n] = start.human_radius
    state.human_v_pref[env, :n] = start.human_v_pref
    state.human_group[env] = -1
    state.human_group[env, :n] = start.human_group
    _load_robot(state, env, start, robot_visible, time_limit)
    state.walls[env] = 0.0
    state.walls[env, :w] = start.walls
    state.wall_active[env] = False
    state.wall_active[env, :w] = True
    state.human_track[env] = np.nan
    if start.human_track is not None:
        if not state.human_track.shape[2]:
            raise ValueError("the episode has recorded tracks but the state keeps none (its scenario has no track_points)")
        state.human_track[env, :n] = resample_track(start.human_track, start.track_step, time_step,
                                                    state.human_track.shape[2])
        state.human_active[env, :n] = np.isfinite(state.human_track[env, :n, 0, 0])  # the others enter later


def rebuild_obstacles(state: WorldState, envs: list[int] | None = None) -> None:
    """Recompute the RVO2 obstacle vertices from the walls of `envs` (all by default)."""
    if envs is None:
        state.obstacles = build_obstacles(state.walls, state.wall_active)
        return
    fresh = build_obstacles(state.walls[envs], state.wall_active[envs])
    if fresh.point.shape[1] > state.obstacles.point.shape[1]:
        state.obstacles = build_obstacles(state.walls, state.wall_active)  # more vertices than the padding
        return
    size = fresh.point.shape[1]
    for old, new in zip(state.obstacles, fresh):
        if old.ndim > 1:
            old[envs, :size] = new
        else:
            old[envs] = new
