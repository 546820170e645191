"""Aggregate episode metrics into the field's table, with 95% confidence intervals."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from crowdnav.sim.metrics import FREEZE_SECONDS, EpisodeMetrics
from crowdnav.sim.outcome import outcome_kind

STANDARD_RATES = ("collision", "timeout", "intrusion")  # outcomes whose rates every summary reports

Z95 = 1.959963984540054  # two-sided 95% normal quantile


@dataclass(frozen=True)
class Estimate:
    """A metric's value with its 95% interval (NaN bounds where none applies)."""

    value: float
    low: float
    high: float

    def as_dict(self) -> dict[str, float]:
        """The estimate as a plain mapping (value, low, high)."""
        return {"value": self.value, "ci95_low": self.low, "ci95_high": self.high}


def rate(hits: int, n: int) -> Estimate:
    """A proportion with its Wilson score interval."""
    if n == 0:
        return Estimate(math.nan, math.nan, math.nan)
    p = hits / n
    denom = 1 + Z95**2 / n
    centre = (p + Z95**2 / (2 * n)) / denom
    half = Z95 * math.sqrt(p * (1 - p) / n + Z95**2 / (4 * n * n)) / denom
    return Estimate(p, max(0.0, centre - half), min(1.0, centre + half))


def mean(values: np.ndarray) -> Estimate:
    """A mean with a normal-approximation interval over the finite values (NaN when there are none,
    e.g. the gap to the nearest human in episodes without humans)."""
    values = np.asarray(values, dtype=float)
    values = values[np.isfinite(values)]
    if values.size == 0:
        return Estimate(math.nan, math.nan, math.nan)
    m = float(values.mean())
    half = Z95 * float(values.std(ddof=1)) / math.sqrt(values.size) if values.size > 1 else math.nan
    return Estimate(m, m - half, m + half)


def summarize(metrics: list[EpisodeMetrics]) -> dict[str, Estimate | int]:
    """The evaluation table: rates over all episodes (success: every outcome that counts as one;
    then the standard outcomes' rates and one per other outcome seen), time to goal and path length
    over successes, discomfort over all steps (CrowdNav's 'frequency of being in danger')."""
    n = len(metrics)
    outcomes = np.array([m.outcome for m in metrics], dtype=object)
    success = np.array([outcome_kind(o).success for o in outcomes], dtype=bool)
    steps = sum(m.steps for m in metrics)
    close_steps = sum(m.discomfort_steps for m in metrics)
    close_gaps = [m.discomfort_gap_sum for m in metrics]
    # The field's standard rates always, and one for any other outcome these episodes ended in (so
    # that the columns do not depend on what else a process happens to have registered).
    names = list(STANDARD_RATES) + sorted({o for o in outcomes if o not in STANDARD_RATES and o != "success"})
    return {
        "episodes": n,
        "success_rate": rate(int(success.sum()), n),
        **{f"{name}_rate": rate(int((outcomes == name).sum()), n) for name in names},
        "time_to_goal": mean(np.array([m.time for m in metrics])[success]),
        "discounted_return": mean(np.array([m.discounted_return for m in metrics])),
        "discomfort_frequency": rate(close_steps, steps),
        "discomfort_min_gap": Estimate(sum(close_gaps) / close_steps, math.nan, math.nan) if close_steps
        else Estimate(math.nan, math.nan, math.nan),
        "path_length": mean(np.array([m.path_length for m in metrics])[success]),
        "min_gap": mean(np.array([m.min_gap for m in metrics])),
        # Episodes with any intrusion (strict settings end them there, relaxed ones go on).
        "intrusion_rate": rate(sum(m.intrusions > 0 for m in metrics), n),
        "intrusions_per_episode": mean(np.array([m.intrusions for m in metrics], dtype=float)),
        "intrusion_step_fraction": rate(sum(m.intrusion_steps for m in metrics), steps),
        "human_speed": mean(np.array([m.human_speed for m in metrics])),
        # Episodes where the robot stood (under 0.1 m/s) away from its goal for 3 s or more.
        "freezing_rate": rate(sum(m.longest_stand >= FREEZE_SECONDS - 1e-9 for m in metrics), n),
    }


LABELS = {
    "success_rate": "success rate",
    "collision_rate": "collision rate",
    "timeout_rate": "timeout rate",
    "time_to_goal": "time to goal (s, successes)",
    "discounted_return": "discounted return",
    "discomfort_frequency": "discomfort frequency (gap < 0.2 m)",
    "discomfort_min_gap": "mean gap in discomfort (m)",
    "path_length": "path length (m, successes)",
    "min_gap": "min distance to humans (m)",
    "intrusion_rate": "intrusion rate (any group space)",
    "intrusions_per_episode": "groups intruded per episode",
    "intrusion_step_fraction": "steps inside a group space",
    "human_speed": "humans' mean speed (m/s)",
    "freezing_rate": "freezing rate (stood 3 s off the goal)",
}


def format_table(summary: dict[str, Estimate | int], title: str) -> str:
    """A summary as the aligned text table `crowdnav evaluate` prints, under `title`."""
    lines = [title, f"{'metric':<38}{'value':>10}   95% CI"]
    rates = {k: k.removesuffix("_rate").replace("_", " ") + " rate" for k in summary
             if k.endswith("_rate") and k not in LABELS}
    for key, label in {**LABELS, **rates}.items():
        e = summary[key]
        assert isinstance(e, Estimate)
        ci = "" if math.isnan(e.low) else f"[{e.low:.3f}, {e.high:.3f}]"
        lines.append(f"{label:<38}{e.value:>10.3f}   {ci}")
    lines.append(f"{'episodes':<38}{summary['episodes']:>10d}")
    return "\n".join(lines)


def summary_json(summary: dict[str, Estimate | int]) -> dict:
    """Flat values under the metric names, with intervals under 'ci95'."""
    out: dict = {"episodes": summary["episodes"], "ci95": {}}
    for key, e in summary.items():
        if isinstance(e, Estimate):
            finite = lambda x: x if math.isfinite(x) else None  # noqa: E731  (strict JSON has no NaN or inf)
            out[key] = finite(e.value)
            out["ci95"][key] = [finite(e.low), finite(e.high)]
    return out
