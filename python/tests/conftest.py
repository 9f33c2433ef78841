"""Shared fixtures: the source tree, this build's CLI, and a runner for it.

CTest sets OFNAV_CLI and OFNAV_SOURCE_DIR (python/CMakeLists.txt); run by hand:
    PYTHONPATH=build/python OFNAV_CLI=build/ofnav /usr/bin/python3 -m pytest python/tests
"""

import json
import os
import subprocess
from pathlib import Path

import pytest

SOURCE_DIR = Path(os.environ.get("OFNAV_SOURCE_DIR", Path(__file__).resolve().parents[2]))
CLI = os.environ.get("OFNAV_CLI", str(SOURCE_DIR / "build" / "ofnav"))


def pytest_configure(config):
    config.addinivalue_line("markers", "serial: measures parallel speed-up; CTest runs it alone")


@pytest.fixture(scope="session")
def source_dir() -> Path:
    return SOURCE_DIR


@pytest.fixture(scope="session")
def cli():
    """Runs the ofnav CLI; returns the CompletedProcess (text)."""

    def run(*args, check=True):
        proc = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True, cwd=SOURCE_DIR)
        if check and proc.returncode not in (0, 1):
            raise AssertionError(f"ofnav {' '.join(map(str, args))} exited {proc.returncode}: {proc.stderr}")
        return proc

    return run


@pytest.fixture(scope="session")
def cli_json(cli):
    def run(*args):
        return json.loads(cli(*args).stdout)

    return run
