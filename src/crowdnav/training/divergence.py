"""A training run that diverges stops with a clear message instead of saving a broken model."""

from __future__ import annotations

import torch
from torch import nn


class TrainingDiverged(ValueError):
    """The loss or the weights became NaN or infinite."""


def check_finite(network: nn.Module, loss: float | None = None) -> None:
    """Raise TrainingDiverged where `loss` or any of the network's weights is not finite."""
    if loss is not None and not torch.isfinite(torch.as_tensor(loss)):
        raise TrainingDiverged(f"training diverged: the loss is {loss}; nothing non-finite was saved "
                               "(lower the learning rate)")
    for name, value in network.state_dict().items():
        if value.is_floating_point() and not torch.isfinite(value).all():
            raise TrainingDiverged(f"training diverged: the weights ({name}) are not finite; nothing non-finite "
                                   "was saved (lower the learning rate)")
