"""Real pedestrians: the ETH/UCY readers, the recorded scenario (replay and reactive), its presets.

The references are the recording files themselves, read here with NumPy alone: a replayed human
must stand where linear interpolation of its annotations puts it, and a group must be a line of
groups.txt. Scenes come from a full copy of the recordings where this machine has one (beside the
checkout, or $CROWDNAV_DATA) and from the zara1 sample shipped in the package otherwise.
"""

from __future__ import annotations

import os
import subprocess
import sys
from functools import cache
from pathlib import Path

import numpy as np
import pytest

from crowdnav.data.ethucy import (
    SAMPLE_ROOT,
    SCENES,
    DataFileError,
    load_scene,
    read_groups,
    read_map,
    read_obsmat,
    read_split_file,
)
from crowdnav.envs.rollout import run_episodes
from crowdnav.policies.straight_line import StraightLineRobot
from crowdnav.presets import load_preset
from crowdnav.sim.metrics import episode_metrics
from crowdnav.sim.scenarios import make_scenario
from crowdnav.sim.simulator import CrowdSimulator
from crowdnav.sim.splits import case_seed

FULL_COPY = Path(__file__).resolve().parents[2] / "shared" / "data" / "ethucy" / "annotated"
ROOT = Path(os.environ.get("CROWDNAV_DATA") or (FULL_COPY if FULL_COPY.is_dir() else SAMPLE_ROOT))
AVAILABLE = [s for s in SCENES if (ROOT / SCENES[s] / "obsmat.txt").is_file()]


def setting(scene: str, **overrides):
    return load_preset(scene, {"scenario.path": str(ROOT), **overrides})


@cache
def annotations(scene: str) -> tuple[np.ndarray, float, float]:
    """The rows of the scene's obsmat.txt, its first frame and its frame step."""
    rows = np.loadtxt(ROOT / SCENES[scene] / "obsmat.txt")
    frames = np.unique(rows[:, 0])
    return rows, frames[0], np.diff(frames).min()


def reference_positions(scene: str, person: int, times: np.ndarray) -> tuple[np.ndarray, bool]:
    """The file's annotations of `person`, linearly interpolated at `times` (seconds from the
    scene's first annotated frame), NaN outside the person's track (inf: seen for less than one
    step); and whether all of them lie on the scene's frame grid."""
    rows, first, step = annotations(scene)
    mine = rows[rows[:, 1] == person]
    mine = mine[np.argsort(mine[:, 0])]
    t = (mine[:, 0] - first) / step * 0.4
    out = np.stack([np.interp(times, t, mine[:, 2]), np.interp(times, t, mine[:, 4])], axis=-1)
    out[(times < t[0] - 1e-9) | (times > t[-1] + 1e-9)] = np.nan
    if t[-1] - t[0] < 0.4:  # the reader puts them on one grid point
        out[:] = np.inf
    return out, bool(np.allclose((mine[:, 0] - first) % step, 0))


def grid_positions(recording, person: int, times: np.ndarray) -> np.ndarray:
    """The reader's grid of `person` (an index), linearly interpolated at `times`."""
    track = recording.position[:, person]
    grid = np.arange(len(track)) * recording.step
    on = np.isfinite(track[:, 0])
    out = np.stack([np.interp(times, grid[on], track[on, 0]), np.interp(times, grid[on], track[on, 1])], axis=-1)
    out[(times < grid[on][0] - 1e-9) | (times > grid[on][-1] + 1e-9)] = np.nan
    return out


def test_the_shipped_sample_is_zara1_and_always_there():
    assert "zara1" in AVAILABLE
    assert (SAMPLE_ROOT / "CREDIT.md").read_text().count("Lerner") == 1


@pytest.mark.parametrize("scene", AVAILABLE)
def test_replayed_humans_stand_where_the_interpolated_recording_puts_them(scene):
    config = setting(scene, **{"scenario.align": False})
    sim = CrowdSimulator(config, num_envs=1)
    seed = case_seed(config.splits, "test", 3)
    scenario = sim.scenario
    k0, people = scenario.draw_window(np.random.default_rng(seed), "test")
    sim.reset([seed])
    ids = scenario.recording.ids[people]
    t0 = k0 * scenario.recording.step
    steps = int(config.time_limit / config.time_step)
    seen = 0
    for k in range(steps):
        times = np.array([t0 + k * config.time_step])
        for slot, (index, person) in enumerate(zip(people, ids)):
            expected, on_grid = reference_positions(scene, int(person), times)
            if not on_grid:  # seq_eth's frames shift off the 0.4 s grid twice: the reader resamples
                expected = grid_positions(scenario.recording, int(index), times)  # those tracks onto it
            expected = expected[0]
            active = sim.state.human_active[0, slot]
            if np.isinf(expected).any():
                continue
            if np.isfinite(expected).all() and active:
                assert np.hypot(*(sim.state.human_position[0, slot] - expected)) < 0.01  # centimetres
                seen += 1
            elif not np.isfinite(expected).all():
                assert not active  # nobody is in the scene where the recording has no one
        sim.step(np.zeros((1, 2)))
    assert seen > steps  # more than one person-step was checked


