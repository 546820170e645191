"""Typed configuration of a crowd simulation: the setting, assembled from the sections its
components own (each component's module defines its section's model and defaults).

Unknown keys and bad values raise `pydantic.ValidationError` naming the field; presets (YAML in
`crowdnav/presets`) and the CLI only override these.
"""

from __future__ import annotations

from typing import Any

from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    PositiveFloat,
    PositiveInt,
    SerializeAsAny,
    field_validator,
    model_validator,
)

from crowdnav.sim.humans import HUMAN_MODELS, ORCAConfig
from crowdnav.sim.kinematics import KINEMATICS
from crowdnav.sim.registry import ComponentConfig, Registry
from crowdnav.sim.rewards import REWARDS, CrowdNavRewardConfig
from crowdnav.sim.robot import RobotConfig
from crowdnav.sim.scenarios import SCENARIOS, CircleCrossingConfig
from crowdnav.sim.termination import TERMINATIONS, CrowdNavTerminationConfig


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class SplitConfig(_Strict):
    """Disjoint seed ranges: validation [0, val), test [val, val + test), train after that."""

    val: PositiveInt = 100
    test: PositiveInt = 500


def check_time_step_fits(time_step: float, time_limit: float | None) -> None:
    """Refuse a time step longer than the time limit."""
    if time_limit is not None and time_step > time_limit:
        raise ValueError(f"time_step={time_step} s is longer than time_limit={time_limit} s: "
                         "an episode must last at least one step")


class SimConfig(_Strict):
    """One crowd-navigation setting. Times in seconds."""

    time_step: PositiveFloat = 0.25
    time_limit: PositiveFloat | None = 24.0  # exact: an episode lasts at most this long
    gamma: float = Field(0.9, gt=0.0, le=1.0)  # discount per second at v_pref, gamma ** (dt * v_pref)
    scenario: SerializeAsAny[ComponentConfig] = CircleCrossingConfig()
    human_model: SerializeAsAny[ComponentConfig] = ORCAConfig()
    robot: RobotConfig = RobotConfig()
    reward: SerializeAsAny[ComponentConfig] = CrowdNavRewardConfig()
    termination: SerializeAsAny[ComponentConfig] = CrowdNavTerminationConfig()
    discomfort_dist: float = Field(0.2, ge=0.0)  # metres: the metrics' "in danger" gap (CrowdNav's 0.2 m)
    splits: SplitConfig = SplitConfig()
    humans_regoal: bool = False  # a human who reaches its goal is given a new one

    @model_validator(mode="after")
    def _time_step_fits(self) -> SimConfig:
        check_time_step_fits(self.time_step, self.time_limit)
        return self

    @field_validator("scenario", mode="before")
    @classmethod
    def _scenario(cls, value: Any) -> ComponentConfig:
        if isinstance(value, dict) and "name" in value:
            raise ValueError(f"a scenario is named by 'type' now, not 'name': scenario: {{type: {value['name']}, ...}} "
                             "(--set scenario.type=...)")
        return SCENARIOS.parse(value)

    @field_validator("human_model", mode="before")
    @classmethod
    def _human_model(cls, value: Any) -> ComponentConfig:
        return HUMAN_MODELS.parse(value)

    @field_validator("reward", mode="before")
    @classmethod
    def _reward(cls, value: Any) -> ComponentConfig:
        return REWARDS.parse(value)

    @field_validator("termination", mode="before")
    @classmethod
    def _termination(cls, value: Any) -> ComponentConfig:
        return TERMINATIONS.parse(value)


# The setting's component sections, by their dotted key, and the registry each one names.
SECTIONS: dict[str, Registry[Any]] = {"scenario": SCENARIOS, "human_model": HUMAN_MODELS, "reward": REWARDS,
                                      "termination": TERMINATIONS, "robot.kinematics": KINEMATICS}
