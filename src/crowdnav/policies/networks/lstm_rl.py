"""LSTM-RL: humans fed to an LSTM from the farthest to the closest, then an MLP."""

from __future__ import annotations

import torch
from torch import nn
from torch.nn.utils.rnn import pack_padded_sequence

from crowdnav.policies.features import HUMAN_DIM, ROBOT_DIM
from crowdnav.policies.networks.common import mlp

DISTANCE = 5  # column of the human state holding its distance to the robot


class LSTMRL(nn.Module):
    """LSTM (hidden 50) over humans by decreasing distance; MLP (150, 100, 100, 1) on [robot, h_n]."""

    local_map = None  # no local maps in the inputs

    def __init__(self, robot_dim: int = ROBOT_DIM, human_dim: int = HUMAN_DIM, hidden: int = 50) -> None:
        super().__init__()
        self.hidden = hidden
        self.lstm = nn.LSTM(human_dim, hidden, batch_first=True)
        self.value = mlp(robot_dim + hidden, (150, 100, 100, 1))

    def forward(self, self_state: torch.Tensor, humans: torch.Tensor, mask: torch.Tensor) -> dict[str, torch.Tensor]:
        """The value of each joint state: {'value': (B,)}."""
        b = humans.shape[0]
        # Real humans first, farthest to closest; padding last and cut off by the packing.
        key = torch.where(mask, -humans[..., DISTANCE], torch.full_like(humans[..., DISTANCE], float("inf")))
        order = key.argsort(dim=1)
        ordered = humans.gather(1, order.unsqueeze(-1).expand_as(humans))
        lengths = mask.sum(dim=1)
        h_n = humans.new_zeros(b, self.hidden)
        has = lengths > 0
        if has.any():
            packed = pack_padded_sequence(ordered[has], lengths[has].cpu(), batch_first=True, enforce_sorted=False)
            _, (h, _) = self.lstm(packed)
            h_n = h_n.clone()
            h_n[has] = h[-1]
        return {"value": self.value(torch.cat([self_state, h_n], dim=-1)).squeeze(-1)}
