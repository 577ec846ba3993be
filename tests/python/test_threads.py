"""The GIL is released while Umbra solves: Python threads run meanwhile and solve in parallel."""

from __future__ import annotations

import hashlib
import os
import threading
import time

import numpy as np
import pytest

import umbra
from conftest import fixed_sun_dict, long_run_dict


def cores() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover
        return os.cpu_count() or 1


def test_python_runs_while_umbra_solves():
    # Not a timing test: with the GIL held through a solve, this thread could not run a single
    # bytecode until the solve returns.
    scn = umbra.Scenario.from_json(long_run_dict(3000, cells=(200, 100)))
    done = threading.Event()
    result = {}

    def work():
        try:
            result["run"] = scn.run(progress=False, threads=1)
        finally:
            done.set()

    t = threading.Thread(target=work)
    ticks = 0
    deadline = time.monotonic() + 300
    t.start()
    # Each wait returns after 1 ms while the run goes on, and at once when it ends.
    while not done.wait(timeout=0.001):
        ticks += 1
        assert time.monotonic() < deadline, "the run did not end within 300 s"
    t.join()
    assert result["run"].steps == 3001
    assert ticks >= 20, f"the main thread ran only {ticks} times during a {result['run'].solve_seconds:.2f} s run"


def test_threads_give_identical_results():
    scn = umbra.Scenario.default()
    ref = [scn.snapshot(at=60 * k, method="raytrace") for k in range(4)]
    out = [None] * 8

    def work(i):
        out[i] = scn.snapshot(at=60 * (i % 4), method="raytrace", threads=1 + i % 2)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for i, snap in enumerate(out):
        assert np.array_equal(snap.panels[0].cells, ref[i % 4].panels[0].cells)


@pytest.mark.timing
def test_two_threads_solve_in_parallel():
    """Two threads do twice the work in well under twice one thread's time.

    A shared machine may have no second core free at the moment, so each attempt is bracketed by
    a control that certainly runs in parallel (hashlib releases the GIL on large buffers): an
    attempt counts only when the control sped up before and after it, and the test is skipped
    when none does."""
    if cores() < 2:
        pytest.skip("needs 2 cores")
    d = fixed_sun_dict(cells=(200, 200))
    d["solver"]["samples_per_cell"] = 8  # 2.6 M rays a solve: compute, not memory traffic
    scn = umbra.Scenario.from_json(d)
    data = os.urandom(32 << 20)

    def solve():
        for _ in range(8):
            scn.snapshot(method="raytrace", threads=1, cells=False)

    def control():
        for _ in range(3):
            hashlib.sha256(data).digest()

    def ratio(work):
        t0 = time.perf_counter()
        work()
        one = time.perf_counter() - t0
        threads = [threading.Thread(target=work) for _ in range(2)]
        t0 = time.perf_counter()
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        return (time.perf_counter() - t0) / one

    solve()  # warm up
    counted = []
    for _ in range(6):
        if ratio(control) > 1.4:
            continue  # no second core free right now
        r = ratio(solve)
        if r < 1.8:
            return
        if ratio(control) <= 1.4:  # the second core was still free after it: the attempt counts
            counted.append(r)
    if not counted:
        pytest.skip("no second core was free on this machine during the test (the control did not speed up)")
    pytest.fail(f"two threads took {min(counted):.2f}x one thread's time for twice the work (attempts: {counted})")
