"""A sweep: ORCA at two crowd sizes, seen and unseen by the humans, on local worker processes.

The same cells run as tasks on a Ray cluster with `--ray auto` (`run_sweep(..., ray_address=...)`,
or `crowdnav sweep SPEC --out DIR --ray auto`); the README says how to start one.
Run: python examples/sweep.py [--out runs/example_sweep] [--episodes 20] [--ray auto]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import yaml

from crowdnav.sweeps import load_spec, run_sweep

SPEC = {
    "policy": "orca",
    "evaluate": {"preset": "crowdnav", "episodes": 20},
    "grid": {"env.scenario.num_humans": [5, 10], "eval.robot.visible": [False, True]},
}


def main(out: str, episodes: int, workers: int, ray: str | None = None) -> Path:
    out_dir = Path(out)
    out_dir.mkdir(parents=True, exist_ok=True)
    spec_file = out_dir / "sweep.yaml"
    spec_file.write_text(yaml.safe_dump({**SPEC, "evaluate": {**SPEC["evaluate"], "episodes": episodes}}))
    results = run_sweep(load_spec(spec_file), out_dir, workers=workers, ray_address=ray, progress=False)
    print((results.parent / "summary.md").read_text())
    return results


if __name__ == "__main__":
    parser = argparse.ArgumentParser()
    parser.add_argument("--out", default="runs/example_sweep")
    parser.add_argument("--episodes", type=int, default=20)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--ray", default=None, help="a Ray cluster's address (auto: the one started here)")
    args = parser.parse_args()
    main(args.out, args.episodes, args.workers, args.ray)
