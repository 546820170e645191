"""Ship a trained PPO robot with the package: its model, metrics.csv, train_config.yaml, and a
json with its command, seed, durations and strict test results (500 cases of group_strict).
Run: python experiments/ship_ppo.py --run runs/curriculum/curriculum_seed0 --command "..."
"""

from __future__ import annotations

import argparse
import csv
import json
import shutil
from pathlib import Path

import yaml

from crowdnav.evaluation.artifacts import machine_description as machine
from crowdnav.evaluation.evaluate import evaluate, split_seeds
from crowdnav.evaluation.summary import summary_json
from crowdnav.policies import make_policy
from crowdnav.policies.model_files import PRETRAINED_DIR
from crowdnav.presets import load_preset
from crowdnav.training.run_log import validation_score

KEYS = ("success_rate", "collision_rate", "intrusion_rate", "timeout_rate", "time_to_goal", "discounted_return",
        "intrusions_per_episode", "intrusion_step_fraction")


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--run", required=True, help="the training run directory")
    parser.add_argument("--policy", default="ppo_group")
    parser.add_argument("--command", required=True, help="the command that trained the run, for the record")
    args = parser.parse_args()
    run = Path(args.run)
    rows = list(csv.DictReader((run / "metrics.csv").open()))
    best = max(rows, key=validation_score)  # as model.pt was kept
    first = next(r for r in rows if float(r["val_success"]) >= float(best["val_success"]))
    config = load_preset("group_strict")
    robot = make_policy(args.policy, config, model=run)
    summary = summary_json(evaluate(config, robot, split_seeds(config, "test", 500), progress=False).summary)
    train_config = yaml.safe_load((run / "train_config.yaml").read_text())["ppo_config"]
    data = {
        "policy": args.policy,
        "command": args.command,
        "seed": train_config["seed"],
        "selected": f"best on 100 strict validation cases: after {best['steps']} env steps "
                    f"(val success {float(best['val_success']):.2f})",
        "training_seconds": float(rows[-1]["seconds"]),
        "seconds_to_selected_success": float(first["seconds"]),
        "duration_note": "wall time of the run's own clock (rollouts, updates and validation) on a host shared "
                         "with another training run",
        "machine": machine(),
        "evaluate_command": f"crowdnav evaluate --policy {args.policy} --preset group_strict",
        "evaluate_results": "test_group_strict",
        "test_group_strict": {k: summary[k] for k in KEYS},
    }
    shutil.copy(run / "model.pt", PRETRAINED_DIR / f"{args.policy}.pt")
    shutil.copy(run / "metrics.csv", PRETRAINED_DIR / f"{args.policy}.metrics.csv")
    shutil.copy(run / "train_config.yaml", PRETRAINED_DIR / f"{args.policy}.train_config.yaml")
    (PRETRAINED_DIR / f"{args.policy}.json").write_text(json.dumps(data, indent=2) + "\n")
    print(json.dumps(data, indent=2))


if __name__ == "__main__":
    main()
