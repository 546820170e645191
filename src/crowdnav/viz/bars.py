"""Bar charts with interval whiskers (sweep summaries, reports)."""

from __future__ import annotations

import math
from pathlib import Path

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure


def bar_chart(labels: list[str], values: list[float], lows: list[float], highs: list[float], ylabel: str,
              path: str | Path) -> Path:
    """Save a PNG of one bar per label with [low, high] whiskers (NaN values drawn as empty);
    a label may span several lines (one parameter each), which the figure grows to fit."""
    path = Path(path)
    lines = max((label.count("\n") + 1 for label in labels), default=1)
    fig = Figure(figsize=(max(4.0, 0.9 * len(labels) + 2), 4 + 0.15 * lines))
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    heights = [0.0 if math.isnan(v) else v for v in values]
    below = [0.0 if math.isnan(v) else max(0.0, v - lo) for v, lo in zip(values, lows)]  # intervals round past 0
    above = [0.0 if math.isnan(v) else max(0.0, hi - v) for v, hi in zip(values, highs)]
    ax.bar(range(len(labels)), heights, yerr=[below, above], capsize=4, color="tab:blue", alpha=0.8)
    ax.set_xticks(range(len(labels)), labels, rotation=30 if lines == 1 else 0, ha="right" if lines == 1 else "center",
                  fontsize=8 if lines == 1 else 6)
    ax.set_ylabel(ylabel)
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    return path


def grouped_bar_chart(groups: list[str], series: dict[str, list[tuple[float, float, float]]], ylabel: str,
                      path: str | Path) -> Path:
    """Save a PNG with one cluster of bars per group and one bar per series in each cluster;
    `series[name][k]` is (value, low, high) for group k (NaN values drawn as empty)."""
    path = Path(path)
    fig = Figure(figsize=(max(5.0, 0.5 * len(groups) * len(series) + 3), 4))
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    width = 0.8 / max(1, len(series))
    for j, (name, points) in enumerate(series.items()):
        xs = [k + (j - (len(series) - 1) / 2) * width for k in range(len(groups))]
        values = [0.0 if math.isnan(v) else v for v, _, _ in points]
        below = [0.0 if math.isnan(v) or math.isnan(lo) else max(0.0, v - lo) for v, lo, _ in points]
        above = [0.0 if math.isnan(v) or math.isnan(hi) else max(0.0, hi - v) for v, _, hi in points]
        ax.bar(xs, values, width, yerr=[below, above], capsize=3, label=name, alpha=0.85)
    ax.set_xticks(range(len(groups)), groups, fontsize=9)
    ax.set_ylabel(ylabel)
    ax.grid(axis="y", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    return path
