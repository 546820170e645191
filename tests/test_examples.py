"""Every script in examples/ runs, on tiny settings, and leaves what it says it leaves."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def run(script: str, *args: str, cwd: Path) -> str:
    done = subprocess.run([sys.executable, str(EXAMPLES / script), *args], capture_output=True, text=True, cwd=cwd,
                          timeout=600)
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_every_example_is_tested():
    tested = {"gym_loop.py", "sb3_ppo.py", "custom_components.py", "sweep.py", "evaluate_view_report.py",
              "real_pedestrians.py"}
    assert {p.name for p in EXAMPLES.glob("*.py")} == tested


def test_gym_loop(tmp_path):
    out = run("gym_loop.py", "--episodes", "2", cwd=tmp_path)
    assert out.count("test case") == 2 and ("success" in out or "collision" in out or "timeout" in out)


@pytest.mark.slow
def test_sb3_ppo(tmp_path):
    assert "after 2048 training steps" in run("sb3_ppo.py", "--steps", "2048", cwd=tmp_path)


def test_custom_components(tmp_path):
    out = run("custom_components.py", "--episodes", "4", cwd=tmp_path)
    assert "ORCA among dawdlers" in out


@pytest.mark.slow
def test_sweep(tmp_path):
    out = run("sweep.py", "--out", "sweep", "--episodes", "2", "--workers", "1", cwd=tmp_path)
    assert (tmp_path / "sweep" / "results.csv").read_text().count("\n") == 5  # header and the 4 cells
    assert "success rate" in out


@pytest.mark.slow
def test_evaluate_view_report(tmp_path):
    run("evaluate_view_report.py", "--out", "rep", "--episodes", "2", cwd=tmp_path)
    for path in ("orca/summary.json", "orca/viewer.html", "sarl/viewer.html", "report/report.html", "report/report.md"):
        assert (tmp_path / "rep" / path).stat().st_size > 0, path


@pytest.mark.slow
def test_real_pedestrians(tmp_path):
    out = run("real_pedestrians.py", "--episodes", "2", "--out", "zara1.png", cwd=tmp_path)
    assert "intrusion into real groups" in out and (tmp_path / "zara1.png").stat().st_size > 0