def test_the_reader_keeps_every_annotation_on_the_grid_exactly():
    scene = AVAILABLE[0]
    rows, first, step = annotations(scene)
    recording = load_scene(scene, str(ROOT))
    slot = {int(p): i for i, p in enumerate(recording.ids)}
    grid = rows[np.isclose((rows[:, 0] - first) % step, 0)]
    k = np.rint((grid[:, 0] - first) / step).astype(int)
    people = np.array([slot[int(p)] for p in grid[:, 1]])
    np.testing.assert_allclose(recording.position[k, people], grid[:, [2, 4]], atol=1e-9)
    np.testing.assert_allclose(recording.velocity[k, people], grid[:, [5, 7]], atol=1e-9)


@pytest.mark.parametrize("scene", [s for s in AVAILABLE if (ROOT / SCENES[s] / "groups.txt").is_file()])
def test_walking_groups_are_the_lines_of_groups_txt(scene):
    lines = [line.split() for line in (ROOT / SCENES[scene] / "groups.txt").read_text().splitlines() if line.split()]
    if len(lines[0]) == 1 and int(lines[0][0]) == len(lines) - 1:
        lines = lines[1:]  # students03's count line
    components: list[set[int]] = []  # lines that share someone walk as one group
    for line in lines:
        ids = {int(float(i)) for i in line}
        if len(ids) < 2:
            continue
        joined = [c for c in components if c & ids]
        components = [c for c in components if not c & ids] + [ids.union(*joined)]
    group_of = {i: n for n, c in enumerate(components) for i in c}
    config = setting(scene)
    scenario = make_scenario(config.scenario, config.robot)
    together = 0
    for case in range(20):
        seed = case_seed(config.splits, "test", case)
        _, people = scenario.draw_window(np.random.default_rng(seed), "test")
        start = scenario.sample_in_split(np.random.default_rng(seed), "test")
        ids = [int(i) for i in scenario.recording.ids[people]]
        for slot, person in enumerate(ids):
            if person in group_of:
                mates = {p for p, g in zip(ids, start.human_group) if g == start.human_group[slot]}
                assert mates == components[group_of[person]] & set(ids)
                together += 1
            else:
                assert start.human_group[slot] == -1
    assert together > 0


def test_an_aligned_episode_is_the_recorded_one_turned_so_that_the_robot_walks_up():
    aligned, recorded = setting("zara1"), setting("zara1", **{"scenario.align": False})
    a, b = (make_scenario(c.scenario, c.robot) for c in (aligned, recorded))
    for case in range(5):
        seed = case_seed(aligned.splits, "test", case)
        x, y = a.sample_in_split(np.random.default_rng(seed), "test"), b.sample_in_split(np.random.default_rng(seed), "test")
        direction = x.robot_goal - x.robot_position
        assert abs(direction[0]) < 1e-9 and direction[1] > 0
        assert np.isclose(x.robot_heading, np.pi / 2)

        def gaps(start):  # every distance between the robot's start and goal, the tracks and the walls
            points = np.concatenate([[start.robot_position, start.robot_goal], start.human_track.reshape(-1, 2),
                                     start.walls.reshape(-1, 2)])
            points = points[np.isfinite(points[:, 0])]
            return np.hypot(*(points[:, None] - points[None]).transpose(2, 0, 1))

        np.testing.assert_allclose(gaps(x), gaps(y), atol=1e-9)


def test_train_validation_and_test_windows_never_share_a_moment():
    config = setting("zara1")
    scenario = make_scenario(config.scenario, config.robot)
    spans = {}
    for split in ("train", "val", "test"):
        starts = [scenario.draw_window(np.random.default_rng(1000 + s), split)[0] for s in range(200)]
        spans[split] = (min(starts), max(starts) + scenario.window_points - 1)
    ordered = sorted(spans.values())
    assert all(a[1] < b[0] for a, b in zip(ordered, ordered[1:]))


