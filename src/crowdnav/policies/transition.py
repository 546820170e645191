"""How a lookahead planner predicts the humans one step ahead (a TransitionModel).

Humans choose their velocities from the state at the start of a step, before the robot's action
is applied, so their next state is the same for every candidate action: one prediction per env
serves all 81 lookaheads.

- `ConstantVelocity`: each human keeps its current velocity (needs only the observation).
- `SimulatorStep`: the humans' true next step, read from the privileged observation key that an
  env made with `privileged=True` publishes. This is CrowdNav's `query_env = true`, the setting of
  the published results: privileged, since a real robot cannot know how people will move.
"""

from __future__ import annotations

from typing import Literal, Protocol

import numpy as np

from crowdnav.envs.observation import HUMAN, PRIVILEGED_KEY

TransitionName = Literal["simulator", "constant_velocity"]


class TransitionModel(Protocol):
    """How a lookahead planner predicts the humans' next state for every candidate action."""

    privileged: bool  # needs the env's privileged observation

    def next_humans(self, obs: dict[str, np.ndarray], time_step: float) -> np.ndarray:
        """The observed humans (E, N, 5: px, py, vx, vy, radius) one step later."""
        ...


class ConstantVelocity:
    """Every human keeps its current velocity for the step."""

    name: TransitionName = "constant_velocity"
    privileged = False

    def next_humans(self, obs: dict[str, np.ndarray], time_step: float) -> np.ndarray:
        humans = obs["humans"].copy()
        humans[..., HUMAN.position] += humans[..., HUMAN.velocity] * time_step
        return humans


class SimulatorStep:
    """The humans' next step as the simulator will take it (`human_next_velocity` in the observation)."""

    name: TransitionName = "simulator"
    privileged = True

    def next_humans(self, obs: dict[str, np.ndarray], time_step: float) -> np.ndarray:
        if PRIVILEGED_KEY not in obs:
            raise ValueError(f"the simulator lookahead reads {PRIVILEGED_KEY!r} from the observation: make the env "
                             "with privileged=True (or use transition='constant_velocity')")
        velocity = obs[PRIVILEGED_KEY]
        humans = obs["humans"].copy()
        humans[..., HUMAN.position] += velocity * time_step
        humans[..., HUMAN.velocity] = velocity
        return humans


TRANSITIONS: dict[str, type[ConstantVelocity] | type[SimulatorStep]] = {
    "simulator": SimulatorStep, "constant_velocity": ConstantVelocity}


def make_transition(name: TransitionName) -> TransitionModel:
    if name not in TRANSITIONS:
        raise ValueError(f"unknown transition {name!r}; choose one of {sorted(TRANSITIONS)}")
    return TRANSITIONS[name]()
