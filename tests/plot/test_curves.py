"""tools/plot/curves.py against independent references: the CSVs written next to the curves hold
the plotted series, the per-day statistics of long runs come from every step (issue 13, item 1),
and the pictures keep identical series apart (item 18). The body faces' lit fraction and absorbed
flux, the SRP torque and the momentum it accumulates (issue 18) are checked the same way, the
momentum also against summary.json's trapezoid sum. The report's electrical, faces and SRP tables
must equal summary.json; that part needs the `umbra` executable (UMBRA_EXE) and is skipped without.

    /usr/bin/python3 -m pytest tests/plot -q
"""
import csv
import html.parser
import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(ROOT, "tools", "plot", "curves.py")
sys.path.insert(0, os.path.dirname(SCRIPT))
import curves  # noqa: E402

SERIES_HEADER = ("time_utc,t_s,spacecraft,panel,sunlit_fraction,sun_gcrf_x,sun_gcrf_y,sun_gcrf_z,sc_gcrf_x_m,"
                 "sc_gcrf_y_m,sc_gcrf_z_m,sun_body_x,sun_body_y,sun_body_z,sun_panel_incidence_deg,hinge_deg,"
                 "hinge2_deg,shadow_area_m2,lit_area_m2,lit_fraction,irradiance_w_m2,power_w,power_ideal_w").split(",")
FACES_HEADER = "time_utc,t_s,spacecraft,face,area_m2,sun_incidence_deg,lit_area_m2,lit_fraction,absorbed_flux_w_m2" \
    .split(",")
SRP_HEADER = ("time_utc,t_s,spacecraft,force_body_x_N,force_body_y_N,force_body_z_N,torque_body_x_Nm,torque_body_y_Nm,"
              "torque_body_z_Nm,force_gcrf_x_N,force_gcrf_y_N,force_gcrf_z_N,torque_gcrf_x_Nm,torque_gcrf_y_Nm,"
              "torque_gcrf_z_Nm,accel_gcrf_x_m_s2,accel_gcrf_y_m_s2,accel_gcrf_z_m_s2").split(",")
FACES = ("bus:+x", "bus:-y")
AXES = ("x", "y", "z")
ORBIT_S = 5676.0  # a 500 km orbit: a long run's stride would sample it at nearly one phase


def write_run(out, steps, step_s, panels=("wing_py", "wing_my"), power=False, torn=False, seed=1, flux=False,
              srp=(), fixed_sun=False):
    """A synthetic run folder: per step and panel a shadow area that follows the orbit plus noise;
    per body face a lit fraction (and with `flux` an absorbed flux); with `srp` (spacecraft names)
    an srp.csv whose torques of ~1e-7 N m turn with the orbit, its GCRF columns empty for a
    `fixed_sun`."""
    rng = np.random.default_rng(seed)
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "timeseries.csv"), "w", newline="") as ts, \
            open(os.path.join(out, "faces.csv"), "w", newline="") as fc, \
            open(os.path.join(out, "srp.csv") if srp else os.devnull, "w", newline="") as sf:
        w, wf, ws = csv.writer(ts), csv.writer(fc), csv.writer(sf)
        w.writerow(SERIES_HEADER)
        wf.writerow(FACES_HEADER)
        ws.writerow(SRP_HEADER)
        for k in range(steps):
            t = k * step_s
            phase = 2 * math.pi * t / ORBIT_S
            sunlit = 0.0 if math.cos(phase) < -0.6 else 1.0
            for i, p in enumerate(panels):
                shadow = 0.7 + 0.3 * math.sin(phase + 0.1 * i) + 0.05 * rng.standard_normal()
                pw = f"{100 * sunlit * (1 + 0.1 * i):.6g}" if power else ""
                row = ["2026-03-20T00:00:00.000Z", f"{t:.3f}", "sat", p, sunlit] + [0.0] * 9 + \
                      [f"{30 + 10 * math.cos(phase):.9g}", 0, 0, f"{shadow:.9g}", f"{2 - shadow:.9g}", 0.5, 600,
                       pw, pw]
                w.writerow(row)
            for i, face in enumerate(FACES):
                lit = sunlit * min(1.0, max(0.0, 0.5 + 0.6 * math.sin(phase + i) + 0.05 * rng.standard_normal()))
                wf.writerow(["2026-03-20T00:00:00.000Z", f"{t:.3f}", "sat", face, 1.5, f"{90 * sunlit:.6g}",
                             f"{1.5 * lit:.9g}", f"{lit:.9g}", f"{700 * lit + 3 * i:.9g}" if flux else ""])
            for j, sc in enumerate(srp):
                body = [1e-7 * sunlit * v for v in (math.sin(phase + j), math.cos(phase), 0.3 + rng.standard_normal())]
                gcrf = [1e-7 * sunlit * v for v in (0.2 + math.cos(phase + j), 0.5, math.sin(2 * phase) - 0.1)]
                ws.writerow(["" if fixed_sun else "2026-03-20T00:00:00.000Z", f"{t:.3f}", sc] + [1e-6] * 3 +
                            [f"{v:.9g}" for v in body] + ([""] * 9 if fixed_sun else
                                                           [2e-6] * 3 + [f"{v:.9g}" for v in gcrf] + [4e-9] * 3))
        if torn:
            ts.write("2026-03-20T00:00:00.000Z,99999.000,sat,wing_py,1,0")  # an interrupted write
    return out


