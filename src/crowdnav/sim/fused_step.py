"""The step of the default robot components (holonomic kinematics, CrowdNav's termination and
reward) in one kernel call.

The simulator's general step calls each component in turn: dozens of small NumPy operations, which
bound a single env's step at tens of microseconds. When these components are exactly the default
ones (`fused_step_for`), the simulator steps through `FusedStep` instead, after the human model
has given the humans' velocities as usual: the same arithmetic, in the same order, in one kernel
(`step_geometry` inside it), the robot's heading taken from NumPy's arctan2 computed before it
(numba's arctan2 differs from NumPy's by 1 ulp on some inputs; its hypot, sqrt, sin and cos do
not: `benchmarks/check_numpy_libm.py`). `tests/test_fused_step.py` plays episodes through both paths
and asserts every array equal bit for bit, so a change to one of the components' rules that is
not made here fails there.

The human model stays outside the kernel: with ORCA's kernel called from inside this one, a first
run compiled about 0.7 s longer (`benchmarks/compile_profile.py`: 4.9 against 4.2 s in-process).
Only a simulator made with `fuse_humans` (the single `CrowdNavEnv`'s, whose step is bound by calls,
not arithmetic) takes that cost: its `FusedORCAStep` plans ORCA humans inside the kernel too.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from crowdnav.sim.collision import step_geometry
from crowdnav.sim.humans.orca import ORCAHumans, fill_agents
from crowdnav.sim.humans.orca_kernel import BOUNDED_MIN_AGENTS, GRID_MIN_AGENTS, kernel_options, orca_kernel
from crowdnav.sim.jit import kernel
from crowdnav.sim.kinematics import Holonomic
from crowdnav.sim.outcome import COLLISION, RUNNING, SUCCESS, TIMEOUT, end_table
from crowdnav.sim.rewards.crowdnav import CrowdNavReward
from crowdnav.sim.state import WorldState
from crowdnav.sim.termination import TIME_EPS, CrowdNavTermination

NONFINITE_ACTION = "robot action contains NaN or inf"
REWARD_TERMS = ("success", "collision", "discomfort")  # CrowdNavReward's terms, rows 1-3 of a fused kernel's floats


class FusedStep:
    """One simulator step of the default robot components for all envs (see the module docstring)."""

    def __init__(self, reward: CrowdNavReward, time_step: float, time_limit: float | None) -> None:
        # The termination rule's comparison `elapsed >= time_limit - TIME_EPS`, its operand precomputed,
        # and the reward's constants, its discomfort scale as CrowdNavReward computes it.
        timeout_at = math.inf if time_limit is None else time_limit - TIME_EPS
        self._rule_args = (float(time_step), timeout_at, float(reward.success), float(reward.collision),
                           float(reward.discomfort_dist), float(reward.discomfort_factor * time_step))

    def __call__(self, state: WorldState, action: np.ndarray, human_velocity: np.ndarray, running: np.ndarray,
                 ) -> StepArrays:
        """Advance the `running` envs of `state` in place, the humans at `human_velocity` (E, N, 2)."""
        s = state
        floats, outcome, flags = step_outputs(s.num_envs)
        valid = fused_kernel(s.human_position, s.human_velocity, s.human_radius, s.human_active, s.robot_position,
                             s.robot_velocity, s.robot_radius, s.robot_v_pref, s.robot_goal, s.robot_heading, s.time,
                             human_velocity, running, action, motion_heading(action), *self._rule_args, end_table(),
                             floats, outcome, flags)
        return _results(valid, floats, outcome, flags)


# reward, outcome, terminated, truncated, min_gap, reward terms: a StepResult's fields
StepArrays = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, np.ndarray]]


def step_outputs(num_envs: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A fused kernel's output arrays: floats (5, E) reward, its three terms, min_gap; outcome (E,);
    flags (2, E) terminated, truncated."""
    return np.empty((5, num_envs)), np.empty(num_envs, dtype=np.int8), np.empty((2, num_envs), dtype=np.bool_)


def motion_heading(action: np.ndarray) -> np.ndarray:
    """The heading (E,) of each holonomic action's motion, NumPy's arctan2 as in `Holonomic.apply`
    (the kernels take it from here: numba's arctan2 differs by 1 ulp on some inputs)."""
    return np.arctan2(action[:, 1], action[:, 0])


