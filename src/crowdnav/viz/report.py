"""A report comparing runs (`crowdnav report`): one page as HTML and as Markdown, PNG figures, and
a replay viewer per evaluation run, all in one directory that reads offline.

A run directory holds an evaluation (`crowdnav evaluate --out`), a training log
(`crowdnav train --out`: metrics.csv), or both.
"""

from __future__ import annotations

import html
import math
from dataclasses import dataclass
from datetime import datetime, timezone
from pathlib import Path
from typing import Any

import numpy as np

from crowdnav.atomic_files import write_text_atomic
from crowdnav.evaluation.runs import EvaluationRun, load_evaluation, load_training_curve
from crowdnav.viz.bars import grouped_bar_chart
from crowdnav.viz.histograms import histograms
from crowdnav.viz.learning_curves import learning_curves
from crowdnav.viz.viewer import write_viewer

TABLE_METRICS = {  # summary.json key -> column title
    "success_rate": "success", "collision_rate": "collision", "timeout_rate": "timeout",
    "intrusion_rate": "intrusion", "time_to_goal": "time to goal (s)", "discounted_return": "discounted return",
    "discomfort_frequency": "discomfort frequency", "path_length": "path length (m)",
}
OUTCOME_RATES = {"success_rate": "success", "collision_rate": "collision", "timeout_rate": "timeout"}


@dataclass(frozen=True)
class ReportRun:
    """One run shown in a report: its name, directory and what was read from it."""

    name: str
    path: Path
    evaluation: EvaluationRun | None
    curve: list[dict[str, Any]] | None


def collect_runs(paths: list[str | Path]) -> list[ReportRun]:
    """Load every run; names are the directory names, made unique with their parents."""
    if not paths:
        raise ValueError("a report needs at least one run directory")
    dirs = [Path(p) for p in paths]
    runs = []
    for path, name in zip(dirs, _unique_names(dirs)):
        if not path.is_dir():
            raise ValueError(f"{path} is not a run directory")
        evaluation = load_evaluation(path) if (path / "summary.json").is_file() else None
        curve = load_training_curve(path)
        if evaluation is None and curve is None:
            raise ValueError(f"{path} holds neither an evaluation (summary.json) nor a training log (metrics.csv)")
        runs.append(ReportRun(name, path, evaluation, curve))
    return runs


def _unique_names(paths: list[Path]) -> list[str]:
    names = [p.resolve().name for p in paths]
    for depth in range(2, 6):
        if len(set(names)) == len(names):
            break
        names = ["/".join(p.resolve().parts[-depth:]) for p in paths]
    return [n if names.count(n) == 1 else f"{n}#{k}" for k, n in enumerate(names)]


def _cell(summary: dict[str, Any], key: str) -> str:
    value = summary.get(key)
    if value is None:
        return "–"
    low, high = (summary.get("ci95", {}).get(key) or [None, None])
    ci = f" [{low:.3f}, {high:.3f}]" if low is not None and high is not None else ""
    return f"{value:.3f}{ci}"


def _estimate(summary: dict[str, Any], key: str) -> tuple[float, float, float]:
    value = summary.get(key)
    low, high = summary.get("ci95", {}).get(key) or [None, None]
    nan = lambda x: math.nan if x is None else float(x)  # noqa: E731
    return nan(value), nan(low), nan(high)


def evaluated_runs(runs: list[ReportRun]) -> list[tuple[ReportRun, EvaluationRun]]:
    """The runs that hold an evaluation, each with it."""
    return [(r, r.evaluation) for r in runs if r.evaluation is not None]


def metrics_table(runs: list[ReportRun]) -> tuple[list[str], list[list[str]]]:
    """Header and rows (one per evaluation run): every metric with its 95% interval."""
    evaluated = evaluated_runs(runs)
    rates = sorted({k for _, e in evaluated for k in e.summary if k.endswith("_rate") and k not in TABLE_METRICS})
    keys = list(TABLE_METRICS) + rates
    header = ["run", "policy", "episodes"] + [TABLE_METRICS.get(k, k.removesuffix("_rate")) for k in keys]
    rows = [[r.name, str(e.meta.get("policy", "")), str(e.summary.get("episodes", ""))]
            + [_cell(e.summary, k) for k in keys] for r, e in evaluated]
    return header, rows


def _successes(run: EvaluationRun, column: str) -> np.ndarray:
    return np.array([e[column] for e in run.episodes if e["outcome"] == "success" and e.get(column) is not None])


