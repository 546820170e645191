"""The step of the default robot components (holonomic kinematics, CrowdNav's termination and
reward) in one kernel call.

The simulator's general step calls each component in turn: dozens of small NumPy operations, which
bound a single env's step at tens of microseconds. When these components are exactly the default
ones (`fused_step_for`), the simulator steps through `FusedStep` instead, after the human model
has given the humans' velocities as usual: the same arithmetic, in the same order, in one kernel
(`step_geometry` inside it), then NumPy's arctan2 for the robot's heading (numba's arctan2 differs
from NumPy's by 1 ulp on some inputs; its hypot, sqrt, sin and cos do not:
`benchmarks/check_numpy_libm.py`). `tests/test_fused_step.py` plays episodes through both paths
and asserts every array equal bit for bit, so a change to one of the components' rules that is
not made here fails there.

The human model stays outside the kernel: with ORCA's kernel called from inside this one, a first
run compiled about 0.7 s longer (`benchmarks/compile_profile.py`: 4.9 against 4.2 s in-process).
"""

from __future__ import annotations

import math

import numpy as np

from crowdnav.sim.collision import step_geometry
from crowdnav.sim.jit import kernel
from crowdnav.sim.kinematics import Holonomic
from crowdnav.sim.outcome import COLLISION, RUNNING, SUCCESS, TIMEOUT
from crowdnav.sim.rewards.crowdnav import CrowdNavReward
from crowdnav.sim.state import WorldState
from crowdnav.sim.termination import TIME_EPS, CrowdNavTermination

NONFINITE_ACTION = "robot action contains NaN or inf"


class FusedStep:
    """One simulator step of the default robot components for all envs (see the module docstring)."""

    def __init__(self, reward: CrowdNavReward, time_step: float, time_limit: float | None) -> None:
        # The termination rule's comparison `elapsed >= time_limit - TIME_EPS`, its operand precomputed,
        # and the reward's constants, its discomfort scale as CrowdNavReward computes it.
        timeout_at = math.inf if time_limit is None else time_limit - TIME_EPS
        self._rule_args = (float(time_step), timeout_at, float(reward.success), float(reward.collision),
                           float(reward.discomfort_dist), float(reward.discomfort_factor * time_step))

    def __call__(self, state: WorldState, action: np.ndarray, human_velocity: np.ndarray, running: np.ndarray,
                 ) -> tuple[np.ndarray, np.ndarray, dict[str, np.ndarray], np.ndarray]:
        """Advance the `running` envs of `state` in place, the humans at `human_velocity` (E, N, 2).
        Returns reward, outcome, reward terms and min_gap, as the general step does."""
        s, e = state, state.num_envs
        floats = np.empty((5, e))  # reward, its three terms, min_gap
        outcome, turn = np.empty(e, dtype=np.int8), np.empty(e, dtype=np.bool_)
        valid = fused_kernel(s.human_position, s.human_velocity, s.human_radius, s.human_active, s.robot_position,
                             s.robot_velocity, s.robot_radius, s.robot_v_pref, s.robot_goal, s.time, human_velocity,
                             running, action, *self._rule_args, floats, outcome, turn)
        if not valid:
            raise ValueError(NONFINITE_ACTION)
        # Holonomic's heading follows the motion: NumPy's arctan2, as there.
        np.copyto(s.robot_heading, np.arctan2(action[:, 1], action[:, 0]), where=turn)
        terms = {"success": floats[1], "collision": floats[2], "discomfort": floats[3]}
        return floats[0], outcome, terms, floats[4]


def fused_step_for(kinematics: object, reward: object, termination: object, time_step: float,
                   time_limit: float | None) -> FusedStep | None:
    """A FusedStep when the components are exactly the default ones (not subclasses, which may
    change a rule), else None."""
    if type(kinematics) is Holonomic and type(reward) is CrowdNavReward and type(termination) is CrowdNavTermination:
        return FusedStep(reward, time_step, time_limit)
    return None


@kernel
def fused_kernel(human_position, human_velocity, human_radius, human_active, robot_position, robot_velocity,
                 robot_radius, robot_v_pref, robot_goal, time, new_human_velocity, running, action, time_step,
                 timeout_at, success_reward, collision_reward, discomfort_dist, discomfort_scale, floats, outcome,
                 turn):
    """The general step's arithmetic for the default robot components; see `FusedStep.__call__`.

    `floats` (5, E) receives reward, success, collision and discomfort terms, min_gap; `outcome`
    (E,) the outcome codes; `turn` (E,) where the robot's heading follows its action. Returns
    False, having changed nothing, if the action of a running env is not finite.
    """
    n_envs, n = human_position.shape[0], human_position.shape[1]
    for e in range(n_envs):
        if running[e] and not (math.isfinite(action[e, 0]) and math.isfinite(action[e, 1])):
            return False

    velocity = np.empty((n_envs, 2))  # Holonomic.apply: the action, its speed capped at v_pref
    for e in range(n_envs):
        speed = math.hypot(action[e, 0], action[e, 1])
        scale = robot_v_pref[e] / max(speed, 1e-12) if speed > robot_v_pref[e] else 1.0
        velocity[e, 0], velocity[e, 1] = action[e, 0] * scale, action[e, 1] * scale
        turn[e] = running[e] and speed > 1e-9

    # step_context: the geometry of the step, the humans at their velocities from before it.
    gaps, next_position = np.empty((n_envs, n)), np.empty((n_envs, 2))
    goal_distance, next_goal_distance = np.empty(n_envs), np.empty(n_envs)
    step_geometry(robot_position, velocity, robot_radius, robot_goal, human_position, human_velocity, human_radius,
                  human_active, time_step, gaps, floats[4], next_position, goal_distance, next_goal_distance)

    for e in range(n_envs):
        min_gap = floats[4, e]
        code = RUNNING  # CrowdNavTermination; frozen envs report running
        if running[e]:
            if min_gap < 0:
                code = COLLISION
            elif next_goal_distance[e] < robot_radius[e]:
                code = SUCCESS
            elif time[e] + time_step >= timeout_at:
                code = TIMEOUT
        outcome[e] = code
        # CrowdNavReward, with its NumPy arithmetic (a bool times a float, np.where, the same sums).
        success = (1.0 if code == SUCCESS else 0.0) * success_reward
        collision = (1.0 if code == COLLISION else 0.0) * collision_reward
        close = code != SUCCESS and code != COLLISION and min_gap < discomfort_dist
        discomfort = (min_gap - discomfort_dist) * discomfort_scale if close else 0.0
        floats[0, e] = (success + collision + discomfort) * (1.0 if running[e] else 0.0)
        floats[1, e], floats[2, e], floats[3, e] = success, collision, discomfort

        if running[e]:  # every agent moves, also on the step that ends the episode
            for i in range(n):
                for k in range(2):
                    human_velocity[e, i, k] = new_human_velocity[e, i, k]
                    human_position[e, i, k] += new_human_velocity[e, i, k] * time_step
            for k in range(2):
                robot_velocity[e, k] = velocity[e, k]
                robot_position[e, k] += velocity[e, k] * time_step
            time[e] += time_step
    return True
