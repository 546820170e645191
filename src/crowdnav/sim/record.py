"""What one finished episode looked like, step by step: the input of metrics and pictures."""

from __future__ import annotations

import zipfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from crowdnav.sim.npz import write_npz_atomic


@dataclass(frozen=True)
class EpisodeRecord:
    """One episode of T steps with N humans and W walls.

    Shapes: robot_position, robot_velocity (T+1, 2); robot_heading (T+1,); human_position, human_velocity (T+1, N, 2);
    reward, min_gap, step_outcome (T,); human_radius, human_group (N,); walls (W, 4).
    What the policy reported of its decisions, when the run recorded it (`Decision`): attention
    (T, N) over the humans before each step, and value (T,) of each chosen action. Where humans
    enter and leave (recorded tracks), human_present (T+1, N) says who is in the scene at each
    step; None: everyone, always.
    """

    seed: int
    time_step: float  # seconds
    outcome: str  # name of the final outcome (crowdnav.sim.outcome)
    robot_position: np.ndarray
    robot_velocity: np.ndarray
    robot_heading: np.ndarray
    robot_goal: np.ndarray
    robot_radius: float
    robot_v_pref: float
    human_position: np.ndarray
    human_velocity: np.ndarray
    human_radius: np.ndarray
    human_group: np.ndarray
    walls: np.ndarray
    reward: np.ndarray
    min_gap: np.ndarray
    step_outcome: np.ndarray
    attention: np.ndarray | None = None
    value: np.ndarray | None = None
    human_present: np.ndarray | None = None

    def present(self) -> np.ndarray:
        """(T+1, N) who is in the scene at each step."""
        if self.human_present is not None:
            return self.human_present
        return np.ones(self.human_position.shape[:2], dtype=bool)

    @property
    def steps(self) -> int:
        """Steps the episode lasted."""
        return int(self.reward.shape[0])

    @property
    def duration(self) -> float:
        """Seconds the episode lasted."""
        return self.steps * self.time_step

    def to_arrays(self) -> dict[str, np.ndarray]:
        """The record as named arrays (what its .npz file holds)."""
        return {
            "seed": np.array(self.seed), "time_step": np.array(self.time_step),
            "outcome": np.array(self.outcome),
            "robot_position": self.robot_position, "robot_velocity": self.robot_velocity,
            "robot_heading": self.robot_heading,
            "robot_goal": self.robot_goal, "robot_radius": np.array(self.robot_radius),
            "robot_v_pref": np.array(self.robot_v_pref),
            "human_position": self.human_position, "human_velocity": self.human_velocity,
            "human_radius": self.human_radius, "human_group": self.human_group, "walls": self.walls,
            "reward": self.reward, "min_gap": self.min_gap, "step_outcome": self.step_outcome,
            **{k: v for k, v in (("attention", self.attention), ("value", self.value),
                                 ("human_present", self.human_present)) if v is not None},
        }


OPTIONAL_FIELDS = ("attention", "value", "human_present")


def save_record(record: EpisodeRecord, path: str | Path) -> None:
    """Write a record as .npz atomically (`crowdnav.sim.npz`). Uncompressed: float trajectories
    hardly compress, and compressing slowed the writing of an evaluation's records."""
    write_npz_atomic(path, record.to_arrays())


# Fields that are finite in every record the simulator writes (min_gap is +inf without humans).
FINITE_FIELDS = ("robot_position", "robot_velocity", "robot_heading", "robot_goal", "robot_radius", "human_position",
                 "human_velocity", "human_radius", "walls", "reward")


def load_record(path: str | Path) -> EpisodeRecord:
    """Read a record written by `save_record`; raises ValueError naming what is missing."""
    path = Path(path)
    if path.is_file() and not zipfile.is_zipfile(path):  # (numpy would take it for a pickle and advise loading it)
        raise ValueError(f"{path} is not an episode record: not an .npz archive of arrays")
    try:
        data = np.load(path, allow_pickle=False)
    except (OSError, ValueError) as err:
        raise ValueError(f"{path} is not an episode record: {err}") from None
    with data:
        missing = [f for f in EpisodeRecord.__dataclass_fields__ if f not in data.files and f not in OPTIONAL_FIELDS]
        if missing:
            raise ValueError(f"{path} is not an episode record: missing {missing}")
        for name in FINITE_FIELDS:  # (the simulator never writes NaN or inf there; a viewer would draw garbage)
            values = data[name]
            if values.dtype.kind == "f" and not np.isfinite(values).all():
                raise ValueError(f"{path}: {name} holds NaN or inf, which no episode has: the record is damaged")
        return EpisodeRecord(
            seed=int(data["seed"]), time_step=float(data["time_step"]),
            outcome=str(data["outcome"]),
            robot_position=data["robot_position"], robot_velocity=data["robot_velocity"],
            robot_heading=data["robot_heading"],
            robot_goal=data["robot_goal"], robot_radius=float(data["robot_radius"]),
            robot_v_pref=float(data["robot_v_pref"]),
            human_position=data["human_position"], human_velocity=data["human_velocity"],
            human_radius=data["human_radius"], human_group=data["human_group"], walls=data["walls"],
            reward=data["reward"], min_gap=data["min_gap"], step_outcome=data["step_outcome"],
            **{f: data[f] for f in OPTIONAL_FIELDS if f in data.files},
        )

