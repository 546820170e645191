"""PPO through Stable-Baselines3 on the batched env, with curricula of environment stages.

Read top to bottom: `train_ppo` builds the SB3 VecEnv over `CrowdNavVectorEnv` (one batched
kernel step for all envs), the actor-critic with the attention extractor over humans (`ppo`) or
over the reduced group state (`ppo_group`), and one callback that, after each rollout, advances the
curriculum, validates on the target setting (keeping the best model as model.pt), logs
metrics.csv. The checkpoint is written once the rollout's update is done (at the next rollout's
start, or the end): then the policy, the optimizer, torch's and NumPy's generators (action
sampling, minibatch order) and the envs are exactly what the next rollout starts from, so a
resumed run is the uninterrupted one.
"""

from __future__ import annotations

import json
import logging
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any, Literal, cast

import gymnasium as gym
import numpy as np
import torch
import yaml
from pydantic import BaseModel, ConfigDict, Field, PositiveFloat, PositiveInt, ValidationError, model_validator
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.policies import MultiInputActorCriticPolicy
from tqdm.auto import tqdm

import crowdnav
from crowdnav.atomic_files import write_text_atomic
from crowdnav.envs.rollout import run_episodes
from crowdnav.envs.sb3 import SB3VecEnv
from crowdnav.policies.model_files import MODEL_FILE, ModelFileError, pretrained_path, read_model_file, save_atomic
from crowdnav.policies.networks.attention_extractor import AttentionExtractor
from crowdnav.policies.ppo_policy import PPO_POLICIES, PPORobot
from crowdnav.presets import ConfigError, apply_overrides, load_preset
from crowdnav.sim.config import SimConfig
from crowdnav.sim.metrics import episode_metrics
from crowdnav.sim.splits import case_seed
from crowdnav.training.checkpoint import read_checkpoint
from crowdnav.training.divergence import check_finite
from crowdnav.training.imitation import ImitationConfig, clone, concatenated, load_or_collect
from crowdnav.training.run_log import RunLog, validation_score

log = logging.getLogger(__name__)
CHECKPOINT_FILE = "checkpoint.pt"  # policy, optimizer, generators and envs: all an exact resume needs
STATE_FILE = "checkpoint.json"  # a readable copy of where the run stands: steps, stage, best score
PPO_LOG_FIELDS = ["phase", "steps", "stage", "val_success", "val_collision", "val_intrusion", "val_timeout",
                  "val_time_to_goal", "val_return", "stage_success", "seconds"]


class CurriculumStage(BaseModel):
    """A setting played before the run's target setting, and when to move on from it."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    name: str
    env_overrides: dict[str, Any] = {}  # on top of the run's env_preset and env_overrides
    max_steps: PositiveInt | None = None  # move on after this many env steps in the stage
    promote_success: float | None = Field(None, gt=0.0, le=1.0)  # ... or once validation in it reaches this

    @model_validator(mode="after")
    def _ends(self) -> CurriculumStage:
        if self.max_steps is None and self.promote_success is None:
            raise ValueError(f"curriculum stage {self.name!r} would never end: give max_steps, promote_success or both")
        return self


class PPOConfig(BaseModel):
    """PPO on a crowdnav setting. Steps are env steps (all envs counted); times in seconds."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    policy: Literal["ppo", "ppo_group"] = "ppo_group"
    env_preset: str = "group_strict"  # the target setting: validation and the final stage
    env_overrides: dict[str, Any] = {}
    reward: dict[str, Any] = {"type": "progress"}  # the training reward (validation reports the preset's)
    action_type: Literal["discrete", "continuous"] = "discrete"
    seed: int = 0
    num_envs: PositiveInt = 64
    total_steps: PositiveInt = 1_500_000
    n_steps: PositiveInt = 64  # rollout length per env between updates (64 x 64 = 4096 steps per update)
    batch_size: PositiveInt = 1024
    n_epochs: PositiveInt = 4
    learning_rate: PositiveFloat = 3e-4
    learning_rate_final: PositiveFloat | None = None  # falls linearly to this over the run; None: constant
    gamma: float = Field(0.99, gt=0.0, le=1.0)  # per step
    gae_lambda: float = Field(0.95, ge=0.0, le=1.0)
    clip_range: PositiveFloat = 0.2
    ent_coef: float = Field(0.01, ge=0.0)
    net_arch: list[PositiveInt] = [64, 64]
    val_every_steps: PositiveInt = 100_000
    val_episodes: PositiveInt = 100
    curriculum: list[CurriculumStage] = []
    torch_threads: PositiveInt = 1  # 2 threads on a loaded 2-core machine are far slower than 1
    # Start from trained weights instead of random ones: a model file or training directory of the
    # same policy, or "pretrained" for the shipped model (fine-tuning, e.g. to other crowd sizes).
    init_model: str | None = None
    # Before PPO, clone the privileged ceiling's choices on the first stage into the actor (DAgger
    # rounds, crowdnav.training.imitation).
    imitation: ImitationConfig | None = None

    @model_validator(mode="after")
    def _rollout_fits(self) -> PPOConfig:
        rollout = self.num_envs * self.n_steps
        if rollout > self.total_steps:
            raise ValueError(f"one rollout (num_envs={self.num_envs} x n_steps={self.n_steps} = {rollout} steps) is "
                             f"longer than the whole run (total_steps={self.total_steps}): use fewer envs or more steps")
        return self

    @model_validator(mode="after")
    def _imitation_acts_on_the_lattice(self) -> PPOConfig:
        if self.imitation is not None and self.action_type != "discrete":
            raise ValueError("imitation clones the ceiling's lattice actions: it needs action_type 'discrete'")
        return self

    @property
    def observation(self) -> str:
        """The observation the policy reads."""
        return PPO_POLICIES[self.policy]

    def target_setting(self) -> SimConfig:
        """The setting the run validates on (and trains on in its last stage)."""
        return load_preset(self.env_preset, self.env_overrides)

    def stage_setting(self, stage: int) -> SimConfig:
        """Setting of stage `stage` (len(curriculum) is the target), with the training reward."""
        overrides = dict(self.env_overrides)
        if stage < len(self.curriculum):
            overrides.update(self.curriculum[stage].env_overrides)
        overrides["reward"] = self.reward
        return load_preset(self.env_preset, overrides)


