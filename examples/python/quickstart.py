#!/usr/bin/env python3
"""Quickstart: the paper's single-axis experiment with power, from Python.

    PYTHONPATH=build/python python3 examples/python/quickstart.py [OUT_DIR]

Loads examples/paper_single_axis_power.json (a box bus with two Sun-tracking wings in a
sun-synchronous orbit, a day at 60 s steps, each wing with strings of cells and bypass diodes),
runs it, and writes into OUT_DIR (default ./quickstart-out):

    lit_fraction.png   lit fraction of each wing over the day
    power.png          electrical power of each wing, at the operating point and without mismatch
    worst_mask.png     the shadow on the worst-shadowed wing at the worst-shadowed step
    umbra-run/         the run's files, as `umbra run` writes them
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only, no display needed
import matplotlib.pyplot as plt  # noqa: E402

import umbra  # noqa: E402

HERE = Path(__file__).resolve().parent
SCENARIO = HERE.parent / "paper_single_axis_power.json"


def main(out_dir: Path) -> None:
    out_dir.mkdir(parents=True, exist_ok=True)
    scn = umbra.Scenario.from_file(SCENARIO)
    print(scn)

    # The whole day: 1441 steps, a progress bar on stderr.
    run = scn.run()
    run.write(out_dir / "umbra-run")
    ts = run.timeseries  # one row per (time, spacecraft, panel); time_utc is a UTC datetime

    # Lit fraction and power of each wing over the day.
    fig, ax = plt.subplots(figsize=(10, 4))
    for name, rows in ts.groupby("panel", sort=False):
        ax.plot(rows["time_utc"], rows["lit_fraction"], label=name)
    ax.set(title=f"{scn.name}: lit fraction", xlabel="time (UTC)", ylabel="lit fraction", ylim=(-0.02, 1.02))
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small")
    ax.grid(alpha=0.3)
    fig.autofmt_xdate()
    fig.savefig(out_dir / "lit_fraction.png", dpi=120, bbox_inches="tight")
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(10, 4))
    for name, rows in ts.groupby("panel", sort=False):
        line, = ax.plot(rows["time_utc"], rows["power_w"], label=f"{name}")
        ax.plot(rows["time_utc"], rows["power_ideal_w"], "--", color=line.get_color(), alpha=0.6,
                label=f"{name}, lit area spread evenly")
    ax.set(title=f"{scn.name}: electrical power", xlabel="time (UTC)", ylabel="power [W]")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small")
    ax.grid(alpha=0.3)
    fig.autofmt_xdate()
    fig.savefig(out_dir / "power.png", dpi=120, bbox_inches="tight")
    plt.close(fig)

    # The figures of summary.json.
    for sc in run.summary["spacecraft"]:
        for p in sc["panels"]:
            power = p.get("power") or {}
            print(f"{p['name']:>8}: mean lit fraction {p['mean_lit_fraction']:.4f}, "
                  f"energy {power.get('energy_Wh', float('nan')):.1f} Wh "
                  f"(mismatch loss {100 * power.get('mismatch_loss_fraction', float('nan')):.1f} %)")

    # The worst-shadowed sunlit step, solved again with per-cell detail.
    worst = run.worst
    if worst is None:
        print("no panel is ever shadowed")
        return
    snap = scn.snapshot(step=worst["step"], method=run.method, cells=True, spacecraft=worst["spacecraft"])
    panel = snap.panels[worst["panel_index"]]
    geometry = scn.panels(worst["spacecraft"])[worst["panel_index"]]
    fig, ax = plt.subplots(figsize=(8, 4.5))
    # panel.cells[j, i]: row j along the panel's v edge (width), column i along u (length).
    image = ax.imshow(panel.cells, origin="lower", cmap="gray", vmin=0, vmax=1,
                      extent=(0, geometry["length_m"], 0, geometry["width_m"]))
    fig.colorbar(image, ax=ax, label="cell lit fraction")
    ax.set(title=f"{panel.name} at {snap.time_utc} (step {snap.step})\nlit fraction {panel.lit_fraction:.3f}",
           xlabel="u [m]", ylabel="v [m]")
    fig.savefig(out_dir / "worst_mask.png", dpi=120, bbox_inches="tight")
    plt.close(fig)
    print(f"worst-shadowed step {snap.step} ({snap.time_utc}): {panel.name} {100 * worst['shadow_fraction']:.1f} % shadowed")
    print(f"wrote {out_dir}/lit_fraction.png, power.png, worst_mask.png, umbra-run/")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("quickstart-out"))
