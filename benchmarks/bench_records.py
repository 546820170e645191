"""Writing an evaluation's episode records: the 500 records of `evaluate --policy orca` on the
test split, each written atomically by `np.savez` (how crowdnav wrote them before) and by
`save_record` (`crowdnav.sim.npz`), into fresh directories, the two alternating round by round.

    python benchmarks/bench_records.py [--rounds 7] [--dir DIR]

Prints min / median / max over rounds of the seconds per 500 records and the ratio of the medians.
"""

from __future__ import annotations

import argparse
import os
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np

from common import host_speed, machine
from crowdnav.evaluation.evaluate import evaluate, split_seeds
from crowdnav.policies import make_policy
from crowdnav.presets import load_preset
from crowdnav.sim.record import save_record


def with_np_savez(record, path: Path) -> None:
    tmp = path.with_name(path.name + ".tmp.npz")
    np.savez(tmp, **record.to_arrays())
    tmp.replace(path)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=7)
    parser.add_argument("--dir", type=Path, default=None, help="where to write (default: the temporary directory)")
    args = parser.parse_args()
    config = load_preset("crowdnav")
    records = evaluate(config, make_policy("orca", config), split_seeds(config, "test"), progress=False).records
    print(f"{machine()}, load average {os.getloadavg()[0]:.2f}, {host_speed()}; {len(records)} records")
    writers = {"np.savez": with_np_savez, "save_record": save_record}
    seconds: dict[str, list[float]] = {name: [] for name in writers}
    for _ in range(args.rounds):
        for name, write in writers.items():
            with tempfile.TemporaryDirectory(dir=args.dir) as out:
                start = time.perf_counter()
                for record in records:
                    write(record, Path(out) / f"episode_{record.seed}.npz")
                seconds[name].append(time.perf_counter() - start)
    print("| writer | s per 500 records (min / median / max) |")
    print("|---|---|")
    for name, values in seconds.items():
        print(f"| {name} | {min(values):.3f} / {statistics.median(values):.3f} / {max(values):.3f} |")
    ratio = statistics.median(seconds["np.savez"]) / statistics.median(seconds["save_record"])
    print(f"np.savez / save_record: {ratio:.2f}")


if __name__ == "__main__":
    main()
