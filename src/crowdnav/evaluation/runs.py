"""Read back what `crowdnav evaluate --out` and `crowdnav train --out` wrote (viewer and reports)."""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from crowdnav.sim.record import EpisodeRecord, load_record

INTEGER_COLUMNS = {"seed", "steps", "episodes", "discomfort_steps", "intrusions", "intrusion_steps"}


def read_csv_rows(path: Path) -> list[dict[str, Any]]:
    """Rows with numbers parsed (NaN and empty cells as None, so that they stay valid JSON)."""
    def parse(key: str, text: str) -> Any:
        if text == "":
            return None
        try:
            value = float(text)
        except ValueError:
            return text
        if not math.isfinite(value):
            return None
        return int(value) if key in INTEGER_COLUMNS else value

    with open(path, newline="") as f:
        return [{k: parse(k, v) for k, v in row.items()} for row in csv.DictReader(f)]


@dataclass(frozen=True)
class EvaluationRun:
    """An evaluation run directory: summary.json, run.json, episodes.csv and the records."""

    path: Path
    summary: dict[str, Any]
    meta: dict[str, Any]
    episodes: list[dict[str, Any]]  # episodes.csv rows

    @property
    def name(self) -> str:
        """The run's directory name."""
        return self.path.name

    def records(self) -> Iterator[EpisodeRecord]:
        """The record of every episode, in episodes.csv order."""
        for row in self.episodes:
            yield load_record(self.path / "episodes" / f"episode_{row['seed']}.npz")

    def title(self) -> str:
        """The policy, preset and split the run evaluated, in words."""
        m = self.meta
        parts = [str(m.get("policy", "?")), f"on {m['preset']}" if m.get("preset") else "",
                 f"({m['split']} split)" if m.get("split") else ""]
        return " ".join(p for p in parts if p)


def load_evaluation(path: str | Path) -> EvaluationRun:
    """The evaluation run at `path`; a ValueError says what is missing."""
    path = Path(path)
    if not path.is_dir():
        raise ValueError(f"{path} is not a run directory")
    missing = [f for f in ("summary.json", "episodes.csv") if not (path / f).is_file()]
    if missing:
        raise ValueError(f"{path} holds no evaluation run (no {' or '.join(missing)}): "
                         "write one with `crowdnav evaluate --out DIR`")
    try:
        summary = json.loads((path / "summary.json").read_text())
        meta = json.loads((path / "run.json").read_text()) if (path / "run.json").is_file() else {}
    except json.JSONDecodeError as err:
        raise ValueError(f"{path}: unreadable JSON: {err}") from None
    episodes = read_csv_rows(path / "episodes.csv")
    absent = [r["seed"] for r in episodes if not (path / "episodes" / f"episode_{r['seed']}.npz").is_file()]
    if absent:
        raise ValueError(f"{path}: {len(absent)} episode records are missing from {path / 'episodes'} "
                         f"(first: seed {absent[0]})")
    return EvaluationRun(path, summary, meta, episodes)


def load_training_curve(path: str | Path) -> list[dict[str, Any]] | None:
    """The metrics.csv rows of a training run directory (None if it holds none)."""
    metrics = Path(path) / "metrics.csv"
    return read_csv_rows(metrics) if metrics.is_file() else None