def run_curves(out):
    subprocess.run([sys.executable, SCRIPT, out], check=True, capture_output=True, text=True, timeout=300)


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def daily_means_reference(out, field):
    """Per (panel, day) mean of `field` over every row of timeseries.csv, by the csv module alone."""
    sums = {}
    with open(os.path.join(out, "timeseries.csv"), newline="") as f:
        for row in csv.DictReader(f):
            key = (row["spacecraft"] + " / " + row["panel"], math.floor(float(row["t_s"]) / 86400.0))
            s = sums.setdefault(key, [0.0, 0, math.inf, -math.inf])
            v = float(row[field])
            s[0] += v
            s[1] += 1
            s[2] = min(s[2], v)
            s[3] = max(s[3], v)
    return sums


def test_long_run_daily_statistics_use_every_step(tmp_path):
    # 4 days at 10 s: 34,561 steps, more than the plots keep, so a decimated mean would differ.
    out = write_run(str(tmp_path / "run"), steps=4 * 8640 + 1, step_s=10.0)
    run_curves(out)
    header, rows = read_csv(os.path.join(out, "curves", "shadow_area.csv"))
    assert header[0] == "t_d"
    ref = daily_means_reference(out, "shadow_area_m2")
    assert len(rows) == 5  # days 0..3 and the last step, alone on day 4
    checked = 0
    for row in rows:
        day = math.floor(float(row[0]))
        assert float(row[0]) == day + 0.5
        assert int(row[1]) == ref[("sat / wing_py", day)][1]
        for panel in ("wing_py", "wing_my"):
            key = "sat / " + panel
            s, n, lo, hi = ref[(key, day)]
            mean = float(row[header.index(key + " mean")])
            assert mean == pytest.approx(s / n, rel=1e-12, abs=1e-12)
            assert float(row[header.index(key + " min")]) == lo
            assert float(row[header.index(key + " max")]) == hi
            checked += 1
    assert checked == 10
    # The same run's lines are kept from a bounded number of steps.
    data = curves.read_series(os.path.join(out, "timeseries.csv"), ("spacecraft", "panel"), ("shadow_area_m2",))
    assert data.steps == 4 * 8640 + 1
    kept_steps = sum(len(k) for k in data.kept) / 2
    assert curves.MAX_POINTS <= kept_steps <= 2 * curves.MAX_POINTS + 1