RELAXED = {"termination": {"type": "groups", "intrusion": "ignore"}}
PPO_PRESETS: dict[str, dict[str, Any]] = {
    "default": {},
    # Relaxed (intrusions only measured) for the first half of the steps, then strict.
    "curriculum": {"curriculum": [{"name": "relaxed", "env_overrides": RELAXED, "max_steps": 750_000}]},
    # Across crowd sizes (0-50 humans drawn per episode), longer, larger rollouts, a falling rate,
    # validation on 240 cases of every size.
    "density": {"env_preset": "group_strict_ladder", "num_envs": 128, "n_steps": 128, "batch_size": 4096,
                "total_steps": 5_000_000, "learning_rate_final": 3e-5, "val_every_steps": 250_000,
                "val_episodes": 240},
    # The shipped model (trained at 10 humans) fine-tuned across crowd sizes at a lower rate.
    "density_finetune": {"env_preset": "group_strict_ladder", "init_model": "pretrained", "num_envs": 128,
                         "n_steps": 128, "batch_size": 4096, "total_steps": 3_000_000, "learning_rate": 1e-4,
                         "learning_rate_final": 1e-5, "val_every_steps": 250_000, "val_episodes": 240},
    # The ceiling's choices across crowd sizes cloned first (three DAgger rounds), then PPO at a low rate
    # with collisions and intrusions penalised above the progress of a whole crossing, and a cost of
    # time (a detour that avoids the crowd is not free). RESULTS.md has the variants tried against it.
    "density_imitation": {"env_preset": "group_strict_ladder", "num_envs": 128,
                          "imitation": {"steps": 32_768, "rounds": 3, "temperature": 0.1},
                          "n_steps": 128, "batch_size": 4096, "total_steps": 2_000_000, "learning_rate": 5e-5,
                          "learning_rate_final": 5e-6,
                          "reward": {"type": "progress", "c_coll": 15, "c_group": 15, "c_time": 0.2},
                          "val_every_steps": 131_072, "val_episodes": 240},
    "smoke": {"num_envs": 8, "total_steps": 2048, "n_steps": 64, "batch_size": 256, "n_epochs": 2,
              "val_every_steps": 1024, "val_episodes": 10},
}


