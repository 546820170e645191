"""The field's per-episode metrics, computed from episode records."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from crowdnav.sim.groups import group_gaps, max_groups
from crowdnav.sim.outcome import COLLISION, SUCCESS
from crowdnav.sim.record import EpisodeRecord

FREEZE_SPEED = 0.1  # m/s: a robot slower than this stands
FREEZE_SECONDS = 3.0  # standing this long away from its goal is freezing


@dataclass(frozen=True)
class EpisodeMetrics:
    """The field's metrics of one recorded episode."""

    outcome: str  # name of the final outcome
    time: float  # seconds the episode lasted
    discounted_return: float  # sum_t gamma^(t * dt * v_pref) r_t, as CrowdNav
    steps: int
    discomfort_steps: int  # steps with a gap under the discomfort distance (no collision/success)
    discomfort_gap_sum: float  # sum of those steps' gaps, metres
    path_length: float  # metres the robot travelled
    min_gap: float  # smallest robot-human surface gap of the episode, metres
    intrusions: int  # groups whose space the robot's disc entered, each counted once
    intrusion_steps: int  # steps that ended inside some group's space
    human_speed: float  # mean speed of the humans over the episode's steps, m/s
    longest_stand: float  # seconds: the longest run of steps the robot stood away from its goal


def longest_stand(record: EpisodeRecord) -> float:
    """The longest run of consecutive steps (seconds) in which the robot moved slower than
    FREEZE_SPEED and ended the step farther than its radius from its goal."""
    speed = np.hypot(*record.robot_velocity[1:].T)  # the velocity of each of the T steps
    away = np.hypot(*(record.robot_position[1:] - record.robot_goal).T) > record.robot_radius
    standing = np.concatenate([[False], (speed < FREEZE_SPEED) & away, [False]])
    edges = np.flatnonzero(np.diff(standing.astype(np.int8)))  # starts and ends of the runs, in pairs
    runs = edges[1::2] - edges[::2]
    return float(runs.max() * record.time_step) if runs.size else 0.0


def step_group_gaps(record: EpisodeRecord) -> np.ndarray:
    """(T, G) gap of the robot's disc to each group's space at the end of each step, as the step
    context measures it (humans advanced at their pre-step velocity); G = 0 without groups."""
    t, n = record.steps, record.human_radius.shape[0]
    if t == 0 or not (record.human_group >= 0).any():
        return np.zeros((t, 0))
    humans = record.human_position[:t] + record.human_velocity[:t] * record.time_step
    out = np.empty((t, max_groups(n)))
    group_gaps(np.ascontiguousarray(record.robot_position[1 : t + 1]), np.full(t, record.robot_radius), humans,
               np.broadcast_to(record.human_radius, (t, n)), np.broadcast_to(record.human_group, (t, n)),
               np.ascontiguousarray(record.present()[:t]), out)
    return out


def episode_metrics(record: EpisodeRecord, gamma: float, discomfort_dist: float) -> EpisodeMetrics:
    """The field's metrics of one recorded episode (discounted by `gamma` per second at v_pref; discomfort
    below `discomfort_dist` metres)."""
    t = np.arange(record.steps)
    discount = gamma ** (t * record.time_step * record.robot_v_pref)
    ends = record.step_outcome
    close = (record.min_gap < discomfort_dist) & (ends != COLLISION) & (ends != SUCCESS)
    path = np.linalg.norm(np.diff(record.robot_position, axis=0), axis=1).sum()
    inside = step_group_gaps(record) < 0  # (T, G)
    speeds = np.hypot(*np.moveaxis(record.human_velocity[1:], -1, 0))  # velocities taken in the T steps
    speeds = speeds[record.present()[1:]]  # (of those in the scene)
    return EpisodeMetrics(
        outcome=record.outcome,
        time=record.duration,
        discounted_return=float((discount * record.reward).sum()),
        steps=record.steps,
        discomfort_steps=int(close.sum()),
        discomfort_gap_sum=float(record.min_gap[close].sum()),
        path_length=float(path),
        min_gap=float(record.min_gap.min()) if record.steps else float("inf"),
        intrusions=int(inside.any(axis=0).sum()),
        intrusion_steps=int(inside.any(axis=1).sum()),
        human_speed=float(speeds.mean()) if speeds.size else float("nan"),
        longest_stand=longest_stand(record),
    )