def test_short_run_csv_holds_every_plotted_value(tmp_path):
    out = write_run(str(tmp_path / "run"), steps=200, step_s=60.0, power=True)
    run_curves(out)
    for name in ("shadow_area", "lit_area", "sun_body_incidence", "sun_panel_incidence", "power"):
        assert os.path.getsize(os.path.join(out, "curves", name + ".png")) > 0
    header, rows = read_csv(os.path.join(out, "curves", "shadow_area.csv"))
    assert header == ["t_h", "eclipse", "sat / wing_py", "sat / wing_my"]
    assert len(rows) == 200
    with open(os.path.join(out, "timeseries.csv"), newline="") as f:
        series = list(csv.DictReader(f))
    for k, row in enumerate(rows):
        ref = series[2 * k: 2 * k + 2]
        assert float(row[0]) == pytest.approx(float(ref[0]["t_s"]) / 3600.0, abs=1e-12)
        assert row[1] == ("1" if float(ref[0]["sunlit_fraction"]) < 1 else "0")
        assert float(row[2]) == float(ref[0]["shadow_area_m2"])
        assert float(row[3]) == float(ref[1]["shadow_area_m2"])
    # No srp.csv and no optical properties: neither SRP curve, nor absorbed flux.
    made = os.listdir(os.path.join(out, "curves"))
    assert "face_lit_fraction.png" in made
    assert not [f for f in made if f.startswith(("srp_", "face_absorbed"))]
    header, _ = read_csv(os.path.join(out, "curves", "power.csv"))
    assert header[2:] == ["sat / wing_py", "sat / wing_py (lit area spread evenly)", "sat / wing_my",
                          "sat / wing_my (lit area spread evenly)"]


def test_torn_last_line_is_skipped(tmp_path):
    out = write_run(str(tmp_path / "run"), steps=50, step_s=60.0, torn=True)
    run_curves(out)
    _, rows = read_csv(os.path.join(out, "curves", "shadow_area.csv"))
    assert len(rows) == 50


class Figures:
    """The figures curves.py draws, caught before they are closed."""

    def __init__(self, monkeypatch):
        self.figs = []
        monkeypatch.setattr(curves.plt, "close", self._keep)

    def _keep(self, fig=None):
        if isinstance(fig, curves.matplotlib.figure.Figure):
            self.figs.append(fig)

    def by_name(self, name):
        for fig in self.figs:
            if fig.axes[0].get_ylabel().startswith(name):
                return fig
        raise KeyError(name)


REAL_CLOSE = curves.plt.close


def draw(out, monkeypatch, render=True):
    """curves.py's main() in this process, its figures kept; `render=False` writes each PNG empty
    (rendering is most of the time and the test is of the data and the files drawn)."""
    REAL_CLOSE("all")  # the figures of an earlier draw(): pyplot would keep them all
    figures = Figures(monkeypatch)
    if not render:
        monkeypatch.setattr(curves.matplotlib.figure.Figure, "savefig", lambda fig, path, **kw: open(path, "w").close())
    monkeypatch.setattr(sys, "argv", ["curves.py", out])
    assert curves.main() == 0
    return figures


def test_identical_series_are_drawn_apart_and_the_legend_is_outside(tmp_path, monkeypatch):
    # Two panels with the same power in eclipse, 12 series in another run: no two lines look alike.
    out = write_run(str(tmp_path / "run"), steps=100, step_s=60.0, power=True)
    figures = draw(out, monkeypatch)
    fig = figures.by_name("power")
    ax = fig.axes[0]
    looks = [(line.get_color(), str(line.get_linestyle()), line.get_marker()) for line in ax.get_lines()]
    assert len(set(looks)) == len(looks) == 4
    fig.canvas.draw()
    legend = ax.get_legend().get_window_extent()
    assert legend.x0 >= ax.get_window_extent().x1  # right of the data, not over it

    many = write_run(str(tmp_path / "many"), steps=20, step_s=60.0, panels=[f"p{i}" for i in range(12)])
    figures = draw(many, monkeypatch)
    lines = figures.by_name("shadow area").axes[0].get_lines()
    assert len(lines) == 12
    assert len({tuple(np.round(matplotlib_rgba(line.get_color()), 6)) for line in lines}) == 12
    for n in (3, 12, 25):
        styles = curves.series_styles(n)
        assert len({(tuple(np.round(matplotlib_rgba(c), 6)), str(ls), m) for c, ls, m in styles}) == n
        assert len({tuple(np.round(matplotlib_rgba(c), 6)) for c, _, _ in styles}) == n


