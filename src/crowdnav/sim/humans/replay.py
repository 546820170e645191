"""Humans that walk their recorded tracks and react to no one (SocNavBench's replay)."""

from __future__ import annotations

import numpy as np

from crowdnav.sim.humans.base import HUMAN_MODELS
from crowdnav.sim.registry import plain_config
from crowdnav.sim.state import WorldState

ReplayConfig = plain_config("replay", "Humans walk their recorded tracks (a recorded scenario's), reacting to no one.")


class ReplayHumans:
    """The velocity that lands each human on its track's next point, or on its goal (where the
    recording last saw it) once the track has no next point, so that it leaves there."""

    def velocities(self, state: WorldState, time_step: float, running: np.ndarray) -> np.ndarray:
        """(E, N, 2) m/s; zero for humans not in the scene and envs not running."""
        points = state.human_track.shape[2]
        if not points:
            raise ValueError("human model 'replay' needs a scenario with recorded tracks (type: recorded)")
        following = np.rint(state.time / time_step).astype(np.int64) + 1  # each env's next step
        index = np.minimum(following, points - 1)[:, None, None, None]
        ahead = np.take_along_axis(state.human_track, index, axis=2)[:, :, 0]  # (E, N, 2)
        on_track = (following < points)[:, None] & np.isfinite(ahead[..., 0])
        target = np.where(on_track[..., None], ahead, state.human_goal)
        velocity = (target - state.human_position) / time_step
        return np.where(state.human_active[..., None] & running[:, None, None], velocity, 0.0)


HUMAN_MODELS.register(ReplayConfig)(lambda config: ReplayHumans())
