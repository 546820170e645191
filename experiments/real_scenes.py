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

from crowdnav.envs.rollout import run_episodes
from crowdnav.evaluation.artifacts import machine_description as machine
from crowdnav.evaluation.summary import summarize
from crowdnav.policies import make_policy
from crowdnav.presets import load_preset
from crowdnav.sim.metrics import episode_metrics
from crowdnav.sim.splits import case_seed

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
    for scene in args.scenes:
        for humans in args.humans:
            config = load_preset(scene, {"human_model": HUMANS[humans]})
            seeds = [case_seed(config.splits, "test", k) for k in range(args.episodes)]
            for policy in args.policies:
                robot = make_policy(policy, config)
                records = run_episodes(config, lambda: robot, seeds, progress=False)
                s = summarize([episode_metrics(r, config.gamma, config.discomfort_dist) for r in records])
                print(f"| {scene} | {humans} | {policy} | " + " | ".join(
                    f"{s[c].value:.2f} [{s[c].low:.2f}, {s[c].high:.2f}]" for c in COLUMNS) + " |", flush=True)


if __name__ == "__main__":
    main()