def matplotlib_rgba(colour):
    return curves.matplotlib.colors.to_rgba(colour)


def test_single_step_run_is_a_bar_chart_not_an_empty_time_axis(tmp_path, monkeypatch):
    out = write_run(str(tmp_path / "run"), steps=1, step_s=60.0, power=True)
    figures = draw(out, monkeypatch)
    ax = figures.by_name("shadow area").axes[0]
    assert "single instant" in ax.get_title()
    assert len(ax.patches) == 2 and not ax.get_lines()
    assert [t.get_text() for t in ax.get_xticklabels()] == ["sat / wing_py", "sat / wing_my"]
    header, rows = read_csv(os.path.join(out, "curves", "shadow_area.csv"))
    assert header == ["t_h", "sat / wing_py", "sat / wing_my"] and len(rows) == 1
    assert [p.get_height() for p in ax.patches] == [float(v) for v in rows[0][1:]]
    assert len(figures.by_name("power").axes[0].patches) == 4


def reference_rows(out):
    """Every row of faces.csv and srp.csv by the csv module alone, as {curve: {series: [(t_s, value)]}}
    with the series named as curves.py names them: lit fraction and absorbed flux per face, torque
    per spacecraft and body component and its magnitude, and the momentum magnitude accumulated
    step by step by the trapezoid rule over the GCRF torque (None where a fixed Sun has none)."""
    ref = {"face_lit_fraction": {}, "face_absorbed_flux": {}, "srp_torque": {}, "srp_momentum": {}}
    with open(os.path.join(out, "faces.csv"), newline="") as f:
        for row in csv.DictReader(f):
            key = row["spacecraft"] + " / " + row["face"]
            t = float(row["t_s"])
            ref["face_lit_fraction"].setdefault(key, []).append((t, float(row["lit_fraction"])))
            if row["absorbed_flux_w_m2"]:
                ref["face_absorbed_flux"].setdefault(key, []).append((t, float(row["absorbed_flux_w_m2"])))
    if not os.path.exists(os.path.join(out, "srp.csv")):
        return ref
    state = {}  # spacecraft -> (t, gcrf torque, H)
    with open(os.path.join(out, "srp.csv"), newline="") as f:
        for row in csv.DictReader(f):
            sc, t = row["spacecraft"], float(row["t_s"])
            body = [float(row[f"torque_body_{a}_Nm"]) for a in AXES]
            for a, v in zip(AXES + ("|T|",), body + [math.sqrt(sum(v * v for v in body))]):
                ref["srp_torque"].setdefault(f"{sc} / {a} [N m]", []).append((t, v))
            if not row["torque_gcrf_x_Nm"]:
                continue
            tau = [float(row[f"torque_gcrf_{a}_Nm"]) for a in AXES]
            if sc in state:
                t0, tau0, h = state[sc]
                h = [hi + (a + b) / 2.0 * (t - t0) for hi, a, b in zip(h, tau0, tau)]
            else:
                h = [0.0, 0.0, 0.0]
            state[sc] = (t, tau, h)
            ref["srp_momentum"].setdefault(sc + " [N m s]", []).append((t, math.sqrt(sum(v * v for v in h))))
    return ref


