"""Write tests/golden/orca.json: the ORCA baseline's test result, the golden test's reference.

Run once on a state of the code whose results are right (it was written before the extension-point
refactor); rerunning it after a change would only copy that change into the reference.
"""

from __future__ import annotations

import json
import shlex
import tempfile
from pathlib import Path

from crowdnav.cli.main import main

COMMAND = "crowdnav evaluate --policy orca"
KEYS = ("success_rate", "collision_rate", "timeout_rate", "time_to_goal", "discounted_return", "discomfort_frequency")

if __name__ == "__main__":
    with tempfile.TemporaryDirectory() as out:
        main(shlex.split(COMMAND)[1:] + ["--out", out, "--quiet"])
        summary = json.loads((Path(out) / "summary.json").read_text())
    data = {"policy": "orca", "evaluate_command": COMMAND,
            "test_invisible_5_humans": {k: summary[k] for k in KEYS}}
    (Path(__file__).parent / "orca.json").write_text(json.dumps(data, indent=2) + "\n")