def load_ppo_config(preset: str, policy: str, overrides: dict[str, Any] | None = None) -> PPOConfig:
    """A PPO config: the preset's fields, `policy` and dotted-key `overrides`, checked with every stage's setting."""
    if preset not in PPO_PRESETS:
        raise ConfigError(f"unknown PPO preset {preset!r}; choose one of {sorted(PPO_PRESETS)}")
    data = apply_overrides({"policy": policy, **PPO_PRESETS[preset]}, overrides or {})
    try:
        config = PPOConfig.model_validate(data)
        target = config.target_setting()
        if config.val_episodes > target.splits.val:
            raise ConfigError(f"val_episodes={config.val_episodes} exceed the {config.env_preset} setting's "
                              f"{target.splits.val} validation cases (its splits.val)")
        for stage in range(len(config.curriculum) + 1):
            config.stage_setting(stage)
    except ValidationError as err:
        lines = [f"  {'.'.join(str(p) for p in e['loc'])}: {e['msg']}" for e in err.errors()]
        raise ConfigError(f"invalid PPO config (preset {preset!r}):\n" + "\n".join(lines)) from None
    return config


def validate(robot: PPORobot, setting: SimConfig, episodes: int) -> dict[str, float]:
    """The greedy policy on the first `episodes` validation cases of `setting`."""
    seeds = [case_seed(setting.splits, "val", k) for k in range(episodes)]
    records = run_episodes(setting, lambda: robot, seeds, batch_size=episodes, progress=False)
    metrics = [episode_metrics(r, setting.gamma, setting.discomfort_dist) for r in records]
    times = [m.time for m in metrics if m.outcome == "success"]

    def share(outcome: str) -> float:
        return sum(m.outcome == outcome for m in metrics) / len(metrics)

    return {"val_success": share("success"), "val_collision": share("collision"),
            "val_intrusion": sum(m.intrusions > 0 for m in metrics) / len(metrics), "val_timeout": share("timeout"),
            "val_time_to_goal": float(np.mean(times)) if times else float("nan"),
            "val_return": float(np.mean([m.discounted_return for m in metrics]))}


class RunState(BaseModel):
    """Where a PPO run stands: what a resume needs besides the checkpoint's tensors."""

    steps: int = 0
    stage: int = 0
    stage_start: int = 0  # steps when the current stage began
    best: float = -float("inf")
    seconds: float = 0.0
    next_val: int = 0


def model_info(model: PPO, config: PPOConfig, extra: dict[str, Any]) -> dict[str, Any]:
    """What a PPO model file records beside its weights: spaces, actions, architecture, config and `extra`."""
    obs_space = model.observation_space
    assert isinstance(obs_space, gym.spaces.Dict)
    n = int(model.action_space.n) if isinstance(model.action_space, gym.spaces.Discrete) else 0
    return {"observation_shapes": {k: list(v.shape or ()) for k, v in obs_space.spaces.items()}, "actions": n,
            "net_arch": list(config.net_arch), "ppo_config": config.model_dump(mode="json"), **extra}


