"""The replay page in a real browser (headless Chromium): loading, drawing, controls, comparisons
and the degenerate traces."""

import json
import re
import time
from pathlib import Path

import numpy as np
import pytest
from selenium.webdriver.common.by import By
from selenium.webdriver.common.keys import Keys

ROBOT_BLUE = (0x00, 0x72, 0xB2)  # the first configuration's colour (Okabe-Ito blue)
OCCUPIED = (0x22, 0x22, 0x22)
FREE = (0xFF, 0xFF, 0xFF)


@pytest.fixture(scope="module")
def s2_run(cli, tmp_path_factory):
    out = tmp_path_factory.mktemp("run")
    html, trace = out / "s2.html", out / "s2.json"
    cli("run", "--scenario", "scenarios/s2.yaml", "--seed", 7, "--html", html, "--trace", trace)
    return html, json.loads(trace.read_text())


@pytest.fixture(scope="module")
def comparison(cli, tmp_path_factory):
    out = tmp_path_factory.mktemp("compare") / "cmp"
    cli("compare", "--scenarios", "s2", "--runs", 1, "--seed", 3, "--quiet", "--out", out,
        "--configs", "improved-astar+ofnav-mpc,improved-astar+mppi,astar+ofmpc")
    return out / "s2" / "replay.html"


def hook(browser, expression):
    return browser.execute_script("return window.ofnavReplay." + expression)


def robot_centroid(browser, x, y, colour, window=30):
    """The centroid [canvas px] of the pixels of exactly `colour` (±8 a channel) within
    `window` px of the canvas point (x, y), and their count."""
    return browser.execute_script(
        """
        const [x, y, w, c] = arguments;
        const canvas = document.getElementById('canvas');
        const ctx = canvas.getContext('2d');
        const x0 = Math.max(0, Math.round(x - w)), y0 = Math.max(0, Math.round(y - w));
        const img = ctx.getImageData(x0, y0, 2 * w, 2 * w).data;
        let sx = 0, sy = 0, n = 0;
        for (let j = 0; j < 2 * w; j++) for (let i = 0; i < 2 * w; i++) {
          const p = 4 * (j * 2 * w + i);
          if (Math.abs(img[p] - c[0]) <= 8 && Math.abs(img[p + 1] - c[1]) <= 8 &&
              Math.abs(img[p + 2] - c[2]) <= 8) { sx += x0 + i + 0.5; sy += y0 + j + 0.5; n++; }
        }
        return [sx / n, sy / n, n];
        """, x, y, window, list(colour))


def test_loads_from_file_with_no_console_errors_and_no_network_requests(page, s2_run):
    html, _ = s2_run
    console, requests = page(html)
    assert [e for e in console if e["level"] in ("SEVERE", "WARNING")] == []
    assert requests and all(u.startswith(("file://", "data:", "about:")) for u in requests), requests


@pytest.mark.parametrize("step", [0, 250])
def test_the_robot_is_drawn_at_its_trace_pose(browser, page, s2_run, step):
    html, trace = s2_run
    page(html)
    hook(browser, f"setStep({step})")
    x, y, _ = trace["steps"][step]["pose"]  # the trace's full-precision pose
    sx, sy = hook(browser, f"worldToScreen({x!r}, {y!r})")
    cx, cy, n = robot_centroid(browser, sx, sy, ROBOT_BLUE)
    assert n >= 20, "the robot's colour is not drawn near its pose"
    assert abs(cx - sx) <= 2.0 and abs(cy - sy) <= 2.0, (cx, cy, sx, sy)


def test_play_pause_slider_and_keys(browser, page, s2_run):
    html, trace = s2_run
    page(html)
    assert hook(browser, "stepCount()") == len(trace["steps"]) + 1  # the final pose too
    assert hook(browser, "step") == 0
    browser.find_element(By.ID, "play").click()
    time.sleep(0.6)
    assert hook(browser, "isPlaying()")
    moved = hook(browser, "step")
    assert moved > 0  # 0.6 s at 1x: about 12 steps of 0.05 s
    browser.find_element(By.ID, "play").click()
    held = hook(browser, "step")
    time.sleep(0.4)
    assert not hook(browser, "isPlaying()") and hook(browser, "step") == held
    # The slider: set it as a user would (its input event) to step 100.
    browser.execute_script("const s = document.getElementById('slider'); s.value = 100;"
                           "s.dispatchEvent(new Event('input'));")
    assert hook(browser, "step") == 100
    body = browser.find_element(By.TAG_NAME, "body")
    body.send_keys(Keys.ARROW_RIGHT)
    assert hook(browser, "step") == 101
    body.send_keys(Keys.ARROW_LEFT, Keys.ARROW_LEFT)
    assert hook(browser, "step") == 99
    body.send_keys(Keys.SHIFT, Keys.ARROW_RIGHT)
    assert hook(browser, "step") == 109
    body.send_keys(Keys.END)
    assert hook(browser, "step") == hook(browser, "stepCount()") - 1
    body.send_keys(Keys.SPACE)  # at the end, play starts over from 0
    time.sleep(0.3)
    assert hook(browser, "isPlaying()") and hook(browser, "step") < 50
    body.send_keys(Keys.SPACE)
    assert not hook(browser, "isPlaying()")
    assert f"step {hook(browser, 'step')} of" in browser.find_element(By.ID, "time").text


