"""Observations: the field layout, named in one place, and the registry of observation builders.

The default observation is a Dict of "robot" (9: px, py, vx, vy, radius, gx, gy, v_pref, heading),
"humans" (N, 5: px, py, vx, vy, radius) padded with zeros, "human_mask" (N,), "human_group" (N,)
(group id, -1 for a lone walker or padding) and, with walls, "walls" (W, 4) and "wall_mask" (W,).
Consumers index columns through `ROBOT` and `HUMAN`, never by number.

An env made with `privileged=True` adds "human_next_velocity" (N, 2): the velocities the humans
will take on the next step, known because they decide before the robot acts (what CrowdNav's
`query_env` lookahead reads; a real robot cannot observe it).
"""

from __future__ import annotations

from typing import NamedTuple, Protocol

import numpy as np
from gymnasium import spaces

from crowdnav.sim.groups import reduce_groups
from crowdnav.sim.jit import kernel
from crowdnav.sim.record import EpisodeRecord
from crowdnav.sim.registry import Registry, plain_config
from crowdnav.sim.state import WorldState

ROBOT_FIELDS = ("px", "py", "vx", "vy", "radius", "gx", "gy", "v_pref", "heading")
HUMAN_FIELDS = ("px", "py", "vx", "vy", "radius")
BIG = 1e4  # bound of positions and velocities in the spaces; the simulator never gets near it
PRIVILEGED_KEY = "human_next_velocity"


class RobotColumns(NamedTuple):
    """Where each field of the observation's `robot` row lies."""

    position: slice
    velocity: slice
    radius: int
    goal: slice
    v_pref: int
    heading: int


class HumanColumns(NamedTuple):
    """Where each field of an observed human's row lies."""

    position: slice
    velocity: slice
    radius: int


ROBOT = RobotColumns(slice(0, 2), slice(2, 4), 4, slice(5, 7), 7, 8)  # columns of ROBOT_FIELDS
HUMAN = HumanColumns(slice(0, 2), slice(2, 4), 4)  # columns of HUMAN_FIELDS


class ObservationBuilder(Protocol):
    """World state -> observation; `space` is the Gymnasium space of one env's observation."""

    def space(self, max_humans: int, max_walls: int) -> spaces.Dict:
        """The Gymnasium space of one env's observation for crowds and walls of these sizes."""
        ...

    def observe(self, state: WorldState) -> dict[str, np.ndarray]:
        """Batched observation (leading axis E) of every env."""
        ...


OBSERVATIONS: Registry[ObservationBuilder] = Registry("observation")


def layout(robot_position: np.ndarray, robot_velocity: np.ndarray, robot_radius: np.ndarray, robot_goal: np.ndarray,
           robot_v_pref: np.ndarray, robot_heading: np.ndarray, human_position: np.ndarray, human_velocity: np.ndarray,
           human_radius: np.ndarray, human_group: np.ndarray, human_mask: np.ndarray) -> dict[str, np.ndarray]:
    """The default fields from batched arrays: robot (B, ...), humans (B, N, ...); padding zeroed."""
    b, n = human_radius.shape
    robot, humans = np.empty((b, len(ROBOT_FIELDS))), np.empty((b, n, len(HUMAN_FIELDS)))
    mask, group = np.empty((b, n), dtype=np.int8), np.empty((b, n), dtype=np.int64)
    fill_layout(robot_position, robot_velocity, robot_radius, robot_goal, robot_v_pref, robot_heading, human_position,
                human_velocity, human_radius, human_group, human_mask, robot, humans, mask, group)
    return {"robot": robot, "humans": humans, "human_mask": mask, "human_group": group}


