"""Value networks: shapes, masking of padded humans, attention, CADRL's worst pair."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from crowdnav.policies.features import joint_features, local_maps
from crowdnav.policies.networks import NETWORKS, make_network


def batch(rng, b=4, n=5):
    robot = np.concatenate([rng.uniform(-4, 4, (b, 2)), rng.uniform(-1, 1, (b, 2)), np.full((b, 1), 0.3),
                            rng.uniform(-4, 4, (b, 2)), np.ones((b, 1)), rng.uniform(-3, 3, (b, 1))], axis=1)
    humans = np.concatenate([rng.uniform(-4, 4, (b, n, 2)), rng.uniform(-1, 1, (b, n, 2)), np.full((b, n, 1), 0.3)], axis=2)
    mask = np.ones((b, n), bool)
    return robot, humans, mask


def value(net, robot, humans, mask):
    s, h = joint_features(robot, humans, mask, net.local_map)
    with torch.no_grad():
        return net(torch.tensor(s, dtype=torch.float32), torch.tensor(h, dtype=torch.float32), torch.tensor(mask))


@pytest.mark.parametrize("name", sorted(NETWORKS))
def test_value_shape_and_padding_never_changes_the_value(name):
    torch.manual_seed(0)
    net = make_network(name).eval()
    robot, humans, mask = batch(np.random.default_rng(0))
    out = value(net, robot, humans, mask)
    assert out["value"].shape == (4,)
    # Three padding humans with arbitrary (masked) contents.
    pad = np.random.default_rng(1).uniform(-3, 3, (4, 3, 5))
    padded = value(net, robot, np.concatenate([humans, pad], axis=1), np.concatenate([mask, np.zeros((4, 3), bool)], axis=1))
    torch.testing.assert_close(padded["value"], out["value"], rtol=1e-5, atol=1e-6)


@pytest.mark.parametrize("name", ["sarl", "lm_sarl"])
def test_attention_sums_to_one_over_real_humans(name):
    torch.manual_seed(0)
    net = make_network(name).eval()
    robot, humans, mask = batch(np.random.default_rng(2))
    mask[0, 3:] = False
    mask[1, :] = False  # nobody around: no attention at all
    out = value(net, robot, humans, mask)
    attention = out["attention"].numpy()
    np.testing.assert_allclose(attention[[0, 2, 3]].sum(axis=1), 1.0, rtol=1e-6)
    assert (attention[~mask] == 0).all()
    assert np.isfinite(out["value"].numpy()).all()


def test_cadrl_values_a_crowd_by_its_worst_pair():
    torch.manual_seed(0)
    net = make_network("cadrl").eval()
    robot, humans, mask = batch(np.random.default_rng(3))
    crowd = value(net, robot, humans, mask)["value"]
    singles = torch.stack([value(net, robot, humans[:, i:i + 1], mask[:, i:i + 1])["value"] for i in range(5)], dim=1)
    torch.testing.assert_close(crowd, singles.min(dim=1).values)


def test_lstm_rl_reads_humans_by_distance_not_by_index():
    torch.manual_seed(0)
    net = make_network("lstm_rl").eval()
    robot, humans, mask = batch(np.random.default_rng(4))
    shuffled = humans[:, np.random.default_rng(5).permutation(5)]
    torch.testing.assert_close(value(net, robot, shuffled, mask)["value"], value(net, robot, humans, mask)["value"])


def test_local_map_marks_a_neighbour_ahead_in_the_walkers_frame():
    # Human 0 walks along +y; human 1 stands 0.5 m ahead of it, walking along +x.
    humans = np.array([[[0.0, 0.0, 0.0, 1.0, 0.3], [0.0, 0.5, 1.0, 0.0, 0.3]]])
    maps = local_maps(humans, np.ones((1, 2), bool))[0, 0].reshape(3, 4, 4)  # channel, gy, gx
    # Ahead in walker 0's frame is +x' -> cell gx = floor(0.5 + 2) = 2, gy = floor(0 + 2) = 2.
    assert maps[0, 2, 2] == 1.0 and maps[0].sum() == 1.0
    # Its velocity (+x in the world) is -y' in walker 0's frame.
    np.testing.assert_allclose(maps[1:, 2, 2], [0.0, -1.0], atol=1e-12)


def slot_map_by_loop(humans, stride):
    """One human at a time, as CrowdNav's build_occupancy_maps (om_channel_size 3): each neighbour
    in cell k appends 1, vx, vy to the lists of slots stride*k, +1, +2; a slot is its list's mean."""
    maps = []
    for i, (px, py, vx, vy) in enumerate(humans[:, :4]):
        heading = np.arctan2(vy, vx)
        slots = [[] for _ in range(48)]
        for j, (qx, qy, wx, wy) in enumerate(humans[:, :4]):
            if j == i:
                continue
            angle, dist = np.arctan2(qy - py, qx - px) - heading, np.hypot(qx - px, qy - py)
            gx, gy = np.floor(np.cos(angle) * dist + 2), np.floor(np.sin(angle) * dist + 2)
            if not (0 <= gx < 4 and 0 <= gy < 4):
                continue
            k = int(4 * gy + gx)
            v_angle, speed = np.arctan2(wy, wx) - heading, np.hypot(wx, wy)
            for offset, entry in enumerate((1.0, np.cos(v_angle) * speed, np.sin(v_angle) * speed)):
                slots[stride * k + offset].append(entry)
        maps.append([np.mean(slot) if slot else 0.0 for slot in slots])
    return np.array(maps)


def test_local_maps_match_a_per_human_loop_in_both_layouts():
    # A dense crowd so that cells hold several humans and neighbouring cells are both occupied.
    rng = np.random.default_rng(6)
    humans = np.concatenate([rng.uniform(-1.5, 1.5, (1, 12, 2)), rng.uniform(-1, 1, (1, 12, 2)),
                             np.full((1, 12, 1), 0.3)], axis=2)
    mask = np.ones((1, 12), bool)
    crowdnav = local_maps(humans, mask, "crowdnav")[0]
    np.testing.assert_allclose(crowdnav, slot_map_by_loop(humans[0], stride=2), atol=1e-12)
    assert (crowdnav[:, 33:] == 0).all()
    # Stride 3 is the paper's map, cell-major; ours holds the same values channel-major.
    channels = local_maps(humans, mask, "channels")[0].reshape(12, 3, 16).transpose(0, 2, 1).reshape(12, 48)
    np.testing.assert_allclose(channels, slot_map_by_loop(humans[0], stride=3), atol=1e-12)


def test_value_inputs_ignore_the_holonomic_heading():
    # The lookahead does not predict a holonomic robot's heading, so the value must not read it.
    robot = np.array([[0.0, -2.0, 0.0, 0.5, 0.3, 0.0, 4.0, 1.0, 0.3]])
    humans = np.array([[[1.0, 0.0, -0.5, 0.0, 0.3]]])
    mask = np.ones((1, 1), bool)
    turned = robot.copy()
    turned[0, 8] = 2.9
    for a, b in zip(joint_features(robot, humans, mask), joint_features(turned, humans, mask)):
        np.testing.assert_array_equal(a, b)
