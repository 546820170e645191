"""Headless Chromium for the browser tests: Debian's chromium and chromedriver, driven by Selenium.

Nothing downloads a browser. Without one the tests skip, unless CROWDNAV_REQUIRE_BROWSER is set
(as `.ci/run` does), where they fail instead.
"""

from __future__ import annotations

import os
import shutil

import pytest

CHROMIUM_FLAGS = ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--disable-quic",
                  "--no-first-run", "--disable-background-networking", "--disable-component-update",
                  "--disable-sync", "--window-size=1400,900")


def find_browser() -> tuple[str, str] | None:
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    driver = shutil.which("chromedriver")
    return (chromium, driver) if chromium and driver else None


def start_browser():
    """A driver for the tests (see `launch`), or a skip (a failure under CROWDNAV_REQUIRE_BROWSER)."""
    found = find_browser()
    try:
        import selenium  # noqa: F401
    except ImportError:
        found = None
    if found is None:
        message = "needs Debian's chromium and chromium-driver and the selenium package"
        if os.environ.get("CROWDNAV_REQUIRE_BROWSER"):
            pytest.fail(message + " (CROWDNAV_REQUIRE_BROWSER is set)")
        pytest.skip(message)
    return launch(*found)


def launch(chromium: str, driver: str):
    """A Selenium Chrome driver on the system's chromium, logging the page's console."""
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    options.binary_location = chromium
    for flag in CHROMIUM_FLAGS:
        options.add_argument(flag)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    return webdriver.Chrome(options=options, service=Service(driver))


def console_errors(browser) -> list[dict]:
    return [entry for entry in browser.get_log("browser") if entry["level"] == "SEVERE"]
