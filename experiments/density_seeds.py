"""Training seeds of a density-trained PPO robot on the strict test cases of every rung of the
crowd-size ladder: one row per seed (success, and the wall time its run took to reach the model it
kept), then the mean over seeds with a 95% interval (Student t) and the seeds' spread, beside the
privileged ceiling where its evaluations are given.

  python experiments/density_seeds.py --runs runs/density_seed0 runs/density_seed1 ...
      [--ceiling runs/ceiling_group_strict_5 ...] [--out runs/density_seeds.md]

Each run is a `crowdnav train --policy ppo_group` directory (its model.pt is the one validation kept);
each ceiling directory a `crowdnav evaluate --policy privileged_rollout --out DIR` of one rung.
"""

from __future__ import annotations

import argparse
import csv
import json
from pathlib import Path

import numpy as np
import yaml

from crowdnav.evaluation.artifacts import machine_description as machine
from crowdnav.evaluation.evaluate import evaluate, split_seeds
from crowdnav.policies import make_policy
from crowdnav.presets import load_preset
from crowdnav.sweeps.sweep import t_975
from crowdnav.training.run_log import validation_score

# The ladder's rungs and how many test cases each is scored on.
RUNGS = {"group_strict_5": 200, "group_strict": 500, "group_strict_20": 200, "group_strict_30": 200,
         "group_strict_50": 200}


def selected_row(run: Path) -> dict[str, str]:
    """The metrics row of the model the run kept (the first with the best validation score)."""
    return max(csv.DictReader((run / "metrics.csv").open()), key=validation_score)


def test_success(run: Path, preset: str, episodes: int, policy: str) -> dict[str, float]:
    """Success, collision and timeout rates of the run's kept model on the first test cases of `preset`."""
    config = load_preset(preset)
    robot = make_policy(policy, config, model=run / "model.pt")
    summary = evaluate(config, robot, split_seeds(config, "test", episodes), progress=False).summary
    return {k: summary[k].value for k in ("success_rate", "collision_rate", "timeout_rate")}


def mean_interval(values: list[float]) -> str:
    """Mean [95% Student t interval over the values], clipped to [0, 1]; the mean alone for one value."""
    mean = float(np.mean(values))
    if len(values) < 2:
        return f"{mean:.3f}"
    half = t_975(len(values) - 1) * float(np.std(values, ddof=1)) / np.sqrt(len(values))
    return f"{mean:.3f} [{max(0.0, mean - half):.3f}, {min(1.0, mean + half):.3f}]"


def ceiling_success(directory: Path) -> tuple[str, float, int]:
    """(preset, success rate, episodes) of a ceiling evaluation's summary.json and config."""
    summary = json.loads((directory / "summary.json").read_text())
    run = json.loads((directory / "run.json").read_text())
    return str(run["preset"]), float(summary["success_rate"]), int(summary["episodes"])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", nargs="+", required=True, help="training run directories, one per seed")
    parser.add_argument("--ceiling", nargs="*", default=[], help="privileged_rollout evaluation directories")
    parser.add_argument("--policy", default="ppo_group")
    parser.add_argument("--out", help="also write the tables to this markdown file")
    args = parser.parse_args()
    runs = [Path(r) for r in args.runs]
    for run in runs:
        if not (run / "model.pt").is_file() or not (run / "metrics.csv").is_file():
            parser.error(f"{run} is not a finished training run (no model.pt and metrics.csv)")
    lines = [f"machine: {machine()}", "",
             "| seed | run | " + " | ".join(f"{p} ({n})" for p, n in RUNGS.items()) + " | steps to the kept model "
             "| seconds to it | seconds in all |", "|---" * (len(RUNGS) + 5) + "|"]
    success: dict[str, list[float]] = {p: [] for p in RUNGS}
    for run in runs:
        seed = yaml.safe_load((run / "train_config.yaml").read_text())["ppo_config"]["seed"]
        cells = []
        for preset, episodes in RUNGS.items():
            result = test_success(run, preset, episodes, args.policy)
            success[preset].append(result["success_rate"])
            cells.append(f"{result['success_rate']:.3f} / {result['collision_rate']:.3f} / {result['timeout_rate']:.3f}")
            print(run, preset, cells[-1], flush=True)
        kept = selected_row(run)
        last = list(csv.DictReader((run / "metrics.csv").open()))[-1]
        lines.append(f"| {seed} | `{run.name}` | " + " | ".join(cells) +
                     f" | {int(kept['steps'])} | {float(kept['seconds']):.0f} | {float(last['seconds']):.0f} |")
    lines += ["", "(success / collision / timeout)", "",
              "| | " + " | ".join(RUNGS) + " |", "|---" * (len(RUNGS) + 1) + "|",
              f"| mean over {len(runs)} seeds [95% t interval] | " + " | ".join(mean_interval(success[p]) for p in RUNGS) + " |",
              "| spread (max - min) | " + " | ".join(f"{max(success[p]) - min(success[p]):.3f}" for p in RUNGS) + " |"]
    if args.ceiling:
        ceiling = {preset: f"{rate:.3f} ({n} cases)" for preset, rate, n in map(ceiling_success, map(Path, args.ceiling))}
        lines.append("| privileged ceiling | " + " | ".join(ceiling.get(p, "") for p in RUNGS) + " |")
    text = "\n".join(lines)
    print(text)
    if args.out:
        Path(args.out).write_text(text + "\n")


if __name__ == "__main__":
    main()
