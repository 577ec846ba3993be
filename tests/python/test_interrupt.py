"""Ctrl-C (KeyboardInterrupt) stops a long run within one batch of steps."""

from __future__ import annotations

import _thread
import os
import threading
import time

import pytest

import umbra
from conftest import long_run_dict


def interrupt_after(seconds):
    stamp = {}

    def fire():
        stamp["t"] = time.perf_counter()
        _thread.interrupt_main()  # as if SIGINT had arrived (Python >= 3.10)

    timer = threading.Timer(seconds, fire)
    timer.start()
    return timer, stamp


def test_keyboard_interrupt_stops_a_long_run(tmp_path):
    # 200 001 steps: minutes of work; the interrupt comes after half a second.
    scn = umbra.Scenario.from_json(long_run_dict(200000))
    out = tmp_path / "out"
    timer, stamp = interrupt_after(0.5)
    t0 = time.perf_counter()
    try:
        with pytest.raises(KeyboardInterrupt):
            scn.run(progress=False, out_dir=out)
    finally:
        timer.cancel()
    stopped = time.perf_counter()
    assert "t" in stamp
    assert stopped - stamp["t"] < 10, f"the run went on {stopped - stamp['t']:.1f} s after Ctrl-C"
    assert stopped - t0 < 20
    # The run stopped part-way: its rows so far are flushed for a resume, nothing is complete.
    assert (out / "timeseries.csv.partial").exists() and not (out / "timeseries.csv").exists()
    assert os.path.getsize(out / "timeseries.csv.partial") > 0


def test_keyboard_interrupt_in_a_temporary_run_leaves_nothing():
    import glob
    import tempfile

    before = set(glob.glob(os.path.join(tempfile.gettempdir(), "umbra-run-*")))
    scn = umbra.Scenario.from_json(long_run_dict(200000))
    timer, _ = interrupt_after(0.3)
    try:
        with pytest.raises(KeyboardInterrupt):
            scn.run(progress=False)
    finally:
        timer.cancel()
    assert set(glob.glob(os.path.join(tempfile.gettempdir(), "umbra-run-*"))) == before


def test_keyboard_interrupt_during_steps():
    scn = umbra.Scenario.from_json(long_run_dict(200000))
    timer, stamp = interrupt_after(0.5)
    n = 0
    try:
        with pytest.raises(KeyboardInterrupt):
            for _ in scn.steps():
                n += 1
    finally:
        timer.cancel()
    assert 0 < n < 200001
    assert time.perf_counter() - stamp["t"] < 10
