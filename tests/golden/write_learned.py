"""Write tests/golden/learned.json: every shipped learned model's test result with torch's CPU
code paths pinned to AVX2 (`NUMERICS`, as tests/conftest.py sets them), the golden test's exact
reference on any x86 CPU with AVX2 (AVX-512 ones included).

A model's own file (`policies/pretrained/<policy>.json`) records what the training machine's
native kernels gave. Native kernels differ by CPU (AVX2, AVX-512) in the last bits, which can
move a near-tie of a planner: one step of one of the 500 episodes. So the model's file stays the
record, and this file is the exact check; the golden test also holds the two together (equal
rates, time to goal within one step of one episode).

Run once, on a state of the code that reproduces the models' own files (it was written from
fa9458b, whose CI reproduced them natively), as `python tests/golden/write_learned.py`; rerunning
it after a change would only copy that change into the reference.
"""

from __future__ import annotations

import os

# MKL's conditional numerical reproducibility, ATen's and oneDNN's kernel choice: AVX2 on every CPU
NUMERICS = {"MKL_CBWR": "AVX2,STRICT", "ATEN_CPU_CAPABILITY": "avx2", "ONEDNN_MAX_CPU_ISA": "AVX2"}
os.environ.update(NUMERICS)  # before torch loads

import json  # noqa: E402
import shlex  # noqa: E402
import tempfile  # noqa: E402
from pathlib import Path  # noqa: E402

from crowdnav.cli.main import main  # noqa: E402
from crowdnav.policies.model_files import PRETRAINED_DIR  # noqa: E402

LEARNED = ("cadrl", "lstm_rl", "sarl", "lm_sarl", "ppo", "ppo_group")
KEYS = ("success_rate", "collision_rate", "timeout_rate", "intrusion_rate", "time_to_goal", "discounted_return",
        "discomfort_frequency", "intrusions_per_episode", "intrusion_step_fraction")

if __name__ == "__main__":
    data = {"numerics": NUMERICS}
    for policy in LEARNED:
        shipped = json.loads((PRETRAINED_DIR / f"{policy}.json").read_text())
        results = shipped.get("evaluate_results", "test_invisible_5_humans")
        with tempfile.TemporaryDirectory() as out:
            main(shlex.split(shipped["evaluate_command"])[1:] + ["--out", out, "--quiet"])
            summary = json.loads((Path(out) / "summary.json").read_text())
        data[policy] = {"evaluate_command": shipped["evaluate_command"], "results": results,
                        results: {k: summary[k] for k in KEYS if k in shipped[results]}}
        print(policy, data[policy][results], flush=True)
    (Path(__file__).parent / "learned.json").write_text(json.dumps(data, indent=2) + "\n")
