"""Table I of Chen et al. 2019 beside our numbers on the 500 test cases, for every available policy.

Settings: invisible robot with 5 humans (the paper's), visible robot, and square crossing.
Learned policies use the models shipped in the package (or --model-dir DIR/<policy>).
Run: python experiments/reproduce_table.py [--policies sarl lm_sarl]
"""

from __future__ import annotations

import argparse
from pathlib import Path

from crowdnav.envs.rollout import run_episodes
from crowdnav.evaluation.artifacts import machine_description as machine
from crowdnav.evaluation.summary import summarize
from crowdnav.policies import LEARNED_POLICIES, make_policy
from crowdnav.policies.model_files import ModelFileError
from crowdnav.presets import load_preset
from crowdnav.sim.metrics import episode_metrics
from crowdnav.sim.splits import case_seed

# Chen et al. 2019, Table I (invisible robot, 5 humans): success / collision / time to goal / reward.
PUBLISHED = {
    "orca": "0.43 / 0.57 / 10.86 / 0.054",
    "cadrl": "0.78 / 0.22 / 10.80 / 0.222",
    "lstm_rl": "0.95 / 0.03 / 11.82 / 0.279",
    "sarl": "0.99-1.00 / 0.00 / 10.55 / 0.338",  # secondary sources disagree: 0.99 or 1.00
    "lm_sarl": "1.00 / 0.00 / 10.46 / 0.342",
}
SETTINGS = {
    "invisible": {},
    "visible": {"robot.visible": True},
    "square crossing": {"scenario.type": "square_crossing"},
}


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--model-dir", default=None, help="directory with one training run per policy")
    parser.add_argument("--episodes", type=int, default=500)
    parser.add_argument("--policies", nargs="+", default=["orca", *LEARNED_POLICIES],
                        choices=["orca", *LEARNED_POLICIES], help="rows to measure (default: all)")
    args = parser.parse_args()
    print(f"machine: {machine()}")
    print("\n| policy | setting | success | collision | time to goal (s) | discounted return | published (success / collision / time / reward) |")
    print("|---|---|---|---|---|---|---|")
    for policy in args.policies:
        for setting, overrides in SETTINGS.items():
            config = load_preset("crowdnav", overrides)
            model = Path(args.model_dir) / policy if args.model_dir and policy in LEARNED_POLICIES else None
            try:
                planner = make_policy(policy, config, model=model)
            except ModelFileError as err:
                print(f"| {policy} | {setting} | no model: {err} | | | | |")
                break
            seeds = [case_seed(config.splits, "test", k) for k in range(args.episodes)]
            records = run_episodes(config, lambda: planner, seeds, progress=False)
            s = summarize([episode_metrics(r, config.gamma, config.discomfort_dist) for r in records])

            def fmt(key: str) -> str:
                e = s[key]
                return f"{e.value:.3f} [{e.low:.3f}, {e.high:.3f}]"

            published = PUBLISHED[policy] if setting == "invisible" else ""
            print(f"| {policy} | {setting} | {fmt('success_rate')} | {fmt('collision_rate')} | {fmt('time_to_goal')} "
                  f"| {fmt('discounted_return')} | {published} |")


if __name__ == "__main__":
    main()
