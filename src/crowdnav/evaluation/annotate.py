"""What a lookahead planner thought along a recorded episode: attention and action values."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from crowdnav.envs.observation import record_observations
from crowdnav.policies.value_planner import ValuePlanner
from crowdnav.sim.record import EpisodeRecord


class PlannerAnnotations(NamedTuple):
    """What a planner considered at each step of a recorded episode, for the pictures."""

    attention: np.ndarray | None  # (T, N) weight of each human before each step (SARL family)
    action_scores: np.ndarray  # (T, A) reward + discounted value of each lattice action
    actions: np.ndarray  # (A, 2) the lattice velocities


def annotate(record: EpisodeRecord, planner: ValuePlanner) -> PlannerAnnotations:
    """Re-run the planner on every state of the record (walls aside, as the networks ignore them).

    A planner that looks ahead with the simulator sees the humans' recorded next velocities, which
    are what the simulator gave.
    """
    look = planner.lookahead(record_observations(record), with_attention=True)
    return PlannerAnnotations(look.attention, look.scores, planner.actions)
