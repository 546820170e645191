"""A lone env's whole step in one kernel call: the ORCA humans' plan, the default robot
components' step and the observation's fields (`one_call_kernel`).

A single `CrowdNavEnv` step is bound by calls, not arithmetic: through its one-env VectorEnv it
made two kernel calls and some forty small NumPy and Python operations around them (outputs,
headings, StepResult, infos, the observation's batch and unbatching), half of its time
(`python benchmarks/env_step_layers.py` times both paths). `OneCallStep` does the same step with
`fused_orca_step` and `fill_layout` called from one kernel, writes the observation straight
into one env's arrays and returns the step's numbers as Python scalars. It applies where the env
steps through a `FusedORCAStep` and builds the `OneCallObservation` without privileged fields;
`tests/test_envs.py` plays it against a one-env VectorEnv, bit for bit.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from crowdnav.envs.observation import HUMAN_FIELDS, ROBOT_FIELDS, OneCallObservation, fill_layout, wall_fields
from crowdnav.envs.vector_env import CrowdNavVectorEnv
from crowdnav.sim.fused_step import NONFINITE_ACTION, REWARD_TERMS, fused_orca_step, step_outputs
from crowdnav.sim.humans.orca_kernel import BOUNDED_MIN_AGENTS, GRID_MIN_AGENTS, kernel_options
from crowdnav.sim.jit import kernel
from crowdnav.sim.outcome import end_table, outcome_name

REWARD_KEYS = tuple("reward_" + term for term in REWARD_TERMS)  # their infos' keys


class OneCallStep:
    """The step of `vector`, a one-env CrowdNavVectorEnv with DISABLED autoreset, in one kernel
    call; build it with `one_call_step_for`."""

    def __init__(self, vector: CrowdNavVectorEnv) -> None:
        self.vector = vector
        self._still = np.zeros((1, 2)), np.zeros(1)  # an action for `observe` (which does not step)
        # The kernel's outputs, read out as scalars after each call: allocated once, as allocations in
        # the kernel (a new overload per shape and dtype) made its first compile about 1 s longer.
        self._outputs = (*step_outputs(1), np.empty(1, dtype=np.bool_))

    def __call__(self, action: np.ndarray, heading: np.ndarray) -> tuple[dict[str, np.ndarray], float, bool, bool,
                                                                         dict[str, Any]]:
        """`CrowdNavEnv.step` of the (1, 2) robot action (`CrowdNavVectorEnv.robot_actions`) whose
        motion has `heading` (1,) (`crowdnav.sim.fused_step.motion_heading`)."""
        vector = self.vector
        obs, valid, reward, outcome, terminated, truncated, min_gap, *terms, time = self._run(action, heading, True)
        if not valid:
            raise ValueError(NONFINITE_ACTION)
        info = {"outcome": outcome_name(outcome), "min_gap": min_gap, "episode_seed": vector.episode_seeds.item(0)}
        info.update(zip(REWARD_KEYS, terms))
        info["time"] = time
        return obs, reward, terminated, truncated, info

    def observe(self) -> dict[str, np.ndarray]:
        """The env's observation (what `CrowdNavVectorEnv.observe` gives, unbatched), from the same
        kernel, so that a first run compiles no other."""
        return self._run(*self._still, False)[0]

    def _run(self, action: np.ndarray, heading: np.ndarray, advance: bool) -> tuple:
        """The observation and `one_call_kernel`'s numbers; the step only if `advance`."""
        vector = self.vector
        sim, ended = vector.sim, vector.ended
        fused, planned, stale = sim.fused_planning()
        s = sim.state
        n = s.human_position.shape[1]
        walls, search = kernel_options(s.obstacles, n + 1, GRID_MIN_AGENTS, BOUNDED_MIN_AGENTS)
        robot, humans = np.empty(len(ROBOT_FIELDS)), np.empty((n, len(HUMAN_FIELDS)))
        mask, group = np.empty(n, dtype=np.int8), np.empty(n, dtype=np.int64)
        running = ~ended if advance and sim.config.humans_regoal else None
        numbers = one_call_kernel(
            s.human_position, s.human_velocity, s.human_radius, s.human_v_pref, s.human_active, s.human_goal,
            s.human_group, s.robot_position, s.robot_velocity, s.robot_radius, s.robot_v_pref, s.robot_visible,
            s.robot_goal, s.robot_heading, s.time, planned, stale, ended, action, heading, fused.constants, *walls,
            *search, end_table(), advance, *self._outputs, robot, humans, mask, group)
        if running is not None and numbers[0]:  # (the observation has no goals: it stays as the kernel wrote it)
            sim.regoal(running)
        obs = {"robot": robot, "humans": humans, "human_mask": mask, "human_group": group}
        if s.walls.shape[1]:  # (as DefaultObservation.observe)
            obs.update(wall_fields(s.walls[0], s.wall_active[0]))
        return obs, *numbers


def one_call_step_for(vector: CrowdNavVectorEnv) -> OneCallStep | None:
    """A OneCallStep for `vector` where it applies (see the module docstring), else None."""
    applies = (vector.num_envs == 1 and vector.sim.fused_planning() is not None and not vector.privileged
               and type(vector.observation) is OneCallObservation)
    return OneCallStep(vector) if applies else None


@kernel
def one_call_kernel(human_position, human_velocity, human_radius, human_v_pref, human_active, human_goal, human_group,
                    robot_position, robot_velocity, robot_radius, robot_v_pref, robot_visible, robot_goal,
                    robot_heading, time, planned, stale, ended, action, heading, constants, o_point, o_dir, o_next,
                    o_prev, o_convex, o_count, use_grid, bounded_scan, ends, advance, floats, outcome, flags,
                    running, robot, humans, mask, group):
    """If `advance`, `fused_orca_step` for one env, running unless `ended` (which it sets when the
    episode ends), into the outputs `floats`, `outcome`, `flags` (`crowdnav.sim.fused_step.step_outputs`)
    and `running` (1,); then `fill_layout` into the unbatched observation arrays. Returns (valid,
    reward, outcome, terminated, truncated, min_gap, the reward terms of REWARD_TERMS, the env's
    time) (the step's numbers as the outputs last held them, without `advance`)."""
    valid = True
    if advance:
        running[0] = not ended[0]
        valid = fused_orca_step(human_position, human_velocity, human_radius, human_v_pref, human_active, human_goal,
                                robot_position, robot_velocity, robot_radius, robot_v_pref, robot_visible, robot_goal,
                                robot_heading, time, planned, stale, running, action, heading, constants,
                                (o_point, o_dir, o_next, o_prev, o_convex, o_count), (use_grid, bounded_scan), ends,
                                floats, outcome, flags)
        if valid and running[0] and (flags[0, 0] or flags[1, 0]):
            ended[0] = True
    if valid:
        n = humans.shape[0]
        fill_layout(robot_position, robot_velocity, robot_radius, robot_goal, robot_v_pref, robot_heading,
                    human_position, human_velocity, human_radius, human_group, human_active,
                    robot.reshape((1, robot.shape[0])), humans.reshape((1, n, humans.shape[1])), mask.reshape((1, n)),
                    group.reshape((1, n)))
    return (valid, floats[0, 0], outcome[0], flags[0, 0], flags[1, 0], floats[4, 0], floats[1, 0], floats[2, 0],
            floats[3, 0], time[0])
