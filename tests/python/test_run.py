"""Scenario.run against `umbra run` (byte-identical files), the DataFrames, steps() and compare()."""

from __future__ import annotations

import json
import os

import numpy as np
import pandas as pd
import pytest

import umbra
from conftest import EXAMPLES, assert_same_fields, default_dict, run_cli


def summary_without_run_seconds(path):
    with open(path, encoding="utf-8") as f:
        text = f.read()
    data = json.loads(text)
    data.pop("run_seconds")
    lines = [line for line in text.splitlines() if '"run_seconds"' not in line]
    return data, lines


def assert_same_files(cli_dir, py_dir, names):
    for name in names:
        with open(os.path.join(cli_dir, name), "rb") as a, open(os.path.join(py_dir, name), "rb") as b:
            assert a.read() == b.read(), f"{name} differs"
    assert summary_without_run_seconds(os.path.join(cli_dir, "summary.json")) == summary_without_run_seconds(
        os.path.join(py_dir, "summary.json")
    )


@pytest.mark.parametrize("method", [None, "projection"])
def test_default_run_writes_the_clis_bytes(umbra_exe, tmp_path, method):
    cli_dir, py_dir = tmp_path / "cli", tmp_path / "py"
    args = ["run", "--out", cli_dir, "--quiet"] + (["--method", method] if method else [])
    run_cli(umbra_exe, *args)
    run = umbra.Scenario.default().run(method=method, progress=False)
    assert run.write(py_dir) == str(py_dir)
    assert_same_files(cli_dir, py_dir, ["timeseries.csv", "faces.csv"])


def test_file_scenario_with_power_and_strings(umbra_exe, tmp_path):
    # The paper's power example, shortened to an hour; the source path is the same string
    # for both, so summary.json's "source" agrees too.
    d = json.loads((EXAMPLES / "paper_single_axis_power.json").read_text())
    d["duration_s"] = 3600
    scenario = tmp_path / "power.json"
    scenario.write_text(json.dumps(d, indent=2))
    cli_dir, py_dir = tmp_path / "cli", tmp_path / "py"
    run_cli(umbra_exe, "run", scenario, "--out", cli_dir, "--quiet", "--strings")
    run = umbra.Scenario.from_file(str(scenario)).run(progress=False, strings=True)
    run.write(py_dir)
    assert_same_files(cli_dir, py_dir, ["timeseries.csv", "faces.csv", "strings.csv"])
    assert run.timeseries["power_w"].notna().all()
    assert list(run.strings.columns) == ["time_utc", "t_s", "spacecraft", "panel", "string", "voltage_v", "current_a", "power_w"]
    assert run.strings["string"].dtype == np.int64


def test_dataframes_hold_the_csvs():
    run = umbra.Scenario.default().run(progress=False)
    path = os.path.join(run.directory, "timeseries.csv")
    with open(path, encoding="utf-8") as f:
        header = f.readline().rstrip("\n").split(",")
        rows = [line.rstrip("\n").split(",") for line in f]
    ts = run.timeseries
    assert list(ts.columns) == header
    assert len(ts) == len(rows) == 96 * 2
    assert str(ts["time_utc"].dtype) == "datetime64[ns, UTC]"
    assert ts["time_utc"].iloc[0] == pd.Timestamp("2026-03-20T00:00:00Z")
    assert ts["time_utc"].iloc[-1] == pd.Timestamp("2026-03-20T01:35:00Z")
    for c in header:
        if c in ("time_utc", "spacecraft", "panel"):
            continue
        assert ts[c].dtype == np.float64, c
        # Every number exactly as printed.
        k = header.index(c)
        expected = [float(r[k]) if r[k] else np.nan for r in rows]
        np.testing.assert_array_equal(ts[c].to_numpy(), np.array(expected), err_msg=c)
    assert ts["panel"].tolist()[:2] == ["wing_py", "wing_my"]
    assert ts["power_w"].isna().all()  # the default scenario has no electrical layout

    faces = run.faces
    with open(os.path.join(run.directory, "faces.csv"), encoding="utf-8") as f:
        assert list(faces.columns) == f.readline().rstrip("\n").split(",")
    assert set(faces["face"]) >= {"bus:+x", "bus:-x"}

    with open(os.path.join(run.directory, "summary.json"), encoding="utf-8") as f:
        assert run.summary == json.load(f)
    panels = run.summary["spacecraft"][0]["panels"]
    mean = ts[ts["panel"] == "wing_py"]["lit_fraction"].mean()
    assert panels[0]["mean_lit_fraction"] == pytest.approx(mean, abs=1e-9)
    assert run.strings is None


def test_worst_step_and_its_mask():
    scn = umbra.Scenario.default()
    run = scn.run(progress=False)
    w = run.worst
    assert w["spacecraft"] == "default-smallsat" and w["panel"] == "wing_py"
    snap = scn.snapshot(step=w["step"], method=run.method)
    p = snap.panels[w["panel_index"]]
    assert 1.0 - p.lit_fraction == pytest.approx(w["shadow_fraction"], abs=1e-9)
    assert p.cells.shape == (100, 200) and p.cells.min() < 1.0


