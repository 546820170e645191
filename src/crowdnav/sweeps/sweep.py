"""Run a sweep: expand its cells, skip the finished ones, run the rest, then aggregate.

DIR/spec.yaml (the spec as run), DIR/cells/<cell>/ (each cell's training run, evaluation and
result.json), DIR/results.csv (one row per cell: its parameters and every evaluation metric),
DIR/summary.md (means and 95% intervals over seeds) and DIR/success_rate.png.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from tqdm.auto import tqdm

from crowdnav.atomic_files import write_csv_atomic, write_text_atomic
from crowdnav.sweeps.cell import check_cell, finished_row
from crowdnav.sweeps.executors import run_processes, run_ray, run_serial
from crowdnav.sweeps.spec import SweepSpec, SweepSpecError, cell_id
from crowdnav.viz.bars import bar_chart

SEED_PARAMS = ("seed", "train.seed")  # cells that differ only in these are seeds of one setting
SUMMARY_METRICS = ("success_rate", "collision_rate", "timeout_rate", "intrusion_rate", "time_to_goal",
                   "discounted_return")
T_975 = {1: 12.706204736, 2: 4.302652730, 3: 3.182446305, 4: 2.776445105, 5: 2.570581836, 6: 2.446911851,
         7: 2.364624252, 8: 2.306004135, 9: 2.262157163}  # Student's t, two-sided 95%, few degrees of freedom
Z_975 = 1.959963984540054


def t_975(dof: int) -> float:
    """Student's t quantile 0.975 for `dof` degrees of freedom: the table above, then the
    Cornish-Fisher expansion around the normal quantile (within 1e-5 from 10 on)."""
    if dof in T_975:
        return T_975[dof]
    z, v = Z_975, float(dof)
    return (z + (z**3 + z) / (4 * v) + (5 * z**5 + 16 * z**3 + 3 * z) / (96 * v**2)
            + (3 * z**7 + 19 * z**5 + 17 * z**3 - 15 * z) / (384 * v**3)
            + (79 * z**9 + 776 * z**7 + 1482 * z**5 - 1920 * z**3 - 945 * z) / (92160 * v**4))


def run_sweep(spec: SweepSpec, out: str | Path, workers: int = 1, ray_address: str | None = None,
              progress: bool = True) -> Path:
    """Run every unfinished cell (serially with workers=1, else on `workers` processes, or on Ray
    at `ray_address`) and write the aggregates; returns DIR/results.csv."""
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise SweepSpecError(f"--out {out} is a file: give a directory for the sweep")
    if (out / "summary.json").exists() or (out / "checkpoint.pt").exists():
        raise SweepSpecError(f"--out {out} holds an evaluation or a training run: give the sweep its own directory")
    cells = spec.expand()
    base = os.getcwd()  # where the cells' relative model paths are read from, wherever they run
    for params in cells:  # every cell's configs are checked before any cell runs
        try:
            check_cell(spec, params, base)
        except ValueError as err:
            raise SweepSpecError(f"cell {params}: {err}") from None
    out.mkdir(parents=True, exist_ok=True)
    with sweep_lock(out):
        return _run_cells(spec, out, cells, base, workers, ray_address, progress)


LOCK_FILE = "sweep.pid"  # the pid of the sweep process working in a sweep directory


@contextmanager
def sweep_lock(out: Path) -> Iterator[None]:
    """Hold `out` for this process: a second sweep on the same directory (which would redo and
    delete the first one's cells) is refused while the first runs; a lock left by a process that
    died is taken over."""
    lock = out / LOCK_FILE
    for _ in range(2):
        try:
            fd = os.open(lock, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
        except FileExistsError:
            try:
                pid = int(lock.read_text() or 0)
                os.kill(pid, 0)  # (signal 0: only asks whether the process exists)
            except (ValueError, ProcessLookupError):
                lock.unlink(missing_ok=True)  # a stale lock
                continue
            except PermissionError:
                pass
            raise SweepSpecError(f"another sweep (pid {pid}) is running in {out}: wait for it or pick another --out") from None
        with os.fdopen(fd, "w") as f:
            f.write(str(os.getpid()))
        break
    try:
        yield
    finally:
        lock.unlink(missing_ok=True)


def _run_cells(spec: SweepSpec, out: Path, cells: list[dict[str, Any]], base: str, workers: int,
               ray_address: str | None, progress: bool) -> Path:
    spec_file = out / "spec.yaml"
    text = yaml.safe_dump(spec.model_dump(mode="json"), sort_keys=False)
    if spec_file.exists() and spec_file.read_text() != text:
        raise SweepSpecError(f"{out} holds a sweep of another spec: pick a new --out")
    write_text_atomic(spec_file, text)
    dirs = [out / "cells" / cell_id(params) for params in cells]
    rows: list[dict[str, Any] | None] = [finished_row(d, params, base) for d, params in zip(dirs, cells)]
    todo = [i for i, row in enumerate(rows) if row is None]
    jobs = [(spec.model_dump_json(), cells[i], str(dirs[i].resolve()), base) for i in todo]
    with tqdm(total=len(cells), initial=len(cells) - len(todo), desc="cells", unit="cell", disable=not progress) as bar:
        def on_done(index: int, row: dict[str, Any]) -> None:
            rows[todo[index]] = row
            bar.update(1)

        if ray_address is not None:
            run_ray(jobs, ray_address, on_done)
        elif workers > 1:
            run_processes(jobs, workers, on_done)
        else:
            run_serial(jobs, on_done)
    finished = [row for row in rows if row is not None]
    params = list(dict.fromkeys(k for c in cells for k in c))
    write_csv_atomic(out / "results.csv", [{**{k: row.get(k, "") for k in params},
                                            **{k: v for k, v in row.items() if k not in params}} for row in finished])
    groups = summarize_seeds(finished, params)
    write_text_atomic(out / "summary.md", summary_markdown(groups, params))
    labels = ["\n".join(f"{k.split('.')[-1]}={v}" for k, v in key if v != "") or "all" for key in groups]
    stats = [mean_interval([r["success_rate"] for r in g if r.get("success_rate") is not None]) for g in groups.values()]
    bar_chart(labels, [s[0] for s in stats], [s[1] for s in stats], [s[2] for s in stats],
              "success rate (mean, 95% CI over seeds)", out / "success_rate.png")
    return out / "results.csv"


def summarize_seeds(rows: list[dict[str, Any]], params: list[str]) -> dict[tuple, list[dict[str, Any]]]:
    """Rows grouped by their parameters other than the seed (and the model, in a row that names
    the seed it was trained with), in first-seen order."""
    groups: dict[tuple, list[dict[str, Any]]] = {}
    for row in rows:
        seeded = any(row.get(k, "") != "" for k in SEED_PARAMS)
        key = tuple((k, "" if seeded and k == "model" else hashable(row.get(k, ""))) for k in params
                    if k not in SEED_PARAMS)
        groups.setdefault(key, []).append(row)
    return groups


def hashable(value: Any) -> Any:
    """A grid value as a group key: mappings and lists (e.g. a whole reward section) as canonical JSON."""
    return json.dumps(value, sort_keys=True) if isinstance(value, (dict, list)) else value


def mean_interval(values: list[float | None]) -> tuple[float, float, float]:
    """Mean and a 95% Student t interval (the mean alone for fewer than two values)."""
    known = [v for v in values if v is not None and not math.isnan(v)]
    if not known:
        return math.nan, math.nan, math.nan
    mean = float(np.mean(known))
    if len(known) < 2:
        return mean, mean, mean
    t = t_975(len(known) - 1)
    half = t * float(np.std(known, ddof=1)) / math.sqrt(len(known))
    return mean, mean - half, mean + half


def summary_markdown(groups: dict[tuple, list[dict[str, Any]]], params: list[str]) -> str:
    """A Markdown table of the cells grouped over seeds: each metric's mean and its Student t interval."""
    keys = [k for k in params if k not in SEED_PARAMS]
    shown = [i for i, k in enumerate(keys) if any(key[i][1] != "" for key in groups)]  # e.g. not a seeds' model
    lines = ["| " + " | ".join([keys[i] for i in shown] + ["seeds"] + [m.replace("_", " ") for m in SUMMARY_METRICS])
             + " |", "|" + "---|" * (len(shown) + 1 + len(SUMMARY_METRICS))]
    for key, rows in groups.items():
        cells = [str(key[i][1]) for i in shown] + [str(len(rows))]
        for metric in SUMMARY_METRICS:
            mean, low, high = mean_interval([r.get(metric) for r in rows])
            cells.append("" if math.isnan(mean) else f"{mean:.3f}" if len(rows) < 2 else f"{mean:.3f} [{low:.3f}, {high:.3f}]")
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"
