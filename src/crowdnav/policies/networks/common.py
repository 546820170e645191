"""Building blocks of the value networks."""

from __future__ import annotations

import torch
from torch import nn
from torch.nn import functional as F


class MLP(nn.Sequential):
    """nn.Sequential of Linear and ReLU layers, run without the per-module call machinery.

    The planner's forward pass is short enough for nn.Module's hooks to cost a tenth of it; the
    parameters (and so the saved models) are exactly those of the nn.Sequential.
    """

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        """The MLP applied to x."""
        for layer in self:
            x = F.linear(x, layer.weight, layer.bias) if isinstance(layer, nn.Linear) else torch.relu_(x)
        return x


def mlp(input_dim: int, dims: tuple[int, ...], last_relu: bool = False) -> MLP:
    """Linear layers of the given widths with ReLU between them (and after the last if asked)."""
    layers: list[nn.Module] = []
    for i, width in enumerate(dims):
        layers.append(nn.Linear(input_dim, width))
        if i < len(dims) - 1 or last_relu:
            layers.append(nn.ReLU())
        input_dim = width
    return MLP(*layers)


def masked_mean(x: torch.Tensor, mask: torch.Tensor) -> torch.Tensor:
    """Mean over the human axis of x (B, N, D) counting only real humans (mask (B, N)); 0 if none."""
    weights = mask.unsqueeze(-1).to(x.dtype)
    return (x * weights).sum(dim=1) / weights.sum(dim=1).clamp(min=1.0)
