"""A PPO warm start from the privileged ceiling: its decisions, cloned into the actor.

`collect_demonstrations` drives the training envs with `PrivilegedRollout` (which reads the true
world) and records what the PPO policy will see instead (its own observation of the same
states), the ceiling's lattice action and the training reward; `clone` then fits the actor to
those actions (cross-entropy) and the critic to the demonstrations' discounted returns, so that
PPO starts from a policy that already avoids most collisions rather than from random weights.
The expert drives every step, so the states are those the ceiling visits (behaviour cloning,
not DAgger); PPO corrects the drift that follows.
"""

from __future__ import annotations

import logging
from pathlib import Path
from typing import cast

import gymnasium as gym
import numpy as np
import torch
from pydantic import BaseModel, ConfigDict, PositiveFloat, PositiveInt
from stable_baselines3.common.policies import ActorCriticPolicy
from tqdm.auto import tqdm

from crowdnav.envs.observation import WorldObservation
from crowdnav.envs.sb3 import SB3VecEnv
from crowdnav.policies.privileged_rollout import PrivilegedRollout

log = logging.getLogger(__name__)
DEMONSTRATIONS_FILE = "demonstrations.npz"  # kept in the run directory: a resumed run clones from it again


class ImitationConfig(BaseModel):
    """How many decisions of the ceiling to collect and how to fit them."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    steps: PositiveInt = 65_536  # env steps driven by the ceiling (all envs counted)
    horizon: PositiveFloat = 3.0  # seconds the ceiling holds each candidate action
    epochs: PositiveInt = 10
    batch_size: PositiveInt = 1024
    learning_rate: PositiveFloat = 1e-3
    value_coef: float = 0.5  # weight of the critic's regression against the actor's cross-entropy


def collect_demonstrations(venv: SB3VecEnv, steps: int, horizon: float, gamma: float, seed: int,
                           progress: bool = True) -> dict[str, np.ndarray]:
    """The ceiling's decisions on `venv`'s setting: the policy's observations (float32, key by key),
    "action" (lattice index), "return" (discounted by `gamma` per step within each episode; an
    episode still running at the end counts no reward after it)."""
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
    actions, rewards, dones = [], [], []
    for _ in tqdm(range(rounds), desc="ceiling decisions", unit="step", unit_scale=venv.num_envs, disable=not progress):
        chosen = expert.act(world.observe(env.state))
        index = np.argmin(((env.actions[None] - chosen[:, None]) ** 2).sum(-1), axis=1)
        for k, v in obs.items():
            kept[k].append(np.asarray(v, dtype=np.float32))
        step_obs, reward, done, _ = venv.step(index)
        obs = cast(dict[str, np.ndarray], step_obs)
        actions.append(index)
        rewards.append(reward)
        dones.append(done)
    reward_t, done_t = np.stack(rewards), np.stack(dones)  # (T, E)
    returns = np.zeros_like(reward_t, dtype=np.float64)
    ahead = np.zeros(venv.num_envs)
    for t in range(len(reward_t) - 1, -1, -1):
        ahead = reward_t[t] + gamma * ahead * ~done_t[t]
        returns[t] = ahead
    data = {k: np.concatenate(v) for k, v in kept.items()}
    data["action"] = np.concatenate(actions).astype(np.int64)
    data["return"] = returns.reshape(-1).astype(np.float32)
    return data


def load_or_collect(out: Path, venv: SB3VecEnv, config: ImitationConfig, gamma: float, seed: int,
                    progress: bool = True) -> dict[str, np.ndarray]:
    """The demonstrations saved in `out`, else freshly collected and saved there."""
    path = out / DEMONSTRATIONS_FILE
    if path.exists():
        with np.load(path) as saved:
            data = {k: saved[k] for k in saved.files}
        if len(data["action"]) >= config.steps:
            log.info("imitation: %d saved decisions of the ceiling in %s", len(data["action"]), path)
            return data
    data = collect_demonstrations(venv, config.steps, config.horizon, gamma, seed, progress)
    tmp = path.with_name(f".{path.name}.tmp.npz")
    np.savez(tmp, **data)  # type: ignore[arg-type]  # (numpy's stub types **kwds like allow_pickle)
    tmp.replace(path)
    return data


def clone(policy: ActorCriticPolicy, data: dict[str, np.ndarray], config: ImitationConfig, seed: int,
          progress: bool = True) -> dict[str, float]:
    """Fit the actor to the demonstrations' actions and the critic to their returns, in place;
    returns the last epoch's mean losses and the actor's agreement with the ceiling."""
    keys = list(cast(gym.spaces.Dict, policy.observation_space).spaces)
    device = policy.device
    tensors = {k: torch.as_tensor(data[k], device=device) for k in keys}
    action = torch.as_tensor(data["action"], device=device)
    target = torch.as_tensor(data["return"], device=device)
    optimizer = torch.optim.Adam(policy.parameters(), lr=config.learning_rate)
    generator = torch.Generator().manual_seed(seed)
    n = len(action)
    policy.train()
    stats: dict[str, float] = {}
    for _ in tqdm(range(config.epochs), desc="cloning the ceiling", unit="epoch", disable=not progress):
        order = torch.randperm(n, generator=generator)
        totals = np.zeros(3)
        for start in range(0, n, config.batch_size):
            rows = order[start:start + config.batch_size].to(device)
            batch = {k: v[rows] for k, v in tensors.items()}
            values, log_prob, _ = policy.evaluate_actions(batch, action[rows])
            actor_loss = -log_prob.mean()
            value_loss = torch.nn.functional.mse_loss(values.squeeze(-1), target[rows])
            optimizer.zero_grad()
            (actor_loss + config.value_coef * value_loss).backward()
            optimizer.step()
            with torch.no_grad():
                agree = (policy.get_distribution(batch).mode() == action[rows]).float().mean()
            totals += len(rows) * np.array([actor_loss.item(), value_loss.item(), agree.item()])
        stats = dict(zip(("actor_loss", "value_loss", "agreement"), (totals / n).tolist()))
    policy.eval()
    return stats
