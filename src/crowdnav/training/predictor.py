"""Training the lookahead's learned predictor on simulator rollouts.

Episodes of the training split of each preset are played by scripted robots (ORCA and straight
to the goal, alternately), and every step gives, for each human, what the robot observed before
it and the velocity the human then took (`record_observations`). The network
(`crowdnav.policies.learned_predictor`) is fitted to those velocities by mean squared error;
the validation split's episodes score each epoch against constant velocity, and the best epoch
is kept as predictor.pt.
"""

from __future__ import annotations

import logging
import time
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np
import torch
import yaml
from pydantic import BaseModel, ConfigDict, Field, PositiveFloat, PositiveInt, ValidationError
from tqdm.auto import tqdm

import crowdnav
from crowdnav.atomic_files import write_text_atomic
from crowdnav.envs.observation import PRIVILEGED_KEY, record_observations
from crowdnav.envs.rollout import run_episodes
from crowdnav.policies import make_policy
from crowdnav.policies.learned_predictor import NextVelocityNet, predictor_file
from crowdnav.policies.model_files import save_atomic
from crowdnav.presets import ConfigError, apply_overrides, load_preset
from crowdnav.sim.splits import case_seed
from crowdnav.training.run_log import RunLog

log = logging.getLogger(__name__)
PREDICTOR_FILE = "predictor.pt"
PREDICTOR_LOG_FIELDS = ["phase", "epoch", "train_mse", "val_mse", "constant_velocity_mse", "seconds"]
DRIVERS = ("orca", "linear")  # the robots that play the rollouts, episode by episode in turn


class PredictorConfig(BaseModel):
    """What the predictor learns from and how. Velocities in m/s, so errors in (m/s)^2."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    presets: list[str] = Field(["crowdnav", "group_relaxed", "group_strict"], min_length=1)
    episodes: PositiveInt = 300  # training-split episodes of each preset
    val_episodes: PositiveInt = 50  # validation-split episodes of each preset
    hidden: PositiveInt = 64
    epochs: PositiveInt = 30
    batch_size: PositiveInt = 256  # env steps (every human of a step in the same batch)
    learning_rate: PositiveFloat = 1e-3
    seed: int = 0


PREDICTOR_PRESETS: dict[str, dict[str, Any]] = {
    "default": {},
    "smoke": {"presets": ["crowdnav", "group_relaxed"], "episodes": 4, "val_episodes": 2, "hidden": 16, "epochs": 2},
}


def load_predictor_config(preset: str, overrides: dict[str, Any] | None = None) -> PredictorConfig:
    """A predictor config: the preset's fields and dotted-key `overrides`, checked against each setting named."""
    if preset not in PREDICTOR_PRESETS:
        raise ConfigError(f"unknown predictor preset {preset!r}; choose one of {sorted(PREDICTOR_PRESETS)}")
    try:
        config = PredictorConfig.model_validate(apply_overrides(dict(PREDICTOR_PRESETS[preset]), overrides or {}))
        for name in config.presets:
            setting = load_preset(name)
            if setting.robot.kinematics.type != "holonomic":
                raise ConfigError(f"preset {name!r}: the learned predictor serves holonomic planners only")
            if config.val_episodes > setting.splits.val:
                raise ConfigError(f"val_episodes={config.val_episodes} exceed preset {name!r}'s {setting.splits.val}")
    except ValidationError as err:
        lines = [f"  {'.'.join(str(p) for p in e['loc'])}: {e['msg']}" for e in err.errors()]
        raise ConfigError(f"invalid predictor config (preset {preset!r}):\n" + "\n".join(lines)) from None
    return config


def rollout_steps(preset: str, split: str, episodes: int, progress: bool = True) -> dict[str, np.ndarray]:
    """Every step of `episodes` episodes of `split`: the robot's observation before it ("robot",
    "humans", "human_mask", "human_group"), the robot's visibility, and "next_velocity" (T, N, 2)."""
    setting = load_preset(preset)
    seeds = [case_seed(setting.splits, split, k) for k in range(episodes)]
    parts: list[dict[str, np.ndarray]] = []
    for offset, driver in enumerate(DRIVERS):
        chosen = seeds[offset::len(DRIVERS)]
        if not chosen:
            continue
        records = run_episodes(setting, partial(make_policy, driver, setting), chosen, progress=progress)
        for record in records:
            obs = record_observations(record)
            obs["next_velocity"] = obs.pop(PRIVILEGED_KEY)
            if record.human_present is not None:  # people who enter and leave: only those there before and after
                t = record.steps
                there = record.human_present[:t] & record.human_present[1:t + 1]
                obs["human_mask"] = there.astype(np.int8)
                obs["humans"] = np.where(there[..., None], obs["humans"], 0.0)
                obs["next_velocity"] = np.where(there[..., None], obs["next_velocity"], 0.0)
            obs["robot_visible"] = np.full(record.steps, setting.robot.visible)
            parts.append(obs)
    return concatenate_padded(parts)