@kernel
def fill_layout(robot_position, robot_velocity, robot_radius, robot_goal, robot_v_pref, robot_heading,
                human_position, human_velocity, human_radius, human_group, human_mask, robot, humans, mask, group):
    """`layout`'s fields, written row by row (one call instead of a dozen NumPy ones, which bound
    a small batch's observation): the columns of ROBOT_FIELDS and HUMAN_FIELDS."""
    for b in range(robot.shape[0]):
        robot[b, 0], robot[b, 1] = robot_position[b, 0], robot_position[b, 1]
        robot[b, 2], robot[b, 3] = robot_velocity[b, 0], robot_velocity[b, 1]
        robot[b, 4] = robot_radius[b]
        robot[b, 5], robot[b, 6] = robot_goal[b, 0], robot_goal[b, 1]
        robot[b, 7], robot[b, 8] = robot_v_pref[b], robot_heading[b]
        for i in range(humans.shape[1]):
            active = human_mask[b, i]
            mask[b, i] = 1 if active else 0
            group[b, i] = human_group[b, i] if active else -1
            humans[b, i, 0] = human_position[b, i, 0] if active else 0.0
            humans[b, i, 1] = human_position[b, i, 1] if active else 0.0
            humans[b, i, 2] = human_velocity[b, i, 0] if active else 0.0
            humans[b, i, 3] = human_velocity[b, i, 1] if active else 0.0
            humans[b, i, 4] = human_radius[b, i] if active else 0.0


def humans_after_step(humans: np.ndarray, velocity: np.ndarray, time_step: float) -> np.ndarray:
    """Observed humans (..., N, 5) after a step at `velocity` (..., N, 2), which becomes their velocity."""
    out = humans.copy()
    out[..., HUMAN.position] += velocity * time_step
    out[..., HUMAN.velocity] = velocity
    return out


def wall_fields(walls: np.ndarray, wall_active: np.ndarray) -> dict[str, np.ndarray]:
    """The "walls" (..., W, 4) and "wall_mask" (..., W) fields, inactive walls zeroed."""
    return {"walls": np.where(wall_active[..., None], walls, 0.0), "wall_mask": wall_active.astype(np.int8)}


def mask_space(n: int) -> spaces.Box:
    """0/1 flags of n slots (a Box, which unlike MultiBinary also allows n = 0: a crowd of none)."""
    return spaces.Box(0, 1, (n,), np.int8)


class DefaultObservation:
    """The full per-human state in the world frame (see the module docstring)."""

    def space(self, max_humans: int, max_walls: int) -> spaces.Dict:
        """robot, humans, human_mask, human_group (and walls, wall_mask where there are walls)."""
        items: dict[str, spaces.Space] = {
            "robot": spaces.Box(-BIG, BIG, (len(ROBOT_FIELDS),), np.float64),
            "humans": spaces.Box(-BIG, BIG, (max_humans, len(HUMAN_FIELDS)), np.float64),
            "human_mask": mask_space(max_humans),
            "human_group": spaces.Box(-1, np.iinfo(np.int32).max, (max_humans,), np.int64),
        }
        if max_walls:
            items["walls"] = spaces.Box(-BIG, BIG, (max_walls, 4), np.float64)
            items["wall_mask"] = mask_space(max_walls)
        return spaces.Dict(items)

    def observe(self, state: WorldState) -> dict[str, np.ndarray]:
        """Every env's observation, padding zeroed."""
        s = state
        obs = layout(s.robot_position, s.robot_velocity, s.robot_radius, s.robot_goal, s.robot_v_pref,
                     s.robot_heading, s.human_position, s.human_velocity, s.human_radius, s.human_group,
                     s.human_active)
        if s.walls.shape[1]:
            obs.update(wall_fields(s.walls, s.wall_active))
        return obs


class GroupObservation(DefaultObservation):
    """GroupNav's reduced state: "robot" as above, and instead of one row per human, "groups"
    (M, 5: cx, cy, vx, vy, radius) with "group_mask" (M,): one row per walking group (centroid,
    mean velocity, radius covering every member's disc) and per lone walker, groups first.
    M is the scenario's maximum number of humans (every walker alone)."""

    def space(self, max_humans: int, max_walls: int) -> spaces.Dict:
        """The default space with one row per group or lone walker instead of one per human."""
        items = dict(super().space(max_humans, max_walls).spaces)
        for key in ("humans", "human_mask", "human_group"):
            del items[key]
        items["groups"] = spaces.Box(-BIG, BIG, (max_humans, len(HUMAN_FIELDS)), np.float64)
        items["group_mask"] = mask_space(max_humans)
        return spaces.Dict(items)

    def observe(self, state: WorldState) -> dict[str, np.ndarray]:
        """Every env's reduced group state."""
        obs = super().observe(state)
        for key in ("humans", "human_mask", "human_group"):
            del obs[key]
        groups = np.zeros(state.human_position.shape[:2] + (len(HUMAN_FIELDS),))
        mask = np.zeros(state.human_active.shape, dtype=bool)
        reduce_groups(state.human_position, state.human_velocity, state.human_radius, state.human_group,
                      state.human_active, groups, mask)
        obs["groups"], obs["group_mask"] = groups, mask.astype(np.int8)
        return obs


