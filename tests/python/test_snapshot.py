"""Scenario.snapshot against `umbra snapshot --cells`, and the numpy cell arrays."""

from __future__ import annotations

import datetime as dt
import gc
import json
import tracemalloc

import numpy as np
import pytest

import umbra
from conftest import EXAMPLES, assert_same_fields, fixed_sun_dict, run_cli


def cli_snapshot(exe, scenario=None, method=None, at=None, spacecraft=None, faces=False):
    args = ["snapshot", "--cells"] + (["--faces"] if faces else [])
    if scenario is not None:
        args.append(scenario)
    if method:
        args += ["--method", method]
    if at:
        args += ["--at", at]
    if spacecraft:
        args += ["--spacecraft", spacecraft]
    return json.loads(run_cli(exe, *args).stdout)


def assert_same_as_cli(snap, j):
    assert_same_fields(snap, j, ["scenario", "spacecraft", "method", "sunlit_fraction"])
    assert snap.sun_body.tolist() == j["sun_body"]
    if "time_utc" in j:
        assert snap.time_utc == j["time_utc"]
        assert snap.sun_gcrf.tolist() == j["sun_gcrf"]
        assert snap.sc_gcrf_m.tolist() == j["sc_gcrf_m"]
    else:
        assert snap.time_utc is None and snap.sun_gcrf is None and snap.sc_gcrf_m is None
    assert len(snap.panels) == len(j["panels"])
    for p, q in zip(snap.panels, j["panels"]):
        assert_same_fields(p, q, ["name", "area_m2", "shadow_area_m2", "lit_area_m2", "lit_fraction", "incidence_deg",
                                  "hinge_deg"])
        assert [p.cells_u, p.cells_v] == q["cells"]
        # The Earth's light: both only with earth_radiation, then the same doubles.
        assert p.earth_front == q.get("earth_front")
        assert p.earth_back == q.get("earth_back")
        # The irradiance and the power (None without an electrical layout), a thermal panel's temperature.
        assert p.irradiance_w_m2 == q["irradiance_w_m2"]
        assert p.power_w == q["power_w"] and p.power_ideal_w == q["power_ideal_w"]
        assert p.temperature_c == q.get("temperature_c")
        m, n = q["cells"]
        flat = q["cell_lit_fraction"]
        assert p.cells.shape == (n, m)
        # The documented order: cells[j, i] is cell_lit_fraction[j*M + i].
        assert p.cells.ravel(order="C").tolist() == flat
        for j_, i_ in [(0, 0), (0, m - 1), (n - 1, 0), (n // 2, m // 3), (n - 1, m - 1)]:
            assert p.cells[j_, i_] == flat[j_ * m + i_]


@pytest.mark.parametrize("method", [None, "raytrace", "projection"])
def test_default_scenario_matches_cli(umbra_exe, method):
    at = "2026-03-20T00:01:00Z"  # the worst-shadowed step of the default run: a partial shadow
    j = cli_snapshot(umbra_exe, method=method, at=at)
    snap = umbra.Scenario.default().snapshot(at=at, method=method, cells=True)
    assert_same_as_cli(snap, j)
    assert 0.0 < snap.panels[0].lit_fraction < 1.0


def test_earth_light_matches_cli_and_only_with_earth_radiation(umbra_exe):
    leo = str(EXAMPLES / "leo_power_budget.json")
    at = "2026-03-20T00:10:00Z"
    j = cli_snapshot(umbra_exe, leo, at=at)
    snap = umbra.Scenario.from_file(leo).snapshot(at=at, cells=True)
    assert_same_as_cli(snap, j)
    # Nadir pointing in a 550 km orbit: some panel side sees the Earth's infrared, none more than a
    # nadir plate's OLR (R / r)^2 with the largest OLR a model gives (< 400 W/m^2).
    ir = [side["ir_w_m2"] for p in snap.panels for side in (p.earth_front, p.earth_back)]
    assert max(ir) > 0.0 and all(0.0 <= v < 400.0 for v in ir)
    assert all(p.earth_front is None and p.earth_back is None for p in umbra.Scenario.default().snapshot().panels)


def test_scenario_files_match_cli(umbra_exe):
    j = cli_snapshot(umbra_exe, EXAMPLES / "fixed_sun_snapshot.json")
    assert_same_as_cli(umbra.Scenario.from_file(EXAMPLES / "fixed_sun_snapshot.json").snapshot(), j)
    two = str(EXAMPLES / "two_spacecraft.json")
    at = "2026-03-20T00:30:00Z"
    j = cli_snapshot(umbra_exe, two, at=at, spacecraft="sat_b")
    assert_same_as_cli(umbra.Scenario.from_file(two).snapshot(at=at, spacecraft="sat_b"), j)
    assert_same_as_cli(umbra.Scenario.from_file(two).snapshot(at=at, spacecraft=1), j)


def test_power_faces_and_srp_match_cli(umbra_exe):
    # Issue 28 item 10: the power of the panels with an electrical layout (a thermal one at its
    # plate's equilibrium), and with faces=True every receiver and the SRP, as `umbra snapshot --faces`.
    for name, at in (("paper_single_axis_power.json", "600"), ("leo_power_budget.json", "1200"),
                     ("dish_srp.json", "780")):
        path = str(EXAMPLES / name)
        j = cli_snapshot(umbra_exe, path, at=at, faces=True)
        snap = umbra.Scenario.from_file(path).snapshot(at=float(at), cells=True, faces=True)
        assert_same_as_cli(snap, j)
        assert snap.faces == j["faces"] and snap.srp == j["srp"]
        plain = umbra.Scenario.from_file(path).snapshot(at=float(at), cells=False)
        assert plain.faces is None and plain.srp is None
        assert [p.power_w for p in plain.panels] == [p["power_w"] for p in j["panels"]]
    powered = umbra.Scenario.from_file(EXAMPLES / "paper_single_axis_power.json").snapshot(at=600)
    assert all(p.power_w > 1 and p.power_w <= p.power_ideal_w + 1e-9 for p in powered.panels)
    thermal = umbra.Scenario.from_file(EXAMPLES / "leo_power_budget.json").snapshot(at=1200)
    assert all(p.temperature_c is not None and p.power_w is not None for p in thermal.panels)
    dish = umbra.Scenario.from_file(EXAMPLES / "dish_srp.json").snapshot(at=780, faces=True)
    assert len(dish.faces) == 66 and dish.srp["torque_body_Nm"] != [0, 0, 0]


def test_snapshot_fields():
    scn = umbra.Scenario.default()
    snap = scn.snapshot()
    assert snap.time_utc == "2026-03-20T00:00:00.000Z" == scn.epoch
    assert snap.time == dt.datetime(2026, 3, 20, tzinfo=dt.timezone.utc)
    assert snap.step is None and snap.t_s == 0.0
    assert snap.sun_body.shape == (3,) and abs(np.linalg.norm(snap.sun_body) - 1) < 1e-12
    assert snap.sc_gcrf_v_mps.shape == (3,)
    assert 1300 < snap.irradiance_w_m2 < 1400
    assert snap.panel("wing_my").name == "wing_my"
    with pytest.raises(KeyError):
        snap.panel("nope")
    for p in snap.panels:
        assert p.lit_area_m2 + p.shadow_area_m2 == pytest.approx(p.area_m2)
        assert p.power_w is None  # the default scenario has no electrical layout
    assert "wing_py" in repr(snap.panels[0]) and "default-smallsat" in repr(snap)


def test_at_forms_agree():
    scn = umbra.Scenario.default()
    ref = scn.snapshot(at="2026-03-20T00:10:00Z", cells=False)
    forms = [
        600,
        600.0,
        dt.timedelta(minutes=10),
        dt.datetime(2026, 3, 20, 0, 10, tzinfo=dt.timezone.utc),
        dt.datetime(2026, 3, 20, 0, 10),  # naive: UTC
        dt.datetime(2026, 3, 20, 1, 10, tzinfo=dt.timezone(dt.timedelta(hours=1))),
        np.datetime64("2026-03-20T00:10:00"),
        "2026-03-20 00:10:00+00:00",
    ]
    for at in forms:
        s = scn.snapshot(at=at, cells=False)
        assert s.time_utc == ref.time_utc, at
        assert [p.lit_fraction for p in s.panels] == [p.lit_fraction for p in ref.panels], at
    with pytest.raises(TypeError):
        scn.snapshot(at=[1, 2])


def test_at_follows_the_cli_instant_rule(umbra_exe):
    # One rule for every front end (the library's parse_instant): an instant outside the run's
    # span is refused, numbers and text alike, with the message the CLI's --at gives.
    scn = umbra.Scenario.default()
    cli = run_cli(umbra_exe, "snapshot", "--at", "1000000000.0", check=False)
    assert cli.returncode == 2, cli.stdout
    calls = {
        "snapshot": lambda at: scn.snapshot(at=at, cells=False),
        "compare": lambda at: scn.compare(at=at),
    }
    for function, call in calls.items():
        for at in (1e9, 1_000_000_000, dt.timedelta(seconds=1e9), "1000000000.0", -60, "2057-01-01T00:00:00Z"):
            with pytest.raises(umbra.InputError) as info:
                call(at)
            e = info.value
            assert (e.file, e.key_path) == (f"{function}()", "at"), str(e)
            assert "is outside the run, which spans 2026-03-20T00:00:00.000Z to" in e.message, str(e)
        with pytest.raises(umbra.InputError) as info:
            call(1e9)
        assert cli.stderr.strip().endswith(info.value.message), (cli.stderr, str(info.value))
    # The span's ends are inside it.
    assert scn.snapshot(at=0, cells=False).t_s == 0.0
    assert scn.snapshot(at=scn.duration_s, cells=False).t_s == scn.duration_s


def test_a_fixed_sun_has_no_instant(umbra_exe, tmp_path):
    # A fixed Sun has no time: `at` is refused, as by `umbra snapshot --at` and the service.
    d = fixed_sun_dict()
    path = tmp_path / "fixed.json"
    path.write_text(json.dumps(d))
    cli = run_cli(umbra_exe, "snapshot", path, "--at", "600", check=False)
    assert cli.returncode == 2 and "fixed" in cli.stderr
    scn = umbra.Scenario.from_json(d)
    for call in (lambda: scn.snapshot(at=600), lambda: scn.snapshot(at="600"), lambda: scn.compare(at=600)):
        with pytest.raises(umbra.InputError) as info:
            call()
        assert info.value.key_path == "at" and cli.stderr.strip().endswith(info.value.message), str(info.value)
    assert scn.snapshot().time_utc is None  # without `at` it solves, as before


def test_step_is_the_runs_step():
    scn = umbra.Scenario.default()
    s = scn.snapshot(step=10, cells=False)
    assert s.step == 10 and s.t_s == 600.0
    assert s.time_utc == scn.snapshot(at=600, cells=False).time_utc


def test_cells_false_has_no_array():
    snap = umbra.Scenario.default().snapshot(cells=False)
    assert all(p.cells is None for p in snap.panels)
    assert snap.panels[0].cells_u == 200 and snap.panels[0].cells_v == 100


def test_cells_are_read_only_views():
    snap = umbra.Scenario.default().snapshot(at=60)
    p = snap.panels[0]
    a, b = p.cells, p.cells
    assert a.dtype == np.float64
    assert a.shape == (p.cells_v, p.cells_u)
    assert a.flags.c_contiguous and not a.flags.owndata and not a.flags.writeable
    assert a.strides == (8 * p.cells_u, 8)
    # Both are views on one buffer that Umbra owns: numpy's base is the capsule holding it.
    assert np.shares_memory(a, b)
    assert a.__array_interface__["data"][0] == b.__array_interface__["data"][0]
    assert type(a.base).__name__ == "PyCapsule"
    with pytest.raises(ValueError):
        a[0, 0] = 0.5
    assert ((a >= 0) & (a <= 1)).all()
    assert a.mean() == pytest.approx(p.lit_fraction, abs=1e-12)


def test_cells_outlive_the_snapshot():
    snap = umbra.Scenario.default().snapshot(at=60)
    expected = snap.panels[0].cells.copy()
    cells = snap.panels[0].cells
    del snap
    gc.collect()
    for _ in range(3):  # reuse the freed memory, if it were freed
        umbra.Scenario.default().snapshot(at=1200)
    assert np.array_equal(cells, expected)


def test_no_copy_of_a_large_panel():
    d = fixed_sun_dict(cells=(1000, 1000))
    snap = umbra.Scenario.from_json(d).snapshot(method="projection")
    p = snap.panels[0]
    tracemalloc.start()
    try:
        cells = p.cells
        total = float(cells.sum())
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert cells.shape == (1000, 1000)
    assert peak < 1_000_000, f"accessing 8 MB of cells allocated {peak} bytes"
    assert total / 1e6 == pytest.approx(p.lit_fraction, abs=1e-9)


def test_methods_and_threads_agree():
    scn = umbra.Scenario.default()
    a = scn.snapshot(at=60, method="raytrace", threads=1)
    b = scn.snapshot(at=60, method="raytrace")
    assert np.array_equal(a.panels[0].cells, b.panels[0].cells)  # bit-identical for every thread count
    c = scn.snapshot(at=60, method="projection")
    assert c.method == "projection"
    assert c.panels[0].lit_fraction == pytest.approx(a.panels[0].lit_fraction, abs=0.01)


def test_mesh_panel_sizes_are_shown_to_float32_digits():
    # Issue 28 item 19: a 2 x 1 m panel from a glTF file's float32 vertices is 2.0, not
    # 1.9999998807907104, in Scenario.panels() and in a snapshot's Panel.area_m2 (as the JSON).
    scn = umbra.Scenario.from_file(EXAMPLES / "gltf_spacecraft.json")
    for p in scn.panels():
        assert (p["area_m2"], p["length_m"], p["width_m"]) == (2.0, 2.0, 1.0), p
    assert [p.area_m2 for p in scn.snapshot().panels] == [2.0, 2.0]
