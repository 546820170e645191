"""Robots driven by a trained PPO actor (Stable-Baselines3 policy with the attention extractor)."""

from __future__ import annotations

from pathlib import Path
from typing import Any, cast

import gymnasium as gym
import numpy as np
import torch
from stable_baselines3.common.policies import MultiInputActorCriticPolicy
from stable_baselines3.common.preprocessing import preprocess_obs

from crowdnav.envs.actions import holonomic_lattice
from crowdnav.envs.rollout import Decision
from crowdnav.policies.base import alone_to_goal
from crowdnav.policies.model_files import MODEL_FILE, ModelFileError, read_model_file
from crowdnav.policies.networks.attention_extractor import AttentionExtractor

PPO_POLICIES = {"ppo": "humans", "ppo_group": "groups"}  # policy -> the observation it reads


def actor_critic(observation_space: gym.spaces.Dict, action_space: gym.spaces.Space, entities: str,
                 net_arch: list[int]) -> MultiInputActorCriticPolicy:
    """The SB3 actor-critic every crowdnav PPO uses: attention over `entities`, then MLP heads."""
    return MultiInputActorCriticPolicy(
        observation_space, action_space, lambda _: 0.0, net_arch=list(net_arch),
        features_extractor_class=AttentionExtractor, features_extractor_kwargs={"entities": entities})


def spaces_from_info(info: dict[str, Any]) -> tuple[gym.spaces.Dict, gym.spaces.Space]:
    """Rebuild the training spaces from the plain values a model file stores."""
    obs = gym.spaces.Dict({k: gym.spaces.Box(-np.inf, np.inf, tuple(shape), np.float32)
                           for k, shape in info["observation_shapes"].items()})
    n = info["actions"]
    action = gym.spaces.Discrete(n) if n else gym.spaces.Box(-np.inf, np.inf, (2,), np.float32)
    return obs, action


class PPORobot:
    """Acts with the mode of the policy's action distribution (deterministic), batched.

    Attributes:
        observation: the observation builder the policy reads ("humans" or "groups"); runners
            build their envs with it.
    """

    privileged = False
    model_sha256: str | None = None  # the checksum of the model file it was loaded from

    def __init__(self, policy: MultiInputActorCriticPolicy, observation: str, v_pref: float,
                 discrete: bool) -> None:
        self.policy = policy.eval()
        self.observation = observation
        self.actions = holonomic_lattice(v_pref) if discrete else None
        self.v_pref = v_pref

    def act(self, obs: dict[str, np.ndarray]) -> np.ndarray:
        """The greedy actions of the policy."""
        return self.decide(obs, report=False)[0]

    def decide(self, obs: dict[str, np.ndarray], report: bool = True) -> tuple[np.ndarray, Decision | None]:
        """`act`, with the critic's value of the state and the attention over the observed humans
        (or groups, for the reduced group state)."""
        keys = cast(gym.spaces.Dict, self.policy.observation_space).spaces
        device = self.policy.device  # (a model still on the GPU it trained on takes its inputs there)
        tensors = {k: torch.as_tensor(obs[k], dtype=torch.float32, device=device) for k in keys}
        with torch.inference_mode():
            inputs = cast(dict[str, torch.Tensor], preprocess_obs(tensors, self.policy.observation_space))
            extractor = cast(AttentionExtractor, self.policy.pi_features_extractor)
            features, attention = extractor.features_and_attention(inputs)
            latent = self.policy.mlp_extractor.forward_actor(features)
            # The distribution's mode: the largest logit of the lattice, or a Gaussian's mean.
            out = self.policy.action_net(latent)
            action = (out.argmax(dim=-1) if self.actions is not None else out).cpu().numpy()
            decision = None
            if report:
                value = self.policy.predict_values(inputs).squeeze(-1).cpu().numpy()
                decision = Decision(value, attention.cpu().numpy(), self.observation)
        if self.actions is not None:
            return alone_to_goal(obs, self.actions[action.astype(np.int64)]), decision
        return alone_to_goal(obs, np.clip(action.astype(np.float64), -self.v_pref, self.v_pref)), decision


def load_ppo(name: str, path: str | Path, v_pref: float) -> PPORobot:
    """The PPO robot stored at `path` (a model file or a training directory holding model.pt)."""
    path = Path(path)
    data = read_model_file(path / MODEL_FILE if path.is_dir() else path, name)
    info = data["info"]
    try:
        obs_space, action_space = spaces_from_info(info)
        policy = actor_critic(obs_space, action_space, PPO_POLICIES[name], info["net_arch"])
        policy.load_state_dict(data["state_dict"])
    except (KeyError, RuntimeError, ValueError) as err:
        raise ModelFileError(f"{path}: cannot rebuild its {name} policy: {err}") from None
    robot = PPORobot(policy, PPO_POLICIES[name], v_pref, discrete=bool(info["actions"]))
    robot.model_sha256 = data["sha256"]  # which weights it plays (a training run may replace model.pt)
    return robot