class RunCallback(BaseCallback):
    """After each rollout: curriculum, validation, best model, metrics row, checkpoint; a progress bar."""

    def __init__(self, config: PPOConfig, out: Path, venv: SB3VecEnv, state: RunState, run_log: RunLog,
                 progress: bool) -> None:
        super().__init__()
        self.config, self.out, self.venv, self.state, self.run_log = config, out, venv, state, run_log
        self.bar = tqdm(total=config.total_steps, initial=state.steps, desc="PPO steps", unit="step",
                        disable=not progress)
        self.clock = time.perf_counter()
        self.pending = False  # a rollout ended: checkpoint once its update is done

    def _on_step(self) -> bool:
        self.bar.update(self.venv.num_envs)
        return True

    @property
    def ppo(self) -> PPO:
        """The SB3 model the callback serves."""
        return cast(PPO, self.model)

    def robot(self) -> PPORobot:
        """The current policy as a crowdnav robot."""
        policy = cast(MultiInputActorCriticPolicy, self.model.policy)
        return PPORobot(policy, self.config.observation, self.config.target_setting().robot.v_pref,
                        self.config.action_type == "discrete")

    def _on_rollout_end(self) -> None:
        c, s = self.config, self.state
        s.steps = int(self.model.num_timesteps)
        s.seconds += time.perf_counter() - self.clock
        self.clock = time.perf_counter()
        if s.steps < s.next_val and s.steps < c.total_steps:
            return
        s.next_val = s.steps + c.val_every_steps
        row = self.validate_and_keep("ppo")
        stage = self.current_stage()
        promote = stage is not None and stage.max_steps is not None and s.steps - s.stage_start >= stage.max_steps
        if stage is not None and stage.promote_success is not None:
            promote |= row["stage_success"] >= stage.promote_success
        if promote:
            self.advance()
        self.pending = True
        self.clock = time.perf_counter()

    def validate_and_keep(self, phase: str, extra: dict[str, Any] | None = None) -> dict[str, Any]:
        """Validate the current policy, keep it as model.pt if it is the best so far, log the row."""
        c, s = self.config, self.state
        row: dict[str, Any] = {"phase": phase, "steps": s.steps, "stage": self.stage_name()}
        row |= validate(self.robot(), c.target_setting(), c.val_episodes)
        stage = self.current_stage()
        if stage is not None and stage.promote_success is not None:
            in_stage = validate(self.robot(), c.stage_setting(s.stage).model_copy(
                update={"reward": c.target_setting().reward}), c.val_episodes)
            row["stage_success"] = in_stage["val_success"]
        check_finite(self.model.policy)
        score = validation_score(row)
        if score > s.best:
            s.best = score
            info = {k: v for k, v in row.items() if k != "phase"} | (extra or {})
            save_atomic({"policy": c.policy, "state_dict": on_cpu(self.model.policy.state_dict()),
                         "info": model_info(self.ppo, c, info)}, self.out / MODEL_FILE)
        row["seconds"] = round(s.seconds, 1)
        self.run_log.append(row)
        self.bar.set_postfix(val_success=row["val_success"], stage=row["stage"])
        return row

    def _on_rollout_start(self) -> None:
        if self.pending:
            self.save_checkpoint()

    def current_stage(self) -> CurriculumStage | None:
        """The curriculum stage the run is in (None once at the target)."""
        s, c = self.state, self.config
        return c.curriculum[s.stage] if s.stage < len(c.curriculum) else None

    def stage_name(self) -> str:
        """The current stage's name ('target' after the curriculum)."""
        stage = self.current_stage()
        return stage.name if stage is not None else "target"

    def advance(self) -> None:
        """Move the running env to the next stage; episodes in flight end with the rollout."""
        s = self.state
        s.stage, s.stage_start = s.stage + 1, s.steps
        log.info("curriculum: stage %s from step %d", self.stage_name(), s.steps)
        self.venv.env.set_config(self.config.stage_setting(s.stage))
        self.model._last_obs = self.venv.reset()
        self.model._last_episode_starts = np.ones(self.venv.num_envs, dtype=bool)

    def save_checkpoint(self) -> None:
        """Write the checkpoint and its readable state."""
        self.pending = False
        save_atomic(checkpoint_state(self.ppo, self.venv, self.state), self.out / CHECKPOINT_FILE)
        write_text_atomic(self.out / STATE_FILE, self.state.model_dump_json())

    def _on_training_end(self) -> None:
        if self.pending:
            self.save_checkpoint()
        self.bar.close()


def _nested(value: Any, leaf: type, change: Callable[[Any], Any]) -> Any:
    """`value` with `change` applied to each `leaf` inside its nested dicts and lists (as state
    dicts and checkpoints hold them)."""
    if isinstance(value, leaf):
        return change(value)
    if isinstance(value, dict):
        return {k: _nested(v, leaf, change) for k, v in value.items()}
    if isinstance(value, list):
        return [_nested(v, leaf, change) for v in value]
    return value


def on_cpu(value: Any) -> Any:
    """Tensors moved to the CPU, so that a model or checkpoint trained on a GPU loads anywhere."""
    return _nested(value, torch.Tensor, lambda t: t.cpu())


def _tensors(value: Any) -> Any:
    """Arrays as tensors, so that torch's weights_only loader reads them back."""
    return _nested(value, np.ndarray,
                   lambda a: torch.from_numpy(a.astype(np.int64) if a.dtype == np.uint32 else a.copy()))


def _arrays(value: Any) -> Any:
    return _nested(value, torch.Tensor, lambda t: t.numpy())


def checkpoint_state(model: PPO, venv: SB3VecEnv, state: RunState) -> dict[str, Any]:
    """Everything an exact resume needs, as tensors and plain values."""
    numpy_rng = np.random.get_state(legacy=False)  # SB3 draws the minibatch order from it
    return _tensors({
        "run_state": state.model_dump(), "num_timesteps": int(model.num_timesteps),
        "policy": on_cpu(model.policy.state_dict()), "optimizer": on_cpu(model.policy.optimizer.state_dict()),
        "torch_rng": torch.get_rng_state(), "numpy_rng": numpy_rng, "env": venv.env.snapshot(),
        "episode_starts": np.asarray(model._last_episode_starts, dtype=bool),
    })


