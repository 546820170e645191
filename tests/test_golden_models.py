"""Golden test: every shipped model (and the ORCA baseline) gives exactly its recorded test result.

Each runs through the command line on the 500 test cases, as the `evaluate_command` recorded
beside the model says. ORCA (numba, the same numbers on every CPU) must reproduce
`tests/golden/orca.json` (written by `python tests/golden/write_orca.py`). A learned model must
reproduce `tests/golden/learned.json`: its result with torch's CPU kernels pinned to their AVX2
versions, as tests/conftest.py pins them, because the kernels torch picks by CPU differ in the
last bits, enough to move one step of one episode; that file is tied to the model's own record
(`pretrained/<policy>.json`, the training machine's native numbers) by the last test here. A
refactor that changes any of them changed a shipped result.
"""

from __future__ import annotations

import json
import os
import shlex
from pathlib import Path

import pytest

from crowdnav.cli.main import main
from crowdnav.policies.model_files import PRETRAINED_DIR
from crowdnav.presets import load_preset

GOLDEN_DIR = Path(__file__).parent / "golden"
RATES = ("success_rate", "collision_rate", "timeout_rate", "intrusion_rate")
MEANS = ("time_to_goal", "discounted_return", "discomfort_frequency", "intrusions_per_episode",
         "intrusion_step_fraction")
LEARNED = json.loads((GOLDEN_DIR / "learned.json").read_text())
PINNED_NUMERICS = LEARNED.pop("numerics")


def reference(policy: str) -> tuple[list[str], dict[str, float]]:
    data = json.loads((GOLDEN_DIR / "orca.json").read_text()) if policy == "orca" else LEARNED[policy]
    argv = shlex.split(data["evaluate_command"])[1:]
    return argv, data[data.get("results", "test_invisible_5_humans")]


@pytest.mark.slow
@pytest.mark.parametrize("policy", ["orca", *LEARNED])
def test_shipped_result_is_reproduced_exactly(policy, tmp_path):
    assert {k: os.environ.get(k) for k in PINNED_NUMERICS} == PINNED_NUMERICS, "see tests/conftest.py"
    argv, expected = reference(policy)
    assert main(argv + ["--out", str(tmp_path), "--quiet"]) == 0
    got = json.loads((tmp_path / "summary.json").read_text())
    assert got["episodes"] == 500
    for key in RATES:
        if key in expected:
            assert got[key] == expected[key], key
    for key in MEANS:  # float sums: allow the last bits to move with summation order
        if key in expected:
            assert got[key] == pytest.approx(expected[key], rel=1e-12, abs=1e-12), key


@pytest.mark.parametrize("policy", list(LEARNED))
def test_the_pinned_reference_is_the_models_own_record_up_to_one_step_of_one_episode(policy):
    shipped = json.loads((PRETRAINED_DIR / f"{policy}.json").read_text())
    results = LEARNED[policy]["results"]
    record, pinned = shipped[results], LEARNED[policy][results]
    assert LEARNED[policy]["evaluate_command"] == shipped["evaluate_command"]
    assert pinned.keys() == record.keys()
    for key in RATES:
        if key in record:
            assert pinned[key] == record[key], key
    argv = shlex.split(shipped["evaluate_command"])[1:]
    preset = argv[argv.index("--preset") + 1] if "--preset" in argv else "crowdnav"
    successes = round(record["success_rate"] * 500)  # time to goal: the mean over successful episodes
    assert abs(pinned["time_to_goal"] - record["time_to_goal"]) <= load_preset(preset).time_step / successes + 1e-12
