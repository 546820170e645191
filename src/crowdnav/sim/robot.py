"""The robot's configuration: its body, whether humans see it, and its kinematics section."""

from __future__ import annotations

from typing import Any

from pydantic import (
    BaseModel,
    ConfigDict,
    PositiveFloat,
    SerializeAsAny,
    field_validator,
)

from crowdnav.sim.kinematics import KINEMATICS, HolonomicConfig
from crowdnav.sim.registry import ComponentConfig


class RobotConfig(BaseModel):
    """Radius in metres, preferred (and top) speed in m/s."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    radius: PositiveFloat = 0.3
    v_pref: PositiveFloat = 1.0
    visible: bool = False  # do humans react to the robot
    kinematics: SerializeAsAny[ComponentConfig] = HolonomicConfig(type="holonomic")  # registered in KINEMATICS

    @field_validator("kinematics", mode="before")
    @classmethod
    def _kinematics(cls, value: Any) -> ComponentConfig:
        return KINEMATICS.parse(value)
