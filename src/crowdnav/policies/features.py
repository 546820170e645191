"""Value-network inputs: the joint robot-human state in CrowdNav's robot-centric frame."""

from __future__ import annotations

from typing import Literal

import numpy as np

from crowdnav.envs.robot_frame import to_robot_frame

ROBOT_DIM = 6  # distance to goal, v_pref, vx, vy, radius, heading (always 0: holonomic robots)
HUMAN_DIM = 7  # px, py, vx, vy, radius, distance to robot, radius + robot radius
MAP_CELLS, MAP_CELL_SIZE, MAP_CHANNELS = 4, 1.0, 3  # LM-SARL's local map around each human
MapLayout = Literal["channels", "crowdnav"]
MAP_LAYOUTS: tuple[MapLayout, ...] = ("channels", "crowdnav")
MAP_DIM = MAP_CHANNELS * MAP_CELLS * MAP_CELLS  # values a local map adds to each human's row


def check_map_layout(layout: str) -> None:
    """Refuse a local-map layout other than MAP_LAYOUTS."""
    if layout not in MAP_LAYOUTS:
        raise ValueError(f"unknown local map layout {layout!r}; choose one of {MAP_LAYOUTS}")


def local_maps(humans: np.ndarray, mask: np.ndarray, layout: MapLayout = "channels") -> np.ndarray:
    """LM-SARL's 4 x 4 maps (1 m cells) around each human, in that human's heading frame.

    Channel 0 marks cells holding another human, channels 1-2 hold those humans' mean velocity
    (rotated into the same frame), as CrowdNav's build_occupancy_maps with om_channel_size 3
    describes. Its code writes cell k's three channels at slots 2k, 2k+1, 2k+2 (stride 2, not 3),
    so each cell's vy is averaged with the next cell's occupancy and slots 33-47 stay 0. Layout
    "channels" keeps the channels apart; "crowdnav" reproduces that code, which the published
    LM-SARL learned from.

    Args:
        humans: (B, N, >=4) world-frame [px, py, vx, vy, ...]; mask: (B, N) real humans.

    Returns:
        (B, N, 48) flattened maps: channel-major, or CrowdNav's slots.
    """
    check_map_layout(layout)
    b, n = mask.shape
    rel = humans[:, None, :, :2] - humans[:, :, None, :2]  # (B, N, N, 2): other j seen from i
    heading = np.arctan2(humans[..., 3], humans[..., 2])[:, :, None]  # (B, N, 1)
    angle = np.arctan2(rel[..., 1], rel[..., 0]) - heading
    dist = np.hypot(rel[..., 0], rel[..., 1])
    x, y = np.cos(angle) * dist, np.sin(angle) * dist
    speed = np.hypot(humans[..., 2], humans[..., 3])[:, None, :]
    v_angle = np.arctan2(humans[..., 3], humans[..., 2])[:, None, :] - heading
    vx, vy = np.cos(v_angle) * speed, np.sin(v_angle) * speed
    gx = np.floor(x / MAP_CELL_SIZE + MAP_CELLS / 2)
    gy = np.floor(y / MAP_CELL_SIZE + MAP_CELLS / 2)
    inside = (gx >= 0) & (gx < MAP_CELLS) & (gy >= 0) & (gy < MAP_CELLS)
    inside &= mask[:, None, :] & mask[:, :, None] & ~np.eye(n, dtype=bool)[None]
    cell = np.where(inside, gy * MAP_CELLS + gx, 0).astype(np.int64)
    cells = MAP_CELLS * MAP_CELLS
    onehot = (cell[..., None] == np.arange(cells)) & inside[..., None]  # (B, N, N, 16)
    count = onehot.sum(axis=2)  # (B, N, 16)
    safe = np.maximum(count, 1)
    sum_vx = (onehot * vx[..., None]).sum(axis=2)
    sum_vy = (onehot * vy[..., None]).sum(axis=2)
    if layout == "crowdnav":
        return _crowdnav_slots(count, sum_vx, sum_vy)
    return np.concatenate([(count > 0).astype(np.float64), sum_vx / safe, sum_vy / safe], axis=-1)


def _crowdnav_slots(count: np.ndarray, sum_vx: np.ndarray, sum_vy: np.ndarray) -> np.ndarray:
    """CrowdNav's 48 slots: slot 2k averages a 1 per human in cell k with the vy of those in cell
    k - 1, slot 2k + 1 is the mean vx of cell k; slots past 32 are never written."""
    cells = count.shape[-1]
    ones = np.concatenate([count, np.zeros_like(count[..., :1])], axis=-1)  # cells 0..16
    vy_before = np.concatenate([np.zeros_like(sum_vy[..., :1]), sum_vy], axis=-1)
    count_before = np.concatenate([np.zeros_like(count[..., :1]), count], axis=-1)
    even = (ones + vy_before) / np.maximum(ones + count_before, 1)  # slots 0, 2, ..., 32
    odd = sum_vx / np.maximum(count, 1)  # slots 1, 3, ..., 31
    slots = np.zeros(count.shape[:-1] + (MAP_DIM,))
    slots[..., 0:2 * cells + 1:2] = even
    slots[..., 1:2 * cells:2] = odd
    return slots


def joint_features(robot: np.ndarray, humans: np.ndarray, mask: np.ndarray, local_map: MapLayout | None = None,
                   robots_per_crowd: int = 1) -> tuple[np.ndarray, np.ndarray]:
    """Network inputs for a batch of joint states.

    Args:
        robot: (B * robots_per_crowd, 9) observation rows; humans: (B, N, 5); mask: (B, N) real humans.
        local_map: the layout of LM-SARL's local maps, None for networks without them.
        robots_per_crowd: consecutive robot rows that share one crowd (the planner's candidate
            next states), so that each crowd's local maps are built once.

    Returns:
        self_state (B * robots_per_crowd, 6) and human_states (B * robots_per_crowd, N, 7)
        [+ 48 map values with a local map]; padded humans are zeros.
    """
    maps = None if local_map is None else local_maps(humans, mask, local_map)
    if robots_per_crowd > 1:
        humans, mask = np.repeat(humans, robots_per_crowd, axis=0), np.repeat(mask, robots_per_crowd, axis=0)
        maps = None if maps is None else np.repeat(maps, robots_per_crowd, axis=0)
    self_state, human_states = to_robot_frame(robot, humans)
    # The planner moves holonomic robots only, whose heading the lookahead does not predict:
    # CrowdNav feeds theta = 0 for them, and so do we.
    self_state[:, 5] = 0.0
    if maps is not None:
        human_states = np.concatenate([human_states, maps], axis=-1)
    return self_state, np.where(mask[..., None], human_states, 0.0)