def summary_momentum(out, spacecraft, step_s):
    """|H| as summary.json integrates it: each step's GCRF torque times its trapezoid weight (half
    a step at the run's two ends, a whole step between)."""
    with open(os.path.join(out, "srp.csv"), newline="") as f:
        rows = [r for r in csv.DictReader(f) if r["spacecraft"] == spacecraft]
    h = [0.0, 0.0, 0.0]
    for k, row in enumerate(rows):
        w = (0.5 if k in (0, len(rows) - 1) else 1.0) * step_s
        h = [hi + w * float(row[f"torque_gcrf_{a}_Nm"]) for hi, a in zip(h, AXES)]
    return math.sqrt(sum(v * v for v in h))


def assert_close(value, ref, scale):
    """Equal to 1e-12 of the series' largest magnitude (a torque component's mean can be ~0)."""
    assert abs(float(value) - ref) <= 1e-12 * max(abs(ref), scale), (value, ref)


def test_short_run_face_and_srp_curves_hold_every_row(tmp_path, monkeypatch):
    out = write_run(str(tmp_path / "run"), steps=120, step_s=60.0, panels=("wing_py",), flux=True,
                    srp=("sat", "sat2"))
    figures = draw(out, monkeypatch)
    ref = reference_rows(out)
    assert sorted(ref["srp_momentum"]) == ["sat [N m s]", "sat2 [N m s]"]
    for name, series in ref.items():
        header, rows = read_csv(os.path.join(out, "curves", name + ".csv"))
        assert header[:2] == ["t_h", "eclipse"]
        assert header[2:] == list(series)  # every series, in first-seen order
        assert len(rows) == 120
        for col, (key, values) in enumerate(series.items(), start=2):
            assert len(values) == 120
            scale = max(abs(v) for _, v in values)
            for row, (t, v) in zip(rows, values):
                assert float(row[0]) == pytest.approx(t / 3600.0, abs=1e-12)
                assert_close(row[col], v, scale)
    # The momentum curve ends where summary.json's trapezoid sum does.
    header, rows = read_csv(os.path.join(out, "curves", "srp_momentum.csv"))
    for sc in ("sat", "sat2"):
        assert float(rows[-1][header.index(sc + " [N m s]")]) == pytest.approx(summary_momentum(out, sc, 60.0),
                                                                                rel=1e-12)
    # Torques of ~1e-7 N m: counted in nN m on the axis, and drawn across it, not flat at 0.
    ax = figures.by_name("torque").axes[0]
    assert ax.get_ylabel() == "torque [nN m]"
    peak = max(abs(v) for values in ref["srp_torque"].values() for _, v in values)
    assert 0.5 * peak < ax.get_ylim()[1] < 2 * peak
    assert [line.get_label() for line in ax.get_lines()] == [k[:-len(" [N m]")] for k in ref["srp_torque"]]
    h_peak = max(v for values in ref["srp_momentum"].values() for _, v in values)
    prefix = {1e-3: "m", 1e-6: "\u00b5", 1e-9: "n"}[10.0 ** (3 * math.floor(math.log10(h_peak) / 3))]
    assert figures.by_name("momentum").axes[0].get_ylabel() == f"momentum [{prefix}N m s]"
    assert figures.by_name("lit fraction").axes[0].get_ylabel() == "lit fraction"


def test_long_run_face_and_srp_curves_are_daily_statistics_of_every_row(tmp_path, monkeypatch):
    # 3 days and 2 hours at 60 s, drawn per day; with the plots keeping at most ~1000 steps they
    # keep every fourth, but the statistics and the momentum must come from every step.
    monkeypatch.setattr(curves, "MAX_POINTS", 500)
    steps = 3 * 1440 + 121
    out = write_run(str(tmp_path / "run"), steps=steps, step_s=60.0, panels=("wing_py",), flux=True, srp=("sat",))
    draw(out, monkeypatch, render=False)
    for name, series in reference_rows(out).items():
        header, rows = read_csv(os.path.join(out, "curves", name + ".csv"))
        assert header[:2] == ["t_d", "steps"] and len(rows) == 4
        for key, values in series.items():
            assert len(values) == steps
            scale = max(abs(v) for _, v in values)
            for row in rows:
                day = math.floor(float(row[0]))
                on_day = [v for t, v in values if math.floor(t / 86400.0) == day]
                assert int(row[1]) == len(on_day)
                assert_close(row[header.index(key + " mean")], sum(on_day) / len(on_day), scale)
                assert float(row[header.index(key + " min")]) == min(on_day)
                assert float(row[header.index(key + " max")]) == max(on_day)
    torque, momentum = curves.read_srp(os.path.join(out, "srp.csv"))
    assert torque.stride == momentum.stride == 8


