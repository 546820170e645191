"""Sweeps: the same results serially, on local processes and on a real local Ray cluster; a worker
killed mid-cell; an interrupted sweep resumed; bad specs refused before any cell runs."""

from __future__ import annotations

import hashlib
import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
import yaml

from crowdnav.cli.main import main
from crowdnav.sim.env_threads import default_threads
from crowdnav.sweeps import load_spec, run_sweep
from crowdnav.sweeps.cell import RESULT_FILE, RUNNING_FILE
from crowdnav.sweeps.executors import share_cpus

pytestmark = pytest.mark.xdist_group("test_sweeps")  # one worker builds the module's fixtures once

SPEC = {"policy": "cadrl", "train": {"preset": "smoke"}, "evaluate": {"preset": "crowdnav", "episodes": 10},
        "grid": {"seed": [0, 1], "env.scenario.num_humans": [2, 3]}}  # 2 cells x 2 seeds


def write_spec(tmp_path: Path, data: dict = SPEC) -> Path:
    path = tmp_path / "spec.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


@pytest.fixture(scope="module")
def serial_sweep(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("serial")
    run_sweep(load_spec(write_spec(out)), out / "sweep", workers=1, progress=False)
    return out / "sweep"


@pytest.fixture(scope="module")
def serial_results(serial_sweep) -> str:
    return (serial_sweep / "results.csv").read_text()


def kill_first_running_cell(out: Path, stop: threading.Event) -> list[int]:
    """Kill (SIGKILL) the process of the first cell seen running; returns the pids killed."""
    killed: list[int] = []
    while not stop.is_set() and not killed:
        for pid_file in (out / "cells").glob(f"*/{RUNNING_FILE}") if (out / "cells").exists() else []:
            try:
                pid = int(pid_file.read_text())
                os.kill(pid, signal.SIGKILL)
                killed.append(pid)
                break
            except (ValueError, OSError):
                continue
        time.sleep(0.05)
    return killed


def run_with_a_kill(spec_path: Path, out: Path, **kwargs) -> tuple[str, list[int]]:
    stop = threading.Event()
    killed: list[int] = []
    killer = threading.Thread(target=lambda: killed.extend(kill_first_running_cell(out, stop)))
    killer.start()
    try:
        results = run_sweep(load_spec(spec_path), out, progress=False, **kwargs)
    finally:
        stop.set()
        killer.join()
    return results.read_text(), killed


def test_a_local_worker_process_gets_its_share_of_the_cpus_unless_the_user_set_one(monkeypatch):
    environ = {k: v for k, v in os.environ.items() if k != "OMP_NUM_THREADS"}
    monkeypatch.setattr(os, "environ", environ)  # (what a spawned worker starts from)
    share_cpus(1)
    assert environ["OMP_NUM_THREADS"] == "1" and default_threads() == 1
    environ["OMP_NUM_THREADS"] = "7"
    share_cpus(1)
    assert environ["OMP_NUM_THREADS"] == "7"


@pytest.mark.slow
def test_local_processes_give_the_serial_results_even_when_a_worker_dies(tmp_path, serial_results):
    text, killed = run_with_a_kill(write_spec(tmp_path), tmp_path / "sweep", workers=2)
    assert killed, "no cell was seen running"
    assert text == serial_results
    assert (tmp_path / "sweep" / "summary.md").exists() and (tmp_path / "sweep" / "success_rate.png").exists()


@pytest.mark.slow
def test_ray_cluster_gives_the_serial_results_even_when_a_worker_dies(tmp_path, serial_results, ray_cluster):
    text, killed = run_with_a_kill(write_spec(tmp_path), tmp_path / "killed", ray_address=ray_cluster)
    assert killed, "no cell was seen running"
    assert text == serial_results


@pytest.mark.slow
def test_an_interrupted_sweep_resumes_without_recomputing_finished_cells(tmp_path, serial_results):
    spec, out = write_spec(tmp_path), tmp_path / "sweep"
    proc = subprocess.Popen([sys.executable, "-m", "crowdnav.cli.main", "sweep", str(spec), "--out", str(out),
                             "--workers", "1", "-q"])
    try:
        deadline = time.time() + 120
        while not list(out.glob(f"cells/*/{RESULT_FILE}")) and time.time() < deadline:
            time.sleep(0.1)
    finally:
        proc.kill()
        proc.wait()
    done = {p: p.stat().st_mtime_ns for p in out.glob(f"cells/*/{RESULT_FILE}")}
    assert 1 <= len(done) < 4
    assert main(["sweep", str(spec), "--out", str(out), "--workers", "1", "-q"]) == 0
    assert {p: p.stat().st_mtime_ns for p in done} == done  # finished cells were not run again
    assert (out / "results.csv").read_text() == serial_results


@pytest.mark.parametrize("text, message", [
    ("policy: orca\ngrid: {seed: [0]}\nevaluate: {episodes: 5, colour: red}\n", "evaluate.colour: Extra inputs"),
    ("policy: orca\ngrid: {seed: []}\n", "grid.seed: an empty list gives no cells"),
    ("policy: orca\ngrid: {seed: [0\n", "is not valid YAML"),
    ("policy: orca\ngrid: {humans: [3]}\n", "unknown cell parameter 'humans'"),
    ("policy: orca\ngrid: {env.scenario.num_human: [3]}\n", "'num_human' is not a field of the scenario"),
    ("policy: orca\ngrid: {model: [runs/orca]}\n", "model applies to learned policies only"),
    ("policy: sarl\ngrid: {model: [no/such/run]}\n", "no model at /"),
    ("policy: sarl\ntrain: {preset: smoke}\ngrid: {model: [runs/sarl]}\n", "evaluates what it trains"),
])
def test_bad_specs_are_one_message_before_any_cell_runs(tmp_path, capsys, text, message):
    spec = tmp_path / "spec.yaml"
    spec.write_text(text)
    assert main(["sweep", str(spec), "--out", str(tmp_path / "out"), "-q"]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err
    assert not (tmp_path / "out" / "cells").exists()


def test_grid_bundles_vary_parameters_together():
    from crowdnav.sweeps.spec import SweepSpec

    spec = SweepSpec(policy="orca", grid={"policy": ["orca", "linear"], "crowd": [
        {"env.scenario.num_humans": 5, "env.scenario.circle_radius": 4.0},
        {"env.scenario.num_humans": 20, "env.scenario.circle_radius": 10.0}]})
    cells = spec.expand()
    assert len(cells) == 4
    assert {"policy": "linear", "env.scenario.num_humans": 20, "env.scenario.circle_radius": 10.0} in cells


def test_a_grid_of_whole_config_sections_is_summarised_per_section(tmp_path):
    """Grid values may be mappings (a reward section, as in the reward study); the summary has a
    row for each one. (An evaluate-only sweep has no seeds to vary: they would replicate one run.)"""
    rewards = [{"env.reward": {"type": "crowdnav"}}, {"env.reward": {"type": "progress", "c_disc": 0.5}}]
    spec = load_spec(write_spec(tmp_path, {"policy": "orca", "evaluate": {"preset": "crowdnav", "episodes": 3},
                                           "grid": {"reward": rewards}}))
    run_sweep(spec, tmp_path / "out", progress=False)
    rows = (tmp_path / "out" / "summary.md").read_text().splitlines()[2:]
    assert len(rows) == 2 and all("| 1 |" in row for row in rows)
    assert '"progress"' in rows[1] and (tmp_path / "out" / "success_rate.png").is_file()


@pytest.mark.slow
def test_an_evaluation_sweep_of_trained_models_summarises_them_as_seeds(tmp_path, monkeypatch, serial_sweep):
    """`model` cells evaluate models trained elsewhere (paths relative to where the sweep runs):
    each gives the metrics its training sweep measured, and the models trained with seeds 0 and 1
    are one setting's two seeds."""
    trained = {}
    for cell in (serial_sweep / "cells").iterdir():
        params = json.loads((cell / "params.json").read_text())
        if params["env.scenario.num_humans"] == 2:
            trained[params["seed"]] = (cell.relative_to(serial_sweep) / "train",
                                       json.loads((cell / RESULT_FILE).read_text()))
    monkeypatch.chdir(serial_sweep)
    spec = {"policy": SPEC["policy"], "evaluate": SPEC["evaluate"], "grid": {"env.scenario.num_humans": [2], "trained": [
        {"seed": seed, "model": str(path)} for seed, (path, _) in sorted(trained.items())]}}  # evaluation only
    run_sweep(load_spec(write_spec(tmp_path, spec)), tmp_path / "out", progress=False)
    for cell in (tmp_path / "out" / "cells").iterdir():
        row = json.loads((cell / RESULT_FILE).read_text())
        expected = trained[row["seed"]][1]
        assert {k: v for k, v in row.items() if k not in ("model", "model_sha256")} == expected
        weights = serial_sweep / row["model"] / "model.pt"
        assert row["model_sha256"] == hashlib.sha256(weights.read_bytes()).hexdigest()  # which weights it played
    header, _, *rows = (tmp_path / "out" / "summary.md").read_text().splitlines()
    assert len(rows) == 1 and "| 2 |" in rows[0] and "model" not in header
