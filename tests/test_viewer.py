"""The replay viewer and the run report, driven in headless Chromium (see tests/browser.py)."""

from __future__ import annotations

import csv
import io

import numpy as np
import pytest
from browser import console_errors, start_browser
from PIL import Image

from crowdnav.cli.main import main
from crowdnav.evaluation.runs import load_evaluation
from crowdnav.sim.record import load_record

pytestmark = pytest.mark.xdist_group("test_viewer")  # one worker builds the module's fixtures once


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """An ORCA run (collisions and successes) and a SARL run (attention and values recorded)."""
    root = tmp_path_factory.mktemp("runs")
    assert main(["evaluate", "--policy", "orca", "--episodes", "30", "--out", str(root / "orca"), "--quiet"]) == 0
    assert main(["evaluate", "--policy", "sarl", "--episodes", "4", "--out", str(root / "sarl"), "--quiet"]) == 0
    for name in ("orca", "sarl"):
        assert main(["view", str(root / name)]) == 0
    return root


@pytest.fixture(scope="module")
def browser():
    driver = start_browser()
    yield driver
    driver.quit()


def episodes_csv(run) -> list[dict]:
    with open(run / "episodes.csv", newline="") as f:
        return list(csv.DictReader(f))


def open_page(browser, path):
    browser.get(path.as_uri())
    browser.find_element("css selector", "#episode-list tbody tr")  # the list is built
    return browser


def listed(browser) -> list[tuple[str, str]]:
    rows = browser.find_elements("css selector", "#episode-list tbody tr")
    return [(r.get_attribute("data-seed"), r.find_element("css selector", "td.outcome").text) for r in rows]


def canvas_png(browser) -> np.ndarray:
    return np.asarray(Image.open(io.BytesIO(browser.find_element("id", "scene").screenshot_as_png)))


def test_viewer_lists_every_episode_and_filters_to_the_collisions(runs, browser):
    page = open_page(browser, runs / "orca" / "viewer.html")
    rows = episodes_csv(runs / "orca")
    assert listed(page) == [(r["seed"], r["outcome"]) for r in rows]
    collisions = [r["seed"] for r in rows if r["outcome"] == "collision"]
    assert 0 < len(collisions) < len(rows)
    page.execute_script("const s = document.getElementById('outcome-filter'); s.value = 'collision';"
                        "s.dispatchEvent(new Event('change'));")
    assert listed(page) == [(seed, "collision") for seed in collisions]
    assert page.find_element("id", "episode-count").text == f"{len(collisions)} of {len(rows)} episodes"
    assert console_errors(page) == []


def test_sorting_by_time_orders_the_list(runs, browser):
    page = open_page(browser, runs / "orca" / "viewer.html")
    page.find_element("css selector", "th[data-key=time]").click()
    times = [float(r.find_elements("tag name", "td")[2].text)
             for r in page.find_elements("css selector", "#episode-list tbody tr")]
    assert times == sorted(times) and times != [float(r["time"]) for r in episodes_csv(runs / "orca")]
    page.find_element("css selector", "th[data-key=time]").click()
    times = [float(r.find_elements("tag name", "td")[2].text)
             for r in page.find_elements("css selector", "#episode-list tbody tr")]
    assert times == sorted(times, reverse=True)


def test_play_advances_the_frame_and_moves_the_robot(runs, browser):
    from selenium.webdriver.support.ui import WebDriverWait

    page = open_page(browser, runs / "orca" / "viewer.html")
    before = canvas_png(page)
    assert page.find_element("id", "status").get_attribute("data-frame") == "0"
    page.find_element("tag name", "body").send_keys(" ")  # the play shortcut
    WebDriverWait(page, 10).until(lambda p: int(p.find_element("id", "status").get_attribute("data-frame")) >= 4)
    page.find_element("id", "play").click()  # pause
    assert page.find_element("id", "play").text == "play"
    after = canvas_png(page)
    assert before.shape == after.shape and (before != after).any()
    frame = int(page.find_element("id", "status").get_attribute("data-frame"))
    record = load_record(runs / "orca" / "episodes" / f"episode_{episodes_csv(runs / 'orca')[0]['seed']}.npz")
    x, y = (float(page.find_element("id", "robot-position").get_attribute(f"data-{a}")) for a in "xy")
    np.testing.assert_allclose([x, y], record.robot_position[frame], atol=0.006)  # centimetre encoding


