"""The documentation site builds with every warning an error, its command reference from the parser."""

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_the_docs_site_builds_strictly(tmp_path):
    done = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "-d", str(tmp_path / "site")], cwd=ROOT,
                          capture_output=True, text=True, env={**os.environ, "NO_MKDOCS_2_WARNING": "1"})
    assert done.returncode == 0, done.stdout + done.stderr
    cli = (tmp_path / "site" / "reference" / "cli" / "index.html").read_text()
    assert "crowdnav evaluate" in cli and "--policy" in cli  # written from the parser
    api = (tmp_path / "site" / "reference" / "api" / "index.html").read_text()
    assert "CrowdSimulator" in api and "follow_tracks" in api  # written from the docstrings
