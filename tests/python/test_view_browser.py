"""The mission page of `uavrelay view` in a real browser: Debian's Chromium, headless, driven by
chromium-driver through python3-selenium (scripts/install-deps.sh --browser installs all three). The page is
loaded from its file, the slot slider is stepped by the keyboard as a user would, and what the
page shows is compared with the evaluator: at the last slot the "delivered" count is the served
count and the rest are "missed"; a screenshot of the page and of its map are not blank.
Skips, saying what is missing, where Chromium, its driver or Selenium is not installed."""

import io
import json
import os
import shutil

import pytest

import uavrelay
from conftest import run_cli

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
DRIVER = shutil.which("chromedriver") or ("/usr/bin/chromedriver" if os.path.exists("/usr/bin/chromedriver") else None)

try:
    from selenium import webdriver
    from selenium.webdriver.chrome.options import Options
    from selenium.webdriver.chrome.service import Service
    from selenium.webdriver.common.by import By
    from selenium.webdriver.common.keys import Keys
    from selenium.webdriver.support.ui import WebDriverWait
except ImportError:  # pragma: no cover - depends on the machine
    webdriver = None

missing = [name for name, found in (("chromium", CHROMIUM), ("chromium-driver (chromedriver)", DRIVER),
                                    ("python3-selenium", webdriver)) if not found]
pytestmark = pytest.mark.skipif(bool(missing), reason="the browser test needs Debian's " + ", ".join(missing) +
                                " (bash scripts/install-deps.sh --browser installs them)")

STATES = ("waiting", "uploading", "collected", "delivering", "delivered", "missed")


@pytest.fixture(scope="module")
def mission(tmp_path_factory):
    """An HD equal-share plan of a 10-device drop: the evaluator serves 3, misses 7 (instant)."""
    folder = tmp_path_factory.mktemp("view")
    scenario = uavrelay.generate("paper-default", seed=2, K=10, N=60)
    plan = uavrelay.equal_share_plan(scenario, "hd")
    verdict = uavrelay.evaluate(scenario, plan)
    plan.served_ids = [d["id"] for d in verdict["devices"] if d["served"]]
    scenario_path, plan_path, page = folder / "s.json", folder / "s.plan.json", folder / "mission.html"
    scenario.write(str(scenario_path))
    plan.write(str(plan_path))
    run_cli("view", scenario_path, plan_path, "-o", page)
    served = json.loads(run_cli("evaluate", scenario_path, plan_path, "--json").stdout)["served"]
    assert 0 < served < 10, "the mission should have delivered and missed devices"
    return {"page": page, "served": served, "devices": 10, "slots": 60, "folder": folder}


@pytest.fixture(scope="module")
def browser():
    options = Options()
    options.binary_location = CHROMIUM
    for argument in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                     "--window-size=1400,1500", "--force-device-scale-factor=1"):
        options.add_argument(argument)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(executable_path=DRIVER), options=options)
    driver.set_page_load_timeout(60)
    yield driver
    driver.quit()


def counts(driver):
    return {s: int(driver.find_element(By.ID, "count-" + s).text) for s in STATES}


def pixel_spread(png_bytes):
    """Standard deviation of the grey levels (0..1) of a PNG, and the share of pixels that are
    not the most common (background) colour."""
    import matplotlib.image
    import numpy as np
    pixels = matplotlib.image.imread(io.BytesIO(png_bytes), format="png")[..., :3]
    grey = pixels.mean(axis=2)
    values, frequency = np.unique(np.round(grey, 2), return_counts=True)
    return float(grey.std()), 1.0 - frequency.max() / grey.size