def test_reactive_humans_enter_when_recorded_and_react_to_the_robot():
    replay, reactive = setting("zara1"), setting("zara1", human_model="social_force")
    seeds = [case_seed(replay.splits, "test", k) for k in range(10)]
    sims = [CrowdSimulator(c, num_envs=10) for c in (replay, reactive)]
    entered = []
    for sim in sims:
        sim.reset(seeds)
        active = [sim.state.human_active.copy()]
        for _ in range(40):
            sim.step(np.zeros((10, 2)))  # a robot standing still: people walk around it
            active.append(sim.state.human_active.copy())
        active = np.array(active)
        entered.append(np.where(active.any(axis=0), active.argmax(axis=0), -1))
    assert (entered[0] == entered[1]).all()  # the same people enter at the same step
    assert (entered[0] > 0).any()  # (and some enter during the episode)
    records = [run_episodes(c, lambda: StraightLineRobot(1.0), seeds, batch_size=10, progress=False)
               for c in (replay, reactive)]
    moved = [np.abs(x.human_position[1:3] - y.human_position[1:3]).max() for x, y in zip(*records)
             if x.human_position.shape == y.human_position.shape]
    assert moved and max(moved) > 0.01  # social force moves them otherwise than the recording did


def test_metrics_count_intrusions_into_real_groups_and_only_present_humans():
    config = setting("zara1")
    seeds = [case_seed(config.splits, "test", k) for k in range(60)]
    records = run_episodes(config, lambda: StraightLineRobot(1.0), seeds, batch_size=60, progress=False)
    metrics = [episode_metrics(r, config.gamma, config.discomfort_dist) for r in records]
    assert sum(m.intrusions > 0 for m in metrics) > 0  # a robot that ignores everyone enters real groups
    assert all(r.human_present is not None and r.human_present.any(axis=0).all() for r in records)
    speeds = [m.human_speed for m in metrics]
    assert 0.5 < np.mean(speeds) < 2.0  # real walking speeds, not diluted by people who are not there


def write_scene(root: Path, obsmat: str, groups: str = "") -> Path:
    folder = root / SCENES["zara1"]
    folder.mkdir(parents=True)
    (folder / "obsmat.txt").write_text(obsmat)
    if groups:
        (folder / "groups.txt").write_text(groups)
    return folder


GOOD_ROWS = "".join(f"{10 * k} {p} {k * 0.5 + p} 0 {p} 1.25 0 0\n" for k in range(100) for p in (1, 2, 3))


@pytest.mark.parametrize("obsmat, groups, message", [
    (GOOD_ROWS + "1000 1 2.0 0 3.0\n", "", "obsmat.txt:301: expected 8 numbers"),
    (GOOD_ROWS.replace("10 2 ", "10 2x ", 1), "", "obsmat.txt:5: not a number"),
    (GOOD_ROWS.replace("10 3 3.5", "10 3 nan", 1), "", "obsmat.txt:6: NaN"),
    (GOOD_ROWS, "1 2\n3 9\n", "groups.txt:2: id 9 is nobody"),
    ("", "", "holds no annotations"),
])
def test_bad_data_files_are_named_with_their_line(tmp_path, obsmat, groups, message):
    write_scene(tmp_path, obsmat, groups)
    with pytest.raises(DataFileError, match=message):
        load_scene("zara1", str(tmp_path))


def test_a_bad_file_or_a_missing_scene_exits_with_code_2_and_one_message(tmp_path):
    write_scene(tmp_path, GOOD_ROWS.replace("20 1 ", "20 1 1 ", 1))
    env = {**os.environ, "CROWDNAV_DATA": str(tmp_path)}
    bad = subprocess.run([sys.executable, "-m", "crowdnav", "evaluate", "--policy", "orca", "--preset", "zara1",
                          "--episodes", "2"], capture_output=True, text=True, env=env)
    assert bad.returncode == 2
    assert "obsmat.txt:7: expected 8 numbers" in bad.stderr and "Traceback" not in bad.stderr
    missing = subprocess.run([sys.executable, "-m", "crowdnav", "evaluate", "--policy", "orca", "--preset", "hotel",
                              "--episodes", "2"], capture_output=True, text=True, env=env)
    assert missing.returncode == 2
    assert "ETH/seq_hotel/obsmat.txt" in missing.stderr and "CROWDNAV_DATA" in missing.stderr


def test_a_recording_whose_test_stretch_is_empty_is_refused_with_exit_code_2(tmp_path, capsys):
    from crowdnav.cli.main import main

    early = "".join(f"{10 * k} {p} {k * 0.1 + p} 0 {p} 0.25 0 0\n" for k in range(100) for p in (1, 2))
    write_scene(tmp_path, early + "5990 3 0 0 0 0 0 0\n")  # 240 s, people in the first 40 s only (and one at the end)
    code = main(["evaluate", "--policy", "orca", "--preset", "zara1", "--set", f"scenario.path={tmp_path}",
                 "--episodes", "2"])
    assert code == 2 and "no window of its val stretch starts with 1 people" in capsys.readouterr().err


