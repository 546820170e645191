"""What a lookahead planner thought along a recorded episode: attention and action values."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from crowdnav.policies.transition import ConstantVelocity, SimulatorStep
from crowdnav.policies.value_planner import ValuePlanner
from crowdnav.sim.record import EpisodeRecord, observations


class PlannerAnnotations(NamedTuple):
    attention: np.ndarray | None  # (T, N) weight of each human before each step (SARL family)
    action_scores: np.ndarray  # (T, A) reward + discounted value of each lattice action
    actions: np.ndarray  # (A, 2) the lattice velocities


def annotate(record: EpisodeRecord, planner: ValuePlanner) -> PlannerAnnotations:
    """Re-run the planner on every state of the record (walls aside, as the networks ignore them).

    A planner that looks ahead with the simulator sees the humans' recorded next states, which are
    what the simulator gave; the last state, with no next one, falls back to constant velocity.
    """
    obs = observations(record)
    next_humans = None
    if isinstance(planner.transition, SimulatorStep):
        next_humans = ConstantVelocity().next_humans(obs, record.time_step)
        next_humans[:-1] = obs["humans"][1:]
    look = planner.lookahead(obs, with_attention=True, next_humans=next_humans)
    return PlannerAnnotations(look.attention, look.scores, planner.actions)