def write_report(paths: list[str | Path], out: str | Path) -> tuple[Path, Path]:
    """Write report.html, report.md, figures/*.png and viewers/*.html to `out`, replacing the
    figures and viewers of an earlier report there."""
    runs = collect_runs(paths)
    out = Path(out)
    figures = out / "figures"
    for stale in [*figures.glob("*.png"), *(out / "viewers").glob("*.html")]:  # of an earlier report here
        stale.unlink()
    evaluated = evaluated_runs(runs)
    sections: list[tuple[str, list[tuple[str, Any]]]] = []  # (title, [(kind, content)])
    sources = [("list", [f"{r.name}: {r.path}" + (f" ({r.evaluation.title()})" if r.evaluation else "")
                         for r in runs])]
    sections.append(("Runs", sources))
    if evaluated:
        sections.append(("Metrics (95% confidence intervals)", [("table", metrics_table(runs)), ("text",
                         "Rates over all episodes (Wilson intervals); time to goal and path length over successes.")]))
        grouped_bar_chart(list(OUTCOME_RATES.values()),
                          {r.name: [_estimate(e.summary, k) for k in OUTCOME_RATES] for r, e in evaluated},
                          "rate", figures / "outcomes.png")
        sections.append(("Outcomes", [("image", "figures/outcomes.png")]))
        histograms({r.name: _successes(e, "time") for r, e in evaluated}, "time to goal (s, successes)",
                   figures / "time_to_goal.png")
        histograms({r.name: _successes(e, "path_length") for r, e in evaluated},
                   "path length (m, successes)", figures / "path_length.png")
        sections.append(("Time to goal and path length", [("image", "figures/time_to_goal.png"),
                                                          ("image", "figures/path_length.png")]))
    trained = {r.name: r.curve for r in runs if r.curve}
    if trained:
        learning_curves(trained, figures / "learning_curves.png")
        sections.append(("Learning curves (validation during training)", [("image", "figures/learning_curves.png")]))
    if evaluated:
        links = []
        for k, (r, e) in enumerate(evaluated):
            target = f"viewers/{k:02d}_{_slug(r.name)}.html"
            write_viewer(e, out / target)
            links.append((f"{r.name}: replay its {len(e.episodes)} episodes", target))
        sections.append(("Episodes", [("links", links)]))
    stamp = datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    title = "crowdnav report: " + ", ".join(r.name for r in runs)
    return (write_text_atomic(out / "report.html", _html(title, stamp, sections)),
            write_text_atomic(out / "report.md", _markdown(title, stamp, sections)))


def _slug(name: str) -> str:
    return "".join(c if c.isalnum() or c in "-_" else "_" for c in name)


def _markdown(title: str, stamp: str, sections: list) -> str:
    lines = [f"# {title}", "", f"Written {stamp} by `crowdnav report`.", ""]
    for heading, parts in sections:
        lines += [f"## {heading}", ""]
        for kind, content in parts:
            if kind == "table":
                header, rows = content
                lines += ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
                lines += ["| " + " | ".join(row) + " |" for row in rows]
            elif kind == "image":
                lines.append(f"![{Path(content).stem}]({content})")
            elif kind == "links":
                lines += [f"- [{text}]({target})" for text, target in content]
            elif kind == "list":
                lines += [f"- {item}" for item in content]
            else:
                lines.append(content)
            lines.append("")
    return "\n".join(lines)


def _html_cell(text: str) -> str:
    value, bracket, interval = text.partition(" [")
    return html.escape(value) + (f"<br><span class=ci>[{html.escape(interval)}</span>" if bracket else "")


def _html(title: str, stamp: str, sections: list) -> str:
    e = html.escape
    body = [f"<h1>{e(title)}</h1>", f"<p class=stamp>Written {e(stamp)} by <code>crowdnav report</code>.</p>"]
    for heading, parts in sections:
        body.append(f"<h2>{e(heading)}</h2>")
        for kind, content in parts:
            if kind == "table":
                header, rows = content
                body.append("<table id=metrics><thead><tr>" + "".join(f"<th>{e(h)}</th>" for h in header)
                            + "</tr></thead><tbody>" + "".join(
                                "<tr>" + "".join(f"<td>{_html_cell(c)}</td>" for c in row) + "</tr>" for row in rows)
                            + "</tbody></table>")
            elif kind == "image":
                body.append(f'<img src="{e(content)}" alt="{e(Path(content).stem)}">')
            elif kind == "links":
                body.append("<ul>" + "".join(f'<li><a href="{e(t)}">{e(text)}</a></li>' for text, t in content) + "</ul>")
            elif kind == "list":
                body.append("<ul>" + "".join(f"<li>{e(item)}</li>" for item in content) + "</ul>")
            else:
                body.append(f"<p>{e(content)}</p>")
    style = ("body{font:14px/1.45 system-ui,sans-serif;margin:24px;color:#222;max-width:1200px}"
             "table{border-collapse:collapse}th,td{border:1px solid #ddd;padding:3px 8px;text-align:right}"
             "th:first-child,td:first-child,td:nth-child(2){text-align:left}th{background:#f3f3f3}"
             ".ci{color:#777;font-size:12px;white-space:nowrap}"
             "img{max-width:48%;margin:4px 12px 4px 0;vertical-align:top}.stamp{color:#666}")
    return (f"<!DOCTYPE html>\n<html lang=en><head><meta charset=utf-8><title>{e(title)}</title>"
            f"<style>{style}</style></head><body>\n" + "\n".join(body) + "\n</body></html>\n")
