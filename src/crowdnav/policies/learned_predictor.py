"""A learned one-step predictor of the humans: each human's next velocity from what the robot sees.

Interaction-aware and rotation-invariant: every human is seen in its own heading frame (the
direction of its velocity; the world's x axis when it stands), each neighbour (the other humans,
and the robot where the humans can see it) by its position, velocity and surface gap in that
frame, whether it walks in the same group and whether it is the robot. A shared MLP embeds every
neighbour, the embeddings are pooled by sum (pushes add up, as forces do) and by max (the
nearest threat), and a head maps the pool and the human's own speed and radius to the change of
its velocity over the step. It reads only the current observation (no history), as the planners'
lookahead has it, and predicts what the simulator's humans do next
(`crowdnav.training.predictor` trains it on simulator rollouts).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import torch
from torch import nn

from crowdnav.envs.observation import HUMAN, ROBOT, humans_after_step
from crowdnav.policies.model_files import PRETRAINED_DIR, ModelFileError, read_model_file

PREDICTOR = "predictor"  # the `policy` field of its model files
PRETRAINED_PREDICTOR = PRETRAINED_DIR / "predictor.pt"
NEIGHBOUR_DIM = 9  # dx, dy, dvx, dvy, gap, closeness, radius, same group, is robot
STANDING = 1e-3  # m/s: slower than this, a human's frame is the world's


def heading_frames(velocity: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
    """(cos, sin, speed) of each velocity (..., 2)'s direction; (1, 0) for a standing human."""
    speed = torch.linalg.vector_norm(velocity, dim=-1)
    moving = speed > STANDING
    safe = torch.where(moving, speed, torch.ones_like(speed))
    cos = torch.where(moving, velocity[..., 0] / safe, torch.ones_like(speed))
    sin = torch.where(moving, velocity[..., 1] / safe, torch.zeros_like(speed))
    return cos, sin, speed


def into_frame(vector: torch.Tensor, cos: torch.Tensor, sin: torch.Tensor) -> torch.Tensor:
    """Vectors (..., 2) turned into the frames given by (cos, sin) of their headings."""
    x, y = vector[..., 0], vector[..., 1]
    return torch.stack([cos * x + sin * y, -sin * x + cos * y], dim=-1)


def out_of_frame(vector: torch.Tensor, cos: torch.Tensor, sin: torch.Tensor) -> torch.Tensor:
    """`into_frame` undone: vectors in those frames back in the world frame."""
    x, y = vector[..., 0], vector[..., 1]
    return torch.stack([cos * x - sin * y, sin * x + cos * y], dim=-1)


