"""Evaluate two policies, write each run, open its viewer, compare both in a report.

Run: python examples/evaluate_view_report.py [--out runs/example_report] [--episodes 20]
Then open OUT/orca/viewer.html (every episode, replayable) and OUT/report/report.html.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from crowdnav.evaluation.evaluate import evaluate, split_seeds, write_evaluation
from crowdnav.evaluation.runs import load_evaluation
from crowdnav.policies import make_policy
from crowdnav.presets import load_preset
from crowdnav.viz.report import write_report
from crowdnav.viz.viewer import write_viewer


def main(out: str, episodes: int) -> tuple[Path, Path]:
    config = load_preset("group_strict")
    seeds = split_seeds(config, "test", episodes)
    runs = []
    for name in ("orca", "sarl"):
        result = evaluate(config, make_policy(name, config), seeds, progress=False)
        run = Path(out) / name
        write_evaluation(run, result, config, {"policy": name, "preset": "group_strict", "split": "test"})
        viewer = write_viewer(load_evaluation(run), run / "viewer.html")
        print(f"{name}: success {result.summary['success_rate'].value:.2f}; replay it in {viewer}")
        runs.append(run)
    html, markdown = write_report(runs, Path(out) / "report")
    print(f"wrote {html} and {markdown}")
    return html, markdown


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--out", default="runs/example_report")
    parser.add_argument("--episodes", type=int, default=20)
    args = parser.parse_args()
    main(args.out, args.episodes)
