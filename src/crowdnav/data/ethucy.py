"""ETH/UCY pedestrian recordings: readers for their file formats and the recorded crowd they hold.

Two formats, both metres in the ground plane, annotated every 0.4 s:
- OpenTraj's annotated scenes (`obsmat.txt`: `frame id pos_x pos_z pos_y vel_x vel_z vel_y`,
  `groups.txt`: the ids of one walking group per line, `map.xml`: static obstacles as
  `<Line x1= y1= x2= y2=>` segments);
- the trajectory-prediction split files (`frame id x y`, tab-separated, no velocities).

A `Recording` puts every person on one time grid (the annotation step, `_on_grid` says how): a
person is present from their first to their last annotation; a gap inside a track (frames where
nobody annotated them) is filled linearly, so a person never blinks out mid-scene. NumPy only, no
simulator here.

Credit (ETH: Pellegrini et al., ICCV 2009; UCY: Lerner et al., Computer Graphics Forum 2007) is
in `crowdnav/data/sample/CREDIT.md`, kept wherever this data or a result on it is shipped.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

ANNOTATION_STEP = 0.4  # seconds between the annotated frames of every ETH/UCY scene
DATA_ENV = "CROWDNAV_DATA"  # a folder laid out as OpenTraj's datasets/ (ETH/seq_eth, UCY/zara01, ...)
SAMPLE_ROOT = Path(__file__).parent / "sample"  # the scene shipped inside the package
SCENES = {"eth": "ETH/seq_eth", "hotel": "ETH/seq_hotel", "zara1": "UCY/zara01", "zara2": "UCY/zara02",
          "univ": "UCY/students03"}
SOURCE = "OpenTraj's datasets folder (github.com/crowdbotp/OpenTraj, datasets/ETH and datasets/UCY)"


class DataFileError(ValueError):
    """A recording file that cannot be read: the message names the file and line."""


@dataclass(frozen=True)
class Recording:
    """Everyone in one recorded scene on a common time grid of K points, P people, W walls.

    Shapes: position, velocity (K, P, 2), NaN where a person is absent; ids (P,) as in the files;
    group (P,) walking-group index, -1 alone; walls (W, 4) segments [x1, y1, x2, y2].
    """

    name: str
    step: float  # seconds between grid points
    position: np.ndarray
    velocity: np.ndarray
    ids: np.ndarray
    group: np.ndarray
    walls: np.ndarray

    @property
    def duration(self) -> float:
        """Seconds from the first grid point to the last."""
        return (self.position.shape[0] - 1) * self.step

    @property
    def present(self) -> np.ndarray:
        """(K, P) who is in the scene at each grid point."""
        return np.isfinite(self.position[..., 0])


def _rows(path: Path, columns: int) -> np.ndarray:
    """The numeric table of a whitespace-separated file, each line `columns` finite numbers."""
    try:
        lines = path.read_text().splitlines()
    except OSError as err:
        raise DataFileError(f"cannot read {path}: {err.strerror or err}") from None
    rows = []
    for number, line in enumerate(lines, start=1):
        fields = line.split()
        if not fields:
            continue
        if len(fields) != columns:
            raise DataFileError(f"{path}:{number}: expected {columns} numbers, found {len(fields)}: {line.strip()!r}")
        try:
            values = [float(f) for f in fields]
        except ValueError:
            raise DataFileError(f"{path}:{number}: not a number in {line.strip()!r}") from None
        if not all(np.isfinite(values)):
            raise DataFileError(f"{path}:{number}: NaN or infinite value in {line.strip()!r}")
        rows.append(values)
    if not rows:
        raise DataFileError(f"{path}: holds no annotations")
    return np.array(rows)


def _on_grid(path: Path, frame: np.ndarray, ids: np.ndarray, xy: np.ndarray,
             vxy: np.ndarray | None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Annotations (frame, id, xy[, velocity]) on a grid of the annotation step from the first
    frame: positions (K, P, 2) and velocities, people ids (P,).

    A frame's time is its distance to the first frame in units of the smallest frame step (0.4 s).
    Each person's track is interpolated linearly at the grid points between their first and last
    annotation: across frames that skip them, and where a recording's frames shift off the grid
    (seq_eth's do twice); a person seen less than one step lies on the grid point nearest their
    first sighting. Without velocities in the file, they are the track's central differences.
    """
    frames = np.unique(frame)
    frame_step = np.diff(frames).min() if frames.size > 1 else 1.0
    time = (frame - frames[0]) / frame_step * ANNOTATION_STEP
    people, slot = np.unique(ids, return_inverse=True)
    if len(set(zip(frame.tolist(), slot.tolist()))) != len(frame):
        raise DataFileError(f"{path}: a person is annotated twice in one frame")
    k = int(np.floor(time.max() / ANNOTATION_STEP + 1e-9)) + 1
    grid = np.arange(k) * ANNOTATION_STEP
    position = np.full((k, people.size, 2), np.nan)
    velocity = np.full((k, people.size, 2), np.nan)
    for p in range(people.size):
        mine = np.flatnonzero(slot == p)
        mine = mine[np.argsort(time[mine])]
        t = time[mine]
        span = np.flatnonzero((grid >= t[0] - 1e-9) & (grid <= t[-1] + 1e-9))
        if span.size == 0:
            span = np.array([min(int(round(t[0] / ANNOTATION_STEP)), k - 1)])
        for axis in range(2):
            position[span, p, axis] = np.interp(grid[span], t, xy[mine, axis])
            if vxy is not None:
                velocity[span, p, axis] = np.interp(grid[span], t, vxy[mine, axis])
        if vxy is None:
            velocity[span, p] = np.gradient(position[span, p], ANNOTATION_STEP, axis=0) if span.size > 1 else 0.0
    return position, velocity, people


