"""A SARL-style attention feature extractor for Stable-Baselines3 policies.

Each entity (a human, or a group of the reduced state) is seen in CrowdNav's robot-centric frame
together with the robot, embedded, weighed by attention against the mean embedding (softmax over
real entities only) and pooled; the pooled feature joined to the robot's own state feeds SB3's
actor and critic heads.
"""

from __future__ import annotations

import gymnasium as gym
import torch
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor

from crowdnav.policies.features import HUMAN_DIM, ROBOT_DIM
from crowdnav.policies.networks.common import masked_mean, mlp

ENTITY_KEYS = {"humans": "human_mask", "groups": "group_mask"}  # observation key -> its mask


def robot_frame(robot: torch.Tensor, entities: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """`crowdnav.envs.robot_frame.to_robot_frame` in torch: robot (B, 9) -> (B, 6), entities
    (B, M, 5) -> (B, M, 7); the heading input is 0, as for the value networks."""
    position, velocity, radius, goal, v_pref = robot[:, 0:2], robot[:, 2:4], robot[:, 4:5], robot[:, 5:7], robot[:, 7:8]
    to_goal = goal - position
    angle = torch.atan2(to_goal[:, 1], to_goal[:, 0])
    cos, sin = torch.cos(angle)[:, None], torch.sin(angle)[:, None]

    def rotate(x: torch.Tensor, y: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        return x * cos + y * sin, -x * sin + y * cos

    vx, vy = rotate(velocity[:, 0:1], velocity[:, 1:2])
    self_state = torch.cat([torch.linalg.norm(to_goal, dim=1, keepdim=True), v_pref, vx, vy, radius,
                            torch.zeros_like(radius)], dim=1)
    cos, sin = cos[:, :, None], sin[:, :, None]
    dx, dy = entities[..., 0:1] - position[:, None, 0:1], entities[..., 1:2] - position[:, None, 1:2]
    px, py = dx * cos + dy * sin, -dx * sin + dy * cos
    evx = entities[..., 2:3] * cos + entities[..., 3:4] * sin
    evy = -entities[..., 2:3] * sin + entities[..., 3:4] * cos
    e_radius = entities[..., 4:5]
    distance = torch.sqrt(dx * dx + dy * dy)
    return self_state, torch.cat([px, py, evx, evy, e_radius, distance, e_radius + radius[:, None]], dim=-1)


class AttentionExtractor(BaseFeaturesExtractor):
    """Features (B, ROBOT_DIM + pooled) from a Dict observation with "robot" and `entities`.

    Args:
        entities: "humans" (per-human state) or "groups" (reduced group state).
        embed, pooled: widths of the entity embedding and of the pooled crowd feature.
    """

    def __init__(self, observation_space: gym.spaces.Dict, entities: str = "humans", embed: int = 64,
                 pooled: int = 32) -> None:
        if entities not in ENTITY_KEYS:
            raise ValueError(f"entities must be one of {sorted(ENTITY_KEYS)}, got {entities!r}")
        if entities not in observation_space.spaces:
            raise ValueError(f"the observation has no {entities!r}: use the matching observation builder")
        super().__init__(observation_space, ROBOT_DIM + pooled)
        self.entities, self.mask_key = entities, ENTITY_KEYS[entities]
        self.embed = mlp(ROBOT_DIM + HUMAN_DIM, (embed, embed), last_relu=True)
        self.interact = mlp(embed, (embed, pooled))
        self.attend = mlp(2 * embed, (embed, 1))

    def forward(self, obs: dict[str, torch.Tensor]) -> torch.Tensor:
        """The features the actor and critic read."""
        features, _ = self.features_and_attention(obs)
        return features

    def features_and_attention(self, obs: dict[str, torch.Tensor]) -> tuple[torch.Tensor, torch.Tensor]:
        """The features and the attention weights over the entities."""
        self_state, entities = robot_frame(obs["robot"], obs[self.entities])
        mask = obs[self.mask_key] > 0.5
        b, m, _ = entities.shape
        embedding = self.embed(torch.cat([self_state.unsqueeze(1).expand(b, m, -1), entities], dim=-1))
        crowd = masked_mean(embedding, mask).unsqueeze(1).expand(b, m, -1)
        scores = self.attend(torch.cat([embedding, crowd], dim=-1)).squeeze(-1).masked_fill(~mask, float("-inf"))
        attention = torch.softmax(scores, dim=1).nan_to_num(0.0)  # no entity at all: zeros
        pooled = (attention.unsqueeze(-1) * self.interact(embedding)).sum(dim=1)
        return torch.cat([self_state, pooled], dim=-1), attention