def test_a_comparison_shows_every_configuration_and_hiding_one_removes_it(browser, page, comparison):
    console, _ = page(comparison)
    assert [e for e in console if e["level"] == "SEVERE"] == []
    runs = hook(browser, "runs")
    assert runs == ["improved-astar+ofnav-mpc", "improved-astar+mppi", "astar+ofmpc"]
    labels = [e.text for e in browser.find_elements(By.CSS_SELECTOR, "#legend label")]
    assert len(labels) == 3 and "Improved A*-MPPI" in labels[1]
    # A step where the three robots are at least 1 m apart, so that each disc is its own.
    n = hook(browser, "stepCount()")
    step = None
    for k in range(20, n, 10):
        p = [hook(browser, f"pose({i}, {k})") for i in range(3)]
        if all(np.hypot(p[i][0] - p[j][0], p[i][1] - p[j][1]) > 1.0
               for i in range(3) for j in range(i + 1, 3)):
            step = k
            break
    assert step is not None
    hook(browser, f"setStep({step})")
    colours = [tuple(int(hook(browser, f"colour({i})")[k:k + 2], 16) for k in (1, 3, 5)) for i in range(3)]
    for i in range(3):
        x, y, _ = hook(browser, f"pose({i}, {step})")
        sx, sy = hook(browser, f"worldToScreen({x}, {y})")
        assert robot_centroid(browser, sx, sy, colours[i], window=8)[2] >= 20, runs[i]
    # Hide the second configuration with its legend checkbox: its robot is gone.
    browser.find_element(By.ID, "run-1").click()
    x, y, _ = hook(browser, f"pose(1, {step})")
    sx, sy = hook(browser, f"worldToScreen({x}, {y})")
    assert robot_centroid(browser, sx, sy, colours[1], window=8)[2] == 0
    x, y, _ = hook(browser, f"pose(0, {step})")
    sx, sy = hook(browser, f"worldToScreen({x}, {y})")
    assert robot_centroid(browser, sx, sy, colours[0], window=8)[2] >= 20


def test_a_screenshot_shows_the_map_and_the_robot(browser, page, s2_run, source_dir):
    import matplotlib.image

    html, _ = s2_run
    page(html)
    hook(browser, "setStep(200)")
    out = source_dir / "out" / "replay"
    out.mkdir(parents=True, exist_ok=True)
    shot = out / "screenshot.png"  # the CI artifact, and docs/replay.md's picture
    assert browser.save_screenshot(str(shot))
    pixels = (matplotlib.image.imread(str(shot))[:, :, :3] * 255).round().astype(int)
    def count(colour):
        return int(np.all(np.abs(pixels - np.array(colour)) <= 8, axis=2).sum())
    assert count(OCCUPIED) > 10000 and count(FREE) > 10000 and count(ROBOT_BLUE) > 20


def data_of(html: Path):
    text = html.read_text()
    m = re.search(r'(<script id="ofnav-data" type="application/json">)(.*?)(</script>)', text, re.S)
    return text, m


def test_a_trace_with_nan_still_renders_with_a_message(browser, page, s2_run, tmp_path):
    html, _ = s2_run
    text, m = data_of(html)
    data = json.loads(m.group(2))
    data["runs"][0]["x"][40] = None  # a pose that was not finite
    broken = tmp_path / "nan.html"
    broken.write_text(text[:m.start(2)] + json.dumps(data) + text[m.end(2):])
    console, _ = page(broken)
    assert [e for e in console if e["level"] == "SEVERE"] == []
    assert "not finite" in browser.find_element(By.ID, "message").text
    hook(browser, "setStep(40)")
    hook(browser, "setStep(41)")


def test_no_obstacles_and_no_steps_render_with_a_message(browser, page, cli, tmp_path, source_dir):
    empty = tmp_path / "empty.yaml"  # S1's map and task without its obstacles
    empty.write_text(f"base: {source_dir / 'scenarios' / 's1.yaml'}\nobstacles: []\n")
    html = tmp_path / "empty.html"
    cli("run", "--scenario", empty, "--seed", 1, "--html", html)
    console, _ = page(html)
    assert [e for e in console if e["level"] == "SEVERE"] == []
    assert "no obstacles" in browser.find_element(By.ID, "message").text

    failed = tmp_path / "failed.yaml"  # a budget of one expansion: planning fails
    failed.write_text(f"base: {source_dir / 'scenarios' / 's1.yaml'}\nplanner:\n  max_expansions: 1\n")
    html = tmp_path / "failed.html"
    cli("run", "--scenario", failed, "--seed", 1, "--html", html)
    console, _ = page(html)
    assert [e for e in console if e["level"] == "SEVERE"] == []
    message = browser.find_element(By.ID, "message").text
    assert "no steps" in message and "IterationLimit" in message
    assert hook(browser, "stepCount()") == 1