def read_obsmat(path: str | Path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """OpenTraj's obsmat.txt: positions, velocities (K, P, 2) on the annotation grid, ids (P,)."""
    path = Path(path)
    rows = _rows(path, 8)
    return _on_grid(path, rows[:, 0], rows[:, 1], rows[:, [2, 4]], rows[:, [5, 7]])


def read_split_file(path: str | Path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A trajectory-prediction split file (`frame id x y`): like `read_obsmat`, the velocities
    taken from the tracks (central differences)."""
    path = Path(path)
    rows = _rows(path, 4)
    return _on_grid(path, rows[:, 0], rows[:, 1], rows[:, 2:4], None)


def read_groups(path: str | Path, ids: np.ndarray) -> np.ndarray:
    """groups.txt: the group index (P,) of each of `ids`, -1 for people in no group.

    A first line holding one number equal to the count of the lines after it (students03) is a
    count, not a group; a line of one id is a person alone. Lines that share a person (seq_eth and
    students03 list a few people on two lines) are one group, numbered by its first line.
    """
    path = Path(path)
    try:
        lines = [(n, line.split()) for n, line in enumerate(path.read_text().splitlines(), start=1)]
    except OSError as err:
        raise DataFileError(f"cannot read {path}: {err.strerror or err}") from None
    lines = [(n, fields) for n, fields in lines if fields]
    if lines and len(lines[0][1]) == 1 and lines[0][1][0].isdigit() and int(lines[0][1][0]) == len(lines) - 1:
        lines = lines[1:]
    slot_of = {int(person): p for p, person in enumerate(ids)}
    group = np.full(len(ids), -1, dtype=np.int64)
    for g, (number, fields) in enumerate(lines):
        members = []
        for field in fields:
            try:
                person = int(float(field))
            except ValueError:
                raise DataFileError(f"{path}:{number}: {field!r} is not a person id") from None
            if person not in slot_of:
                raise DataFileError(f"{path}:{number}: id {person} is nobody in the recording")
            members.append(slot_of[person])
        if len(set(members)) < 2:
            continue
        earlier = {int(x) for x in group[members] if x >= 0}  # groups of earlier lines this one joins
        target = min(earlier | {g})
        group[np.isin(group, list(earlier))] = target
        group[members] = target
    return group


LINE = re.compile(r"<Line\b([^>]*)>")
ATTRIBUTE = re.compile(r'(\w+)\s*=\s*"([^"]*)"')


def read_map(path: str | Path) -> np.ndarray:
    """map.xml's obstacle lines (W, 4) [x1, y1, x2, y2]."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as err:
        raise DataFileError(f"cannot read {path}: {err.strerror or err}") from None
    walls = []
    for match in LINE.finditer(text):
        number = text.count("\n", 0, match.start()) + 1
        attributes = dict(ATTRIBUTE.findall(match.group(1)))
        try:
            segment = [float(attributes[k]) for k in ("x1", "y1", "x2", "y2")]
        except (KeyError, ValueError):
            raise DataFileError(f"{path}:{number}: a Line needs numbers x1, y1, x2, y2: {match.group(0)!r}") from None
        if not np.isfinite(segment).all():
            raise DataFileError(f"{path}:{number}: NaN or infinite coordinate in {match.group(0)!r}")
        walls.append(segment)
    return np.array(walls).reshape(-1, 4)


def data_root(path: str | None = None) -> Path:
    """Where scenes are read: `path`, else $CROWDNAV_DATA, else the sample shipped with crowdnav."""
    chosen = path or os.environ.get(DATA_ENV)
    return Path(chosen).expanduser() if chosen else SAMPLE_ROOT


def scene_folder(scene: str, path: str | None = None) -> Path:
    """The folder of `scene` (a name of SCENES) under the data root; a clear error when absent."""
    if scene not in SCENES:
        raise DataFileError(f"unknown recorded scene {scene!r}; choose one of {sorted(SCENES)}")
    root = data_root(path)
    folder = root / SCENES[scene]
    if not (folder / "obsmat.txt").is_file():
        where = f"{DATA_ENV}={root}" if (path or os.environ.get(DATA_ENV)) else "the sample shipped with crowdnav"
        raise DataFileError(f"scene {scene!r} needs {SCENES[scene]}/obsmat.txt, which {where} does not hold: "
                            f"point {DATA_ENV} (or the scenario's path) at a copy of {SOURCE}")
    return folder


def load_scene(scene: str, path: str | None = None) -> Recording:
    """One annotated scene: tracks, real walking groups (groups.txt) and walls (map.xml), each
    file optional but obsmat.txt."""
    folder = scene_folder(scene, path)
    position, velocity, ids = read_obsmat(folder / "obsmat.txt")
    groups = folder / "groups.txt"
    group = read_groups(groups, ids) if groups.exists() else np.full(ids.size, -1, dtype=np.int64)
    walls = read_map(folder / "map.xml") if (folder / "map.xml").exists() else np.zeros((0, 4))
    return Recording(scene, ANNOTATION_STEP, position, velocity, ids.astype(np.int64), group, walls)
