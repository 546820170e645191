"""Humans that walk their recorded tracks and react to no one (SocNavBench's replay)."""

from __future__ import annotations

import numpy as np

from crowdnav.sim.humans.base import HUMAN_MODELS
from crowdnav.sim.registry import plain_config
from crowdnav.sim.state import WorldState
from crowdnav.sim.tracks import step_index

ReplayConfig = plain_config("replay", "Humans walk their recorded tracks (a recorded scenario's), reacting to no one.")


class ReplayHumans:
    """The velocity that lands each human on its track's next point, or on its goal (where the
    recording last saw it) once the track has no next point, so that it leaves there."""

    def velocities(self, state: WorldState, time_step: float, running: np.ndarray) -> np.ndarray:
        points = state.human_track.shape[2]
        if not points:
            raise ValueError("human model 'replay' needs a scenario with recorded tracks (type: recorded)")
        target = state.human_goal.copy()
        for env in np.flatnonzero(running):
            k = step_index(float(state.time[env]), time_step) + 1
            if k < points:
                on_track = np.isfinite(state.human_track[env, :, k, 0])
                target[env, on_track] = state.human_track[env, on_track, k]
        velocity = (target - state.human_position) / time_step
        return np.where(state.human_active[..., None] & running[:, None, None], velocity, 0.0)


HUMAN_MODELS.register(ReplayConfig)(lambda config: ReplayHumans())
