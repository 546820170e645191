"""Make the README's pictures with the tools themselves: a viewer and a report, shot in headless
Chromium (Debian's chromium and chromedriver, see tests/browser.py).

    python docs/make_screenshots.py     # writes docs/viewer.png and docs/report.png

Runs: the shipped SARL and ORCA on the first 100 test cases, and the shipped CADRL's training log.
"""

from __future__ import annotations

import contextlib
import io
import shutil
import sys
import time
from importlib import resources
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from browser import find_browser, launch  # noqa: E402

from crowdnav.cli.main import main as crowdnav  # noqa: E402


def main() -> None:
    found = find_browser()
    if found is None:
        sys.exit("needs chromium and chromedriver on PATH")
    work = ROOT / "runs" / "screenshots"
    shutil.rmtree(work, ignore_errors=True)
    training = work / "cadrl_training"
    training.mkdir(parents=True)
    shutil.copy(resources.files("crowdnav.policies") / "pretrained" / "cadrl.metrics.csv", training / "metrics.csv")
    with contextlib.redirect_stdout(io.StringIO()):
        for policy in ("sarl", "orca"):
            assert crowdnav(["evaluate", "--policy", policy, "--episodes", "100", "--out", str(work / policy),
                             "--quiet"]) == 0
        assert crowdnav(["view", str(work / "sarl")]) == 0
        assert crowdnav(["report", str(work / "sarl"), str(work / "orca"), str(training),
                         "--out", str(work / "report")]) == 0
    browser = launch(*found)
    try:
        browser.set_window_size(1400, 760)
        browser.get((work / "sarl" / "viewer.html").as_uri())
        browser.find_element("css selector", "#episode-list tr[data-seed='109']").click()  # SARL's collision
        for _ in range(14):
            browser.find_element("id", "step-forward").click()
        time.sleep(0.2)
        browser.save_screenshot(str(ROOT / "docs" / "viewer.png"))
        browser.set_window_size(1100, 1200)
        browser.get((work / "report" / "report.html").as_uri())
        time.sleep(0.3)
        browser.save_screenshot(str(ROOT / "docs" / "report.png"))
    finally:
        browser.quit()
    print("wrote docs/viewer.png and docs/report.png")


if __name__ == "__main__":
    main()
