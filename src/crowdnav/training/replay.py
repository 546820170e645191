"""A fixed-capacity ring buffer of value-learning samples.

Each sample's target is `reward + discount * V_target(next state)`. CrowdNav stores the finished
target (discount 0, no next state); with `with_next_states` the next state's features are kept
too, so that the target can be recomputed with the current target network whenever the sample is
drawn.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import torch


class Batch(NamedTuple):
    """A minibatch of joint states and their value targets."""

    robot: np.ndarray  # (B, robot_dim)
    humans: np.ndarray  # (B, N, human_dim)
    mask: np.ndarray  # (B, N)
    reward: np.ndarray  # (B,) the whole target when discount is 0
    next_robot: np.ndarray | None = None
    next_humans: np.ndarray | None = None
    next_mask: np.ndarray | None = None
    discount: np.ndarray | None = None  # (B,) 0 where the episode ended


class ReplayMemory:
    """Holds robot features (C, 6), human features (C, N, D), masks (C, N) and rewards (C,), plus
    the same for the next states and a discount (C,) with `with_next_states`."""

    def __init__(self, capacity: int, max_humans: int, robot_dim: int, human_dim: int,
                 with_next_states: bool = False) -> None:
        self.fields = ["robot", "humans", "mask", "reward"]
        if with_next_states:
            self.fields += ["next_robot", "next_humans", "next_mask", "discount"]
        shapes = {"robot": (robot_dim,), "humans": (max_humans, human_dim), "mask": (max_humans,), "reward": ()}
        for name in self.fields:
            shape = shapes[name.removeprefix("next_")] if name != "discount" else ()
            dtype = bool if name.endswith("mask") else np.float32
            setattr(self, name, np.zeros((capacity, *shape), dtype=dtype))
        self.capacity, self.size, self.next = capacity, 0, 0

    def push(self, batch: Batch) -> None:
        """Add B samples, overwriting the oldest once full; humans (B, n, D) with n <= max_humans."""
        given = {name: getattr(batch, name) for name in self.fields}
        if any(v is None for v in given.values()):
            raise ValueError(f"this memory stores {self.fields}; got None for some")
        total = len(batch.reward)
        for start in range(0, total, self.capacity):
            count = min(self.capacity, total - start)
            idx = (self.next + np.arange(count)) % self.capacity
            for name, value in given.items():
                part = value[start:start + count]
                array = getattr(self, name)
                if array.ndim >= 2 and name.removeprefix("next_") in ("humans", "mask"):
                    array[idx] = 0  # padding humans beyond this batch's n
                    array[idx, : part.shape[1]] = part
                else:
                    array[idx] = part
            self.next = (self.next + count) % self.capacity
            self.size = min(self.size + count, self.capacity)

    def sample(self, rng: np.random.Generator, batch_size: int) -> Batch:
        """A random minibatch of stored samples."""
        idx = rng.integers(0, self.size, batch_size)
        return Batch(**{name: getattr(self, name)[idx] for name in self.fields})

    def state_dict(self) -> dict:
        """Arrays as torch tensors, so that checkpoints load with torch.load(weights_only=True)."""
        return {**{k: torch.from_numpy(getattr(self, k)) for k in self.fields}, "size": self.size, "next": self.next}

    def load_state_dict(self, state: dict) -> None:
        """Restore the memory from `state_dict`'s arrays."""
        for k, v in state.items():
            setattr(self, k, v.numpy() if isinstance(v, torch.Tensor) else v)
