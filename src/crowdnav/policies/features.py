"""Value-network inputs: the joint robot-human state in CrowdNav's robot-centric frame."""

from __future__ import annotations

import numpy as np

from crowdnav.envs.robot_frame import to_robot_frame

ROBOT_DIM = 6  # distance to goal, v_pref, vx, vy, radius, heading (always 0: holonomic robots)
HUMAN_DIM = 7  # px, py, vx, vy, radius, distance to robot, radius + robot radius
MAP_CELLS, MAP_CELL_SIZE, MAP_CHANNELS = 4, 1.0, 3  # LM-SARL's local map around each human


def local_maps(humans: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """LM-SARL's 4 x 4 maps (1 m cells) around each human, in that human's heading frame.

    Channel 0 marks cells holding another human, channels 1-2 hold those humans' mean velocity
    (rotated into the same frame), as CrowdNav's build_occupancy_maps with om_channel_size 3
    describes. Its code writes cell k's three channels at slots 2k, 2k+1, 2k+2 (stride 2, not 3),
    so each cell's vy is averaged with the next cell's occupancy and slots 33-47 stay 0; we keep
    the channels apart.

    Args:
        humans: (B, N, >=4) world-frame [px, py, vx, vy, ...]; mask: (B, N) real humans.

    Returns:
        (B, N, 48) flattened maps, channel-major.
    """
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
    occupancy = (count > 0).astype(np.float64)
    mean_vx = (onehot * vx[..., None]).sum(axis=2) / safe
    mean_vy = (onehot * vy[..., None]).sum(axis=2) / safe
    return np.concatenate([occupancy, mean_vx, mean_vy], axis=-1)


def joint_features(robot: np.ndarray, humans: np.ndarray, mask: np.ndarray,
                   with_local_map: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Network inputs for a batch of joint states.

    Args:
        robot: (B, 9) observation rows; humans: (B, N, 5); mask: (B, N) real humans.

    Returns:
        self_state (B, 6) and human_states (B, N, 7) [+ 48 map values with the local map];
        padded humans are zeros.
    """
    self_state, human_states = to_robot_frame(robot, humans)
    # The planner moves holonomic robots only, whose heading the lookahead does not predict:
    # CrowdNav feeds theta = 0 for them, and so do we.
    self_state[:, 5] = 0.0
    if with_local_map:
        human_states = np.concatenate([human_states, local_maps(humans, mask)], axis=-1)
    return self_state, np.where(mask[..., None], human_states, 0.0)