def test_a_window_longer_than_a_stretch_is_refused(tmp_path):
    write_scene(tmp_path, GOOD_ROWS)  # 99 grid steps: a validation stretch of 4 s
    with pytest.raises(DataFileError, match="val stretch .* shorter than scenario.window"):
        make_scenario(load_preset("zara1", {"scenario.path": str(tmp_path)}).scenario, load_preset("zara1").robot)


def test_the_readers_fill_gaps_linearly_and_read_maps_and_split_files(tmp_path):
    (tmp_path / "obsmat.txt").write_text("0 7 0 0 0 1 0 0\n10 8 5 0 5 0 0 0\n30 7 2 0 0 1 0 0\n")
    position, velocity, ids = read_obsmat(tmp_path / "obsmat.txt")
    assert ids.tolist() == [7, 8] and position.shape == (4, 2, 2)
    np.testing.assert_allclose(position[:, 0, 0], [0, 2 / 3, 4 / 3, 2])  # the skipped frames, linear
    assert np.isnan(position[0, 1]).all() and np.isfinite(position[1, 1]).all() and np.isnan(position[2, 1]).all()
    (tmp_path / "map.xml").write_text('<Lines>\n<Line x1="1" y1="2" x2="3" y2="4.5" thickness="1" />\n</Lines>')
    assert read_map(tmp_path / "map.xml").tolist() == [[1, 2, 3, 4.5]]
    (tmp_path / "groups.txt").write_text("1\n7 8\n")  # students03's count line, then the groups
    assert read_groups(tmp_path / "groups.txt", ids).tolist() == [0, 0]
    (tmp_path / "obsmat.txt").write_text("".join(f"0 {p} {p} 0 0 0 0 0\n" for p in range(1, 6)))
    five = read_obsmat(tmp_path / "obsmat.txt")[2]
    (tmp_path / "groups.txt").write_text("1 2\n4 5\n2 3\n")  # lines sharing person 2: one group
    assert read_groups(tmp_path / "groups.txt", five).tolist() == [0, 0, 0, 1, 1]
    (tmp_path / "groups.txt").write_text("7\n8\n")  # lines of one: people alone
    assert read_groups(tmp_path / "groups.txt", ids).tolist() == [-1, -1]
    (tmp_path / "split.txt").write_text("0\t1\t0.0\t1.0\n10\t1\t0.4\t1.0\n20\t1\t1.2\t1.0\n")
    position, velocity, ids = read_split_file(tmp_path / "split.txt")
    np.testing.assert_allclose(velocity[:, 0, 0], np.gradient([0.0, 0.4, 1.2], 0.4))


def test_walls_come_from_map_xml_unless_turned_off():
    lines = (ROOT / SCENES["zara1"] / "map.xml").read_text().count("<Line ")
    for walls, expected in ((True, lines), (False, 0)):
        config = setting("zara1", **{"scenario.walls": walls})
        start = make_scenario(config.scenario, config.robot).sample_in_split(np.random.default_rng(0), "test")
        assert start.walls.shape == (expected, 4)


def test_the_viewer_and_pictures_show_who_is_in_the_scene(tmp_path):
    import base64
    import json

    from crowdnav.viz.style import group_spaces
    from crowdnav.viz.trajectory import plot_trajectories
    from crowdnav.viz.viewer import encode_episode

    config = setting("zara1")
    record = run_episodes(config, lambda: StraightLineRobot(1.0), [case_seed(config.splits, "test", 1)],
                          progress=False)[0]
    encoded = encode_episode({"seed": record.seed}, record)
    present = np.frombuffer(base64.b64decode(encoded["present"]), dtype=np.uint8).reshape(record.human_present.shape)
    assert (present == record.human_present).all() and not present.all()  # someone enters or leaves
    json.dumps(encoded)
    assert plot_trajectories(record, tmp_path / "zara1.png").stat().st_size > 0

    from matplotlib.figure import Figure

    ax = Figure().subplots()
    for frame in (0, record.steps):
        patches = group_spaces(ax, record, frame)  # a group's space only over its members then present
        members = [np.flatnonzero(record.human_group == g) for g in np.unique(record.human_group[record.human_group >= 0])]
        members = [m for m in members if len(m) >= 2]
        for patch, m in zip(patches, members):
            assert patch.get_visible() == (record.human_present[frame, m].sum() >= 2)
