"""Ctrl-C (KeyboardInterrupt) stops a long run within one batch of steps."""

from __future__ import annotations

import _thread
import os
import threading
import time

import pytest

import umbra
from conftest import long_run_dict


class CtrlC:
    """Ctrl-C (_thread.interrupt_main: as if SIGINT had arrived) as soon as the run is under way,
    i.e. when `started` is set (from a progress callback, or by the first step handed out), not
    after a fixed delay that a loaded machine may spend before the run has begun. Without `started`
    within `timeout` seconds it fires anyway, and `late` says so."""

    def __init__(self, timeout=120.0):
        self.started = threading.Event()
        self.fired_at = None
        self.late = False
        self._cancelled = False
        self._timeout = timeout
        self._thread = threading.Thread(target=self._fire, daemon=True)
        self._thread.start()

    def _fire(self):
        self.late = not self.started.wait(self._timeout)
        if not self._cancelled:
            self.fired_at = time.perf_counter()
            _thread.interrupt_main()

    def progress(self, fraction):
        self.started.set()

    def cancel(self):
        self._cancelled = True
        self.started.set()
        self._thread.join()


def test_keyboard_interrupt_stops_a_long_run(tmp_path):
    # 200 001 steps: minutes of work; Ctrl-C comes after the first batch.
    scn = umbra.Scenario.from_json(long_run_dict(200000))
    out = tmp_path / "out"
    ctrl_c = CtrlC()
    t0 = time.perf_counter()
    try:
        with pytest.raises(KeyboardInterrupt):
            scn.run(progress=ctrl_c.progress, out_dir=out)
    finally:
        ctrl_c.cancel()
    stopped = time.perf_counter()
    assert ctrl_c.fired_at is not None and not ctrl_c.late
    assert stopped - ctrl_c.fired_at < 10, f"the run went on {stopped - ctrl_c.fired_at:.1f} s after Ctrl-C"
    assert stopped - t0 < 60
    # The run stopped part-way: its rows so far are flushed for a resume, nothing is complete.
    assert (out / "timeseries.csv.partial").exists() and not (out / "timeseries.csv").exists()
    with open(out / "timeseries.csv.partial") as f:
        assert sum(1 for _ in f) > 1, "no row of the first batch was kept"


def test_keyboard_interrupt_in_a_temporary_run_leaves_nothing():
    import glob
    import tempfile

    before = set(glob.glob(os.path.join(tempfile.gettempdir(), "umbra-run-*")))
    scn = umbra.Scenario.from_json(long_run_dict(200000))
    ctrl_c = CtrlC()
    try:
        with pytest.raises(KeyboardInterrupt):
            scn.run(progress=ctrl_c.progress)
    finally:
        ctrl_c.cancel()
    assert not ctrl_c.late
    assert set(glob.glob(os.path.join(tempfile.gettempdir(), "umbra-run-*"))) == before


def test_keyboard_interrupt_during_steps():
    scn = umbra.Scenario.from_json(long_run_dict(200000))
    ctrl_c = CtrlC()
    n = 0
    try:
        with pytest.raises(KeyboardInterrupt):
            for _ in scn.steps():
                n += 1
                ctrl_c.started.set()
    finally:
        ctrl_c.cancel()
    assert not ctrl_c.late
    assert 0 < n < 200001
    assert time.perf_counter() - ctrl_c.fired_at < 10
