"""How sure a PPO robot's policy is on the states of a run's saved ceiling labels: the entropy of
its action distribution (nats) and the probability of its likeliest action, over every tenth
state of the labels file, beside the labels' own entropy.

Run: python experiments/clone_confidence.py --model RUN/model.pt --labels RUN/demonstrations_2.npz [...]
"""

from __future__ import annotations

import argparse

import numpy as np
import torch

from crowdnav.evaluation.artifacts import machine_description as machine
from crowdnav.policies.ppo_policy import load_ppo


def confidence(model: str, labels: str, every: int = 10) -> dict[str, float]:
    """The policy's entropy (mean, median), its likeliest action's probability (median) and the
    share of states where that exceeds 0.99, and the labels' mean entropy."""
    policy = load_ppo("ppo_group", model, v_pref=1.0).policy
    with np.load(labels) as data:
        rows = np.arange(0, len(data["target"]), every)
        obs = {k: torch.as_tensor(data[k][rows]) for k in policy.observation_space.spaces}
        target = torch.as_tensor(data["target"][rows])
    with torch.no_grad():
        distribution = policy.get_distribution(obs).distribution
    entropy, top = distribution.entropy(), distribution.probs.max(dim=1).values
    return {"entropy_mean": float(entropy.mean()), "entropy_median": float(entropy.median()),
            "top_median": float(top.median()), "top_above_0.99": float((top > 0.99).float().mean()),
            "labels_entropy_mean": float(-(target * torch.log(target.clamp(min=1e-12))).sum(dim=1).mean())}


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--model", nargs="+", required=True, help="ppo_group model files or training directories")
    parser.add_argument("--labels", nargs="+", required=True, help="one demonstrations_R.npz per model")
    args = parser.parse_args()
    if len(args.model) != len(args.labels):
        parser.error("give one --labels file per --model")
    torch.set_num_threads(1)
    print(f"machine: {machine()}\n")
    print("| model | entropy mean / median (nats) | likeliest action, median | share above 0.99 | labels' entropy |")
    print("|---|---|---|---|---|")
    for model, labels in zip(args.model, args.labels):
        c = confidence(model, labels)
        print(f"| `{model}` | {c['entropy_mean']:.2f} / {c['entropy_median']:.2f} | {c['top_median']:.3f} | "
              f"{c['top_above_0.99']:.2f} | {c['labels_entropy_mean']:.3f} |")


if __name__ == "__main__":
    main()
