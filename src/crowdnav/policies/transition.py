"""How a lookahead planner predicts the humans one step ahead (DESIGN.md §4, TransitionModel).

Humans choose their velocities from the state at the start of a step, before the robot's action
is applied, so their next state is the same for every candidate action: one prediction per env
serves all 81 lookaheads.

- `ConstantVelocity`: each human keeps its current velocity (needs only the observation).
- `SimulatorStep`: the humans' true next step, asked of the simulator the robot acts in. This is
  CrowdNav's `query_env = true`, the setting of the published results: privileged, since a real
  robot cannot query how people will move.
"""

from __future__ import annotations

from typing import Literal, Protocol

import numpy as np

from crowdnav.sim.simulator import CrowdSimulator

TransitionName = Literal["simulator", "constant_velocity"]


class TransitionModel(Protocol):
    def next_humans(self, obs: dict[str, np.ndarray], time_step: float) -> np.ndarray:
        """The observed humans (E, N, 5: px, py, vx, vy, radius) one step later."""
        ...


class ConstantVelocity:
    name: TransitionName = "constant_velocity"

    def next_humans(self, obs: dict[str, np.ndarray], time_step: float) -> np.ndarray:
        humans = obs["humans"].copy()
        humans[..., 0:2] += humans[..., 2:4] * time_step
        return humans


class SimulatorStep:
    """The humans' next step from the human model of an attached `CrowdSimulator`.

    `crowdnav.envs.rollout` attaches the simulator of each batch; with a Gymnasium env, call
    `planner.attach(env.unwrapped.sim)` after making it.
    """

    name: TransitionName = "simulator"

    def __init__(self) -> None:
        self.simulator: CrowdSimulator | None = None

    def attach(self, simulator: CrowdSimulator) -> None:
        self.simulator = simulator

    def next_humans(self, obs: dict[str, np.ndarray], time_step: float) -> np.ndarray:
        sim = self.simulator
        if sim is None:
            raise RuntimeError("the simulator lookahead needs the simulator the robot acts in: call "
                               "planner.attach(simulator) first (or use transition='constant_velocity')")
        s = sim.state
        if obs["humans"].shape[:2] != s.human_position.shape[:2] or not np.array_equal(
                obs["humans"][..., 0:2], np.where(s.human_active[..., None], s.human_position, 0.0)):
            raise RuntimeError("the observation does not come from the attached simulator's current state")
        velocity = sim.human_model.velocities(s, time_step, np.ones(sim.num_envs, dtype=bool))
        velocity = velocity * s.human_active[..., None]
        humans = obs["humans"].copy()
        humans[..., 0:2] += velocity * time_step
        humans[..., 2:4] = velocity
        return humans


def make_transition(name: TransitionName) -> ConstantVelocity | SimulatorStep:
    if name == "simulator":
        return SimulatorStep()
    if name == "constant_velocity":
        return ConstantVelocity()
    raise ValueError(f"unknown transition {name!r}; choose 'simulator' or 'constant_velocity'")
