"""The value planners with each lookahead predictor: how much a robot loses when it cannot ask the
simulator where the humans go, and how much of that a learned predictor wins back.

Shipped models; the group_relaxed setting (walking groups, social force humans who see the robot)
and CrowdNav's own (ORCA humans, invisible robot). Brackets are 95% Wilson intervals.
Run: python experiments/lookahead_table.py [--policies sarl lm_sarl] [--episodes 200 500]
"""

from __future__ import annotations

import argparse
import time

from crowdnav.evaluation.artifacts import machine_description as machine
from crowdnav.evaluation.evaluate import evaluate, split_seeds
from crowdnav.policies import make_policy
from crowdnav.presets import load_preset

PRESETS = ("group_relaxed", "crowdnav")
PREDICTORS = ("simulator", "learned", "constant_velocity")
COLUMNS = ("success_rate", "collision_rate", "timeout_rate", "time_to_goal")


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--policies", nargs="+", default=["sarl"])
    parser.add_argument("--episodes", nargs=2, type=int, default=[200, 500], metavar=("GROUP_RELAXED", "CROWDNAV"))
    args = parser.parse_args()
    print(f"machine: {machine()}, {time.strftime('%Y-%m-%d')}")
    print("\n| setting | test cases | policy | lookahead | " + " | ".join(c.replace("_", " ") for c in COLUMNS) + " |")
    print("|---|---|---|---|" + "---|" * len(COLUMNS))
    for preset, episodes in zip(PRESETS, args.episodes):
        config = load_preset(preset)
        seeds = split_seeds(config, "test", episodes)
        for policy in args.policies:
            for predictor in PREDICTORS:
                s = evaluate(config, make_policy(policy, config, lookahead=predictor), seeds, progress=False).summary
                print(f"| {preset} | {episodes} | {policy} | {predictor} | " + " | ".join(
                    f"{s[c].value:.3f} [{s[c].low:.3f}, {s[c].high:.3f}]" for c in COLUMNS) + " |", flush=True)


if __name__ == "__main__":
    main()
