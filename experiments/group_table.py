"""Every robot policy in the group setting, on the same 500 test cases, in one run.

Strict (group_strict: entering a group's space ends the episode as a failure) and relaxed
(group_relaxed) settings; ORCA, social force, the shipped SARL and LM-SARL, and the shipped PPO
robots (or --model-dir DIR/<policy>). Brackets are 95% intervals (Wilson for rates, normal for means).
Run: python experiments/group_table.py [--settings group_strict] [--policies orca sarl ppo_group]
"""

from __future__ import annotations

import argparse
from pathlib import Path

from crowdnav.envs.rollout import run_episodes
from crowdnav.evaluation.artifacts import machine_description as machine
from crowdnav.evaluation.summary import summarize
from crowdnav.policies import make_policy
from crowdnav.policies.model_files import ModelFileError
from crowdnav.presets import load_preset
from crowdnav.sim.metrics import episode_metrics
from crowdnav.sim.splits import case_seed

POLICIES = ("orca", "social_force", "sarl", "lm_sarl", "ppo", "ppo_group")
COLUMNS = ("success_rate", "collision_rate", "intrusion_rate", "timeout_rate", "time_to_goal", "intrusion_step_fraction")


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--settings", nargs="+", default=["group_strict", "group_relaxed"])
    parser.add_argument("--policies", nargs="+", default=list(POLICIES), choices=POLICIES)
    parser.add_argument("--model-dir", default=None, help="directory with one training run per learned policy")
    parser.add_argument("--episodes", type=int, default=500)
    args = parser.parse_args()
    print(f"machine: {machine()}")
    print("\n| setting | policy | " + " | ".join(c.replace("_", " ") for c in COLUMNS) + " |")
    print("|---|---|" + "---|" * len(COLUMNS))
    for setting in args.settings:
        config = load_preset(setting)
        seeds = [case_seed(config.splits, "test", k) for k in range(args.episodes)]
        for policy in args.policies:
            model = Path(args.model_dir) / policy if args.model_dir and policy not in ("orca", "social_force") else None
            try:
                robot = make_policy(policy, config, model=model)
            except ModelFileError as err:
                print(f"| {setting} | {policy} | no model: {err} |" + " |" * (len(COLUMNS) - 1))
                continue
            records = run_episodes(config, lambda: robot, seeds, progress=False)
            s = summarize([episode_metrics(r, config.gamma, config.discomfort_dist) for r in records])
            print(f"| {setting} | {policy} | " + " | ".join(
                f"{s[c].value:.3f} [{s[c].low:.3f}, {s[c].high:.3f}]" for c in COLUMNS) + " |", flush=True)


if __name__ == "__main__":
    main()
