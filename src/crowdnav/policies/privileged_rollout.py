"""A privileged planner, the ceiling of a setting: it reads the simulator's true state and plays
every candidate action forward in copies of the true world.

Each decision copies each env's world once per lattice action into its own simulator (the same
components as the env: the humans' model, the termination rule and the reward), holds that action
for `horizon` seconds and takes the first action of the best rollout: a success first (the
sooner the better), then an episode still running (by its progress toward the goal and the
rewards the env paid on the way), then a timeout, and a failure (collision, intrusion) last (the
later the better). A real robot cannot copy the world, so this is not a deployable result: it
tells how much of a setting's failures a policy could avoid, boxed-in starts included.
"""

from __future__ import annotations

import numpy as np

from crowdnav.envs.actions import holonomic_lattice
from crowdnav.envs.observation import WORLD_FIELDS
from crowdnav.sim.config import SimConfig
from crowdnav.sim.obstacles import build_obstacles
from crowdnav.sim.outcome import RUNNING, TIMEOUT, outcome_kind
from crowdnav.sim.simulator import Components, CrowdSimulator

FAILURE_SCORE = -1e6  # below every rollout that does not fail: plus the steps it lasted
SUCCESS_SCORE = 1e6  # above every rollout that does not succeed: minus the steps it took
TIMEOUT_SCORE = -1e3  # below every running rollout's progress and rewards


class PrivilegedRollout:
    """The ceiling planner (see the module docstring); holonomic robots, CrowdNav's 81 actions.

    Args:
        config: the env's setting (its components are those the copies use).
        horizon: seconds each candidate action is held.
        components: components passed to the env from Python, so that the copies use them too.
    """

    observation = "world"  # the whole true state (`crowdnav.envs.observation.WorldObservation`)

    def __init__(self, config: SimConfig, horizon: float = 3.0, components: Components | None = None) -> None:
        if config.robot.kinematics.type != "holonomic":
            raise ValueError("the privileged rollout planner supports holonomic robots only")
        if horizon <= 0:
            raise ValueError(f"horizon must be positive seconds, got {horizon}")
        self.config = config
        self.components = components
        self.steps = max(1, round(horizon / config.time_step))
        self.actions = holonomic_lattice(config.robot.v_pref)
        self._sim: CrowdSimulator | None = None

    def _copies(self, num_envs: int, max_humans: int) -> CrowdSimulator:
        rows = num_envs * len(self.actions)
        if self._sim is None or self._sim.num_envs != rows or self._sim.state.max_humans != max_humans:
            self._sim = CrowdSimulator(self.config, rows, self.components, max_humans=max_humans)
        return self._sim

    def act(self, obs: dict[str, np.ndarray]) -> np.ndarray:
        """The first action of the best rollout in each env."""
        return self.actions[np.argmax(self.scores(obs), axis=1)]

    def scores(self, obs: dict[str, np.ndarray]) -> np.ndarray:
        """The score (E, K) of each lattice action in each env (see the module docstring): a
        success about 1e6 minus its steps, a running rollout its progress and rewards (metres), a
        timeout -1e3, a failure about -1e6 plus the steps it lasted."""
        num_envs, max_humans = obs["human_position"].shape[:2]
        k = len(self.actions)
        sim = self._copies(num_envs, max_humans)
        s = sim.state
        for name in WORLD_FIELDS:
            getattr(s, name)[...] = np.repeat(obs[name], k, axis=0)
        s.obstacles = build_obstacles(s.walls, s.wall_active)
        sim.forget_planned()
        action = np.tile(self.actions, (num_envs, 1))  # (E * K, 2): env e's rows e*K ... e*K + K - 1
        start = np.hypot(*(s.robot_goal - s.robot_position).T)
        score, paid = np.zeros(num_envs * k), np.zeros(num_envs * k)
        running = np.ones(num_envs * k, dtype=bool)
        for step in range(self.steps):
            result = sim.step(action, running)
            paid += np.where(running, result.reward, 0.0)
            for code in np.unique(result.outcome[running & (result.outcome != RUNNING)]):
                ended = running & (result.outcome == code)
                kind = outcome_kind(int(code))
                score[ended] = (SUCCESS_SCORE - step if kind.success else
                                TIMEOUT_SCORE if code == TIMEOUT else FAILURE_SCORE + step)
                running &= ~ended
            if not running.any():
                break
        progress = start - np.hypot(*(s.robot_goal - s.robot_position).T)
        return np.where(running, progress + paid, score).reshape(num_envs, k)


def soft_choice(scores: np.ndarray, temperature: float) -> np.ndarray:
    """A distribution (E, K) over the actions from their scores: exp((score - best) / temperature),
    normalised, so that actions within a few temperatures of the best share its weight and a
    failure beside a success gets none; temperature 0 puts all on the best (its first, on ties)."""
    best = scores.max(axis=1, keepdims=True)
    if temperature <= 0:
        weights = (np.arange(scores.shape[1]) == scores.argmax(axis=1)[:, None]).astype(float)
    else:
        weights = np.exp(np.maximum((scores - best) / temperature, -50.0))
    return weights / weights.sum(axis=1, keepdims=True)