def test_scrubbing_to_the_last_frame_shows_the_recorded_final_position(runs, browser):
    from selenium.webdriver.common.keys import Keys

    page = open_page(browser, runs / "orca" / "viewer.html")
    seed = [r["seed"] for r in episodes_csv(runs / "orca") if r["outcome"] == "collision"][-1]
    page.find_element("css selector", f"#episode-list tr[data-seed='{seed}']").click()
    record = load_record(runs / "orca" / "episodes" / f"episode_{seed}.npz")
    page.find_element("id", "scrub").send_keys(Keys.END)  # the slider's own key
    assert page.find_element("id", "status").get_attribute("data-frame") == str(record.steps)
    x, y = (float(page.find_element("id", "robot-position").get_attribute(f"data-{a}")) for a in "xy")
    np.testing.assert_allclose([x, y], record.robot_position[-1], atol=0.006)
    assert console_errors(page) == []


def test_a_run_with_attention_shows_the_weights_and_values(runs, browser):
    from selenium.webdriver.common.keys import Keys

    page = open_page(browser, runs / "sarl" / "viewer.html")
    seed = episodes_csv(runs / "sarl")[0]["seed"]
    record = load_record(runs / "sarl" / "episodes" / f"episode_{seed}.npz")
    assert record.attention is not None and record.value is not None
    body = page.find_element("tag name", "body")
    for _ in range(3):
        body.send_keys(Keys.ARROW_RIGHT)
    rows = page.find_elements("css selector", "#attention tr[data-human]")
    weights = [float(r.find_elements("tag name", "td")[1].text) for r in rows]
    np.testing.assert_allclose(weights, record.attention[3], atol=0.003)  # stored as weight x 255
    assert page.find_element("id", "decision").text == f"decision value: {record.value[3]:.3f}"
    assert console_errors(page) == []


def test_report_of_two_runs_renders_with_both_runs_numbers(runs, browser, tmp_path):
    out = tmp_path / "report"
    assert main(["report", str(runs / "orca"), str(runs / "sarl"), "--out", str(out)]) == 0
    browser.get((out / "report.html").as_uri())
    text = browser.find_element("tag name", "body").text
    for name in ("orca", "sarl"):
        summary = load_evaluation(runs / name).summary
        row = next(r for r in browser.find_elements("css selector", "#metrics tbody tr")
                   if r.find_element("tag name", "td").text == name)
        assert f"{summary['success_rate']:.3f}" in row.text and f"{summary['collision_rate']:.3f}" in row.text
    assert "Learning curves" not in text  # neither run trained
    images = browser.find_elements("tag name", "img")
    assert len(images) == 3 and all(browser.execute_script("return arguments[0].naturalWidth", i) > 0 for i in images)
    links = [a.get_attribute("href") for a in browser.find_elements("css selector", "a")]
    assert len(links) == 2
    browser.get(links[1])
    assert len(listed(browser)) == 4
    assert console_errors(browser) == []
    markdown = (out / "report.md").read_text()
    assert f"| orca | orca | 30 | {load_evaluation(runs / 'orca').summary['success_rate']:.3f} [" in markdown


def test_markup_in_a_runs_files_stays_text(runs, browser, tmp_path):
    import shutil

    run = tmp_path / "hostile"
    shutil.copytree(runs / "orca", run)
    rows = episodes_csv(run)
    attack = '<img src=x onerror="window.__pwned=1">'
    rows[0]["outcome"] = attack
    with open(run / "episodes.csv", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    assert main(["view", str(run)]) == 0
    open_page(browser, run / "viewer.html")
    for row in browser.find_elements("css selector", "#episode-list tbody tr")[:2]:
        row.click()  # (its metrics table too)
    assert browser.execute_script("return window.__pwned") is None
    texts = [cell.text for cell in browser.find_elements("css selector", "#episode-list td")]
    assert attack in texts and not browser.find_elements("css selector", "#episode-list img, #episode-metrics img")


def test_a_recorded_scene_shows_only_the_people_present_in_each_frame(browser, tmp_path):
    from selenium.webdriver.common.keys import Keys

    run = tmp_path / "zara1"
    assert main(["evaluate", "--policy", "orca", "--preset", "zara1", "--episodes", "2", "--out", str(run), "--quiet"]) == 0
    assert main(["view", str(run)]) == 0
    page = open_page(browser, run / "viewer.html")
    seed = episodes_csv(run)[0]["seed"]
    record = load_record(run / "episodes" / f"episode_{seed}.npz")
    counts = record.present().sum(axis=1)
    assert counts.min() < counts.max()  # people enter or leave during the window
    scrub = page.find_element("id", "scrub")
    seen = []
    for frame in range(record.steps + 1):
        shown = page.find_element("id", "people-present")
        assert page.find_element("id", "status").get_attribute("data-frame") == str(frame)
        seen.append(int(shown.get_attribute("data-count")))
        scrub.send_keys(Keys.ARROW_RIGHT)
    assert seen == counts.tolist()
    assert console_errors(page) == []
