"""Validation curves of training runs from their metrics.csv rows (reports)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

CURVES = (("val_success", "success", "-"), ("val_collision", "collision", "--"))


def progress_column(rows: list[dict[str, Any]]) -> str:
    """The x axis of a training log: env steps (PPO) or episodes (value networks)."""
    for key in ("steps", "episodes"):
        if rows and key in rows[0]:
            return key
    raise ValueError("a training log needs a 'steps' or 'episodes' column")


def learning_curves(runs: dict[str, list[dict[str, Any]]], path: str | Path) -> Path:
    """Save a PNG of validation success (solid) and collision (dashed) against training progress,
    one colour per run; rows without a validation value are skipped."""
    path = Path(path)
    fig = Figure(figsize=(7, 4))
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    xlabels = set()
    for k, (name, rows) in enumerate(runs.items()):
        x = progress_column(rows)
        xlabels.add(x)
        for key, label, style in CURVES:
            points = [(r[x], r[key]) for r in rows if r.get(key) is not None and r.get(x) is not None]
            if points:
                xs, ys = zip(*points)
                ax.plot(xs, ys, style, color=f"C{k}", label=f"{name}: {label}")
    ax.set_xlabel(" / ".join(sorted(xlabels)) or "progress")
    ax.set_ylabel("validation rate")
    ax.set_ylim(-0.02, 1.02)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    return path
