"""A self-contained HTML replay of every episode of an evaluation run (`crowdnav view`).

The page (template `viewer.html` beside this file) needs no network and no server. Episodes are
embedded compactly and decoded only when shown: positions as little-endian int16 centimetres,
headings as int16 milliradians, attention as uint8 (weight x 255), values as float32, each
base64-encoded.
"""

from __future__ import annotations

import base64
import json
from collections.abc import Iterable
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from crowdnav.atomic_files import write_text_atomic
from crowdnav.evaluation.runs import EvaluationRun
from crowdnav.sim.record import EpisodeRecord

CENTIMETRES_LIMIT = 327.0  # int16 centimetres reach +-327.67 m


def _b64(array: np.ndarray, dtype: str) -> str:
    return base64.b64encode(np.ascontiguousarray(array, dtype=np.dtype(dtype).newbyteorder("<")).tobytes()).decode()


def encode_episode(metrics: dict[str, Any], record: EpisodeRecord) -> dict[str, Any]:
    """One episode as the page reads it: metrics (an episodes.csv row) and the compact arrays."""
    positions = np.concatenate([record.robot_position[:, None], record.human_position], axis=1)  # (T+1, 1+N, 2)
    if np.abs(positions).max(initial=0.0) > CENTIMETRES_LIMIT:
        raise ValueError(f"episode {record.seed} leaves the viewer's +-{CENTIMETRES_LIMIT:.0f} m area")
    heading = np.round(np.angle(np.exp(1j * record.robot_heading)) * 1000)
    return {
        "metrics": metrics, "steps": record.steps,
        "positions": _b64(np.round(positions * 100), "i2"), "heading": _b64(heading, "i2"),
        "radius": np.round(record.human_radius, 3).tolist(), "group": record.human_group.astype(int).tolist(),
        "goal": np.round(record.robot_goal, 3).tolist(), "robot_radius": round(float(record.robot_radius), 3),
        "walls": np.round(record.walls, 3).tolist(),
        "attention": None if record.attention is None else _b64(np.round(np.clip(record.attention, 0, 1) * 255), "u1"),
        "value": None if record.value is None else _b64(record.value, "f4"),
        "present": None if record.human_present is None else _b64(record.human_present, "u1"),  # (T+1, N)
    }


def viewer_html(title: str, summary_line: str, episodes: Iterable[tuple[dict[str, Any], EpisodeRecord]]) -> str:
    """The page replaying `episodes` ((episodes.csv row, record) pairs, one time step for all)."""
    encoded, time_steps = [], set()
    for metrics, record in episodes:
        encoded.append(encode_episode(metrics, record))
        time_steps.add(record.time_step)
    if len(time_steps) > 1:
        raise ValueError(f"the episodes have different time steps {sorted(time_steps)}")
    data = {"title": title, "summary_line": summary_line, "time_step": time_steps.pop() if time_steps else 0.25,
            "episodes": encoded}
    payload = json.dumps(data, separators=(",", ":"), allow_nan=False).replace("</", "<\\/")
    template = resources.files("crowdnav.viz").joinpath("viewer.html").read_text()
    return template.replace("__TITLE__", _escape(title)).replace("__DATA__", payload)


def _escape(text: str) -> str:
    return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")


def run_summary_line(run: EvaluationRun) -> str:
    """One line of a run's headline numbers, for the viewer's header."""
    s = run.summary
    parts = [f"{s.get('episodes', len(run.episodes))} episodes"]
    for key, label in (("success_rate", "success"), ("collision_rate", "collision"), ("timeout_rate", "timeout"),
                       ("intrusion_rate", "intrusion")):
        if s.get(key) is not None and (key != "intrusion_rate" or s[key] > 0):
            parts.append(f"{label} {s[key]:.3f}")
    if s.get("time_to_goal") is not None:
        parts.append(f"time to goal {s['time_to_goal']:.2f} s")
    return " · ".join(parts)


def write_viewer(run: EvaluationRun, out: str | Path) -> Path:
    """Write the viewer of `run` to `out` (an .html file)."""
    html = viewer_html(f"{run.name}: {run.title()}", run_summary_line(run), zip(run.episodes, run.records()))
    return write_text_atomic(out, html)
