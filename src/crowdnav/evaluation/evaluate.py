"""Evaluate a robot policy on seeded cases and write what `crowdnav evaluate --out` writes."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any, NamedTuple

from crowdnav.atomic_files import write_csv_atomic, write_json_atomic
from crowdnav.envs.rollout import Actor, run_episodes
from crowdnav.evaluation.artifacts import write_run_metadata
from crowdnav.evaluation.summary import Estimate, summarize, summary_json
from crowdnav.presets import ConfigError
from crowdnav.sim.config import SimConfig
from crowdnav.sim.metrics import EpisodeMetrics, episode_metrics
from crowdnav.sim.record import EpisodeRecord, save_record
from crowdnav.sim.splits import case_seed, split_size

EPISODE_COLUMNS = ("outcome", "time", "discounted_return", "discomfort_steps", "steps", "path_length", "min_gap",
                   "intrusions", "intrusion_steps", "human_speed", "longest_stand")


class Evaluation(NamedTuple):
    """An evaluation's records, their metrics and the summary over them."""

    records: list[EpisodeRecord]
    metrics: list[EpisodeMetrics]
    summary: dict[str, Estimate | int]


def split_seeds(config: SimConfig, split: str, episodes: int | None = None) -> list[int]:
    """Seeds of the first `episodes` cases of `split` (all of a finite split by default, else 500)."""
    size = split_size(config.splits, split)
    episodes = episodes if episodes is not None else (size or 500)
    if episodes < 1:
        raise ConfigError(f"episodes must be at least 1, got {episodes}")
    if size is not None and episodes > size:
        raise ConfigError(f"{episodes} episodes exceed the {split} split's {size} cases")
    return [case_seed(config.splits, split, k) for k in range(episodes)]


def evaluate(config: SimConfig, policy: Actor, seeds: Sequence[int], batch_size: int = 100,
             progress: bool = True) -> Evaluation:
    """Play one episode per seed (batch_size envs at a time) and compute the field's metrics; the
    records keep the policy's decisions when it reports them."""
    if batch_size < 1:
        raise ConfigError(f"batch size must be at least 1, got {batch_size}")
    records = run_episodes(config, lambda: policy, seeds, batch_size=batch_size, progress=progress,
                           record_decisions=True)
    metrics = [episode_metrics(r, config.gamma, config.discomfort_dist) for r in records]
    return Evaluation(records, metrics, summarize(metrics))


def write_evaluation(out: str | Path, evaluation: Evaluation, config: SimConfig, meta: dict[str, Any]) -> None:
    """summary.json (with `meta`), episodes.csv, episodes/episode_SEED.npz, config.yaml and run.json.

    Records of an earlier evaluation in the same directory are removed first, so that every
    record there belongs to this run.
    """
    out = Path(out)
    write_json_atomic(out / "summary.json", {**summary_json(evaluation.summary), **meta})
    write_csv_atomic(out / "episodes.csv", [
        {"seed": r.seed, **{k: getattr(m, k) for k in EPISODE_COLUMNS}}
        for r, m in zip(evaluation.records, evaluation.metrics)])
    episodes = out / "episodes"
    episodes.mkdir(parents=True, exist_ok=True)
    for old in episodes.glob("episode_*.npz"):
        old.unlink()
    for r in evaluation.records:
        save_record(r, episodes / f"episode_{r.seed}.npz")
    write_run_metadata(out, config, {"command": "evaluate", **meta})
