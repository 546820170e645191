"""CADRL (Chen et al. 2017): a value of the robot and one human; with a crowd, the worst pair."""

from __future__ import annotations

import torch
from torch import nn

from crowdnav.policies.features import HUMAN_DIM, ROBOT_DIM
from crowdnav.policies.networks.common import mlp


class CADRL(nn.Module):
    """MLP (150, 100, 100, 1) over [robot state, one human]; the value is the minimum over humans."""

    local_map = None  # no local maps in the inputs

    def __init__(self, robot_dim: int = ROBOT_DIM, human_dim: int = HUMAN_DIM) -> None:
        super().__init__()
        self.value = mlp(robot_dim + human_dim, (150, 100, 100, 1))

    def forward(self, self_state: torch.Tensor, humans: torch.Tensor, mask: torch.Tensor) -> dict[str, torch.Tensor]:
        """self_state (B, 6), humans (B, N, 7), mask (B, N) -> {"value": (B,)}."""
        b, n, _ = humans.shape
        if n == 0:
            humans, mask, n = humans.new_zeros(b, 1, humans.shape[-1]), mask.new_zeros(b, 1), 1
        # A robot with nobody around is valued against one zero (padding) human.
        mask = mask.clone()
        mask[:, 0] |= ~mask.any(dim=1)
        pairs = torch.cat([self_state.unsqueeze(1).expand(b, n, -1), humans], dim=-1)
        values = self.value(pairs).squeeze(-1)  # (B, N)
        return {"value": values.masked_fill(~mask, float("inf")).min(dim=1).values}
