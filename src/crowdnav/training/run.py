"""Train any learned robot by name: value networks (imitation + TD) or PPO."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from crowdnav.policies import PPO_NAMES


def train_policy(policy: str, preset: str | None, overrides: dict[str, Any], out: str | Path, resume: bool = False,
                 progress: bool = True, tensorboard: bool = False, device: str = "auto") -> Path:
    """Train `policy` with a training preset (value networks: paper by default; PPO: default) and
    dotted-key `overrides` into `out`; returns the best model's path. `device`: see
    `crowdnav.training.device` (value networks train on the CPU: `auto` keeps them there, `cuda`
    is refused)."""
    from crowdnav.training.device import resolve_device

    resolved = resolve_device(device)
    if resume and not Path(out).is_dir():
        raise ValueError(f"--resume: {out} holds no run to continue (leave out --resume to start one there)")
    if policy == "predictor":
        from crowdnav.training.predictor import load_predictor_config, train_predictor

        if resume:
            raise ValueError("--resume: a predictor run has no checkpoint (it takes minutes); start it again")
        return train_predictor(load_predictor_config(preset or "default", overrides), out, progress=progress)
    if policy in PPO_NAMES:
        from crowdnav.training.ppo import load_ppo_config, train_ppo  # Stable-Baselines3 only when asked for

        return train_ppo(load_ppo_config(preset or "default", policy, overrides), out, resume=resume,
                         progress=progress, tensorboard=tensorboard, device=resolved)
    if device == "cuda":
        raise ValueError(f"--device cuda: {policy} trains on the CPU (its TD learning has no GPU path yet)")
    from crowdnav.training.config import load_train_config
    from crowdnav.training.td_value import train

    return train(load_train_config(preset or "paper", policy, overrides), out, resume=resume, progress=progress,
                 tensorboard=tensorboard)
