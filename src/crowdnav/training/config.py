"""Typed configuration of value-network training; presets `paper`, `fast`, `fresh`, `group` and `smoke`."""

from __future__ import annotations

from typing import Any, Literal

from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    PositiveFloat,
    PositiveInt,
    ValidationError,
    field_validator,
    model_validator,
)

from crowdnav.policies.features import MapLayout
from crowdnav.policies.transition import PREDICTORS
from crowdnav.presets import ConfigError, apply_overrides


class TrainConfig(BaseModel):
    """CrowdNav's recipe (Chen et al. 2019) as defaults: imitation of ORCA, then TD learning.

    Episode counts are episodes; learning rates per SGD step (momentum 0.9); times in seconds.
    """

    model_config = ConfigDict(extra="forbid", frozen=True)

    policy: Literal["cadrl", "lstm_rl", "sarl", "lm_sarl"] = "sarl"
    env_preset: str = "crowdnav"
    env_overrides: dict[str, Any] = {}
    train_humans: int | None = Field(None, ge=1)  # CADRL trains against one human, as CrowdNav
    seed: int = 0
    il_episodes: int = Field(3000, ge=0)
    il_epochs: int = Field(50, ge=0)
    il_learning_rate: PositiveFloat = 0.01
    il_safety_space: float = Field(0.15, ge=0.0)  # the ORCA demonstrator's extra radius, metres
    # How the planner predicts the humans: CrowdNav's query_env (the simulator's true step) or
    # constant velocity; the model keeps it, and evaluation uses the same by default.
    lookahead: str = "simulator"  # a registered predictor (crowdnav.policies.transition.PREDICTORS)
    # LM-SARL's local maps: channels kept apart (as the paper describes) or laid out as CrowdNav's
    # code does (see crowdnav.policies.features.local_maps).
    local_map_layout: MapLayout = "channels"
    rl_episodes: int = Field(10000, ge=0)
    rl_learning_rate: PositiveFloat = 0.001
    batch_size: PositiveInt = 100
    batches_per_episode: int = Field(100, ge=0)
    capacity: PositiveInt = 100_000
    # False: CrowdNav's TD targets, computed once when an episode is stored, with the target
    # network of that moment. True: recomputed with the current target network each time a sample
    # is drawn (as DQN does), so old samples never train toward stale values.
    fresh_targets: bool = False
    epsilon_start: float = Field(0.5, ge=0.0, le=1.0)
    epsilon_end: float = Field(0.1, ge=0.0, le=1.0)
    epsilon_decay_episodes: PositiveInt = 4000
    target_update_episodes: PositiveInt = 50
    val_every_episodes: PositiveInt = 1000
    val_episodes: PositiveInt = 100
    envs: PositiveInt = 10  # episodes played in lockstep per rollout
    checkpoint_every_episodes: PositiveInt = 500
    # Torch's intra-op threads while training. Results depend on it (float sums split differently),
    # and one thread is also the fastest on a loaded 2-core machine; every documented run used 1.
    torch_threads: PositiveInt = 1

    @field_validator("lookahead")
    @classmethod
    def _known_predictor(cls, name: str) -> str:
        return PREDICTORS.check(name)

    @model_validator(mode="after")
    def _map_layout_needs_maps(self) -> TrainConfig:
        if self.local_map_layout != "channels" and self.policy != "lm_sarl":
            raise ValueError(f"local_map_layout applies to lm_sarl only, not {self.policy}")
        return self

    def network_options(self) -> dict[str, Any]:
        """The keywords of `make_network` for this run's network."""
        return {"local_map": self.local_map_layout} if self.policy == "lm_sarl" else {}


TRAIN_PRESETS: dict[str, dict[str, Any]] = {
    "paper": {},
    # Fewer, larger-batch updates on the same number of episodes; see RESULTS.md for what it reaches.
    "fast": {"il_epochs": 10, "rl_episodes": 5000, "batches_per_episode": 10, "envs": 25,
             "val_every_episodes": 500, "epsilon_decay_episodes": 2000},
    # The paper's 100 updates per episode on a fifth of its episodes, with TD targets recomputed
    # at every draw (fresh_targets) so that learning needs fewer episodes; see RESULTS.md.
    "fresh": {"il_epochs": 20, "rl_episodes": 2000, "fresh_targets": True, "epsilon_decay_episodes": 1000,
              "val_every_episodes": 250},
    # `fresh` in the strict group setting, an intrusion into a group's space paid as a collision is:
    # a value baseline that knows the rules it is tested by.
    "group": {"il_epochs": 20, "rl_episodes": 2000, "fresh_targets": True, "epsilon_decay_episodes": 1000,
              "val_every_episodes": 250, "env_preset": "group_strict",
              "env_overrides": {"reward": {"type": "crowdnav", "failure": -0.25}}},
    # Seconds-long run for tests and smoke checks.
    "smoke": {"il_episodes": 20, "il_epochs": 2, "rl_episodes": 20, "batches_per_episode": 2, "envs": 10,
              "val_every_episodes": 10, "val_episodes": 10, "target_update_episodes": 10,
              "checkpoint_every_episodes": 10, "epsilon_decay_episodes": 20},
}


def load_train_config(preset: str, policy: str, overrides: dict[str, Any] | None = None) -> TrainConfig:
    """A value-network training config: the preset's fields, `policy` and dotted-key `overrides`, checked."""
    if preset not in TRAIN_PRESETS:
        raise ConfigError(f"unknown training preset {preset!r}; choose one of {sorted(TRAIN_PRESETS)}")
    data: dict[str, Any] = {"policy": policy, **TRAIN_PRESETS[preset]}
    if policy == "cadrl":
        data["train_humans"] = 1
    data = apply_overrides(data, overrides or {})
    try:
        return TrainConfig.model_validate(data)
    except ValidationError as err:
        lines = [f"  {'.'.join(str(p) for p in e['loc'])}: {e['msg']}" for e in err.errors()]
        raise ConfigError(f"invalid training config (preset {preset!r}):\n" + "\n".join(lines)) from None
