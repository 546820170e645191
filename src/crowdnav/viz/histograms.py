"""Overlaid histograms of one per-episode quantity across runs (reports)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure


def histograms(samples: dict[str, np.ndarray], xlabel: str, path: str | Path, bins: int = 30) -> Path:
    """Save a PNG of one step histogram per run (same bins for all); empty runs are left out."""
    path = Path(path)
    fig = Figure(figsize=(6, 3.6))
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    filled = {name: np.asarray(v, dtype=float) for name, v in samples.items() if len(v)}
    if filled:
        edges = np.histogram_bin_edges(np.concatenate(list(filled.values())), bins=bins)
        for name, values in filled.items():
            ax.hist(values, bins=list(edges), histtype="step", linewidth=1.6, label=f"{name} (n={len(values)})")
        ax.legend(fontsize=8)
    else:
        ax.text(0.5, 0.5, "no episodes", ha="center", va="center", transform=ax.transAxes)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("episodes")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    return path
