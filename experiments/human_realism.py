"""How real are the human models: ADE/FDE (metres) of 12 predicted steps (4.8 s) after 8 observed
(3.2 s) on the five standard test sets of the trajectory-prediction literature (each held-out
scene's whole recording; formulas and hand-made models need no training on the other four), and
the share of people the prediction puts in contact (centres < 0.2 m) where the real ones were not.
See crowdnav.evaluation.realism for the protocol.
Run: python experiments/human_realism.py --splits DIR   (DIR: the split files' all_data/ folder);
`crowdnav predict --predictor NAME --data DIR --out FILE.json` writes one predictor's figures.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from crowdnav.evaluation.artifacts import machine_description as machine
from crowdnav.evaluation.realism import TEST_SETS, test_sets

PREDICTORS = ("constant_velocity", "linear", "orca", "social_force")


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--splits", required=True, help="folder of the split files (biwi_eth.txt, ...)")
    parser.add_argument("--predictors", nargs="+", default=list(PREDICTORS))
    args = parser.parse_args()
    print(f"machine: {machine()}, {time.strftime('%Y-%m-%d')}")
    print("\n| predictor | " + " | ".join(s.upper() for s in TEST_SETS) + " | mean | false contacts (mean) |")
    print("|---|" + "---|" * (len(TEST_SETS) + 2))
    for predictor in args.predictors:
        results = test_sets(predictor, args.splits)
        cells = [f"{r.ade:.2f} / {r.fde:.2f}" for r in results.values()]
        mean = lambda field: np.mean([getattr(r, field) for r in results.values()])  # noqa: E731
        print(f"| {predictor} | " + " | ".join(cells) + f" | {mean('ade'):.2f} / {mean('fde'):.2f} | "
              f"{mean('false_contacts'):.3f} |", flush=True)


if __name__ == "__main__":
    main()
