#!/usr/bin/env python3
"""What the Python module adds to a snapshot: a 1000 x 1000-cell panel through `umbra` versus the
same library call made in C++ (no Python in the loop), and versus `umbra snapshot --cells`.

    PYTHONPATH=build/python python3 bench/python_overhead.py [--repeats 7] [--threads N] [--umbra build/tools/umbra]

Each row is the median of the repeats, in ms:
  C++          solve_instant(), timed in C++ (timeline, solver set-up, solve with cells)
  Python       scn.snapshot(cells=True) plus reading every panel's .cells (a numpy view)
  overhead     Python - C++
  CLI          `umbra snapshot --cells` end to end (process, JSON of every cell), when found
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import umbra
from umbra import _umbra

ROOT = Path(__file__).resolve().parents[1]


def scenario_dict(cells):
    d = json.loads((ROOT / "examples" / "fixed_sun_snapshot.json").read_text())
    d["panels"] = d["panels"][:1]
    d["panels"][0]["cells"] = [cells, cells]
    return d


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--cells", type=int, default=1000, help="cells per side (default 1000)")
    ap.add_argument("--threads", type=int, default=None)
    ap.add_argument("--umbra", default=os.environ.get("UMBRA_EXE", str(ROOT / "build" / "tools" / "umbra")))
    args = ap.parse_args()

    d = scenario_dict(args.cells)
    scn = umbra.Scenario.from_json(d)
    print(f"one {args.cells} x {args.cells}-cell panel, fixed Sun; median of {args.repeats}; "
          f"threads {args.threads or 'all'} ({os.cpu_count()} cores)\n")
    print(f"{'method':<11} {'C++ ms':>9} {'Python ms':>10} {'overhead ms':>12} {'overhead':>9} {'CLI ms':>9}")
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "scenario.json"
        path.write_text(json.dumps(d))
        for method in ("raytrace", "projection"):
            _umbra._bench_solve_instant(scn._core, 0, method, True, 1, args.threads)  # warm up
            cpp = statistics.median(_umbra._bench_solve_instant(scn._core, 0, method, True, args.repeats, args.threads))
            py = []
            for _ in range(args.repeats):
                t0 = time.perf_counter()
                snap = scn.snapshot(method=method, cells=True, threads=args.threads)
                cells = [p.cells for p in snap.panels]
                py.append(time.perf_counter() - t0)
                assert cells[0].shape == (args.cells, args.cells)
            py_med = statistics.median(py)
            cli = float("nan")
            if os.path.exists(args.umbra):
                runs = []
                for _ in range(max(1, args.repeats // 2)):
                    cmd = [args.umbra] + (["--threads", str(args.threads)] if args.threads else [])
                    cmd += ["snapshot", str(path), "--cells", "--method", method]
                    t0 = time.perf_counter()
                    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
                    runs.append(time.perf_counter() - t0)
                cli = statistics.median(runs)
            print(f"{method:<11} {1e3 * cpp:9.2f} {1e3 * py_med:10.2f} {1e3 * (py_med - cpp):12.3f} "
                  f"{100 * (py_med - cpp) / cpp:8.2f}% {1e3 * cli:9.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