def resume_model(config: PPOConfig, checkpoint: Path, device: str = "cpu") -> tuple[PPO, SB3VecEnv, RunState]:
    """The model, envs and run state exactly as the checkpoint left them."""
    saved = _arrays(read_checkpoint(checkpoint))
    try:
        state = RunState.model_validate(saved["run_state"])
        venv = make_venv(config, state.stage)
        model = new_model(config, venv, device)
        model.policy.load_state_dict({k: torch.from_numpy(v) for k, v in saved["policy"].items()})
        model.policy.optimizer.load_state_dict(_tensors(saved["optimizer"]))
        venv.env.restore(saved["env"])
        numpy_rng = saved["numpy_rng"]
        numpy_rng["state"]["key"] = numpy_rng["state"]["key"].astype(np.uint32)
        np.random.set_state(numpy_rng)
        torch.set_rng_state(torch.from_numpy(saved["torch_rng"]))
    except (KeyError, TypeError, ValueError, RuntimeError) as err:
        raise ValueError(f"{checkpoint} does not fit this run ({type(err).__name__}: {err}): start it again "
                         "without --resume or in a new --out") from None
    model._last_obs = venv.env.observe()
    model._last_episode_starts = saved["episode_starts"]
    model.num_timesteps = int(saved["num_timesteps"])
    return model, venv, state


def make_venv(config: PPOConfig, stage: int) -> SB3VecEnv:
    """The training envs of curriculum stage `stage`, their spaces sized for every stage's crowd."""
    settings = [config.stage_setting(k) for k in range(len(config.curriculum) + 1)]
    from crowdnav.sim.scenarios import make_scenario

    most = max(make_scenario(s.scenario, s.robot).max_humans for s in settings)  # every stage fits the spaces
    return SB3VecEnv.make(config.num_envs, config=settings[stage], action_type=config.action_type,
                          observation=config.observation, max_humans=most)


def learning_rate(config: PPOConfig) -> float | Callable[[float], float]:
    """The optimiser's rate: constant, or falling linearly to `learning_rate_final` over the run
    (SB3 passes the fraction of the run left, 1 to 0; a resumed run continues the schedule)."""
    start, final = config.learning_rate, config.learning_rate_final
    if final is None:
        return start
    return lambda remaining: final + (start - final) * remaining


def new_model(config: PPOConfig, venv: SB3VecEnv, device: str = "cpu") -> PPO:
    """A fresh SB3 PPO with crowdnav's actor-critic on `venv`."""
    return PPO("MultiInputPolicy", venv, n_steps=config.n_steps, batch_size=config.batch_size,
               n_epochs=config.n_epochs, learning_rate=learning_rate(config), gamma=config.gamma,
               gae_lambda=config.gae_lambda, clip_range=config.clip_range, ent_coef=config.ent_coef,
               seed=config.seed, device=device,
               policy_kwargs={"net_arch": list(config.net_arch), "features_extractor_class": AttentionExtractor,
                              "features_extractor_kwargs": {"entities": config.observation}})


def load_initial_weights(model: PPO, config: PPOConfig) -> None:
    """The weights of `config.init_model` in `model`'s policy (the attention pools any number of
    humans, so a model trained with fewer observed slots fits)."""
    name = config.init_model
    assert name is not None
    path = pretrained_path(config.policy) if name == "pretrained" else Path(name)
    data = read_model_file(path / MODEL_FILE if path.is_dir() else path, config.policy)
    try:
        model.policy.load_state_dict(data["state_dict"])
    except RuntimeError as err:
        raise ModelFileError(f"{path}: its weights do not fit this {config.policy} run (net_arch "
                             f"{config.net_arch}, {config.action_type} actions): {err}") from None


# Fields that act only after the imitation (PPO's updates and its validation): a run that changes
# them clones the same labels.
AFTER_IMITATION = {"total_steps", "n_steps", "batch_size", "n_epochs", "learning_rate", "learning_rate_final",
                   "gae_lambda", "clip_range", "ent_coef", "val_every_steps", "val_episodes"}


def labels_key(config: PPOConfig) -> str:
    """What the ceiling's saved labels depend on, as text: the config without AFTER_IMITATION."""
    return json.dumps(config.model_dump(mode="json", exclude=AFTER_IMITATION), sort_keys=True)


