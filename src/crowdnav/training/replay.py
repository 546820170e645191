"""A fixed-capacity ring buffer of (network input, value target) pairs."""

from __future__ import annotations

import numpy as np


class ReplayMemory:
    """Holds robot features (C, 6), human features (C, N, D), masks (C, N) and targets (C,)."""

    def __init__(self, capacity: int, max_humans: int, robot_dim: int, human_dim: int) -> None:
        self.robot = np.zeros((capacity, robot_dim), dtype=np.float32)
        self.humans = np.zeros((capacity, max_humans, human_dim), dtype=np.float32)
        self.mask = np.zeros((capacity, max_humans), dtype=bool)
        self.target = np.zeros(capacity, dtype=np.float32)
        self.capacity, self.size, self.next = capacity, 0, 0

    def push(self, robot: np.ndarray, humans: np.ndarray, mask: np.ndarray, target: np.ndarray) -> None:
        """Add B pairs, overwriting the oldest once full. humans (B, n, D) with n <= max_humans."""
        for start in range(0, len(target), self.capacity):
            sl = slice(start, start + self.capacity)
            b = len(target[sl])
            idx = (self.next + np.arange(b)) % self.capacity
            n = humans.shape[1]
            self.robot[idx] = robot[sl]
            self.humans[idx] = 0.0
            self.humans[idx, :n] = humans[sl]
            self.mask[idx] = False
            self.mask[idx, :n] = mask[sl]
            self.target[idx] = target[sl]
            self.next = (self.next + b) % self.capacity
            self.size = min(self.size + b, self.capacity)

    def sample(self, rng: np.random.Generator, batch_size: int) -> tuple[np.ndarray, ...]:
        idx = rng.integers(0, self.size, batch_size)
        return self.robot[idx], self.humans[idx], self.mask[idx], self.target[idx]

    def state_dict(self) -> dict:
        return {k: getattr(self, k) for k in ("robot", "humans", "mask", "target", "size", "next")}

    def load_state_dict(self, state: dict) -> None:
        for k, v in state.items():
            setattr(self, k, v)