def test_srp_curves_without_an_inertial_frame_or_srp_csv(tmp_path, monkeypatch):
    # A fixed Sun: torque, but no inertial frame to accumulate momentum in.
    fixed = write_run(str(tmp_path / "fixed"), steps=20, step_s=60.0, srp=("sat",), fixed_sun=True)
    draw(fixed, monkeypatch, render=False)
    made = os.listdir(os.path.join(fixed, "curves"))
    assert "srp_torque.png" in made and "srp_torque.csv" in made
    assert "srp_momentum.png" not in made and "srp_momentum.csv" not in made
    # The same folder rerun without srp.csv: the earlier run's SRP curve does not linger.
    os.remove(os.path.join(fixed, "srp.csv"))
    draw(fixed, monkeypatch, render=False)
    assert not [f for f in os.listdir(os.path.join(fixed, "curves")) if f.startswith("srp_")]


class Tables(html.parser.HTMLParser):
    """The report's tables as lists of rows of cell texts, by the class of the table."""

    def __init__(self):
        super().__init__()
        self.tables, self._row, self._cell, self._class = {}, None, None, None

    def handle_starttag(self, tag, attrs):
        if tag == "table":
            self._class = dict(attrs).get("class", "")
            self.tables.setdefault(self._class, [])
        elif tag == "tr":
            self._row = []
        elif tag in ("td", "th"):
            self._cell = ""

    def handle_data(self, data):
        if self._cell is not None:
            self._cell += data

    def handle_endtag(self, tag):
        if tag in ("td", "th") and self._row is not None:
            self._row.append(self._cell.strip())
            self._cell = None
        elif tag == "tr" and self._class is not None:
            self.tables[self._class].append(self._row)


@pytest.mark.skipif(not os.environ.get("UMBRA_EXE"), reason="needs UMBRA_EXE (the umbra executable)")
def test_report_shows_the_electrical_results_of_summary_json(tmp_path):
    out = str(tmp_path / "power")
    subprocess.run([os.environ["UMBRA_EXE"], "run", os.path.join(ROOT, "examples", "paper_single_axis_power.json"),
                    "--method", "projection", "--out", out, "--report", "--quiet"], check=True, timeout=600)
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    with open(os.path.join(out, "report.html")) as f:
        page = f.read()
    parser = Tables()
    parser.feed(page)
    table = parser.tables["power"]
    assert table[0] == ["panel", "electrical energy [Wh]", "energy without mismatch [Wh]", "mismatch loss [%]",
                        "mean power [W]", "energy per day [Wh]", "orbit period [min]", "energy per orbit [Wh]"]
    columns = [("energy_Wh", 1.0), ("ideal_energy_Wh", 1.0), ("mismatch_loss_fraction", 100.0),
               ("mean_power_w", 1.0), ("energy_per_day_Wh", 1.0), ("orbit_period_s", 1 / 60.0),
               ("energy_per_orbit_Wh", 1.0)]
    panels = {p["name"]: p["power"] for sc in summary["spacecraft"] for p in sc["panels"] if "power" in p}
    assert sorted(row[0] for row in table[1:]) == sorted(panels)
    for row in table[1:]:
        for text, (key, factor) in zip(row[1:], columns):
            assert float(text) == pytest.approx(panels[row[0]][key] * factor, abs=0.005 + 1e-9)
    assert "electrical power of each panel" in page  # the embedded power.png's caption
    assert os.path.getsize(os.path.join(out, "curves", "power.png")) > 0
    header, rows = read_csv(os.path.join(out, "curves", "power.csv"))
    assert header[0] == "t_h" and len(rows) == summary["steps"]


