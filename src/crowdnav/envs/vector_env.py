"""A batched Gymnasium VectorEnv: all envs step through the simulator together.

This is crowdnav's one stepping path: the single `CrowdNavEnv` (a one-env vector), evaluation and
training all step episodes through it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import fields
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode
from gymnasium.vector.utils import batch_space

from crowdnav.envs.actions import action_table, continuous_space
from crowdnav.envs.observation import (
    BIG,
    PRIVILEGED_KEY,
    ObservationBuilder,
    make_observation,
    unbatch,
)
from crowdnav.presets import load_preset
from crowdnav.sim.config import SimConfig
from crowdnav.sim.obstacles import build_obstacles
from crowdnav.sim.outcome import outcome_names
from crowdnav.sim.pcg64 import generator_from_state, generator_state
from crowdnav.sim.simulator import Components, CrowdSimulator, StepResult
from crowdnav.sim.splits import case_seed, random_train_seed
from crowdnav.sim.state import WorldState


def resolve_config(preset: str, config: SimConfig | None, overrides: dict[str, Any] | None) -> SimConfig:
    """The env's setting: `config` if given (no overrides allowed with it), else the preset with `overrides`."""
    if config is not None:
        if overrides:
            raise ValueError("pass either config or overrides, not both")
        return config
    return load_preset(preset, overrides)


RESET_OPTIONS = {"episode_seeds", "split", "cases", "case", "reset_mask"}


def episode_seeds(options: dict[str, Any], rng: np.random.Generator, config: SimConfig, count: int) -> list[int]:
    """Episode seeds for `count` envs: options "episode_seeds" (raw seeds), or "split" with "cases"
    (or one "case"), else training-split seeds drawn from `rng`."""
    unknown = set(options) - RESET_OPTIONS
    if unknown:
        raise ValueError(f"unknown reset options {sorted(unknown)}; known: {sorted(RESET_OPTIONS)}")
    for key in ("episode_seeds", "cases", "case"):
        values = np.atleast_1d(options.get(key, []))
        if not all(isinstance(v, (int, np.integer)) and not isinstance(v, bool) for v in values.tolist()):
            raise ValueError(f"reset option {key!r} takes integers, got {options[key]!r}")
    if "episode_seeds" in options:
        seeds = [int(s) for s in np.atleast_1d(options["episode_seeds"])]
    elif "cases" in options or "case" in options:
        cases = np.atleast_1d(options["cases"] if "cases" in options else options["case"])
        seeds = [case_seed(config.splits, options.get("split", "test"), int(k)) for k in cases]
    else:
        return [random_train_seed(rng, config.splits) for _ in range(count)]
    if len(seeds) != count:
        raise ValueError(f"got {len(seeds)} episode seeds or cases for {count} envs")
    return seeds