def test_the_last_slot_shows_the_evaluators_served_count(mission, browser):
    browser.get(mission["page"].as_uri())
    WebDriverWait(browser, 30).until(lambda d: d.find_element(By.ID, "slot-label").text.startswith("slot 1 of"))
    slider = browser.find_element(By.ID, "slot")
    assert slider.get_attribute("max") == str(mission["slots"])
    # Every device is in exactly one state at every slot.
    assert sum(counts(browser).values()) == mission["devices"]

    slider.click()  # focus: the keys below move it as they would for a user
    slider.send_keys(Keys.HOME)
    slider.send_keys(Keys.ARROW_RIGHT)
    assert browser.find_element(By.ID, "slot-label").text.startswith("slot 2 of 60")
    slider.send_keys(Keys.END)
    assert browser.find_element(By.ID, "slot-label").text.startswith("slot 60 of 60")
    shown = counts(browser)
    assert shown["delivered"] == mission["served"]
    assert shown["missed"] == mission["devices"] - mission["served"]
    assert sum(shown.values()) == mission["devices"]

    errors = [entry for entry in browser.get_log("browser") if entry["level"] == "SEVERE"]
    assert not errors, errors

    page_png = browser.get_screenshot_as_png()
    (mission["folder"] / "mission.png").write_bytes(page_png)
    spread, drawn = pixel_spread(page_png)
    assert spread > 0.05 and drawn > 0.05, (spread, drawn)
    map_spread, map_drawn = pixel_spread(browser.find_element(By.ID, "map").screenshot_as_png)
    assert map_spread > 0.02 and map_drawn > 0.02, (map_spread, map_drawn)


def test_the_play_button_advances_the_mission(mission, browser):
    browser.get(mission["page"].as_uri())
    WebDriverWait(browser, 30).until(lambda d: d.find_element(By.ID, "slot-label").text.startswith("slot 1 of"))
    browser.find_element(By.ID, "play").click()
    WebDriverWait(browser, 30).until(lambda d: int(d.find_element(By.ID, "slot").get_attribute("value")) >= 4)
    browser.find_element(By.ID, "play").click()  # pause
    paused_at = browser.find_element(By.ID, "slot").get_attribute("value")
    assert browser.find_element(By.ID, "slot-label").text.startswith("slot " + paused_at + " of 60")


@pytest.fixture(scope="module")
def fleet_mission(tmp_path_factory):
    """A 2-UAV partitioned plan of a small fleet drop, its page written by the CLI."""
    folder = tmp_path_factory.mktemp("fleet-view")
    fleet = uavrelay.generate_fleet("fleet", seed=2, K=8, N=50, M=2, area=600, start_max=10, end_min=20, end_max=35)
    solved = uavrelay.solve_fleet(fleet, "fd", method="partitioned")
    assert solved.certified, solved.message
    scenario_path, plan_path, page = folder / "f.json", folder / "f.plan.json", folder / "fleet.html"
    fleet.write(str(scenario_path))
    solved.plan.write(str(plan_path))
    run_cli("view", scenario_path, plan_path, "-o", page)
    served = json.loads(run_cli("evaluate", scenario_path, plan_path, "--json").stdout)["served"]
    assert served > 0
    return {"page": page, "served": served, "devices": 8, "slots": 50, "folder": folder}


def test_a_fleet_page_shows_every_uav_and_the_fleet_evaluators_served_count(fleet_mission, browser):
    browser.get(fleet_mission["page"].as_uri())
    WebDriverWait(browser, 30).until(lambda d: d.find_element(By.ID, "slot-label").text.startswith("slot 1 of"))
    # One key and one cache gauge per UAV.
    keys = [k.text for k in browser.find_elements(By.CSS_SELECTOR, "#uav-keys span")]
    assert [k.split(" ")[0] for k in keys[:2]] == ["u1", "u2"], keys
    assert len(browser.find_elements(By.CSS_SELECTOR, "#gauges .gauge-row")) == 2
    slider = browser.find_element(By.ID, "slot")
    slider.click()
    slider.send_keys(Keys.END)
    assert browser.find_element(By.ID, "slot-label").text.startswith("slot 50 of 50")
    shown = counts(browser)
    assert shown["delivered"] == fleet_mission["served"]
    assert sum(shown.values()) == fleet_mission["devices"]
    errors = [entry for entry in browser.get_log("browser") if entry["level"] == "SEVERE"]
    assert not errors, errors
    map_spread, map_drawn = pixel_spread(browser.find_element(By.ID, "map").screenshot_as_png)
    assert map_spread > 0.02 and map_drawn > 0.02, (map_spread, map_drawn)
