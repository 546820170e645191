"""Bar charts with interval whiskers (sweep summaries, reports)."""

from __future__ import annotations

import math
from pathlib import Path

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure


def bar_chart(labels: list[str], values: list[float], lows: list[float], highs: list[float], ylabel: str,
              path: str | Path) -> Path:
    """Save a PNG of one bar per label with [low, high] whiskers (NaN values drawn as empty)."""
    path = Path(path)
    fig = Figure(figsize=(max(4.0, 0.9 * len(labels) + 2), 4))
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    heights = [0.0 if math.isnan(v) else v for v in values]
    below = [0.0 if math.isnan(v) else v - lo for v, lo in zip(values, lows)]
    above = [0.0 if math.isnan(v) else hi - v for v, hi in zip(values, highs)]
    ax.bar(range(len(labels)), heights, yerr=[below, above], capsize=4, color="tab:blue", alpha=0.8)
    ax.set_xticks(range(len(labels)), labels, rotation=30, ha="right", fontsize=8)
    ax.set_ylabel(ylabel)
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    return path
