"""What one step did, geometrically: computed once per step and read by rewards, terminations
and metrics. A lookahead planner builds the same context for every candidate action, so that no
rule is written twice.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from crowdnav.sim.collision import step_geometry
from crowdnav.sim.groups import group_gaps, max_groups


class StepContext(NamedTuple):
    """One step of B rows (envs, or envs x candidate actions). Metres, seconds, m/s."""

    time_step: float
    robot_position: np.ndarray  # (B, 2) before the step
    robot_next_position: np.ndarray  # (B, 2) after it
    robot_velocity: np.ndarray  # (B, 2) during it
    robot_radius: np.ndarray  # (B,)
    goal_distance: np.ndarray  # (B,) robot centre to goal, before
    next_goal_distance: np.ndarray  # (B,) after
    human_gap: np.ndarray  # (B, N) closest surface gap along the step, +inf for padding
    human_active: np.ndarray  # (B, N) bool
    human_group: np.ndarray  # (B, N) int, -1 for a lone walker
    min_gap: np.ndarray  # (B,) smallest human_gap, +inf without humans
    group_gap: np.ndarray  # (B, G) the robot disc's gap to each group's space after the step (<0: inside), +inf unused
    elapsed: np.ndarray  # (B,) episode time after the step
    time_limit: np.ndarray | None  # (B,) each row's limit, inf without one; None: no clock (a planner's lookahead)


def step_context(time_step: float, robot_position: np.ndarray, robot_velocity: np.ndarray, robot_radius: np.ndarray,
                 robot_goal: np.ndarray, human_position: np.ndarray, human_velocity: np.ndarray,
                 human_radius: np.ndarray, human_active: np.ndarray, human_group: np.ndarray,
                 elapsed: np.ndarray, time_limit: np.ndarray | None) -> StepContext:
    """The context of a step of straight motion; humans move at `human_velocity`, their velocity
    before the step (CrowdNav's collision check). Shapes as in `StepContext`."""
    b = robot_radius.shape[0]
    gaps, min_gap, next_position = np.empty(human_radius.shape), np.empty(b), np.empty((b, 2))
    goal_distance, next_goal_distance = np.empty(b), np.empty(b)
    step_geometry(robot_position, robot_velocity, robot_radius, robot_goal, human_position, human_velocity,
                  human_radius, human_active, time_step, gaps, min_gap, next_position, goal_distance,
                  next_goal_distance)
    if (human_group >= 0).any():
        # Where the step ends: the robot moved, the humans at their pre-step velocity (as for collisions).
        groups = np.empty((human_group.shape[0], max_groups(human_group.shape[1])))
        group_gaps(next_position, robot_radius, human_position + human_velocity * time_step, human_radius,
                   human_group, human_active, groups)
    else:
        groups = np.empty((human_group.shape[0], 0))
    return StepContext(
        time_step=time_step, robot_position=robot_position, robot_next_position=next_position,
        robot_velocity=robot_velocity, robot_radius=robot_radius,
        goal_distance=goal_distance, next_goal_distance=next_goal_distance,
        human_gap=gaps, human_active=human_active, human_group=human_group, min_gap=min_gap, group_gap=groups,
        elapsed=elapsed, time_limit=time_limit)
