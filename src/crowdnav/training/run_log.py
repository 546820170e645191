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


def validation_score(row: dict[str, Any]) -> float:
    """How a validation row ranks when a run keeps its best model: success first, the return
    breaking ties (a metrics.csv row's strings work too)."""
    return float(row["val_success"]) * 1000 + float(row["val_return"])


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

    def rows(self) -> tuple[list[dict[str, str]], bool]:
        """The rows logged so far, and whether the last line was cut short (a run killed while it
        appended: the line is dropped, its validation is logged again). A ValueError names any
        other damage (another header, a row of other fields), which an append would bury."""
        text = self.path.read_text()

        def damaged(why: str) -> ValueError:
            return ValueError(f"{self.path} is damaged ({why}): repair it or move it away, then resume again "
                              "(the checkpoint holds the run)")

        cut = bool(text) and not text.endswith("\n")
        if cut:
            text = text[: text.rfind("\n") + 1]
        reader = csv.reader(io.StringIO(text))
        if next(reader, None) != self.fields:
            raise damaged(f"its header is not {','.join(self.fields)}")
        rows = []
        for line, cells in enumerate(reader, start=2):
            if len(cells) != len(self.fields):
                raise damaged(f"line {line} has {len(cells)} fields, not {len(self.fields)}")
            row = dict(zip(self.fields, cells))
            try:
                float(row[self.step_field])
            except ValueError:
                raise damaged(f"line {line}: {self.step_field} {row[self.step_field]!r} is not a number") from None
            rows.append(row)
        return rows, cut

    def keep_until(self, step: int) -> None:
        """Drop the rows logged after `step` (episodes or env steps), e.g. those a resumed run replays."""
        if not self.path.exists():
            return
        rows, cut = self.rows()
        kept = [row for row in rows if float(row[self.step_field]) <= step]
        if len(kept) == len(rows) and not cut:
            return
        buffer = io.StringIO()
        writer = csv.DictWriter(buffer, fieldnames=self.fields)
        writer.writeheader()
        writer.writerows({k: row.get(k, "") for k in self.fields} for row in kept)
        tmp = self.path.with_name(f".{self.path.name}.tmp")
        tmp.write_text(buffer.getvalue())
        tmp.replace(self.path)

    def append(self, row: dict[str, Any]) -> None:
        """Append one row (and log it to TensorBoard when asked)."""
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
        """Close the TensorBoard writer."""
        if self.writer is not None:
            self.writer.close()
