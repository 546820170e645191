"""How much a value policy's test results vary over training seeds: one row per seed, then the mean
with a 95% confidence interval over seeds (Student t), on the 500 test cases of the crowdnav preset.

Train the seeds here (each run lands in OUT/seed_K, timed) or evaluate runs made before:
  python experiments/seed_spread.py --policy sarl --preset fast --seeds 0 1 2 --out runs/sarl_seeds
  python experiments/seed_spread.py --policy sarl --runs runs/a runs/b runs/c
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from crowdnav.envs.rollout import run_episodes
from crowdnav.evaluation.artifacts import machine_description as machine
from crowdnav.evaluation.summary import summarize
from crowdnav.policies import LEARNED_POLICIES, make_policy
from crowdnav.presets import load_preset
from crowdnav.sim.metrics import episode_metrics
from crowdnav.sim.splits import case_seed
from crowdnav.sweeps.sweep import t_975
from crowdnav.training.config import load_train_config
from crowdnav.training.td_value import train

METRICS = ("success_rate", "collision_rate", "time_to_goal", "discounted_return")


def test_results(policy: str, run: Path, episodes: int) -> dict[str, float]:
    config = load_preset("crowdnav")
    planner = make_policy(policy, config, model=run)
    seeds = [case_seed(config.splits, "test", k) for k in range(episodes)]
    records = run_episodes(config, lambda: planner, seeds, progress=False)
    summary = summarize([episode_metrics(r, config.gamma, config.discomfort_dist) for r in records])
    return {key: summary[key].value for key in METRICS}


def interval(values: list[float], rate: bool) -> str:
    mean = float(np.mean(values))
    if len(values) < 2:
        return f"{mean:.3f}"
    half = t_975(len(values) - 1) * np.std(values, ddof=1) / np.sqrt(len(values))
    low, high = (max(0.0, mean - half), min(1.0, mean + half)) if rate else (mean - half, mean + half)
    return f"{mean:.3f} [{low:.3f}, {high:.3f}]"


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--policy", default="sarl", choices=LEARNED_POLICIES)
    parser.add_argument("--runs", nargs="*", default=[], help="training run directories to evaluate")
    parser.add_argument("--preset", default="fast", help="training preset for --seeds")
    parser.add_argument("--seeds", nargs="*", type=int, default=[], help="train these seeds first")
    parser.add_argument("--out", default="runs/seed_spread", help="where --seeds runs are written")
    parser.add_argument("--episodes", type=int, default=500)
    args = parser.parse_args()
    print(f"machine: {machine()}")
    runs = [Path(r) for r in args.runs]
    durations: dict[Path, float] = {}
    for seed in args.seeds:
        run = Path(args.out) / f"seed_{seed}"
        start = time.perf_counter()
        train(load_train_config(args.preset, args.policy, {"seed": seed}), run, progress=False)
        durations[run] = time.perf_counter() - start
        runs.append(run)
    if not runs:
        parser.error("give --runs or --seeds")
    rows = {run: test_results(args.policy, run, args.episodes) for run in runs}
    print(f"\n| {args.policy} run | training (s) | success | collision | time to goal (s) | discounted return |")
    print("|---|---|---|---|---|---|")
    for run, r in rows.items():
        took = f"{durations[run]:.0f}" if run in durations else ""
        print(f"| {run} | {took} | " + " | ".join(f"{r[k]:.3f}" for k in METRICS) + " |")
    print(f"| mean over {len(runs)} seeds, 95% CI | | "
          + " | ".join(interval([r[k] for r in rows.values()], k.endswith("_rate")) for k in METRICS) + " |")


if __name__ == "__main__":
    main()