WORLD_FIELDS = ("human_position", "human_velocity", "human_goal", "human_radius", "human_v_pref", "human_group",
                "human_active", "robot_position", "robot_velocity", "robot_goal", "robot_radius", "robot_v_pref",
                "robot_heading", "robot_visible", "walls", "wall_active", "time", "time_limit")


class WorldObservation:
    """The simulator's whole state, field by field (`WORLD_FIELDS`, flags as int8): privileged, for
    a planner that may copy the true world (`crowdnav.policies.privileged_rollout`)."""

    def space(self, max_humans: int, max_walls: int) -> spaces.Dict:
        """One Box per field of WORLD_FIELDS, flags as int8."""
        n, w = max_humans, max_walls
        shapes = {"human_position": (n, 2), "human_velocity": (n, 2), "human_goal": (n, 2), "human_radius": (n,),
                  "human_v_pref": (n,), "robot_position": (2,), "robot_velocity": (2,), "robot_goal": (2,),
                  "robot_radius": (), "robot_v_pref": (), "robot_heading": (), "walls": (w, 4), "time": ()}
        items: dict[str, spaces.Space] = {k: spaces.Box(-BIG, BIG, shape, np.float64) for k, shape in shapes.items()}
        items["human_group"] = spaces.Box(-1, np.iinfo(np.int32).max, (n,), np.int64)
        items["time_limit"] = spaces.Box(0.0, np.inf, (), np.float64)  # inf without a clock
        items.update(human_active=mask_space(n), robot_visible=spaces.Box(0, 1, (), np.int8), wall_active=mask_space(w))
        return spaces.Dict({k: items[k] for k in WORLD_FIELDS})

    def observe(self, state: WorldState) -> dict[str, np.ndarray]:
        """A copy of every field of the world state."""
        obs = {name: getattr(state, name).copy() for name in WORLD_FIELDS}
        for flag in ("human_active", "robot_visible", "wall_active"):
            obs[flag] = obs[flag].astype(np.int8)
        return obs


OBSERVATIONS.register(plain_config("world", WorldObservation.__doc__))(lambda config: WorldObservation())
OBSERVATIONS.register(plain_config("humans", DefaultObservation.__doc__))(lambda config: DefaultObservation())
OBSERVATIONS.register(plain_config("groups", "GroupNav's reduced state, one row per walking group."))(
    lambda config: GroupObservation())


def make_observation(observation: str | ObservationBuilder) -> ObservationBuilder:
    """The builder a registered name gives (its defaults), or `observation` itself."""
    return OBSERVATIONS.build(observation) if isinstance(observation, str) else observation


def record_observations(record: EpisodeRecord) -> dict[str, np.ndarray]:
    """The default observation before each of the T steps of a record, batched (T, ...), with the
    privileged next velocities (those the record shows the humans taking on each step).

    Walls are left out: the value networks do not see them.
    """
    t, n = record.steps, record.human_radius.shape[0]
    obs = layout(record.robot_position[:t], record.robot_velocity[:t], np.full(t, record.robot_radius),
                 np.broadcast_to(record.robot_goal, (t, 2)), np.full(t, record.robot_v_pref),
                 record.robot_heading[:t], record.human_position[:t], record.human_velocity[:t],
                 np.broadcast_to(record.human_radius, (t, n)), np.broadcast_to(record.human_group, (t, n)),
                 np.ones((t, n), dtype=bool))
    obs[PRIVILEGED_KEY] = record.human_velocity[1 : t + 1]
    return obs


def unbatch(obs: dict[str, np.ndarray], env: int) -> dict[str, np.ndarray]:
    """Env `env`'s observation out of a batched one."""
    return {k: v[env] for k, v in obs.items()}
