"""Load time and drawing cost of `crowdnav view` pages in headless Chromium.

Writes ORCA evaluation runs (500 test episodes with 5 humans; 500 with 50 humans on a 12 m
circle, where the ORCA robot collides in every episode after about 50 steps) to runs/bench_viewer, their viewers, and loads each page `--loads` times in a fresh tab:
time to first frame is the page's own mark (`window.crowdnavFirstFrame`, ms since navigation
start: parse, list of every episode, decode and draw of the first). Then, in the loaded page,
the mean time of a redraw of the last frame (full robot trail) and of switching to the next
episode (decode and draw). Needs Debian's chromium and chromedriver (see tests/browser.py).

    python benchmarks/bench_viewer.py [--loads 10]
"""

from __future__ import annotations

import argparse
import contextlib
import io
import os
import statistics
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
sys.path.insert(0, str(Path(__file__).parent))

from browser import find_browser, launch  # noqa: E402

from common import machine, spread  # noqa: E402
from crowdnav.cli.main import main as crowdnav  # noqa: E402
from crowdnav.evaluation.runs import load_evaluation  # noqa: E402

RUNS = {  # name -> evaluate arguments
    "500 episodes x 5 humans": ["--policy", "orca", "--episodes", "500"],
    "500 episodes x 50 humans": ["--policy", "orca", "--episodes", "500", "--humans", "50",
                                 "--set", "scenario.circle_radius=12", "--set", "time_limit=40"],
}
REDRAW = """const t = performance.now();
for (let i = 0; i < 100; i++) document.dispatchEvent(new KeyboardEvent('keydown', {key: 'End'}));
return (performance.now() - t) / 100;"""
SWITCH = """const t = performance.now();
for (let i = 0; i < 40; i++) document.dispatchEvent(new KeyboardEvent('keydown', {key: i % 2 ? 'ArrowUp' : 'ArrowDown'}));
return (performance.now() - t) / 40;"""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--loads", type=int, default=10)
    parser.add_argument("--out", default=str(ROOT / "runs" / "bench_viewer"))
    args = parser.parse_args()
    found = find_browser()
    if found is None:
        sys.exit("needs chromium and chromedriver on PATH")
    out = Path(args.out)
    print(f"{machine()}, load average {os.getloadavg()[0]:.2f}")
    print("| run | frames per episode | file (MB) | time to first frame, ms (min / median / max) | redraw, ms "
          "| next episode, ms |")
    print("|---|---|---|---|---|---|")
    for k, (name, options) in enumerate(RUNS.items()):
        run = out / f"run{k}"
        with contextlib.redirect_stdout(io.StringIO()):
            if not (run / "summary.json").is_file():
                assert crowdnav(["evaluate", *options, "--out", str(run), "--quiet"]) == 0
            assert crowdnav(["view", str(run)]) == 0
        steps = [e["steps"] for e in load_evaluation(run).episodes]
        page = run / "viewer.html"
        browser = launch(*found)
        try:
            first = []
            for _ in range(args.loads):
                browser.get("about:blank")
                browser.get(page.as_uri())
                first.append(browser.execute_script("return window.crowdnavFirstFrame"))
            redraw = browser.execute_script(REDRAW)
            switch = browser.execute_script(SWITCH)
        finally:
            browser.quit()
        print(f"| {name} | {statistics.mean(steps) + 1:.0f} | {page.stat().st_size / 1e6:.2f} | {spread(first, 0)} | {redraw:.2f} | {switch:.2f} |")


if __name__ == "__main__":
    main()
