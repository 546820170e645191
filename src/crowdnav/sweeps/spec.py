"""What a sweep runs: a base command and the cells (a grid and/or a list of parameter sets).

    policy: ppo_group
    train: {preset: smoke, set: {total_steps: 4096}}     # leave out to evaluate only
    evaluate: {preset: group_strict, episodes: 100}
    grid: {seed: [0, 1, 2], env.scenario.num_humans: [5, 10]}
    cells: [{policy: sarl}]                             # more cells, after the grid's

Cell parameters: `policy`; `seed` (the training seed); `train.KEY` (a training-config field);
`env.KEY` (a setting field, for training and evaluation alike); `eval.KEY` (a setting field for the
evaluation only); `model` (evaluate-only sweeps: the learned policy's model file or training
directory, relative to the directory the sweep runs in). A grid entry whose values are mappings
varies several parameters together:
`grid: {crowd: [{env.scenario.num_humans: 5, env.scenario.circle_radius: 4}, ...]}`, or
`grid: {trained: [{seed: 0, model: runs/a}, {seed: 1, model: runs/b}]}` (models trained with
those seeds, summarised as seeds of one setting).
"""

from __future__ import annotations

import hashlib
import itertools
import json
import re
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, PositiveInt

from crowdnav.sim.config_file import read_config_file

PARAM_PREFIXES = ("train.", "env.", "eval.")


class SweepSpecError(ValueError):
    """A sweep spec that cannot be run."""


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class TrainStep(_Strict):
    """A sweep's training command: a preset and field overrides."""

    preset: str | None = None  # the training preset (value networks: paper; PPO: default)
    set: dict[str, Any] = {}


class EvaluateStep(_Strict):
    """A sweep's evaluation: the setting, split, number of cases and overrides."""

    preset: str = "crowdnav"
    split: str = "test"
    episodes: PositiveInt | None = 100
    set: dict[str, Any] = {}


class SweepSpec(_Strict):
    """A sweep: its base command and the cells it varies."""

    policy: str = "orca"
    train: TrainStep | None = None
    evaluate: EvaluateStep = EvaluateStep()
    grid: dict[str, list[Any]] = {}
    cells: list[dict[str, Any]] = []

    def expand(self) -> list[dict[str, Any]]:
        """The parameter sets of every cell: the grid's product, then the listed cells."""
        for key, values in self.grid.items():
            if not values:
                raise SweepSpecError(f"grid.{key}: an empty list gives no cells")
            bundles = [isinstance(v, dict) for v in values]
            if any(bundles) and not all(bundles):
                raise SweepSpecError(f"grid.{key}: give all values as mappings of parameters, or none")
            for params in values if all(bundles) else [{key: None}]:
                for name in params:
                    check_param(name)
        product: list[dict[str, Any]] = []
        for combination in itertools.product(*self.grid.values()) if self.grid else []:
            cell: dict[str, Any] = {}
            for key, value in zip(self.grid, combination):
                cell.update(value if isinstance(value, dict) else {key: value})
            product.append(cell)
        for cell in self.cells:
            for key in cell:
                check_param(key)
        cells = product + [dict(c) for c in self.cells]
        if not cells:
            raise SweepSpecError("the sweep has no cells: give a non-empty grid or cells")
        for i, cell in enumerate(cells):  # by value: seed 1 and seed 1.0 are one cell
            if any(cell == other for other in cells[:i]):
                raise SweepSpecError(f"two cells have the same parameters: {cell}")
        return cells


def check_param(key: str) -> None:
    """Refuse a grid parameter that no cell understands."""
    if key not in ("policy", "seed", "model") and not key.startswith(PARAM_PREFIXES):
        raise SweepSpecError(f"unknown cell parameter {key!r}: use policy, seed, model, train.KEY, env.KEY or eval.KEY")


def cell_id(params: dict[str, Any]) -> str:
    """A directory name for a cell: readable parameters and a hash that keeps them apart."""
    text = json.dumps(params, sort_keys=True, default=str)
    readable = re.sub(r"[^A-Za-z0-9._=-]+", "_", "_".join(f"{k.split('.')[-1]}={v}" for k, v in params.items()))
    return f"{readable[:60]}-{hashlib.sha1(text.encode()).hexdigest()[:8]}"


def load_spec(path: str | Path) -> SweepSpec:
    """Read and validate a sweep spec (YAML or JSON); every problem is one SweepSpecError."""
    spec = read_config_file(path, SweepSpec, SweepSpecError, "sweep spec")
    spec.expand()
    return spec
