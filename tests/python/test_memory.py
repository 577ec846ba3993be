"""Memory stays flat over thousands of snapshots and over a long stream of steps."""

from __future__ import annotations

import os

import pytest

import umbra
from conftest import fixed_sun_dict, long_run_dict


def rss_bytes() -> int:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


pytestmark = pytest.mark.skipif(not os.path.exists("/proc/self/statm"), reason="needs /proc")


def test_thousands_of_snapshots():
    scn = umbra.Scenario.from_json(fixed_sun_dict(cells=(60, 30)))
    total = 0.0

    def batch(n):
        nonlocal total
        for k in range(n):
            snap = scn.snapshot(method="raytrace" if k % 2 else "projection")
            for p in snap.panels:
                total += float(p.cells.sum())

    batch(300)  # warm up: allocator pools, solver code paths
    before = rss_bytes()
    batch(3000)
    growth = rss_bytes() - before
    assert total > 0
    # 3000 snapshots of 2 x 14 KiB cells: a leak of one array each would be 84 MiB.
    assert growth < 16 * 2**20, f"RSS grew {growth / 2**20:.1f} MiB over 3000 snapshots"


def test_a_long_stream_of_steps():
    scn = umbra.Scenario.from_json(long_run_dict(6000, step_s=1.0, cells=(100, 50)))
    it = scn.steps(cells=True, batch_steps=128)
    for _ in range(1000):
        next(it)
    before = rss_bytes()
    n = 1000
    for snap in it:
        n += 1
        assert snap.panels[0].cells.shape == (50, 100)
    growth = rss_bytes() - before
    assert n == 6001
    # 5000 more steps with 80 KiB of cells each would be 390 MiB if they were kept.
    assert growth < 32 * 2**20, f"RSS grew {growth / 2**20:.1f} MiB over 5000 streamed steps"
