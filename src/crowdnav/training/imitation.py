"""A PPO warm start from the privileged ceiling: its decisions, cloned into the actor (DAgger).

`collect_demonstrations` steps the training envs and, at every state, asks `PrivilegedRollout`
(which reads the true world) how good each lattice action is; it records what the PPO policy
sees there instead (its own observation), the ceiling's choice as a distribution over the
lattice (`soft_choice`: actions within a few `temperature`s of the best share its weight, since
the ceiling's best is often one of many nearly as good) and the training reward. In the first
round the ceiling drives; in each later round the cloned policy drives and the ceiling only
labels (DAgger: the student learns the states its own mistakes lead to). `clone` fits the actor
to every round's labels so far (cross-entropy against the distributions) and, with a
`value_coef`, the critic to the discounted returns.
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from pathlib import Path
from typing import cast

import gymnasium as gym
import numpy as np
import torch
from pydantic import BaseModel, ConfigDict, Field, PositiveFloat, PositiveInt
from stable_baselines3.common.policies import ActorCriticPolicy
from tqdm.auto import tqdm

from crowdnav.envs.observation import WorldObservation
from crowdnav.envs.sb3 import SB3VecEnv
from crowdnav.policies.privileged_rollout import PrivilegedRollout, soft_choice

log = logging.getLogger(__name__)
DEMONSTRATIONS_FILE = "demonstrations_{round}.npz"  # kept in the run directory: a restarted run reuses them


class ImitationConfig(BaseModel):
    """How many decisions of the ceiling to collect per round and how to fit them."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    steps: PositiveInt = 65_536  # env steps per round (all envs counted)
    rounds: PositiveInt = 1  # the first with the ceiling driving, the others with the cloned policy
    horizon: PositiveFloat = 3.0  # seconds the ceiling holds each candidate action
    temperature: float = Field(0.0, ge=0.0)  # metres of score; 0: the ceiling's best action alone
    epochs: PositiveInt = 10  # per round, over every round's labels so far
    batch_size: PositiveInt = 1024
    learning_rate: PositiveFloat = 1e-3
    value_coef: float = Field(0.0, ge=0.0)  # weight of the critic's regression (shares the extractor)
    # Share of every label spread evenly over the lattice: a clone as sure as its labels (the
    # ceiling's near-one-hot choices) leaves PPO no other action to try.
    label_smoothing: float = Field(0.0, ge=0.0, lt=1.0)


Driver = Callable[[dict[str, np.ndarray]], np.ndarray]  # observation -> lattice indices (E,)


