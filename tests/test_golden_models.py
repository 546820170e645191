"""Golden test: every shipped model (and the ORCA baseline) gives exactly its recorded test result.

Each runs through the command line on the 500 test cases, as the `evaluate_command` recorded
beside the model says, and must reproduce the numbers in `pretrained/<policy>.json` (ORCA's are in
`tests/golden/orca.json`, written by `python tests/golden/write_orca.py`). A refactor that changes any
of them changed a shipped result.
"""

from __future__ import annotations

import json
import shlex
from pathlib import Path

import pytest

from crowdnav.cli.main import main
from crowdnav.policies.model_files import PRETRAINED_DIR

GOLDEN_DIR = Path(__file__).parent / "golden"
RATES = ("success_rate", "collision_rate", "timeout_rate", "intrusion_rate")
MEANS = ("time_to_goal", "discounted_return", "discomfort_frequency", "intrusions_per_episode",
         "intrusion_step_fraction")


def reference(policy: str) -> tuple[list[str], dict[str, float]]:
    path = GOLDEN_DIR / "orca.json" if policy == "orca" else PRETRAINED_DIR / f"{policy}.json"
    data = json.loads(path.read_text())
    argv = shlex.split(data["evaluate_command"])[1:]
    return argv, data[data.get("evaluate_results", "test_invisible_5_humans")]


@pytest.mark.slow
@pytest.mark.parametrize("policy", ["orca", "cadrl", "lstm_rl", "sarl", "lm_sarl", "ppo", "ppo_group"])
def test_shipped_result_is_reproduced_exactly(policy, tmp_path):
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
