"""How a lookahead planner predicts the humans one step ahead (a TransitionModel), by name.

Humans choose their velocities from the state at the start of a step, before the robot's action
is applied, so their next state is the same for every candidate action: one prediction per env
serves all 81 lookaheads.

- `constant_velocity`: each human keeps its current velocity (needs only the observation).
- `simulator`: the humans' true next step, read from the privileged observation key that an env
  made with `privileged=True` publishes. This is CrowdNav's `query_env = true`, the setting of
  the published results: privileged, since a real robot cannot know how people will move.
- `learned`: a network that predicts each human's next velocity from what the robot observes
  (`crowdnav.policies.learned_predictor`; one ships with the package).

Predictors register in `PREDICTORS` like every other component; a factory takes its config
section and the setting the planner acts in.
"""

from __future__ import annotations

from typing import Any, Literal, Protocol

import numpy as np

from crowdnav.envs.observation import HUMAN, PRIVILEGED_KEY, humans_after_step
from crowdnav.sim.config import SimConfig
from crowdnav.sim.registry import ComponentConfig, Registry, plain_config


class TransitionModel(Protocol):
    """How a lookahead planner predicts the humans' next state for every candidate action."""

    name: str
    privileged: bool  # needs the env's privileged observation

    def next_humans(self, obs: dict[str, np.ndarray], time_step: float) -> np.ndarray:
        """The observed humans (E, N, 5: px, py, vx, vy, radius) one step later (padding as given)."""
        ...


PREDICTORS: Registry[TransitionModel] = Registry("predictor")  # factories take (config, SimConfig)


class ConstantVelocity:
    """Every human keeps its current velocity for the step."""

    name = "constant_velocity"
    privileged = False

    def next_humans(self, obs: dict[str, np.ndarray], time_step: float) -> np.ndarray:
        """The humans moved one step at their current velocity."""
        humans = obs["humans"].copy()
        humans[..., HUMAN.position] += humans[..., HUMAN.velocity] * time_step
        return humans


class SimulatorStep:
    """The humans' next step as the simulator will take it (`human_next_velocity` in the observation)."""

    name = "simulator"
    privileged = True

    def next_humans(self, obs: dict[str, np.ndarray], time_step: float) -> np.ndarray:
        """The humans moved one step at the velocity the simulator planned for them."""
        if PRIVILEGED_KEY not in obs:
            raise ValueError(f"the simulator lookahead reads {PRIVILEGED_KEY!r} from the observation: make the env "
                             "with privileged=True (or use transition='constant_velocity')")
        return humans_after_step(obs["humans"], obs[PRIVILEGED_KEY], time_step)


class LearnedPredictorConfig(ComponentConfig):
    """A trained next-velocity network; `model` is its file (default: the one shipped)."""

    type: Literal["learned"] = "learned"
    model: str | None = None


PREDICTORS.register(plain_config("constant_velocity", ConstantVelocity.__doc__))(lambda config, setting: ConstantVelocity())
PREDICTORS.register(plain_config("simulator", SimulatorStep.__doc__))(lambda config, setting: SimulatorStep())


@PREDICTORS.register(LearnedPredictorConfig)
def _learned(config: LearnedPredictorConfig, setting: SimConfig | None) -> TransitionModel:
    from crowdnav.policies.learned_predictor import load_predictor  # torch only where a network predicts

    if setting is None:
        raise ValueError("the learned predictor needs the setting it predicts in (whether the humans see the robot)")
    return load_predictor(config.model, robot_visible=setting.robot.visible)


def make_transition(name: str | dict[str, Any] | ComponentConfig | TransitionModel,
                    setting: SimConfig | None = None) -> TransitionModel:
    """The predictor `name` names (a name, a config section or a predictor itself) for planners
    acting in `setting`."""
    if hasattr(name, "next_humans"):
        return name  # type: ignore[return-value]
    return PREDICTORS.build(name, setting)
