"""Typed configuration of a crowd simulation: the only home of its defaults.

Unknown keys and bad values raise `pydantic.ValidationError` naming the field; presets (YAML in
`crowdnav/presets`) and the CLI only override these.
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, PositiveFloat, PositiveInt, SerializeAsAny, field_validator, model_validator

from crowdnav.sim.registry import ComponentConfig
from crowdnav.sim.rewards import REWARDS, CrowdNavRewardConfig
from crowdnav.sim.termination import TERMINATIONS, CrowdNavTerminationConfig


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class ORCAConfig(ComponentConfig):
    """ORCA humans (RVO2 parameters; distances in metres, horizons in seconds)."""

    type: Literal["orca"] = "orca"
    neighbor_dist: PositiveFloat = 10.0
    max_neighbors: PositiveInt = 10
    time_horizon: PositiveFloat = 5.0
    time_horizon_obst: PositiveFloat = 5.0
    radius_margin: float = Field(0.01, ge=0.0)


class SocialForceConfig(ComponentConfig):
    """Social force (Helbing & Molnár 1995) with walking groups (Moussaïd et al. 2010).

    Forces in m/s² per unit mass; distances in metres; times in seconds.
    """

    type: Literal["social_force"] = "social_force"
    relaxation_time: PositiveFloat = 0.5  # tau: how fast walkers reach their desired velocity
    repulsion_strength: PositiveFloat = 2.1  # V0 of the elliptical human-human potential
    repulsion_range: PositiveFloat = 0.3  # sigma
    step_time: PositiveFloat = 2.0  # delta t of the elliptical potential's step
    interaction_range: PositiveFloat = 4.0  # pairs farther apart are skipped (force < 1e-3 m/s² at 1 m/s)
    wall_strength: PositiveFloat = 10.0  # U0
    wall_range: PositiveFloat = 0.2  # R
    fov_half_angle: float = Field(100.0, gt=0.0, le=180.0)  # degrees
    out_of_view_factor: float = Field(0.5, ge=0.0, le=1.0)
    max_speed_factor: PositiveFloat = 1.3  # speed cap = factor * v_pref
    group_gaze: float = Field(4.0, ge=0.0)  # beta1
    group_cohesion: float = Field(3.0, ge=0.0)  # beta2
    group_repulsion: float = Field(1.0, ge=0.0)  # beta3
    group_repulsion_dist: PositiveFloat = 0.55
    group_vision_half_angle: float = Field(90.0, gt=0.0, le=180.0)  # degrees


class LinearConfig(ComponentConfig):
    """Humans keep walking at v_pref straight toward their goals, ignoring everyone."""

    type: Literal["linear"] = "linear"


class StaticConfig(ComponentConfig):
    """Humans stand still."""

    type: Literal["static"] = "static"


HumanModelConfig = ComponentConfig  # a section registered in crowdnav.sim.humans.HUMAN_MODELS


class ScenarioConfig(_Strict):
    """Which episodes are drawn. Sizes in metres, speeds in m/s."""

    name: str = "circle_crossing"  # a scenario registered in crowdnav.sim.scenarios.SCENARIOS
    num_humans: int = Field(5, ge=0)
    circle_radius: PositiveFloat = 4.0
    square_width: PositiveFloat = 10.0
    human_radius: PositiveFloat = 0.3
    human_v_pref: PositiveFloat = 1.0
    randomize_attributes: bool = False  # v_pref ~ U(0.5, 1.5), radius ~ U(0.3, 0.5), as CrowdNav
    spawn_clearance: float = Field(0.2, ge=0.0)  # extra gap between sampled starts and goals
    num_groups: int = Field(2, ge=0)  # group_crossing: groups of 2-4 among num_humans
    corridor_length: PositiveFloat = 14.0
    corridor_width: PositiveFloat = 4.0

    @field_validator("name")
    @classmethod
    def _registered(cls, name: str) -> str:
        from crowdnav.sim.scenarios import SCENARIOS  # late: scenarios import this module

        return SCENARIOS.check(name)


class RobotConfig(_Strict):
    radius: PositiveFloat = 0.3
    v_pref: PositiveFloat = 1.0
    visible: bool = False  # do humans react to the robot
    kinematics: str = "holonomic"  # registered in crowdnav.sim.kinematics.KINEMATICS

    @field_validator("kinematics")
    @classmethod
    def _registered(cls, name: str) -> str:
        from crowdnav.sim.kinematics import KINEMATICS

        return KINEMATICS.check(name)


class SplitConfig(_Strict):
    """Disjoint seed ranges: validation [0, val), test [val, val + test), train after that."""

    val: PositiveInt = 100
    test: PositiveInt = 500


def check_time_step_fits(time_step: float, time_limit: float | None) -> None:
    if time_limit is not None and time_step > time_limit:
        raise ValueError(f"time_step={time_step} s is longer than time_limit={time_limit} s: "
                         "an episode must last at least one step")


class SimConfig(_Strict):
    """One crowd-navigation setting. Times in seconds."""

    time_step: PositiveFloat = 0.25
    time_limit: PositiveFloat | None = 24.0  # exact: an episode lasts at most this long
    gamma: float = Field(0.9, gt=0.0, le=1.0)  # discount per second at v_pref, gamma ** (dt * v_pref)
    scenario: ScenarioConfig = ScenarioConfig()
    human_model: SerializeAsAny[HumanModelConfig] = ORCAConfig()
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

    @field_validator("human_model", mode="before")
    @classmethod
    def _human_model(cls, value: Any) -> ComponentConfig:
        from crowdnav.sim.humans import HUMAN_MODELS  # late: human models import this module

        return HUMAN_MODELS.parse(value)

    @field_validator("reward", mode="before")
    @classmethod
    def _reward(cls, value: Any) -> ComponentConfig:
        return REWARDS.parse(value, default="crowdnav")

    @field_validator("termination", mode="before")
    @classmethod
    def _termination(cls, value: Any) -> ComponentConfig:
        return TERMINATIONS.parse(value, default="crowdnav")