@pytest.mark.skipif(not os.environ.get("UMBRA_EXE"), reason="needs UMBRA_EXE (the umbra executable)")
def test_report_shows_the_faces_and_srp_of_summary_json(tmp_path):
    # The default scenario with optical properties on the bus and both sides of the wings, and an
    # srp block: the report's tables equal summary.json, and the curves agree with it.
    exe = os.environ["UMBRA_EXE"]
    scenario = json.loads(subprocess.run([exe, "scenario", "--print-default"], check=True, capture_output=True,
                                         text=True, timeout=60).stdout)
    optical = {"specular": 0.1, "diffuse": 0.2}
    scenario["body"][0]["optical"] = optical
    for p in scenario["panels"]:
        p["optical"] = p["optical_back"] = optical
    scenario["srp"] = {"center_of_mass_m": [0, 0, 0], "mass_kg": 500}
    path = str(tmp_path / "srp.json")
    with open(path, "w") as f:
        json.dump(scenario, f)
    out = str(tmp_path / "out")
    subprocess.run([exe, "run", path, "--out", out, "--report", "--quiet"], check=True, timeout=600,
                   capture_output=True)
    with open(os.path.join(out, "summary.json")) as f:
        sc = json.load(f)["spacecraft"][0]
    with open(os.path.join(out, "report.html")) as f:
        page = f.read()
    parser = Tables()
    parser.feed(page)
    faces = parser.tables["faces"]
    assert faces[0] == ["face", "area [m\u00b2]", "lit time [h]", "mean lit fraction", "mean absorbed flux [W/m\u00b2]",
                        "peak absorbed flux [W/m\u00b2]"]
    assert [row[0] for row in faces[1:]] == [f["name"] for f in sc["faces"]]
    for row, f in zip(faces[1:], sc["faces"]):
        for text, value, digits in zip(row[1:], (f["area_m2"], f["lit_time_s"] / 3600.0, f["mean_lit_fraction"],
                                                 f["mean_absorbed_flux_w_m2"], f["peak_absorbed_flux_w_m2"]),
                                       (4, 3, 4, 2, 2)):
            assert float(text) == pytest.approx(value, abs=0.5 * 10.0 ** -digits + 1e-12)
    srp = parser.tables["srp"]
    assert len(srp) == 2
    s = sc["srp"]
    row = srp[1]
    expect = [s["mean_torque_Nm"] * 1e6, s["peak_torque_Nm"] * 1e6, None, s["peak_torque_t_s"],
              s["momentum"]["magnitude_Nms"] * 1e6] + [v * 1e6 for v in s["momentum"]["gcrf_Nms"]]
    for text, value in zip(row, expect):
        if value is None:
            assert text == s["peak_torque_utc"]
        else:
            assert float(text) == pytest.approx(value, rel=1e-5)  # printed to 6 digits
    for caption in ("lit fraction of each body face group", "solar flux absorbed by each body face group",
                    "SRP torque in the body frame", "angular momentum accumulated by the SRP torque"):
        assert caption in page
    # The curves' CSVs against the summary: the momentum's last value is summary.json's, the
    # torque's largest magnitude its peak.
    header, rows = read_csv(os.path.join(out, "curves", "srp_momentum.csv"))
    assert len(rows) == sc["steps"]
    assert float(rows[-1][2]) == pytest.approx(s["momentum"]["magnitude_Nms"], rel=1e-12)
    header, rows = read_csv(os.path.join(out, "curves", "srp_torque.csv"))
    magnitude = header.index(sc["name"] + " / |T| [N m]")
    assert max(float(r[magnitude]) for r in rows) == pytest.approx(s["peak_torque_Nm"], rel=1e-12)
