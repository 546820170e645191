"""The curriculum experiment: group-aware PPO trained relaxed -> strict against strict only.

Both arms train `ppo_group` for the same number of env steps with the same settings and seeds;
the curriculum arm plays group_relaxed (intrusions only measured) for the first half of the steps,
then group_strict. Each run's best model on validation is evaluated on the 500 strict test cases.
Writes DIR/<arm>_seed<k>/ (training runs), DIR/results.md (table with 95% intervals over seeds)
and DIR/learning_curves.png. Runs already finished are reused, unfinished ones resumed.
Run: python experiments/curriculum_experiment.py --seeds 0 1 2 --steps 1500000 --workers 2
"""

from __future__ import annotations

import argparse
import multiprocessing
import time
from pathlib import Path

import numpy as np

from crowdnav.envs.rollout import run_episodes
from crowdnav.evaluation.artifacts import machine_description as machine
from crowdnav.evaluation.summary import summarize
from crowdnav.policies import make_policy
from crowdnav.presets import load_preset
from crowdnav.sim.metrics import episode_metrics
from crowdnav.sim.splits import case_seed
from crowdnav.training.ppo import RELAXED, STATE_FILE, RunState, load_ppo_config, train_ppo

METRICS = ("success_rate", "collision_rate", "intrusion_rate", "timeout_rate", "time_to_goal")
T_975 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571}  # Student t, two-sided 95%, by degrees of freedom


def arm_config(arm: str, seed: int, steps: int):
    overrides = {"seed": seed, "total_steps": steps}
    if arm == "curriculum":
        overrides["curriculum"] = [{"name": "relaxed", "env_overrides": RELAXED, "max_steps": steps // 2}]
    return load_ppo_config("default", "ppo_group", overrides)


def train_one(job: tuple[str, int, int, str]) -> float:
    arm, seed, steps, out = job
    run = Path(out)
    state = run / STATE_FILE
    if state.exists() and RunState.model_validate_json(state.read_text()).steps >= steps:
        return 0.0
    start = time.perf_counter()
    train_ppo(arm_config(arm, seed, steps), run, resume=state.exists(), progress=False)
    return time.perf_counter() - start


def test_results(run: Path, episodes: int) -> dict[str, float]:
    config = load_preset("group_strict")
    robot = make_policy("ppo_group", config, model=run)
    seeds = [case_seed(config.splits, "test", k) for k in range(episodes)]
    records = run_episodes(config, lambda: robot, seeds, progress=False)
    summary = summarize([episode_metrics(r, config.gamma, config.discomfort_dist) for r in records])
    return {k: summary[k].value for k in METRICS}


def interval(values: list[float]) -> str:
    mean = float(np.mean(values))
    if len(values) < 2:
        return f"{mean:.3f}"
    half = T_975[len(values) - 1] * float(np.std(values, ddof=1)) / np.sqrt(len(values))
    return f"{mean:.3f} [{mean - half:.3f}, {mean + half:.3f}]"


def phase_table(runs: dict[tuple[str, int], Path], steps: int) -> str:
    """What the validations of each arm show in the first and second half of training (means over
    the validations of all seeds; outcomes of the 100 strict validation cases)."""
    import csv

    lines = ["| arm | steps | validations | success | collision | intrusion | timeout |", "|---|---|---|---|---|---|---|"]
    for arm in ("strict", "curriculum"):
        for label, low, high in (("first half", 1, steps // 2), ("second half", steps // 2 + 1, steps)):
            rows = [r for (a, _), run in runs.items() if a == arm
                    for r in csv.DictReader((run / "metrics.csv").open())
                    if low <= int(r["steps"]) <= high and int(r["steps"]) > 4096]  # the first row is untrained
            mean = lambda k: float(np.mean([float(r[k]) for r in rows]))  # noqa: E731
            lines.append(f"| {arm} | {label} | {len(rows)} | " + " | ".join(
                f"{mean(k):.2f}" for k in ("val_success", "val_collision", "val_intrusion", "val_timeout")) + " |")
    return "\n".join(lines)


def learning_curves(out: Path, runs: dict[tuple[str, int], Path]) -> Path:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(7, 4))
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    colors = {"strict": "tab:red", "curriculum": "tab:blue"}
    for (arm, seed), run in runs.items():
        rows = [line.split(",") for line in (run / "metrics.csv").read_text().splitlines()]
        header = rows[0]
        steps = [int(r[header.index("steps")]) for r in rows[1:]]
        success = [float(r[header.index("val_success")]) for r in rows[1:]]
        ax.plot(steps, success, color=colors[arm], alpha=0.7, label=f"{arm}" if seed == min(s for _, s in runs) else None)
    ax.set_xlabel("env steps")
    ax.set_ylabel("strict validation success (100 cases)")
    ax.set_ylim(0, 1)
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    path = out / "learning_curves.png"
    fig.savefig(path, dpi=110)
    return path


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--seeds", nargs="+", type=int, default=[0, 1, 2])
    parser.add_argument("--steps", type=int, default=1_500_000)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--episodes", type=int, default=500)
    parser.add_argument("--out", default="runs/curriculum")
    args = parser.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    print(f"machine: {machine()}")
    runs = {(arm, seed): out / f"{arm}_seed{seed}" for seed in args.seeds for arm in ("strict", "curriculum")}
    jobs = [(arm, seed, args.steps, str(run)) for (arm, seed), run in runs.items()]
    with multiprocessing.get_context("spawn").Pool(args.workers) as pool:
        durations = dict(zip(runs, pool.map(train_one, jobs)))
    results = {key: test_results(run, args.episodes) for key, run in runs.items()}
    lines = ["| arm | seed | training (s) | " + " | ".join(k.replace("_", " ") for k in METRICS) + " |",
             "|---|---|---|" + "---|" * len(METRICS)]
    for (arm, seed), r in results.items():
        took = f"{durations[(arm, seed)]:.0f}" if durations[(arm, seed)] else "reused"
        lines.append(f"| {arm} | {seed} | {took} | " + " | ".join(f"{r[k]:.3f}" for k in METRICS) + " |")
    for arm in ("strict", "curriculum"):
        values = [r for (a, _), r in results.items() if a == arm]
        lines.append(f"| {arm}, mean over {len(values)} seeds, 95% CI | | | "
                     + " | ".join(interval([v[k] for v in values]) for k in METRICS) + " |")
    table = "\n".join(lines) + "\n\n" + phase_table(runs, args.steps)
    (out / "results.md").write_text(table + "\n")
    print(table)
    print(f"wrote {learning_curves(out, runs)} and {out / 'results.md'}")


if __name__ == "__main__":
    main()
