"""One cell of a sweep: train (if the spec says so), evaluate, and write result.json last."""

from __future__ import annotations

import json
import os
import shutil
from pathlib import Path
from typing import Any

from crowdnav.atomic_files import write_json_atomic
from crowdnav.evaluation.artifacts import file_sha256
from crowdnav.evaluation.evaluate import evaluate, split_seeds, write_evaluation
from crowdnav.policies import make_policy
from crowdnav.policies.model_files import MODEL_FILE
from crowdnav.presets import load_preset
from crowdnav.sweeps.spec import SweepSpec

RESULT_FILE = "result.json"  # written last: a cell holding it is finished
RUNNING_FILE = "running.pid"  # the pid of the process running the cell
MODEL_CHECKSUM = "model_sha256"  # in an evaluate-only cell's row: the weights it evaluated


def settings(spec: SweepSpec, params: dict[str, Any]) -> tuple[str, dict[str, Any], dict[str, Any], dict[str, Any]]:
    """(policy, training overrides, setting overrides for training, setting overrides for evaluation)."""
    policy = params.get("policy", spec.policy)
    train = dict(spec.train.set) if spec.train else {}
    env = {k.removeprefix("env."): v for k, v in params.items() if k.startswith("env.")}
    evaluation = {**spec.evaluate.set, **env, **{k.removeprefix("eval."): v for k, v in params.items()
                                                  if k.startswith("eval.")}}
    train.update({k.removeprefix("train."): v for k, v in params.items() if k.startswith("train.")})
    if "seed" in params:
        train["seed"] = params["seed"]
    return policy, train, env, evaluation


def model_path(params: dict[str, Any], base: str) -> Path | None:
    """The cell's `model` parameter as a path; a relative one is read from `base` (where the
    sweep was started), wherever the cell runs."""
    return Path(base) / params["model"] if "model" in params else None


def check_cell(spec: SweepSpec, params: dict[str, Any], base: str) -> None:
    """Validate a cell's configs and model without running anything (raises ValueError naming the field)."""
    from crowdnav.policies import POLICIES, PPO_NAMES, SCRIPTED_POLICIES

    policy, train, env, evaluation = settings(spec, params)
    if not isinstance(policy, str) or policy not in POLICIES.names():
        raise ValueError(f"unknown policy {policy!r}; choose one of {POLICIES.names()}")
    if spec.train is None:  # (they would change nothing: cells that differ only by them replicate one run)
        trained = [k for k in params if k.startswith("train.")]
        if trained:
            raise ValueError(f"{', '.join(trained)}: a sweep without a train step trains nothing")
        if "seed" in params and "model" not in params:
            raise ValueError("seed is the training seed: a sweep without a train step has none to vary "
                             "(give it with the model it trained, as a grid entry {seed: S, model: PATH})")
    if "model" in params and not isinstance(params["model"], str):
        raise ValueError(f"model must be the path of a model file or training directory, got {params['model']!r}")
    config = load_preset(spec.evaluate.preset, evaluation)
    split_seeds(config, spec.evaluate.split, spec.evaluate.episodes)  # a known split, enough cases
    model = model_path(params, base)
    if model is not None:
        if spec.train is not None:
            raise ValueError("model names a trained model to evaluate; a sweep with a train step evaluates what it trains")
        if policy in SCRIPTED_POLICIES:
            raise ValueError(f"model applies to learned policies only; {policy} is scripted")
        make_policy(policy, config, model=model)  # a missing model or another policy's fails here
    if spec.train is not None:
        if policy in PPO_NAMES:
            from crowdnav.training.ppo import load_ppo_config

            load_ppo_config(spec.train.preset or "default", policy, {**train, **_env_overrides(train, env)})
        else:
            from crowdnav.training.config import load_train_config

            load_train_config(spec.train.preset or "paper", policy, {**train, **_env_overrides(train, env)})


def _env_overrides(train: dict[str, Any], env: dict[str, Any]) -> dict[str, Any]:
    return {"env_overrides": {**train.get("env_overrides", {}), **env}} if env else {}


def run_cell(spec_json: str, params: dict[str, Any], cell_dir: str, base: str) -> dict[str, Any]:
    """Run one cell into `cell_dir` and return its results row (parameters and metrics); `base` is
    the directory relative paths in `params` are read from.

    An unfinished earlier attempt is discarded and the cell redone from scratch, so that a cell's
    results never depend on where or how often it ran.
    """
    import torch

    from crowdnav.training.run import train_policy

    torch.set_num_threads(1)  # the same float results in every worker
    spec = SweepSpec.model_validate_json(spec_json)
    out = Path(cell_dir)
    if out.exists():
        shutil.rmtree(out)
    out.mkdir(parents=True)
    (out / RUNNING_FILE).write_text(str(os.getpid()))
    (out / "params.json").write_text(json.dumps(params, indent=2, default=str))
    policy, train, env, evaluation = settings(spec, params)
    model = model_path(params, base)
    if spec.train is not None:
        model = train_policy(policy, spec.train.preset, {**train, **_env_overrides(train, env)}, out / "train",
                             progress=False)
    config = load_preset(spec.evaluate.preset, evaluation)
    robot = make_policy(policy, config, model=model)
    result = evaluate(config, robot, split_seeds(config, spec.evaluate.split, spec.evaluate.episodes), progress=False)
    write_evaluation(out / "eval", result, config, {"policy": policy, "preset": spec.evaluate.preset,
                                                    "split": spec.evaluate.split})
    summary = json.loads((out / "eval" / "summary.json").read_text())
    row = {**params, **{k: v for k, v in summary.items() if isinstance(v, (int, float)) or v is None}}
    if "model" in params:  # a cell is finished only while its model is these weights
        row[MODEL_CHECKSUM] = getattr(robot, "model_sha256", None)
    write_json_atomic(out / RESULT_FILE, row)
    (out / RUNNING_FILE).unlink()
    return row


def finished_row(cell_dir: Path, params: dict[str, Any], base: str) -> dict[str, Any] | None:
    """The results of a finished cell; None for a cell to run (again): unfinished, or evaluating a
    model whose weights changed since (a file replaced, a symlink pointing elsewhere)."""
    path = cell_dir / RESULT_FILE
    if not path.exists():
        return None
    row = json.loads(path.read_text())
    model = model_path(params, base)
    if model is not None:
        file = model / MODEL_FILE if model.is_dir() else model
        if not file.is_file() or file_sha256(file) != row.get(MODEL_CHECKSUM):
            return None
    return row
