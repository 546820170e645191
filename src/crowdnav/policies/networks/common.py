"""Building blocks of the value networks."""

from __future__ import annotations

import torch
from torch import nn


def mlp(input_dim: int, dims: tuple[int, ...], last_relu: bool = False) -> nn.Sequential:
    """Linear layers of the given widths with ReLU between them (and after the last if asked)."""
    layers: list[nn.Module] = []
    for i, width in enumerate(dims):
        layers.append(nn.Linear(input_dim, width))
        if i < len(dims) - 1 or last_relu:
            layers.append(nn.ReLU())
        input_dim = width
    return nn.Sequential(*layers)


def masked_mean(x: torch.Tensor, mask: torch.Tensor) -> torch.Tensor:
    """Mean over the human axis of x (B, N, D) counting only real humans (mask (B, N)); 0 if none."""
    weights = mask.unsqueeze(-1).to(x.dtype)
    return (x * weights).sum(dim=1) / weights.sum(dim=1).clamp(min=1.0)
