"""examples/python/quickstart.py runs and draws its pictures."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

from conftest import ROOT


def test_quickstart(tmp_path):
    pytest.importorskip("matplotlib")
    out = tmp_path / "out"
    proc = subprocess.run([sys.executable, ROOT / "examples" / "python" / "quickstart.py", out],
                          capture_output=True, text=True, timeout=600, env=dict(os.environ))
    assert proc.returncode == 0, proc.stderr
    for name in ("lit_fraction.png", "power.png", "worst_mask.png"):
        data = (out / name).read_bytes()
        assert data.startswith(b"\x89PNG") and len(data) > 10_000, name
    for name in ("timeseries.csv", "faces.csv", "summary.json"):
        assert (out / "umbra-run" / name).exists()
    assert "worst-shadowed step" in proc.stdout
    assert "100.0%" in proc.stderr  # the progress bar
