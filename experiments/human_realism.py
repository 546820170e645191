"""How real are the human models: ADE/FDE (metres) of 12 predicted steps (4.8 s) after 8 observed
(3.2 s) on the five standard test sets of the trajectory-prediction literature (each held-out
scene's whole recording; formulas and hand-made models need no training on the other four), and
the share of people the prediction puts in contact (centres < 0.2 m) where the real ones were not.
See crowdnav.evaluation.realism for the protocol.
Run: python experiments/human_realism.py --splits DIR   (DIR: the split files' all_data/ folder)
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from crowdnav.data.ethucy import read_split_file
from crowdnav.evaluation.artifacts import machine_description as machine
from crowdnav.evaluation.realism import realism

TEST_SETS = {"ETH": ["biwi_eth"], "HOTEL": ["biwi_hotel"], "UNIV": ["students001", "students003"],
             "ZARA1": ["crowds_zara01"], "ZARA2": ["crowds_zara02"]}
PREDICTORS = ("constant_velocity", "linear", "orca", "social_force")


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--splits", required=True, help="folder of the split files (biwi_eth.txt, ...)")
    parser.add_argument("--predictors", nargs="+", default=list(PREDICTORS))
    args = parser.parse_args()
    print(f"machine: {machine()}, {time.strftime('%Y-%m-%d')}")
    print("\n| predictor | " + " | ".join(TEST_SETS) + " | mean | false contacts (mean) |")
    print("|---|" + "---|" * (len(TEST_SETS) + 2))
    for predictor in args.predictors:
        cells, ades, fdes, contacts = [], [], [], []
        for files in TEST_SETS.values():
            results = [realism(predictor, read_split_file(Path(args.splits) / f"{name}.txt")[0]) for name in files]
            people = sum(r.people for r in results)
            ade = sum(r.ade * r.people for r in results) / people
            fde = sum(r.fde * r.people for r in results) / people
            contacts.append(sum(r.false_contacts * r.people for r in results) / people)
            ades.append(ade)
            fdes.append(fde)
            cells.append(f"{ade:.2f} / {fde:.2f}")
        print(f"| {predictor} | " + " | ".join(cells) + f" | {np.mean(ades):.2f} / {np.mean(fdes):.2f} | "
              f"{np.mean(contacts):.3f} |", flush=True)


if __name__ == "__main__":
    main()