def concatenate_padded(parts: list[dict[str, np.ndarray]]) -> dict[str, np.ndarray]:
    """Step arrays of crowds of different sizes, padded to the largest (mask 0, group -1)."""
    n = max(p["humans"].shape[1] for p in parts)
    fill = {"human_group": -1}
    out: dict[str, list[np.ndarray]] = {k: [] for k in parts[0]}
    for p in parts:
        for k, v in p.items():
            if v.ndim >= 2 and k != "robot":
                pad = [(0, 0), (0, n - v.shape[1])] + [(0, 0)] * (v.ndim - 2)
                v = np.pad(v, pad, constant_values=fill.get(k, 0))
            out[k].append(v)
    return {k: np.concatenate(v) for k, v in out.items()}


def step_tensors(data: dict[str, np.ndarray]) -> dict[str, torch.Tensor]:
    """Rollout steps as the network's input tensors and the target velocities."""
    return {"humans": torch.as_tensor(data["humans"], dtype=torch.float32),
            "mask": torch.as_tensor(data["human_mask"].astype(bool)),
            "group": torch.as_tensor(data["human_group"], dtype=torch.int64),
            "robot": torch.as_tensor(data["robot"], dtype=torch.float32),
            "robot_visible": torch.as_tensor(data["robot_visible"].astype(bool)),
            "target": torch.as_tensor(data["next_velocity"], dtype=torch.float32)}


def masked_mse(predicted: torch.Tensor, target: torch.Tensor, mask: torch.Tensor) -> torch.Tensor:
    """Mean squared error of the real humans' velocities (summed over x and y)."""
    error = ((predicted - target) ** 2).sum(dim=-1)
    return (error * mask).sum() / mask.sum().clamp(min=1)


def evaluate_mse(network: NextVelocityNet, data: dict[str, torch.Tensor]) -> tuple[float, float]:
    """(the network's, constant velocity's) mean squared error on `data`."""
    inputs = {k: v for k, v in data.items() if k != "target"}
    with torch.inference_mode():
        learned = masked_mse(network(**inputs), data["target"], data["mask"]).item()
        constant = masked_mse(data["humans"][..., 2:4], data["target"], data["mask"]).item()
    return learned, constant


def train_predictor(config: PredictorConfig, out_dir: str | Path, progress: bool = True) -> Path:
    """Collect the rollouts, fit the network, keep the best epoch as `out_dir`/predictor.pt."""
    out = Path(out_dir)
    if (out / "metrics.csv").exists():
        raise ValueError(f"{out} already holds a predictor run: pick a new --out (a run takes minutes; it has "
                         "no checkpoint to resume)")
    out.mkdir(parents=True, exist_ok=True)
    started = time.perf_counter()
    train = step_tensors(concatenate_padded([rollout_steps(p, "train", config.episodes, progress) for p in config.presets]))
    val = step_tensors(concatenate_padded([rollout_steps(p, "val", config.val_episodes, progress) for p in config.presets]))
    torch.manual_seed(config.seed)
    network = NextVelocityNet(config.hidden)
    optimizer = torch.optim.Adam(network.parameters(), lr=config.learning_rate)
    generator = torch.Generator().manual_seed(config.seed)
    write_text_atomic(out / "train_config.yaml", yaml.safe_dump(
        {"crowdnav_version": crowdnav.__version__, "predictor_config": config.model_dump(mode="json")}, sort_keys=False))
    run_log = RunLog(out, fields=PREDICTOR_LOG_FIELDS, step_field="epoch")
    steps = len(train["target"])
    best = float("inf")
    bar = tqdm(range(1, config.epochs + 1), desc="predictor epochs", unit="epoch", disable=not progress)
    for epoch in bar:
        network.train()
        order, total = torch.randperm(steps, generator=generator), 0.0
        for start in range(0, steps, config.batch_size):
            rows = order[start:start + config.batch_size]
            batch = {k: v[rows] for k, v in train.items()}
            target, inputs = batch.pop("target"), batch
            loss = masked_mse(network(**inputs), target, inputs["mask"])
            optimizer.zero_grad()
            loss.backward()
            optimizer.step()
            total += loss.item() * len(rows)
        network.eval()
        val_mse, constant_mse = evaluate_mse(network, val)
        row = {"phase": "fit", "epoch": epoch, "train_mse": total / steps, "val_mse": val_mse,
               "constant_velocity_mse": constant_mse, "seconds": round(time.perf_counter() - started, 1)}
        run_log.append(row)
        bar.set_postfix(val_mse=f"{val_mse:.4f}", constant_velocity=f"{constant_mse:.4f}")
        if val_mse < best:
            best = val_mse
            save_atomic(predictor_file(network, {k: v for k, v in row.items() if k != "phase"}), out / PREDICTOR_FILE)
    run_log.close()
    return out / PREDICTOR_FILE