def test_temporary_folder_goes_with_the_run(tmp_path):
    run = umbra.Scenario.default().run(progress=False)
    folder = run.directory
    assert os.path.exists(os.path.join(folder, "timeseries.csv"))
    del run
    import gc

    gc.collect()
    assert not os.path.exists(folder)
    kept = umbra.Scenario.default().run(progress=False, out_dir=tmp_path / "kept")
    assert kept.directory == str(tmp_path / "kept")
    del kept
    gc.collect()
    assert (tmp_path / "kept" / "summary.json").exists()


def test_progress_forms(capsys):
    scn = umbra.Scenario.from_json(default_dict() | {"duration_s": 3000 * 60})
    seen = []
    scn.run(progress=seen.append)
    assert seen == sorted(seen) and seen[-1] == 1.0 and len(seen) == 12  # 3001 steps, batches of 256
    scn.run(progress=False)
    assert capsys.readouterr().err == ""
    scn.run(progress=True)
    err = capsys.readouterr().err
    assert "umbra run default-smallsat" in err and "100.0%" in err and err.endswith("\n")

    class Stop(Exception):
        pass

    def stop(fraction):
        if fraction > 0.2:
            raise Stop()

    with pytest.raises(Stop):
        scn.run(progress=stop)
    with pytest.raises(TypeError):
        scn.run(progress="yes")


def test_steps_stream_the_run():
    scn = umbra.Scenario.from_file(EXAMPLES / "two_spacecraft.json")
    run = scn.run(progress=False)
    ts = run.timeseries
    it = scn.steps(batch_steps=50)
    assert it.total_steps == scn.step_count == 96 and it.method == "projection"
    items = list(it)
    assert len(items) == 96 * 2
    assert [s.spacecraft for s in items[:4]] == ["sat_a", "sat_b", "sat_a", "sat_b"]
    assert [s.step for s in items[::2]] == list(range(96))
    rows = [(s.time_utc, s.spacecraft, p.name, p.lit_fraction, p.incidence_deg) for s in items for p in s.panels]
    assert len(rows) == len(ts)
    for (t, sc, name, lit, inc), (_, r) in zip(rows, ts.iterrows()):
        assert pd.Timestamp(t) == r["time_utc"] and sc == r["spacecraft"] and name == r["panel"]
        assert lit == pytest.approx(r["lit_fraction"], abs=1e-8)
        assert inc == pytest.approx(r["sun_panel_incidence_deg"], abs=1e-6)
    assert items[0].panels[0].cells is None


def test_steps_carry_power_and_cells():
    d = json.loads((EXAMPLES / "paper_single_axis_power.json").read_text())
    d["duration_s"] = 600
    scn = umbra.Scenario.from_json(d)
    ts = scn.run(progress=False).timeseries
    items = list(scn.steps(cells=True))
    assert len(items) == 11
    powers = [p.power_w for s in items for p in s.panels]
    np.testing.assert_allclose(powers, ts["power_w"].to_numpy(), rtol=1e-8)
    assert items[3].panels[1].cells.shape == (50, 100)
    assert items[3].panels[1].power_ideal_w >= items[3].panels[1].power_w - 1e-9
    # Without cells the run still solves them for the power model; every other figure is kept.
    fields = ("name", "index", "area_m2", "shadow_area_m2", "lit_area_m2", "lit_fraction", "incidence_deg",
              "hinge_deg", "hinge2_deg", "cells_u", "cells_v", "power_w", "power_ideal_w")
    lean = list(scn.steps(cells=False))
    assert len(lean) == len(items)
    for a, b in zip(items, lean):
        assert (b.t_s, b.sunlit_fraction, list(b.sun_body)) == (a.t_s, a.sunlit_fraction, list(a.sun_body))
        for p, q in zip(a.panels, b.panels):
            assert q.cells is None
            assert [getattr(q, f) for f in fields] == [getattr(p, f) for f in fields]


def test_compare_matches_cli(umbra_exe):
    at = "2026-03-20T00:01:00Z"
    j = json.loads(run_cli(umbra_exe, "compare", "--json", "--at", at).stdout)
    c = umbra.Scenario.default().compare(at=at)
    assert c.within_bound == j["within_bound"] is True
    assert c.samples_per_cell == j["samples_per_cell"] and c.time_utc == j["time_utc"]
    assert c.raytrace_ms > 0 and c.projection_ms > 0
    for p, q in zip(c.panels, j["panels"]):
        assert_same_fields(p, q, ["name", "lit_fraction_raytrace", "lit_fraction_projection", "difference", "bound",
                                  "max_cell_difference", "interior_cell_mismatches", "within_bound"])
        assert p.verdict == "ok"
    c4 = umbra.Scenario.default().compare(at=at, samples=4)
    assert c4.samples_per_cell == 4 and c4.panels[0].bound < c.panels[0].bound