class CrowdNavVectorEnv(gym.vector.VectorEnv):
    """`num_envs` CrowdNavEnv episodes in lockstep.

    Spaces and rewards are those of `CrowdNavEnv`, batched. Autoreset (Gymnasium's modes):
    NEXT_STEP (default): the step after an episode ends ignores that env's action and starts a new
    episode. SAME_STEP: the new episode starts in the step that ends the old one, whose last
    observation and info are in `infos["final_obs"]` / `infos["final_info"]` (masks `_final_obs`,
    `_final_info`), as Stable-Baselines3 expects. DISABLED: a finished env stays frozen (reward 0,
    outcome "running") until `reset(options={"reset_mask": mask})`.

    Seeds: `reset(seed=s)` seeds the generator that draws training-split episodes, so no plain seed
    ever plays a validation or test case; those are reached through `options={"split": "test",
    "cases": [...]}` (one case per env), or `options={"episode_seeds": [...]}` for raw episode seeds.
    With `options["reset_mask"]` only the masked envs restart (seeds and cases then count those).

    Args:
        components: simulator components passed from Python (see `crowdnav.sim.simulator.Components`).
        observation: a registered observation builder's name, or a builder.
        privileged: add the humans' next velocities to the observation (simulator lookahead).
        action_type: "discrete" (the lattice) or "continuous" (kinematics units).
        max_humans: pad observations to this many humans (default: the scenario's maximum), so
            that `set_config` can later switch to a larger crowd.
        threads: how many threads the humans' model (ORCA, social force) may use on a large batch
            (`CrowdSimulator`'s option; default one per CPU the process may use, at most
            OMP_NUM_THREADS); the same episodes for any.
    """

    def __init__(self, num_envs: int = 8, preset: str = "crowdnav", config: SimConfig | None = None,
                 overrides: dict[str, Any] | None = None, action_type: str = "discrete",
                 components: Components | None = None, observation: str | ObservationBuilder = "humans",
                 privileged: bool = False, autoreset_mode: AutoresetMode | str = AutoresetMode.NEXT_STEP,
                 max_humans: int | None = None, threads: int | None = None) -> None:
        self.config = resolve_config(preset, config, overrides)
        self.num_envs = num_envs
        self.autoreset_mode = AutoresetMode(autoreset_mode)
        self.metadata = {"autoreset_mode": self.autoreset_mode, "render_modes": []}
        self.components = components
        self.sim = CrowdSimulator(self.config, num_envs=num_envs, components=components, max_humans=max_humans,
                                  threads=threads)
        self.observation = make_observation(observation)
        self.privileged = privileged
        self.actions = action_table(self.config, action_type)
        humans = self.sim.state.max_humans
        space = self.observation.space(humans, self.sim.scenario.max_walls)
        if privileged:
            space = gym.spaces.Dict({**space.spaces, PRIVILEGED_KEY: gym.spaces.Box(-BIG, BIG, (humans, 2), np.float64)})
        self.single_observation_space = space
        if self.actions is None:
            self.single_action_space = continuous_space(self.config.robot.kinematics.type, self.config.robot.v_pref)
        else:
            self.single_action_space = gym.spaces.Discrete(len(self.actions))
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_space = batch_space(self.single_action_space, num_envs)
        self._seed_rng = np.random.default_rng()
        self._ended = np.zeros(num_envs, dtype=bool)  # episode over, not yet restarted
        self._started = False  # reset has drawn the episodes
        # `running` while no episode has ended (writable, as a read-only array would be another numba type)
        self._everyone = np.ones(num_envs, dtype=bool)
        self.episode_seeds = np.zeros(num_envs, dtype=np.int64)
        self.last_step: StepResult | None = None

    def set_config(self, config: SimConfig) -> None:
        """Switch to `config` (e.g. the next stage of a curriculum); call `reset` next. The spaces stay
        as they are: its crowd must fit the observation and its walls the current ones."""
        sim = CrowdSimulator(config, self.num_envs, self.components, max_humans=self.sim.state.max_humans,
                             threads=self.sim.threads)
        if sim.scenario.max_walls != self.sim.scenario.max_walls:
            raise ValueError("the new setting has another number of walls than the observation holds")
        if config.robot.kinematics != self.config.robot.kinematics or config.robot.v_pref != self.config.robot.v_pref:
            raise ValueError("the new setting changes the robot's kinematics or speed, which the action space fixes")
        self.config, self.sim = config, sim

    def snapshot(self) -> dict[str, Any]:
        """Everything that decides what the env does next, as arrays and ints (an exact resume of
        training restores it with `restore`)."""
        s = self.sim.state
        return {"world": {f.name: getattr(s, f.name).copy() for f in fields(s) if f.name != "obstacles"},
                "ended": self._ended.copy(), "episode_seeds": self.episode_seeds.copy(),
                "rngs": [generator_state(r) for r in self.sim.rngs], "seed_rng": generator_state(self._seed_rng)}

    def restore(self, snapshot: dict[str, Any]) -> None:
        """Put the env back where `snapshot` was taken (same setting and number of envs)."""
        s = self.sim.state
        missing = {f.name for f in fields(s) if f.name != "obstacles"} - set(snapshot["world"])
        if missing:
            raise ValueError(f"the snapshot lacks the world's {', '.join(sorted(missing))} (made by another version)")
        for name, value in snapshot["world"].items():
            current = getattr(s, name)
            if current.shape != np.shape(value):
                raise ValueError(f"the snapshot's {name} has shape {np.shape(value)}, the env's {current.shape}")
            current[...] = value
        s.obstacles = build_obstacles(s.walls, s.wall_active)
        self.sim.rngs = [generator_from_state(v) for v in snapshot["rngs"]]
        self.sim.forget_planned()
        self._seed_rng = generator_from_state(snapshot["seed_rng"])
        self._started = True
        self._ended[...] = snapshot["ended"]
        self.episode_seeds[...] = snapshot["episode_seeds"]

    @property
    def state(self) -> WorldState:
        """The simulator's world state (read it; stepping is the env's job)."""
        return self.sim.state

    def observe(self) -> dict[str, np.ndarray]:
        """The batched observation of the current state (with the humans' planned velocities if privileged)."""
        obs = self.observation.observe(self.sim.state)
        if self.privileged:
            obs[PRIVILEGED_KEY] = self.sim.planned_human_velocity().copy()
        return obs

    def reset(self, *, seed: int | Sequence[int] | None = None, options: dict[str, Any] | None = None):
        """Start episodes in every env (or the `reset_mask` ones), seeded by `seed` or by `options`' episode seeds."""
        options = dict(options or {})
        if seed is not None:
            self._seed_rng = np.random.default_rng(seed if isinstance(seed, (int, np.integer)) else list(seed))
        mask = np.asarray(options.pop("reset_mask", np.ones(self.num_envs, dtype=bool)), dtype=bool)
        if mask.shape != (self.num_envs,):
            raise ValueError(f"reset_mask must have shape ({self.num_envs},), got {mask.shape}")
        envs = np.flatnonzero(mask)
        seeds = episode_seeds(options, self._seed_rng, self.config, envs.size)
        self.sim.reset(seeds, envs)
        self.episode_seeds[envs] = seeds
        self._ended[envs] = False
        self._started = True
        return self.observe(), {"episode_seed": self.episode_seeds.copy()}

    def robot_actions(self, actions: np.ndarray) -> np.ndarray:
        """The robot actions (E, 2) in the kinematics' units of `actions` from the action space."""
        if self.actions is not None:
            given = np.asarray(actions)
            if given.dtype.kind not in "iu" and not (given.dtype.kind == "f" and np.array_equal(given, np.round(given))):
                raise ValueError(f"discrete actions are whole numbers in [0, {len(self.actions)}), got {actions!r}")
            index = given.astype(np.int64).reshape(self.num_envs)
            if index.min() < 0 or index.max() >= len(self.actions):  # (faster than two .any() on few envs)
                raise ValueError(f"actions must lie in [0, {len(self.actions)})")
            return self.actions[index]
        space = self.single_action_space
        assert isinstance(space, gym.spaces.Box)
        action = np.asarray(actions, dtype=np.float64).reshape(self.num_envs, 2)
        if not np.isfinite(action).all():
            raise ValueError("robot action contains NaN or inf")
        return np.clip(action, space.low, space.high)

    def episode_seed_from(self, rng: np.random.Generator) -> int:
        """A training-split episode seed drawn from `rng`."""
        return random_train_seed(rng, self.config.splits)

    def _restart(self, envs: np.ndarray) -> None:
        seeds = [self.episode_seed_from(self._seed_rng) for _ in envs]
        self.sim.reset(seeds, envs)
        self.episode_seeds[envs] = seeds

    def step(self, actions: np.ndarray):
        """Step every env; ended episodes restart as the autoreset mode says."""
        if not self._started:
            raise RuntimeError("call reset() before step(): no episode has been drawn yet")
        some_ended = np.count_nonzero(self._ended) > 0  # (count_nonzero: faster than .any() on few envs)
        running = ~self._ended if some_ended else self._everyone
        result = self.sim.step(self.robot_actions(actions), running=running)
        self.last_step = result
        if some_ended and self.autoreset_mode == AutoresetMode.NEXT_STEP:
            restart = np.flatnonzero(self._ended)
            self._restart(restart)
            self._ended[restart] = False
        done = result.terminated | result.truncated
        if some_ended:
            done &= running
        infos = step_infos(result, self.episode_seeds)
        if self.autoreset_mode == AutoresetMode.SAME_STEP:
            if done.any():
                ended = np.flatnonzero(done)
                final_obs = unbatch_all(self.observe(), ended, self.num_envs)
                final_info = np.full(self.num_envs, None, dtype=object)
                for env in ended:
                    final_info[env] = {k: v[env] for k, v in infos.items()}
                self._restart(ended)
                infos["episode_seed"] = self.episode_seeds.copy()
                infos.update(final_obs=final_obs, _final_obs=done, final_info=final_info, _final_info=done)
        else:
            self._ended = self._ended | done  # (rebinding: faster than |= on few envs)
        return self.observe(), result.reward, result.terminated, result.truncated, infos


def step_infos(result: StepResult, episode_seeds: np.ndarray) -> dict[str, np.ndarray]:
    """A step's infos, arrays (E,): outcome names, min_gap, episode seeds, reward_<term> of each term."""
    infos: dict[str, Any] = {"outcome": outcome_names(result.outcome), "min_gap": result.min_gap,
                             "episode_seed": episode_seeds.copy()}
    for term, value in result.reward_terms.items():
        infos["reward_" + term] = value
    return infos


def unbatch_all(obs: dict[str, np.ndarray], envs: np.ndarray, num_envs: int) -> np.ndarray:
    """An object array (E,) holding the observation dicts of `envs` and None elsewhere."""
    out = np.full(num_envs, None, dtype=object)
    for env in envs:
        out[env] = unbatch(obs, int(env))
    return out