def imitate(model: PPO, venv: SB3VecEnv, config: PPOConfig, out: Path, robot: PPORobot,
            progress: bool) -> dict[str, float]:
    """The imitation rounds before PPO (`crowdnav.training.imitation`): the ceiling drives the first,
    `robot` (the model's policy, cloned so far) the others; returns the last fit's statistics."""
    im = config.imitation
    assert im is not None
    actions = venv.env.actions
    assert actions is not None

    def student(obs: dict[str, np.ndarray]) -> np.ndarray:
        chosen = robot.act(obs)
        return np.argmin(((actions[None] - chosen[:, None]) ** 2).sum(-1), axis=1)

    labels_for = labels_key(config)
    parts, fit = [], {}
    for round_index in range(im.rounds):
        driver = None if round_index == 0 else student
        parts.append(load_or_collect(out, round_index, venv, im, config.gamma, config.seed, driver, labels_for,
                                     progress))
        fit = clone(model.policy, concatenated(parts), im, config.seed + round_index, progress)
        log.info("imitation round %d: %d labels, agreement %.2f", round_index, sum(len(p["target"]) for p in parts),
                 fit["agreement"])
    return fit


def train_ppo(config: PPOConfig, out_dir: str | Path, resume: bool = False, progress: bool = True,
              tensorboard: bool = False, stop_after: int | None = None, device: str = "cpu") -> Path:
    """Train a PPO robot into `out_dir` (model.pt best on validation, checkpoint.pt and its readable
    checkpoint.json, metrics.csv, train_config.yaml) and return the model's path.

    Args:
        resume: continue from the checkpoint (same config): the run goes on exactly as if it had
            not stopped; a run killed before its first checkpoint starts again.
        stop_after: stop after the update of the first rollout past this many steps, as an
            interruption would.
        device: the torch device of the policy's updates ("cpu" or "cuda"; the envs step on the CPU).
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    checkpoint = out / CHECKPOINT_FILE
    for name in (CHECKPOINT_FILE, MODEL_FILE):
        for stale in out.glob(f".{name}.*.tmp"):  # a save cut short by a kill
            stale.unlink()
    if resume and checkpoint.exists():
        written = yaml.safe_load((out / "train_config.yaml").read_text())
        saved = PPOConfig.model_validate(written["ppo_config"])
        if saved.model_copy(update={"total_steps": config.total_steps}) != config:
            raise ValueError("the checkpoint was written with another PPO config; pass the same options "
                             "(only --set total_steps=N may differ, to train a run longer)")
        if config.total_steps != saved.total_steps:  # longer (or shorter): the rate's schedule follows the new length
            written["ppo_config"] = config.model_dump(mode="json")
            write_text_atomic(out / "train_config.yaml", yaml.safe_dump(written, sort_keys=False))
        model, venv, state = resume_model(config, checkpoint, device)
        log.info("resumed %s at %d steps", out, state.steps)
    elif not resume and (checkpoint.exists() or (out / "metrics.csv").exists()):
        raise ValueError(f"{out} already holds a training run: pass --resume to continue it or pick a new --out")
    else:  # a new run, or one killed before its first checkpoint, which starts again
        state = RunState()
        venv = make_venv(config, 0)
        model = new_model(config, venv, device)
        if config.init_model is not None:
            load_initial_weights(model, config)
        write_text_atomic(out / "train_config.yaml", yaml.safe_dump(
            {"crowdnav_version": crowdnav.__version__, "ppo_config": config.model_dump(mode="json"),
             "target_setting": config.target_setting().model_dump(mode="json")}, sort_keys=False))
    run_log = RunLog(out, tensorboard, PPO_LOG_FIELDS, step_field="steps")
    run_log.keep_until(state.steps if state.steps else -1)  # rows after the checkpoint are logged again
    callback = RunCallback(config, out, venv, state, run_log, progress)
    remaining = config.total_steps - state.steps
    if stop_after is not None:
        remaining = min(remaining, max(0, stop_after - state.steps))
    # The cloning too: torch's sums round differently with another thread count, and the run's
    # result must not depend on how many cores the machine has.
    threads = torch.get_num_threads()
    torch.set_num_threads(config.torch_threads)
    try:
        if config.imitation is not None and state.steps == 0:
            callback.init_callback(model)
            started = time.perf_counter()
            fit = imitate(model, venv, config, out, callback.robot(), progress)
            state.seconds += time.perf_counter() - started
            callback.validate_and_keep("imitation", {"imitation_" + k: v for k, v in fit.items()})
            callback.clock = time.perf_counter()
        if remaining > 0:
            model.learn(remaining, callback=callback, reset_num_timesteps=False)
    finally:
        torch.set_num_threads(threads)
        run_log.close()
    return out / MODEL_FILE
