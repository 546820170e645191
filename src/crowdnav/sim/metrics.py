"""The field's per-episode metrics, computed from episode records."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from crowdnav.sim.outcome import COLLISION, SUCCESS
from crowdnav.sim.record import EpisodeRecord


@dataclass(frozen=True)
class EpisodeMetrics:
    outcome: str  # name of the final outcome
    time: float  # seconds the episode lasted
    discounted_return: float  # sum_t gamma^(t * dt * v_pref) r_t, as CrowdNav
    steps: int
    discomfort_steps: int  # steps with a gap under the discomfort distance (no collision/success)
    discomfort_gap_sum: float  # sum of those steps' gaps, metres
    path_length: float  # metres the robot travelled
    min_gap: float  # smallest robot-human surface gap of the episode, metres


def episode_metrics(record: EpisodeRecord, gamma: float, discomfort_dist: float) -> EpisodeMetrics:
    t = np.arange(record.steps)
    discount = gamma ** (t * record.time_step * record.robot_v_pref)
    ends = record.step_outcome
    close = (record.min_gap < discomfort_dist) & (ends != COLLISION) & (ends != SUCCESS)
    path = np.linalg.norm(np.diff(record.robot_position, axis=0), axis=1).sum()
    return EpisodeMetrics(
        outcome=record.outcome,
        time=record.duration,
        discounted_return=float((discount * record.reward).sum()),
        steps=record.steps,
        discomfort_steps=int(close.sum()),
        discomfort_gap_sum=float(record.min_gap[close].sum()),
        path_length=float(path),
        min_gap=float(record.min_gap.min()) if record.steps else float("inf"),
    )
