"""Browser fixtures: Debian's chromium, headless, driven by chromium-driver through selenium.

CTest runs these (web.replay) with OFNAV_CLI and OFNAV_SOURCE_DIR set; by hand:
    OFNAV_CLI=build/ofnav /usr/bin/python3 -m pytest web/tests
Nothing downloads a browser: the binaries are the Debian packages'.
"""

import json
import os
import subprocess
from pathlib import Path

import pytest

SOURCE_DIR = Path(os.environ.get("OFNAV_SOURCE_DIR", Path(__file__).resolve().parents[2]))
CLI = os.environ.get("OFNAV_CLI", str(SOURCE_DIR / "build" / "ofnav"))
CHROMIUM = "/usr/bin/chromium"
CHROMEDRIVER = "/usr/bin/chromedriver"


@pytest.fixture(scope="session")
def source_dir():
    return SOURCE_DIR


@pytest.fixture(scope="session")
def cli():
    def run(*args):
        proc = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True, cwd=SOURCE_DIR)
        assert proc.returncode in (0, 1), proc.stderr
        return proc

    return run


@pytest.fixture(scope="session")
def browser():
    from selenium import webdriver
    from selenium.webdriver.chrome.options import Options
    from selenium.webdriver.chrome.service import Service

    for binary in (CHROMIUM, CHROMEDRIVER):
        assert os.path.exists(binary), f"{binary} is missing: run scripts/install-deps.sh"
    options = Options()
    options.binary_location = CHROMIUM
    # 1200 x 800 CSS pixels at a device pixel ratio of 1; no sandbox (CI runs as root).
    for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                "--window-size=1200,800", "--force-device-scale-factor=1"):
        options.add_argument(arg)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL", "performance": "ALL"})
    driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)
    yield driver
    driver.quit()


@pytest.fixture()
def page(browser):
    """Opens a file:// page; returns (console entries, network request URLs) of the load."""

    def open_page(path):
        browser.get_log("browser")
        browser.get_log("performance")
        browser.get(Path(path).resolve().as_uri())
        browser.execute_script("return window.ofnavReplay && window.ofnavReplay.version")
        console = browser.get_log("browser")
        requests = []
        for entry in browser.get_log("performance"):
            message = json.loads(entry["message"])["message"]
            if message["method"] == "Network.requestWillBeSent":
                requests.append(message["params"]["request"]["url"])
        return console, requests

    return open_page