def _results(valid: bool, floats: np.ndarray, outcome: np.ndarray, flags: np.ndarray) -> StepArrays:
    """What a fused kernel's outputs mean, as the general step returns them."""
    if not valid:
        raise ValueError(NONFINITE_ACTION)
    terms = dict(zip(REWARD_TERMS, floats[1:4]))
    return floats[0], outcome, flags[0], flags[1], floats[4], terms


class FusedORCAStep(FusedStep):
    """A FusedStep that also plans the ORCA humans' velocities in its kernel (`fused_orca_kernel`):
    one kernel call per step instead of three, for a longer first compile (ORCA is compiled again
    inside it), so only the single Env asks for it."""

    def __init__(self, reward: CrowdNavReward, time_step: float, time_limit: float | None,
                 humans: ORCAHumans) -> None:
        super().__init__(reward, time_step, time_limit)
        p = humans.params
        # The kernel's constants in one array (numba unboxes every argument of every call).
        self.constants = np.array([p.radius_margin, p.neighbor_dist, p.max_neighbors, p.time_horizon,
                                   p.time_horizon_obst, *self._rule_args], dtype=np.float64)

    def step_planning(self, state: WorldState, action: np.ndarray, planned: np.ndarray, stale: np.ndarray,
                      running: np.ndarray) -> StepArrays:
        """`FusedStep.__call__`, the humans at `planned` (E, N, 2), first planned afresh where `stale`
        (E,) and running (what `CrowdSimulator.planned_human_velocity` does); `stale` is then set
        where the step ran. Both are updated in place."""
        s = state
        walls, search = kernel_options(s.obstacles, s.human_position.shape[1] + 1, GRID_MIN_AGENTS, BOUNDED_MIN_AGENTS)
        floats, outcome, flags = step_outputs(s.human_position.shape[0])
        valid = fused_orca_kernel(s.human_position, s.human_velocity, s.human_radius, s.human_v_pref, s.human_active,
                                  s.human_goal, s.robot_position, s.robot_velocity, s.robot_radius, s.robot_v_pref,
                                  s.robot_visible, s.robot_goal, s.robot_heading, s.time, planned, stale, running,
                                  action, motion_heading(action), self.constants, *walls, *search, end_table(),
                                  floats, outcome, flags)
        return _results(valid, floats, outcome, flags)


def fused_step_for(kinematics: object, reward: object, termination: object, time_step: float,
                   time_limit: float | None, humans: object = None) -> FusedStep | None:
    """A FusedStep when the components are exactly the default ones (not subclasses, which may
    change a rule), else None; a FusedORCAStep when `humans` is also given and exactly ORCAHumans."""
    if type(kinematics) is Holonomic and type(reward) is CrowdNavReward and type(termination) is CrowdNavTermination:
        if type(humans) is ORCAHumans:
            return FusedORCAStep(reward, time_step, time_limit, humans)
        return FusedStep(reward, time_step, time_limit)
    return None


@kernel
def fused_kernel(human_position, human_velocity, human_radius, human_active, robot_position, robot_velocity,
                 robot_radius, robot_v_pref, robot_goal, robot_heading, time, new_human_velocity, running, action,
                 heading, time_step, timeout_at, success_reward, collision_reward, discomfort_dist, discomfort_scale,
                 ends, floats, outcome, flags):
    """The general step's arithmetic for the default robot components; see `FusedStep.__call__`.

    Writes the outputs of `step_outputs` (terminated and truncated looked up in the outcome table's
    `ends`, from `end_table`); a moving robot turns to `heading` (`motion_heading`). Returns
    False, having changed nothing, if the action of a running env is not finite.
    """
    n_envs, n = human_position.shape[0], human_position.shape[1]
    for e in range(n_envs):
        if running[e] and not (math.isfinite(action[e, 0]) and math.isfinite(action[e, 1])):
            return False

    velocity = np.empty((n_envs, 2))  # Holonomic.apply: the action, its speed capped at v_pref
    speed = np.empty(n_envs)  # (a float array: a bool one would compile another np.empty)
    for e in range(n_envs):
        speed[e] = math.hypot(action[e, 0], action[e, 1])
        scale = robot_v_pref[e] / max(speed[e], 1e-12) if speed[e] > robot_v_pref[e] else 1.0
        velocity[e, 0], velocity[e, 1] = action[e, 0] * scale, action[e, 1] * scale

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
        flags[0, e], flags[1, e] = ends[0, code], ends[1, code]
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
            if speed[e] > 1e-9:  # Holonomic: the heading follows the motion
                robot_heading[e] = heading[e]
            time[e] += time_step
    return True