class NextVelocityNet(nn.Module):
    """humans (B, N, 5), mask (B, N), group (B, N), robot (B, 9 observation row), robot_visible
    (B,) -> next velocities (B, N, 2) in the world frame."""

    def __init__(self, hidden: int = 64) -> None:
        super().__init__()
        self.hidden = hidden
        self.embed = nn.Sequential(nn.Linear(NEIGHBOUR_DIM, hidden), nn.ReLU(), nn.Linear(hidden, hidden), nn.ReLU())
        self.head = nn.Sequential(nn.Linear(2 * hidden + 2, hidden), nn.ReLU(), nn.Linear(hidden, hidden), nn.ReLU(),
                                  nn.Linear(hidden, 2))

    def forward(self, humans: torch.Tensor, mask: torch.Tensor, group: torch.Tensor, robot: torch.Tensor,
                robot_visible: torch.Tensor) -> torch.Tensor:
        """Next velocities (B, N, 2) in the world frame, zero for padding."""
        b, n = mask.shape
        position, velocity, radius = humans[..., HUMAN.position], humans[..., HUMAN.velocity], humans[..., HUMAN.radius]
        robot_row = torch.cat([robot[:, ROBOT.position], robot[:, ROBOT.velocity], robot[:, ROBOT.radius, None]], -1)
        others = torch.cat([humans, robot_row[:, None]], dim=1)  # (B, N + 1, 5): the robot last
        seen = torch.cat([mask, robot_visible[:, None]], dim=1)
        cos, sin, speed = heading_frames(velocity)
        c, s = cos[..., None], sin[..., None]  # (B, N, 1): each human's frame, for all its neighbours
        rel_position = into_frame(others[:, None, :, 0:2] - position[:, :, None], c, s)  # (B, N, N + 1, 2)
        rel_velocity = into_frame(others[:, None, :, 2:4] - velocity[:, :, None], c, s)
        other_radius = others[..., 4][:, None].expand(b, n, n + 1)
        gap = torch.linalg.vector_norm(rel_position, dim=-1) - radius[..., None] - other_radius
        other_group = torch.cat([group, torch.full_like(group[:, :1], -1)], dim=1)
        same_group = ((group[..., None] == other_group[:, None]) & (group[..., None] >= 0)).float()
        is_robot = torch.zeros(b, n, n + 1, dtype=humans.dtype, device=humans.device)
        is_robot[..., n] = 1.0
        features = torch.cat([rel_position, rel_velocity, gap[..., None], torch.exp(-gap.clamp(min=0.0))[..., None],
                              other_radius[..., None], same_group[..., None], is_robot[..., None]], dim=-1)
        pair = seen[:, None, :] & mask[..., None]  # (B, N, N + 1): real neighbours of real humans
        pair = pair & ~torch.eye(n, n + 1, dtype=torch.bool, device=humans.device)[None]
        embedded = self.embed(features) * pair[..., None]
        pooled_max = torch.where(pair[..., None], embedded, torch.zeros_like(embedded)).amax(dim=2)
        own = torch.stack([speed, radius], dim=-1)
        change = self.head(torch.cat([own, embedded.sum(dim=2), pooled_max], dim=-1))
        next_in_frame = torch.stack([speed, torch.zeros_like(speed)], dim=-1) + change
        return out_of_frame(next_in_frame, cos, sin) * mask[..., None]


def predictor_inputs(obs: dict[str, np.ndarray], robot_visible: bool) -> dict[str, torch.Tensor]:
    """The network's inputs from a batched observation (the default `humans` observation)."""
    mask = obs["human_mask"].astype(bool)
    return {"humans": torch.as_tensor(obs["humans"], dtype=torch.float32), "mask": torch.as_tensor(mask),
            "group": torch.as_tensor(obs.get("human_group", np.full(mask.shape, -1)), dtype=torch.int64),
            "robot": torch.as_tensor(obs["robot"], dtype=torch.float32),
            "robot_visible": torch.full((mask.shape[0],), robot_visible, dtype=torch.bool)}


class LearnedPredictor:
    """The lookahead's `learned` predictor: the network's next velocities, held for the step."""

    name = "learned"
    privileged = False

    def __init__(self, network: NextVelocityNet, robot_visible: bool, model_sha256: str | None = None) -> None:
        self.network = network.eval()
        self.robot_visible = robot_visible
        self.model_sha256 = model_sha256

    def next_velocities(self, obs: dict[str, np.ndarray]) -> np.ndarray:
        """The network's next velocities (E, N, 2) of the observed humans."""
        with torch.inference_mode():
            return self.network(**predictor_inputs(obs, self.robot_visible)).numpy().astype(np.float64)

    def next_humans(self, obs: dict[str, np.ndarray], time_step: float) -> np.ndarray:
        """The observed humans one step later, at their predicted velocities."""
        return humans_after_step(obs["humans"], self.next_velocities(obs), time_step)


def predictor_file(network: NextVelocityNet, info: dict[str, Any]) -> dict[str, Any]:
    """What a predictor's model file holds: its weights, how to rebuild it, and `info`."""
    return {"policy": PREDICTOR, "state_dict": network.state_dict(), "options": {"hidden": network.hidden},
            "info": info}


def load_predictor(path: str | Path | None, robot_visible: bool) -> LearnedPredictor:
    """The predictor stored at `path` (a model file or a directory holding predictor.pt; None: shipped)."""
    path = PRETRAINED_PREDICTOR if path is None else Path(path)
    if path.is_dir():
        path = path / "predictor.pt"
    data = read_model_file(path, PREDICTOR)
    try:
        network = NextVelocityNet(**data.get("options", {}))
        network.load_state_dict(data["state_dict"])
    except (TypeError, RuntimeError) as err:
        raise ModelFileError(f"{path}: cannot rebuild its predictor: {err}") from None
    return LearnedPredictor(network, robot_visible, data["sha256"])
