"""Humans on recorded tracks: when they enter and leave the scene.

A scenario may give each human a track (EpisodeStart.human_track: positions every `track_step`
seconds, NaN where the person is not in the scene). The simulator resamples it to its own step
(linear between recorded points; a step that falls between a point and an absence is absent) into
WorldState.human_track (E, N, K, 2), and after every step applies one rule, whatever moves the
humans (the `replay` model walks them along their tracks, ORCA or social force toward their
goals):

- a human enters when its track begins: it becomes active where the track puts it;
- a human leaves once its track has ended and it stands at its goal (within its radius): a
  replayed human at the end of its track, a reactive one that arrives later than the recording
  did (one that arrives early waits there until the recording lets it go).

Scenarios without tracks have K = 0 and nothing here runs.
"""

from __future__ import annotations

import numpy as np

from crowdnav.sim.jit import kernel


def resample_track(track: np.ndarray, track_step: float, time_step: float, points: int) -> np.ndarray:
    """`track` (N, K', 2) at `track_step` seconds as `points` positions (N, points, 2) every
    `time_step` seconds, linear between recorded points, NaN outside them."""
    n, k = track.shape[:2]
    at = np.arange(points) * time_step / track_step  # fractional index into the recording
    below = np.minimum(np.floor(at + 1e-9).astype(np.int64), k - 1)
    above = np.minimum(below + 1, k - 1)
    weight = np.clip(at - below, 0.0, 1.0)[None, :, None]
    out = track[:, below] * (1 - weight) + track[:, above] * weight
    exact = np.abs(at - np.rint(at)) < 1e-9  # on a recorded point: its neighbour's absence does not matter
    out[:, exact] = track[:, np.minimum(np.rint(at[exact]).astype(np.int64), k - 1)]
    out[:, at > k - 1 + 1e-9] = np.nan
    return out


@kernel
def follow_tracks(human_track, human_position, human_velocity, human_goal, human_radius, human_active, time, envs,
                  time_step):
    """Enter and leave the humans of the `envs` (E,) mask as their tracks say, in place."""
    points = human_track.shape[2]
    if points == 0:
        return
    for e in range(human_track.shape[0]):
        if not envs[e]:
            continue
        k = int(round(time[e] / time_step))
        for i in range(human_track.shape[1]):
            on_track = k < points and not np.isnan(human_track[e, i, k, 0])
            if on_track and not human_active[e, i]:
                human_active[e, i] = True
                for d in range(2):
                    human_position[e, i, d] = human_track[e, i, k, d]
                    human_velocity[e, i, d] = 0.0
            elif not on_track and human_active[e, i]:
                gap = np.hypot(human_position[e, i, 0] - human_goal[e, i, 0], human_position[e, i, 1] - human_goal[e, i, 1])
                if gap < human_radius[e, i] + 1e-9:
                    human_active[e, i] = False
