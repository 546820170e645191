"""The default robot components' one-kernel step plays exactly what the components play one by one."""

from __future__ import annotations

from dataclasses import fields

import numpy as np
import pytest

from crowdnav.presets import load_preset
from crowdnav.sim.simulator import Components, CrowdSimulator
from crowdnav.sim.state import WorldState
from crowdnav.sim.termination import CrowdNavTermination


class GeneralTermination(CrowdNavTermination):
    """The same rule; as a subclass (which could change it) it sends the simulator down its general path."""


SETTINGS = {
    "crowdnav": ("crowdnav", {}),
    "walls, visible robot, new goals": ("corridor", {}),
    "mixed crowd sizes (padding)": ("mixed", {}),
    "50 humans (grid neighbours)": ("crowdnav", {"scenario.num_humans": 50, "scenario.circle_radius": 20.0}),
    "no time limit": ("crowdnav", {"time_limit": None}),
    "social force humans": ("crowdnav", {"human_model": {"type": "social_force"}}),
    "no humans (infinite gaps)": ("crowdnav", {"scenario.num_humans": 0}),
}


def assert_same_state(a: WorldState, b: WorldState) -> None:
    for f in fields(a):
        if f.name != "obstacles":
            np.testing.assert_array_equal(getattr(a, f.name), getattr(b, f.name), err_msg=f.name)


@pytest.mark.parametrize("setting", SETTINGS)
def test_fused_step_equals_the_components_step_by_step(setting):
    preset, overrides = SETTINGS[setting]
    config = load_preset(preset, overrides)
    envs = 6
    fused = CrowdSimulator(config, envs)
    general = CrowdSimulator(config, envs, components=Components(termination=GeneralTermination()))
    planning = CrowdSimulator(config, envs, fuse_humans=True)  # ORCA humans planned in the step's kernel too
    assert fused.fused and not general.fused
    rng = np.random.default_rng(7)
    seeds = list(range(100, 100 + envs))
    for sim in (fused, general, planning):
        sim.reset(seeds)
    running = np.ones(envs, dtype=bool)
    outcomes = set()
    for step in range(300):
        # Speeds up to twice v_pref (capped by the kinematics), some actions zero (the heading stays).
        action = rng.uniform(-1.4, 1.4, (envs, 2)) * (rng.random((envs, 1)) > 0.1)
        if step % 3 == 0:  # a lookahead planner reads the planned velocities first: the step reuses them
            np.testing.assert_array_equal(fused.planned_human_velocity(running), general.planned_human_velocity(running))
            if step % 6 == 0:  # (and the planning step then skips planning them)
                np.testing.assert_array_equal(planning.planned_human_velocity(running),
                                              general.planned_human_velocity(running))
        a, b = fused.step(action, running), general.step(action, running)
        for other in (b, planning.step(action, running)):
            for name in ("reward", "outcome", "terminated", "truncated", "min_gap"):
                np.testing.assert_array_equal(getattr(a, name), getattr(other, name), err_msg=name)
            assert a.reward_terms.keys() == other.reward_terms.keys()
            for name in a.reward_terms:
                np.testing.assert_array_equal(a.reward_terms[name], other.reward_terms[name], err_msg=name)
        assert_same_state(fused.state, general.state)
        assert_same_state(planning.state, general.state)
        outcomes |= set(a.outcome.tolist())
        # Ended envs stay frozen for a few steps (like a disabled autoreset), then restart.
        running &= ~(a.terminated | a.truncated)
        if step % 7 == 6 and not running.all():
            restart = np.flatnonzero(~running)
            seeds = [1000 + step * envs + int(k) for k in restart]
            for sim in (fused, general, planning):
                sim.reset(seeds, restart)
            running[restart] = True
    assert len(outcomes) >= 2  # the episodes ended in more than one way (not only running)


def test_a_changed_component_takes_the_general_path():
    config = load_preset("crowdnav")
    assert CrowdSimulator(config).fused
    assert not CrowdSimulator(load_preset("group_strict")).fused  # the group rules are not fused
    assert CrowdSimulator(load_preset("group_crossing")).fused  # groups of social-force humans, CrowdNav's rules
    assert not CrowdSimulator(config, components=Components(termination=GeneralTermination())).fused


@pytest.mark.parametrize("components, fuse_humans", [(None, False), (None, True),
                                                     (Components(termination=GeneralTermination()), False)],
                         ids=["fused", "fused with humans", "general"])
def test_a_nonfinite_action_is_refused_and_changes_nothing(components, fuse_humans):
    sim = CrowdSimulator(load_preset("crowdnav"), 2, components=components, fuse_humans=fuse_humans)
    sim.reset([1, 2])
    before = sim.state.copy()
    with pytest.raises(ValueError, match="NaN or inf"):
        sim.step(np.array([[0.5, 0.0], [np.inf, 0.0]]))
    assert_same_state(sim.state, before)
    sim.step(np.array([[0.5, 0.0], [np.nan, 0.0]]), running=np.array([True, False]))  # a frozen env's is ignored
    assert sim.state.time.tolist() == [0.25, 0.0]


def test_a_large_batch_writes_orcas_agents_in_a_kernel_exactly_as_numpy_does(monkeypatch):
    # 512 envs of the mixed crowd (0-5 humans: padding), a batch of FILL_KERNEL_MIN_ENVS:
    # ORCAHumans fills its agent arrays with `fill_agents_kernel`; below, with `write_agents`.
    import crowdnav.sim.humans.orca as orca
    from crowdnav.sim.humans.orca_kernel import AgentArrays

    envs = 512
    sim = CrowdSimulator(load_preset("mixed"), envs)
    sim.reset(list(range(envs)))
    rng = np.random.default_rng(0)
    for _ in range(5):
        sim.step(rng.uniform(-1, 1, (envs, 2)))
    s, running = sim.state, rng.random(envs) > 0.3
    assert envs >= orca.FILL_KERNEL_MIN_ENVS and not s.human_active.all()
    by_numpy, by_kernel = AgentArrays().get(envs, s.max_humans + 1), AgentArrays().get(envs, s.max_humans + 1)
    orca.write_agents(s, running, 0.01, by_numpy)
    orca.fill_agents_kernel(s.human_position, s.human_velocity, s.human_radius, s.human_v_pref, s.human_active,
                            s.human_goal, s.robot_position, s.robot_velocity, s.robot_radius, s.robot_v_pref,
                            s.robot_visible, running, 0.01, *by_kernel)
    for a, b in zip(by_numpy, by_kernel):
        np.testing.assert_array_equal(a, b)
    humans = sim.human_model
    with monkeypatch.context() as patch:
        patch.setattr(orca, "write_agents", None)  # (the large batch must not call it)
        with_kernel = humans.velocities(s, sim.time_step, running)
    monkeypatch.setattr(orca, "FILL_KERNEL_MIN_ENVS", 10**9)
    np.testing.assert_array_equal(humans.velocities(s, sim.time_step, running), with_kernel)