def collect_demonstrations(venv: SB3VecEnv, steps: int, horizon: float, temperature: float, gamma: float,
                           seed: int, driver: Driver | None = None, progress: bool = True) -> dict[str, np.ndarray]:
    """The ceiling's labels on `venv`'s states: the policy's observations (float32, key by key),
    "target" (N, K) its choice as a distribution, "return" (discounted by `gamma` per step within
    each episode; one still running at the end counts no reward after it). The ceiling drives
    unless a `driver` is given."""
    env = venv.env
    if env.actions is None:
        raise ValueError("imitation needs discrete (lattice) actions")
    expert = PrivilegedRollout(env.config, horizon=horizon, components=env.components)
    if not np.allclose(expert.actions, env.actions):
        raise ValueError("the ceiling's lattice differs from the env's actions")
    world = WorldObservation()
    venv.seed(seed)
    obs = cast(dict[str, np.ndarray], venv.reset())
    rounds = -(-steps // venv.num_envs)
    kept: dict[str, list[np.ndarray]] = {k: [] for k in obs}
    targets, rewards, dones = [], [], []
    who = "ceiling" if driver is None else "policy"
    for _ in tqdm(range(rounds), desc=f"ceiling labels ({who} driving)", unit="step", unit_scale=venv.num_envs,
                  disable=not progress):
        scores = expert.scores(world.observe(env.state))
        index = np.argmax(scores, axis=1) if driver is None else driver(obs)
        for k, v in obs.items():
            kept[k].append(np.asarray(v, dtype=np.float32))
        targets.append(soft_choice(scores, temperature).astype(np.float32))
        step_obs, reward, done, _ = venv.step(index)
        obs = cast(dict[str, np.ndarray], step_obs)
        rewards.append(reward)
        dones.append(done)
    reward_t, done_t = np.stack(rewards), np.stack(dones)  # (T, E)
    returns = np.zeros_like(reward_t, dtype=np.float64)
    ahead = np.zeros(venv.num_envs)
    for t in range(len(reward_t) - 1, -1, -1):
        ahead = reward_t[t] + gamma * ahead * ~done_t[t]
        returns[t] = ahead
    data = {k: np.concatenate(v) for k, v in kept.items()}
    data["target"] = np.concatenate(targets)
    data["return"] = returns.reshape(-1).astype(np.float32)
    return data


def load_or_collect(out: Path, round_index: int, venv: SB3VecEnv, config: ImitationConfig, gamma: float, seed: int,
                    driver: Driver | None, labels_for: str, progress: bool = True) -> dict[str, np.ndarray]:
    """Round `round_index`'s labels saved in `out` by a run of the same `labels_for` (the run's
    config, as text), else freshly collected and saved there."""
    path = out / DEMONSTRATIONS_FILE.format(round=round_index)
    if path.exists():
        with np.load(path) as saved:
            data = {k: saved[k] for k in saved.files}
        if str(data.pop("labels_for", "")) != labels_for:
            log.warning("imitation: %s was collected by a run of another config; collecting it again", path)
        elif len(data["target"]) >= config.steps:
            log.info("imitation: %d saved labels of the ceiling in %s", len(data["target"]), path)
            return data
    data = collect_demonstrations(venv, config.steps, config.horizon, config.temperature, gamma, seed + round_index,
                                  driver, progress)
    tmp = path.with_name(f".{path.name}.tmp.npz")
    np.savez(tmp, **data, labels_for=np.array(labels_for))  # type: ignore[arg-type]  # (numpy's stub types **kwds like allow_pickle)
    tmp.replace(path)
    return data


def clone(policy: ActorCriticPolicy, data: dict[str, np.ndarray], config: ImitationConfig, seed: int,
          progress: bool = True) -> dict[str, float]:
    """Fit the actor to the labels' distributions (and the critic to their returns), in place;
    returns the last epoch's mean losses and how often the actor's mode is the ceiling's best."""
    keys = list(cast(gym.spaces.Dict, policy.observation_space).spaces)
    device = policy.device
    tensors = {k: torch.as_tensor(data[k], device=device) for k in keys}
    target = torch.as_tensor(data["target"], device=device)
    best = target.argmax(dim=1)
    target = (1.0 - config.label_smoothing) * target + config.label_smoothing / target.shape[1]
    returns = torch.as_tensor(data["return"], device=device)
    optimizer = torch.optim.Adam(policy.parameters(), lr=config.learning_rate)
    generator = torch.Generator().manual_seed(seed)
    n = len(target)
    policy.set_training_mode(True)
    stats: dict[str, float] = {}
    for _ in tqdm(range(config.epochs), desc="cloning the ceiling", unit="epoch", disable=not progress):
        order = torch.randperm(n, generator=generator)
        totals = np.zeros(3)
        for start in range(0, n, config.batch_size):
            rows = order[start:start + config.batch_size].to(device)
            batch = {k: v[rows] for k, v in tensors.items()}
            distribution = cast(torch.distributions.Categorical, policy.get_distribution(batch).distribution)
            log_probs = torch.log_softmax(distribution.logits, dim=-1)
            actor_loss = -(target[rows] * log_probs).sum(dim=-1).mean()
            loss = actor_loss
            value_loss = torch.zeros(())
            if config.value_coef > 0:
                value_loss = torch.nn.functional.mse_loss(policy.predict_values(batch).squeeze(-1), returns[rows])
                loss = loss + config.value_coef * value_loss
            optimizer.zero_grad()
            loss.backward()
            optimizer.step()
            agree = (log_probs.argmax(dim=-1) == best[rows]).float().mean()
            totals += len(rows) * np.array([actor_loss.item(), value_loss.item(), agree.item()])
        stats = dict(zip(("actor_loss", "value_loss", "agreement"), (totals / n).tolist()))
    policy.set_training_mode(False)
    return stats


def concatenated(parts: list[dict[str, np.ndarray]]) -> dict[str, np.ndarray]:
    """Rounds of labels as one set (key by key)."""
    return {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}
