"""Value targets from recorded episodes: discounted returns (imitation) and TD targets."""

from __future__ import annotations

import numpy as np


def discounted_returns(rewards: np.ndarray, step_discount: float) -> np.ndarray:
    """G_t = sum_{k >= t} step_discount^(k - t) r_k for every t of one episode (T,)."""
    out = np.zeros(len(rewards))
    running = 0.0
    for t in range(len(rewards) - 1, -1, -1):
        running = rewards[t] + step_discount * running
        out[t] = running
    return out


def td_targets(rewards: np.ndarray, next_values: np.ndarray, step_discount: float) -> np.ndarray:
    """y_t = r_t + step_discount * V(s_{t+1}) before the last step, y_{T-1} = r_{T-1} (CrowdNav).

    next_values: (T,) the target network's values of s_1 ... s_T (the last one is ignored).
    """
    y = rewards + step_discount * next_values
    y[-1] = rewards[-1]
    return y
