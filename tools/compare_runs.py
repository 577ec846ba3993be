#!/usr/bin/env python3
"""Compares the outputs of two `umbra run`s (or two folders of runs, one sub-folder per run) the
way a regression check needs: timeseries.csv, faces.csv and strings.csv byte for byte,
summary.json as data without its timing (`run_seconds`), the masks' PNGs byte for byte and their
EXRs past the header (OpenEXR stores the write time, capDate, in it).

    tools/compare_runs.py OLD NEW [--allow-new-keys k1,k2]

--allow-new-keys: summary keys that NEW may add per panel or per spacecraft (a new figure:
min_beta_deg); they must be present in NEW and are otherwise ignored. Prints each difference, or "same"; exits 1 on any difference.
"""

import argparse
import filecmp
import json
import sys
from pathlib import Path

EXR_HEADER_BYTES = 150  # the header's attributes, capDate among them, sit in the first bytes


def strip(summary, new_keys):
    summary.pop("run_seconds", None)
    for sc in summary.get("spacecraft", []):
        for key in new_keys:
            sc.pop(key, None)
        for panel in sc.get("panels", []):
            for key in new_keys:
                panel.pop(key, None)
    return summary


def compare_run(old: Path, new: Path, new_keys, out):
    for name in ("timeseries.csv", "faces.csv", "strings.csv"):
        a, b = old / name, new / name
        if a.exists() != b.exists():
            out.append(f"{new.name}/{name}: only in one run")
        elif a.exists() and not filecmp.cmp(a, b, shallow=False):
            out.append(f"{new.name}/{name}: differs")
    a, b = old / "summary.json", new / "summary.json"
    if a.exists() or b.exists():
        ja, jb = json.loads(a.read_text()), json.loads(b.read_text())
        missing = [k for sc in jb.get("spacecraft", []) for p in sc.get("panels", []) for k in new_keys
                   if k not in p and k not in sc]
        if missing:
            out.append(f"{new.name}/summary.json: lacks {sorted(set(missing))}")
        if strip(ja, new_keys) != strip(jb, new_keys):
            out.append(f"{new.name}/summary.json: differs")
    masks = old / "masks"
    if masks.is_dir():
        for m in sorted(masks.iterdir()):
            other = new / "masks" / m.name
            if not other.exists():
                out.append(f"{new.name}/masks/{m.name}: missing")
            elif m.suffix == ".exr":
                x, y = m.read_bytes(), other.read_bytes()
                if len(x) != len(y) or x[EXR_HEADER_BYTES:] != y[EXR_HEADER_BYTES:]:
                    out.append(f"{new.name}/masks/{m.name}: differs")
            elif not filecmp.cmp(m, other, shallow=False):
                out.append(f"{new.name}/masks/{m.name}: differs")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("old", type=Path)
    ap.add_argument("new", type=Path)
    ap.add_argument("--allow-new-keys", default="", help="comma-separated per-panel or per-spacecraft summary keys NEW may add")
    args = ap.parse_args()
    new_keys = [k for k in args.allow_new_keys.split(",") if k]
    runs = [args.old] if (args.old / "timeseries.csv").exists() else sorted(p for p in args.old.iterdir() if p.is_dir())
    out = []
    for run in runs:
        other = args.new if run == args.old else args.new / run.name
        if not other.is_dir():
            out.append(f"{run.name}: no such run in {args.new}")
            continue
        compare_run(run, other, new_keys, out)
    print("\n".join(out) if out else f"same ({len(runs)} run(s))")
    return 1 if out else 0


if __name__ == "__main__":
    sys.exit(main())
