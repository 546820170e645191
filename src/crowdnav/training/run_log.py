"""A training run's log: metrics.csv always, TensorBoard event files when asked."""

from __future__ import annotations

import csv
import io
import math
from pathlib import Path
from typing import Any

LOG_FIELDS = ["phase", "episodes", "loss", "epsilon", "val_success", "val_collision", "val_return",
              "val_time_to_goal", "seconds"]
TENSORBOARD_DIR = "tensorboard"


class RunLog:
    """Appends one row per validation to `out/metrics.csv` (and to TensorBoard under
    `out/tensorboard` with `tensorboard=True`, which needs the `tensorboard` package)."""

    def __init__(self, out: Path, tensorboard: bool = False, fields: list[str] = LOG_FIELDS,
                 step_field: str = "episodes") -> None:
        self.path = out / "metrics.csv"
        self.fields, self.step_field = fields, step_field
        self.writer = None
        if tensorboard:
            try:
                from torch.utils.tensorboard import SummaryWriter
            except ImportError:
                raise ValueError("TensorBoard logging needs the tensorboard package: "
                                 "pip install 'crowdnav[tensorboard]'") from None
            self.writer = SummaryWriter(str(out / TENSORBOARD_DIR))

    def keep_until(self, step: int) -> None:
        """Drop the rows logged after `step` (episodes or env steps), e.g. those a resumed run replays."""
        if not self.path.exists():
            return
        with self.path.open(newline="") as f:
            rows = list(csv.DictReader(f))
        kept = [row for row in rows if row.get(self.step_field, "") != "" and float(row[self.step_field]) <= step]
        if len(kept) == len(rows):
            return
        buffer = io.StringIO()
        writer = csv.DictWriter(buffer, fieldnames=self.fields)
        writer.writeheader()
        writer.writerows({k: row.get(k, "") for k in self.fields} for row in kept)
        tmp = self.path.with_name(f".{self.path.name}.tmp")
        tmp.write_text(buffer.getvalue())
        tmp.replace(self.path)

    def append(self, row: dict[str, Any]) -> None:
        new = not self.path.exists()
        with self.path.open("a", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=self.fields)
            if new:
                writer.writeheader()
            writer.writerow({k: row.get(k, "") for k in self.fields})
        if self.writer is not None:
            for key in self.fields[2:]:
                value = row.get(key)
                if isinstance(value, (int, float)) and not math.isnan(value):
                    self.writer.add_scalar(f"{row['phase']}/{key}", value, row[self.step_field])
            self.writer.flush()

    def close(self) -> None:
        if self.writer is not None:
            self.writer.close()
