"""Every shipped robot policy among real pedestrians: the ETH/UCY scene presets, replay and reactive.

Replay: people walk their recorded tracks and ignore the robot (`human_model: replay`). Reactive:
they enter where and when the recording has them and head for where their track ends, moved by
social force (`human_model: social_force`), so they make way for the robot. The robot crosses each
scene's main flow; entering a real walking group's space (groups.txt) ends the episode, as in
group_strict. Brackets are 95% intervals (Wilson for rates, normal for means). Scenes other than
zara1 need $CROWDNAV_DATA (OpenTraj's datasets/ folder).
Run: python experiments/real_scenes.py [--scenes zara1 hotel] [--policies orca sarl] [--episodes 200]
"""

from __future__ import annotations

import argparse
import time

from crowdnav.evaluation.artifacts import machine_description as machine
from crowdnav.evaluation.evaluate import evaluate, split_seeds
from crowdnav.policies import make_policy
from crowdnav.presets import load_preset

SCENES = ("eth", "hotel", "zara1", "zara2", "univ")
POLICIES = ("orca", "social_force", "sarl", "lm_sarl", "ppo", "ppo_group")
HUMANS = {"replay": "replay", "reactive": "social_force"}
COLUMNS = ("success_rate", "collision_rate", "intrusion_rate", "timeout_rate", "time_to_goal", "path_length", "min_gap")


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--scenes", nargs="+", default=list(SCENES), choices=SCENES)
    parser.add_argument("--policies", nargs="+", default=list(POLICIES), choices=POLICIES)
    parser.add_argument("--humans", nargs="+", default=list(HUMANS), choices=list(HUMANS))
    parser.add_argument("--episodes", type=int, default=200)
    args = parser.parse_args()
    print(f"machine: {machine()}, {time.strftime('%Y-%m-%d')}, {args.episodes} test windows per scene")
    print("\n| scene | humans | policy | " + " | ".join(c.replace("_", " ") for c in COLUMNS) + " |")
    print("|---|---|---|" + "---|" * len(COLUMNS))
    success: dict[tuple[str, str], list[float]] = {}
    for scene in args.scenes:
        for humans in args.humans:
            config = load_preset(scene, {"human_model": HUMANS[humans]})
            seeds = split_seeds(config, "test", args.episodes)
            for policy in args.policies:
                s = evaluate(config, make_policy(policy, config), seeds, progress=False).summary
                success.setdefault((humans, policy), []).append(s["success_rate"].value)
                print(f"| {scene} | {humans} | {policy} | " + " | ".join(
                    f"{s[c].value:.2f} [{s[c].low:.2f}, {s[c].high:.2f}]" for c in COLUMNS) + " |", flush=True)
    print(f"\nmean success over {', '.join(args.scenes)}:")
    for (humans, policy), values in success.items():
        print(f"  {humans:<9}{policy:<14}{sum(values) / len(values):.2f}")


if __name__ == "__main__":
    main()