@kernel
def fused_orca_kernel(human_position, human_velocity, human_radius, human_v_pref, human_active, human_goal,
                      robot_position, robot_velocity, robot_radius, robot_v_pref, robot_visible, robot_goal,
                      robot_heading, time, planned, stale, running, action, heading, constants, o_point, o_dir,
                      o_next, o_prev, o_convex, o_count, use_grid, bounded_scan, ends, floats, outcome, flags):
    """`FusedORCAStep.step_planning`: `fused_orca_step` called from Python."""
    return fused_orca_step(human_position, human_velocity, human_radius, human_v_pref, human_active, human_goal,
                           robot_position, robot_velocity, robot_radius, robot_v_pref, robot_visible, robot_goal,
                           robot_heading, time, planned, stale, running, action, heading, constants,
                           (o_point, o_dir, o_next, o_prev, o_convex, o_count), (use_grid, bounded_scan), ends, floats,
                           outcome, flags)


# Inlined into its callers (numba's IR), not linked: a linked function's code is optimised and
# generated again in each caller, which made a first `CrowdNavEnv` step compile about 1.8 s longer.
# (At most 30 arguments: CPython passes more as *args, which numba's inlining refuses.)
@njit(cache=True, inline="always")
def fused_orca_step(human_position, human_velocity, human_radius, human_v_pref, human_active, human_goal,
                    robot_position, robot_velocity, robot_radius, robot_v_pref, robot_visible, robot_goal,
                    robot_heading, time, planned, stale, running, action, heading, constants, walls, search, ends,
                    floats, outcome, flags):
    """ORCAHumans.velocities for the stale running envs into `planned` (zero for inactive humans, as
    the simulator masks them), then `fused_kernel`; `stale` is then set where the step ran.
    `constants` holds ORCA's parameters, then `FusedStep`'s rule arguments; `walls` and `search`
    are `kernel_options`'s."""
    o_point, o_dir, o_next, o_prev, o_convex, o_count = walls
    use_grid, bounded_scan = search
    radius_margin, neighbor_dist, max_neighbors = constants[0], constants[1], np.int64(constants[2])
    time_horizon, time_horizon_obst, time_step, timeout_at = constants[3], constants[4], constants[5], constants[6]
    success_reward, collision_reward, discomfort_dist, discomfort_scale = constants[7:11]
    n_envs, n = human_position.shape[0], human_position.shape[1]
    need = np.empty(n_envs, dtype=np.bool_)
    any_need = False
    for e in range(n_envs):
        need[e] = stale[e] and running[e]
        any_need = any_need or need[e]
    if any_need:
        shape = (n_envs, n + 1)
        vectors, scalars = np.empty((3,) + shape + (2,)), np.empty((2,) + shape)  # (three allocations, not seven)
        masks = np.empty((2,) + shape, dtype=np.bool_)
        position, velocity, pref = vectors[0], vectors[1], vectors[2]
        radius, max_speed, compute, observable = scalars[0], scalars[1], masks[0], masks[1]
        fill_agents(human_position, human_velocity, human_radius, human_v_pref, human_active, human_goal,
                    robot_position, robot_velocity, robot_radius, robot_v_pref, robot_visible, need, radius_margin,
                    position, velocity, radius, max_speed, pref, compute, observable)
        out = np.zeros(shape + (2,))
        orca_kernel(position, velocity, radius, max_speed, pref, compute, observable, neighbor_dist, max_neighbors,
                    time_horizon, time_horizon_obst, time_step, o_point, o_dir, o_next, o_prev, o_convex, o_count,
                    out, use_grid, bounded_scan)
        for e in range(n_envs):
            if need[e]:
                for i in range(n):
                    active = 1.0 if human_active[e, i] else 0.0
                    for k in range(2):
                        planned[e, i, k] = out[e, i, k] * active
                stale[e] = False
    valid = fused_kernel(human_position, human_velocity, human_radius, human_active, robot_position, robot_velocity,
                         robot_radius, robot_v_pref, robot_goal, robot_heading, time, planned, running, action,
                         heading, time_step, timeout_at, success_reward, collision_reward, discomfort_dist,
                         discomfort_scale, ends, floats, outcome, flags)
    if valid:
        for e in range(n_envs):
            stale[e] = stale[e] or running[e]
    return valid
