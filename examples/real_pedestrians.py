"""A robot among real people: the UCY zara1 recording (shipped), replayed and reactive, and a picture.

Run: python examples/real_pedestrians.py [--episodes 20] [--out runs/example_zara1.png]
Other scenes (eth, hotel, zara2, univ) need CROWDNAV_DATA, a copy of OpenTraj's datasets/ folder.
"""

from __future__ import annotations

import argparse

from crowdnav.evaluation.evaluate import evaluate, split_seeds
from crowdnav.policies import make_policy
from crowdnav.presets import load_preset
from crowdnav.viz.trajectory import plot_trajectories


def main(episodes: int, picture: str) -> dict[str, float]:
    success = {}
    for humans in ("replay", "social_force"):  # people on their recorded tracks, or making way
        config = load_preset("zara1", {"human_model": humans})
        result = evaluate(config, make_policy("sarl", config), split_seeds(config, "test", episodes), progress=False)
        s = result.summary
        success[humans] = s["success_rate"].value
        print(f"SARL in zara1 ({humans}): success {s['success_rate'].value:.2f}, "
              f"intrusion into real groups {s['intrusion_rate'].value:.2f}")
    print(f"wrote {plot_trajectories(result.records[0], picture)}")
    return success


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--episodes", type=int, default=20)
    parser.add_argument("--out", default="runs/example_zara1.png")
    args = parser.parse_args()
    main(args.episodes, args.out)
