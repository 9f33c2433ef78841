"""Every example runs (with small sizes) and prints what it should."""

import os
import subprocess
import sys
from pathlib import Path

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def run(source_dir, name, *args):
    proc = subprocess.run([sys.executable, str(EXAMPLES / name), *map(str, args)],
                          capture_output=True, text=True, cwd=source_dir, env=os.environ.copy(),
                          timeout=600)
    assert proc.returncode == 0, proc.stderr
    return proc.stdout


def test_plan_ros_map(source_dir, tmp_path):
    out = tmp_path / "paths.png"
    text = run(source_dir, "plan_ros_map.py", "--map", "maps/office.yaml", "--out", out)
    assert "improved-astar:" in text and "astar:" in text
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_compare_controllers(source_dir):
    text = run(source_dir, "compare_controllers.py", "--scenario", "scenarios/s2.yaml", "--runs", 8)
    assert "improved-astar+ofnav-mpc" in text and "McNemar p =" in text


def test_behavioural_cloning(source_dir):
    text = run(source_dir, "behavioural_cloning.py", "--train-episodes", 3, "--test-episodes", 2,
               "--iterations", 200)
    assert "training MSE" in text and "held-out episodes" in text
