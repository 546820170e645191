"""SARL and LM-SARL (Chen et al. 2019): self-attention over humans, pooled into a crowd feature."""

from __future__ import annotations

import torch
from torch import nn

from crowdnav.policies.features import HUMAN_DIM, MAP_DIM, ROBOT_DIM, MapLayout, check_map_layout
from crowdnav.policies.networks.common import masked_mean, mlp


class SARL(nn.Module):
    """Per-human embedding (150, 100), interaction feature (100, 50), attention (100, 100, 1) on
    [embedding, mean embedding], softmax over real humans, weighted sum, planner (150, 100, 100, 1).

    The attention weights are returned with the value, never stored on the module.
    """

    local_map: MapLayout | None = None  # no local maps in the inputs

    def __init__(self, robot_dim: int = ROBOT_DIM, human_dim: int = HUMAN_DIM) -> None:
        super().__init__()
        self.embed = mlp(robot_dim + human_dim, (150, 100), last_relu=True)
        self.interact = mlp(100, (100, 50))
        self.attend = mlp(200, (100, 100, 1))
        self.value = mlp(robot_dim + 50, (150, 100, 100, 1))

    def forward(self, self_state: torch.Tensor, humans: torch.Tensor, mask: torch.Tensor) -> dict[str, torch.Tensor]:
        """self_state (B, 6), humans (B, N, D), mask (B, N) -> value (B,), attention (B, N)."""
        b, n, _ = humans.shape
        pairs = torch.cat([self_state.unsqueeze(1).expand(b, n, -1), humans], dim=-1)
        embedding = self.embed(pairs)  # (B, N, 100)
        crowd = masked_mean(embedding, mask).unsqueeze(1).expand(b, n, -1)
        scores = self.attend(torch.cat([embedding, crowd], dim=-1)).squeeze(-1)  # (B, N)
        scores = scores.masked_fill(~mask, float("-inf"))
        attention = torch.softmax(scores, dim=1).nan_to_num(0.0)  # all-padding rows -> zeros
        feature = (attention.unsqueeze(-1) * self.interact(embedding)).sum(dim=1)  # (B, 50)
        value = self.value(torch.cat([self_state, feature], dim=-1)).squeeze(-1)
        return {"value": value, "attention": attention}


class LMSARL(SARL):
    """SARL whose human inputs also carry a 4 x 4 local map (occupancy, mean velocity)."""

    def __init__(self, robot_dim: int = ROBOT_DIM, human_dim: int = HUMAN_DIM, local_map: MapLayout = "channels") -> None:
        super().__init__(robot_dim, human_dim + MAP_DIM)
        check_map_layout(local_map)
        self.local_map = local_map  # how the features lay out the maps this network reads
