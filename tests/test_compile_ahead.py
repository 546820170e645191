"""A first command-line run compiles on two cores (`crowdnav.sim.compile_ahead`): what the forked
child may and may not do. `tests/test_cold_start.py` checks a real first run end to end."""

from __future__ import annotations

import os
import sys
import time
from dataclasses import fields

import numpy as np
import pytest
from numba import njit

from crowdnav.presets import load_preset
from crowdnav.sim import compile_ahead
from crowdnav.sim.simulator import CrowdSimulator


@njit(cache=True)
def _never_called(x):  # never compiled anywhere: its cache holds nothing, as on a first run
    return x


@njit(cache=True)
def _called(x):
    return x


@pytest.fixture
def may_fork(monkeypatch):
    """A process that has not forked yet and has no torch loaded (as a command line's ORCA run)."""
    monkeypatch.setattr(compile_ahead, "_forked", False)
    monkeypatch.delitem(sys.modules, "torch", raising=False)
    monkeypatch.delenv("CROWDNAV_COMPILE_AHEAD", raising=False)


def test_the_child_works_on_a_copy_its_files_reach_the_parent_and_its_errors_do_not(tmp_path, may_fork):
    touched = []

    def work():
        touched.append("child")
        (tmp_path / "compiled").write_text("by the child")
        raise RuntimeError("dropped with the child")

    with compile_ahead.allowed():
        child = compile_ahead.in_child(work, first_run_sign=_never_called)
        assert child is not None
        child.wait()
        assert (tmp_path / "compiled").read_text() == "by the child"
        assert touched == []  # the parent's objects are its own
        assert compile_ahead.in_child(work, first_run_sign=_never_called) is None  # once per process


def test_a_child_past_the_wait_limit_is_killed_and_the_parent_goes_on(tmp_path, may_fork, monkeypatch):
    monkeypatch.setattr(compile_ahead, "WAIT_LIMIT_S", 0.2)

    def work():
        time.sleep(30)
        (tmp_path / "finished").write_text("too late")

    with compile_ahead.allowed():
        child = compile_ahead.in_child(work, first_run_sign=_never_called)
        start = time.monotonic()
        child.wait()
    assert time.monotonic() - start < 5
    with pytest.raises(ChildProcessError):  # reaped: no child left behind
        os.waitpid(child.pid, 0)
    assert not (tmp_path / "finished").exists()


def test_no_fork_outside_the_command_line_when_turned_off_after_a_first_run_or_with_torch(monkeypatch, may_fork):
    def work():
        raise AssertionError("no child should run")

    assert compile_ahead.in_child(work, first_run_sign=_never_called) is None  # a library user's process
    monkeypatch.setenv("CROWDNAV_COMPILE_AHEAD", "0")
    with compile_ahead.allowed():
        assert compile_ahead.in_child(work, first_run_sign=_never_called) is None
    monkeypatch.delenv("CROWDNAV_COMPILE_AHEAD")
    _called(1)
    with compile_ahead.allowed():
        assert compile_ahead.never_compiled(_never_called) and not compile_ahead.never_compiled(_called)
        assert compile_ahead.in_child(work, first_run_sign=_called) is None
        monkeypatch.setitem(sys.modules, "torch", object())
        assert compile_ahead.in_child(work, first_run_sign=_never_called) is None


def test_compiling_the_step_ahead_changes_nothing_the_simulator_plays():
    config = load_preset("crowdnav")
    sims = [CrowdSimulator(config, num_envs=4) for _ in range(2)]
    for sim in sims:
        sim.reset([3, 4, 5, 6])
    sims[0].compile_step()
    rng = np.random.default_rng(0)
    for _ in range(20):
        action = rng.uniform(-1, 1, (4, 2))
        results = [sim.step(action) for sim in sims]
        for a, b in zip(*results):
            assert np.array_equal(a, b) if isinstance(a, np.ndarray) else a.keys() == b.keys()
    for field in fields(sims[0].state):
        if field.name != "obstacles":
            assert np.array_equal(getattr(sims[0].state, field.name), getattr(sims[1].state, field.name))
