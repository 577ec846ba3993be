"""Shared fixtures of the Python module's tests.

Run from the repository's root with the module on PYTHONPATH (ctest does this):
    PYTHONPATH=build/python UMBRA_EXE=build/tools/umbra /usr/bin/python3 -m pytest tests/python -q
UMBRA_EXE is the CLI the results are checked against; tests that need it skip without it.
Markers: `timing` (wall-clock assertions; ctest runs them alone), `pip` (installs into a venv).
"""

from __future__ import annotations

import copy
import json
import os
import subprocess
from pathlib import Path

import pytest

import umbra

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"


def pytest_configure(config):
    config.addinivalue_line("markers", "timing: asserts on wall-clock time (run with no other load)")
    config.addinivalue_line("markers", "pip: installs the package into a fresh venv (slow)")


@pytest.fixture(scope="session")
def umbra_exe() -> str:
    exe = os.environ.get("UMBRA_EXE")
    if not exe or not os.path.exists(exe):
        pytest.skip("UMBRA_EXE (the umbra CLI) is not set")
    return exe


def run_cli(exe, *args, cwd=None, check=True) -> subprocess.CompletedProcess:
    env = dict(os.environ)
    env["UMBRA_PLOT_SCRIPT"] = "/nonexistent/curves.py"  # `umbra run` then skips the curves
    proc = subprocess.run([exe, *map(str, args)], cwd=cwd, env=env, capture_output=True, text=True, timeout=300)
    if check and proc.returncode != 0:
        raise AssertionError(f"umbra {' '.join(map(str, args))} failed ({proc.returncode}):\n{proc.stderr}")
    return proc


def assert_same_fields(obj, j: dict, names) -> None:
    """obj's attribute of each name equals j's value of that key, to the bit (the CLI prints
    round-trip precision and json reads it back exactly)."""
    for name in names:
        assert getattr(obj, name) == j[name], name


def default_dict() -> dict:
    return json.loads(umbra.default_scenario_json())


def fixed_sun_dict(cells=(40, 20), direction=(0.6, -0.7, 0.2)) -> dict:
    """A small fixed-Sun scenario (no orbit, one step): quick to solve many times."""
    d = json.loads((EXAMPLES / "fixed_sun_snapshot.json").read_text())
    d["sun"]["direction_body"] = list(direction)
    for p in d["panels"]:
        p["cells"] = list(cells)
    return d


def long_run_dict(duration_s, step_s=1.0, cells=(200, 100)) -> dict:
    d = copy.deepcopy(default_dict())
    d["duration_s"] = duration_s
    d["step_s"] = step_s
    for p in d["panels"]:
        p["cells"] = list(cells)
    return d
