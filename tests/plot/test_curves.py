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
import re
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
              srp=(), fixed_sun=False, spacecraft=("sat",), faces=FACES, incidence=None):
    """A synthetic run folder: per step and panel a shadow area that follows the orbit plus noise;
    per body face a lit fraction (and with `flux` an absorbed flux); with `srp` (spacecraft names)
    an srp.csv whose torques of ~1e-7 N m turn with the orbit, its GCRF columns empty for a
    `fixed_sun`. Each of `spacecraft` flies 1.3 rad behind the one before, so each has its own
    eclipses (cos(phase) < -0.6: sunlit 0). `incidence(phase)`: the panels' Sun incidence [deg]."""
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
            for n, sat in enumerate(spacecraft):
                phase = 2 * math.pi * t / ORBIT_S - 1.3 * n
                sunlit = sunlit_at(phase)
                inc = incidence(phase) if incidence else 30 + 10 * math.cos(phase)
                for i, p in enumerate(panels):
                    shadow = 0.7 + 0.3 * math.sin(phase + 0.1 * i) + 0.05 * rng.standard_normal()
                    pw = f"{100 * sunlit * (1 + 0.1 * i):.6g}" if power else ""
                    row = ["2026-03-20T00:00:00.000Z", f"{t:.3f}", sat, p, sunlit] + [0.0] * 9 + \
                          [f"{inc:.9g}", 0, 0, f"{shadow:.9g}", f"{2 - shadow:.9g}", 0.5, 600, pw, pw]
                    w.writerow(row)
                for i, face in enumerate(faces):
                    lit = sunlit * min(1.0, max(0.0, 0.5 + 0.6 * math.sin(phase + i) + 0.05 * rng.standard_normal()))
                    wf.writerow(["2026-03-20T00:00:00.000Z", f"{t:.3f}", sat, face, 1.5, f"{90 * sunlit:.6g}",
                                 f"{1.5 * lit:.9g}", f"{lit:.9g}", f"{700 * lit + 3 * i:.9g}" if flux else ""])
            phase = 2 * math.pi * t / ORBIT_S
            sunlit = sunlit_at(phase)
            for j, sc in enumerate(srp):
                body = [1e-7 * sunlit * v for v in (math.sin(phase + j), math.cos(phase), 0.3 + rng.standard_normal())]
                gcrf = [1e-7 * sunlit * v for v in (0.2 + math.cos(phase + j), 0.5, math.sin(2 * phase) - 0.1)]
                ws.writerow(["" if fixed_sun else "2026-03-20T00:00:00.000Z", f"{t:.3f}", sc] + [1e-6] * 3 +
                            [f"{v:.9g}" for v in body] + ([""] * 9 if fixed_sun else
                                                           [2e-6] * 3 + [f"{v:.9g}" for v in gcrf] + [4e-9] * 3))
        if torn:
            ts.write("2026-03-20T00:00:00.000Z,99999.000,sat,wing_py,1,0")  # an interrupted write
    return out


def sunlit_at(phase):
    return 0.0 if math.cos(phase) < -0.6 else 1.0


def run_curves(out):
    subprocess.run([sys.executable, SCRIPT, out], check=True, capture_output=True, text=True, timeout=300)


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def self_shadow(row):
    """The self-shadow of a timeseries.csv row whose Sun is fully up or fully down (these synthetic
    runs have no penumbra): its shadow area where the Sun is up and in front of the panel, else None."""
    up = float(row["sunlit_fraction"]) == 1.0 and float(row["sun_panel_incidence_deg"]) < 90.0
    return float(row["shadow_area_m2"]) if up else None


def daily_means_reference(out):
    """Per (panel, day) the rows of timeseries.csv, and the sum, count, min and max of the self-shadow
    over the rows that have one, by the csv module alone: [sum, count, min, max, rows]."""
    sums = {}
    with open(os.path.join(out, "timeseries.csv"), newline="") as f:
        for row in csv.DictReader(f):
            key = (row["spacecraft"] + " / " + row["panel"], math.floor(float(row["t_s"]) / 86400.0))
            s = sums.setdefault(key, [0.0, 0, math.inf, -math.inf, 0])
            s[4] += 1
            v = self_shadow(row)
            if v is None:
                continue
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
    assert header[:3] == ["t_d", "steps", "complete"]
    ref = daily_means_reference(out)
    assert len(rows) == 5  # days 0..3 and the last step, alone on day 4
    checked = 0
    for row in rows:
        day = math.floor(float(row[0]))
        assert float(row[0]) == day + 0.5
        assert int(row[1]) == ref[("sat / wing_py", day)][4]  # every step of the day
        assert row[2] == ("0" if day == 4 else "1")  # the lone last step is a partial day
        for panel in ("wing_py", "wing_my"):
            key = "sat / " + panel
            s, n, lo, hi, _ = ref[(key, day)]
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
        # The self-shadow: the row's shadow area with the Sun up, nothing (a gap) in eclipse.
        for cell, r in zip(row[2:4], ref):
            assert (float(cell) if cell else None) == self_shadow(r)
    assert any(not row[2] for row in rows) and any(row[2] for row in rows)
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
        """The figure of curves/NAME.png."""
        for fig in self.figs:
            if fig.get_label() == name:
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
    lines = figures.by_name("shadow_area").axes[0].get_lines()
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
    ax = figures.by_name("shadow_area").axes[0]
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
        # One eclipse column per spacecraft; sat2 has no panels, so no eclipse flag: empty.
        dark = ["eclipse"] if name.startswith("face") else ["eclipse sat", "eclipse sat2"]
        assert header[:1 + len(dark)] == ["t_h"] + dark
        assert header[1 + len(dark):] == list(series)  # every series, in first-seen order
        assert len(rows) == 120
        if len(dark) == 2:
            assert {row[2] for row in rows} == {""} and {row[1] for row in rows} == {"0", "1"}
        for col, (key, values) in enumerate(series.items(), start=1 + len(dark)):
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
    # Torques of ~1e-7 N m: counted in nN m on the axis, and drawn across it, not flat at 0. Two
    # spacecraft: one axes each, the same components in the same styles.
    fig = figures.by_name("srp_torque")
    for ax, sc in zip(fig.axes, ("sat", "sat2")):
        assert ax.get_ylabel() == "torque [nN m]"
        assert ax.get_title(loc="left") == sc
        peak = max(abs(v) for key, values in ref["srp_torque"].items() if key.startswith(sc + " /") for _, v in values)
        assert 0.5 * peak < ax.get_ylim()[1] < 2 * peak
        assert [line.get_label() for line in ax.get_lines()] == ["x", "y", "z", "|T|"]
    assert [(line.get_color(), line.get_linestyle()) for line in fig.axes[0].get_lines()] == \
        [(line.get_color(), line.get_linestyle()) for line in fig.axes[1].get_lines()]
    h_peak = max(v for values in ref["srp_momentum"].values() for _, v in values)
    prefix = {1e-3: "m", 1e-6: "\u00b5", 1e-9: "n"}[10.0 ** (3 * math.floor(math.log10(h_peak) / 3))]
    assert figures.by_name("srp_momentum").axes[0].get_ylabel() == f"momentum [{prefix}N m s]"
    assert figures.by_name("face_lit_fraction").axes[0].get_ylabel() == "lit fraction"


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
def test_report_shows_the_state_of_charge_of_power_budget_csv(tmp_path):
    # examples/leo_power_budget.json for one orbit: the report embeds the state-of-charge curve,
    # whose CSV holds power_budget.csv's soc at every step, and the Earth-light and temperature ones.
    with open(os.path.join(ROOT, "examples", "leo_power_budget.json")) as f:
        scenario = json.load(f)
    scenario["duration_s"] = 5760
    path = str(tmp_path / "leo.json")
    with open(path, "w") as f:
        json.dump(scenario, f)
    out = str(tmp_path / "leo")
    subprocess.run([os.environ["UMBRA_EXE"], "run", path, "--out", out, "--report", "--quiet"], check=True,
                   timeout=600)
    with open(os.path.join(out, "report.html")) as f:
        page = f.read()
    for caption in ("battery state of charge", "Earth albedo on the front", "temperature of each thermal panel"):
        assert caption in page
    _, budget = read_csv(os.path.join(out, "power_budget.csv"))
    header, rows = read_csv(os.path.join(out, "curves", "state_of_charge.csv"))
    assert header[:2] == ["t_h", "eclipse"] and len(header) == 3
    assert len(rows) == len(budget) == 5760 // 30 + 1
    for row, b in zip(rows, budget):
        assert float(row[2]) == pytest.approx(float(b[-1]), rel=1e-8)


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


# ---------------------------------------------------------------------------------------------
# Issue 28: eclipses per spacecraft, self-shadow apart from eclipse, partial days, readable axes.

def eclipse_bands(ax):
    """The (x0, x1) of every eclipse drawn in `ax`, with the (y0, y1) it spans: (0, 1) in axes
    units for a grey band over the whole height, (row, row + 1) for a heat map row's white bar."""
    out = []
    for c in ax.collections:
        if c.get_label() != "eclipse":
            continue
        if isinstance(c, curves.matplotlib.collections.LineCollection):
            for seg in c.get_segments():
                row = math.floor(seg[0][1])
                out.append((min(seg[:, 0]), max(seg[:, 0]), row, row + 1))
            continue
        for path in c.get_paths():
            v = path.vertices
            out.append((v[:, 0].min(), v[:, 0].max(), v[:, 1].min(), v[:, 1].max()))
    return out


def umbra_run_without_curves(args, out):
    """`umbra run ARGS --out OUT`, its own curves left out (the test draws them in this process)."""
    env = dict(os.environ, UMBRA_PLOT_SCRIPT=os.path.join(out + "-none", "curves.py"))
    subprocess.run([os.environ["UMBRA_EXE"], "run", *args, "--out", out, "--quiet"], check=True, timeout=600,
                   capture_output=True, env=env)


def timeseries_eclipse(out):
    """{spacecraft: {t_h: sunlit_fraction < 1}} by the csv module alone."""
    dark = {}
    with open(os.path.join(out, "timeseries.csv"), newline="") as f:
        for row in csv.DictReader(f):
            dark.setdefault(row["spacecraft"], {})[float(row["t_s"]) / 3600.0] = float(row["sunlit_fraction"]) < 1
    return dark


def assert_bands_are_eclipses(bands, dark, what):
    """Each step lies inside one of `bands` exactly when it is an eclipse step: a band stands for its
    steps, from half a step before the first to half a step before the first sunlit one."""
    assert any(dark.values()), what + ": no eclipse to check"
    for t, d in dark.items():
        inside = any(x0 < t < x1 for x0, x1, _, _ in bands)
        assert inside == d, f"{what}: t = {t} h is {'dark' if d else 'sunlit'}, band: {inside}"


@pytest.mark.skipif(not os.environ.get("UMBRA_EXE"), reason="needs UMBRA_EXE (the umbra executable)")
def test_two_spacecraft_each_band_is_its_own_eclipse(tmp_path, monkeypatch):
    # examples/two_spacecraft.json: sat_a and sat_b are in eclipse at different times. Each is drawn
    # in an axes of its own, grey exactly over its own eclipse steps (not over the union of both).
    out = str(tmp_path / "two")
    umbra_run_without_curves([os.path.join(ROOT, "examples", "two_spacecraft.json")], out)
    dark = timeseries_eclipse(out)
    assert sorted(dark) == ["sat_a", "sat_b"]
    assert dark["sat_a"] != dark["sat_b"]
    figures = draw(out, monkeypatch, render=False)
    for name in ("shadow_area", "lit_area", "sun_panel_incidence", "sun_body_incidence", "face_lit_fraction"):
        fig = figures.by_name(name)
        axes = [ax for ax in fig.axes if ax.get_title(loc="left")]
        assert [ax.get_title(loc="left") for ax in axes] == ["sat_a", "sat_b"], name
        for ax in axes:
            sc = ax.get_title(loc="left")
            assert_bands_are_eclipses(eclipse_bands(ax), dark[sc], f"{name}, {sc}")
        header, rows = read_csv(os.path.join(out, "curves", name + ".csv"))
        assert header[1:3] == ["eclipse sat_a", "eclipse sat_b"]
        for row in rows:
            t = float(row[0])
            assert (row[1], row[2]) == (str(int(dark["sat_a"][t])), str(int(dark["sat_b"][t])))


def test_a_constellation_is_one_row_per_spacecraft_each_with_its_own_eclipses(tmp_path, monkeypatch):
    # Eight spacecraft, more than MAX_MULTIPLES: per panel a heat map with a row per spacecraft,
    # each row marked over that spacecraft's eclipses, and the fraction in eclipse below, instead
    # of sixteen lines under the union of everyone's eclipses.
    names = [f"sat{n}" for n in range(8)]
    out = write_run(str(tmp_path / "walker"), steps=150, step_s=60.0, spacecraft=names)
    figures = draw(out, monkeypatch, render=False)
    dark = timeseries_eclipse(out)
    fig = figures.by_name("shadow_area")
    heat = [ax for ax in fig.axes if ax.get_title(loc="left") in ("wing_py", "wing_my")]
    assert len(heat) == 2 and not any(ax.get_lines() for ax in heat)
    for ax in heat:
        assert [t.get_text() for t in ax.get_yticklabels()] == names
        bands = eclipse_bands(ax)
        for row, sc in enumerate(names):
            assert_bands_are_eclipses([b for b in bands if (b[2], b[3]) == (row, row + 1)], dark[sc], sc)
    assert all(ax.get_legend() is None for ax in fig.axes)
    header, rows = read_csv(os.path.join(out, "curves", "shadow_area.csv"))
    assert header[:3] == ["t_h", "eclipse fraction", "eclipse sat0"]
    for row in rows:
        t = float(row[0])
        assert float(row[1]) == pytest.approx(sum(dark[sc][t] for sc in names) / len(names), abs=1e-12)
    fraction = [ax for ax in fig.axes if ax.get_ylabel() == "in eclipse"]
    assert len(fraction) == 1


def test_self_shadow_leaves_out_eclipse_and_the_sun_behind_the_panel():
    # A 2 m^2 panel: sunlit (0.3 m^2 self-shadow), eclipse, the Sun behind it, the Sun in its plane,
    # and the penumbra with half the disk, where the row's lit area is half the geometric 1.7 m^2.
    import pandas as pd
    rows = pd.DataFrame({"sunlit_fraction": [1.0, 0.0, 1.0, 1.0, 0.5],
                         "sun_panel_incidence_deg": [30.0, 30.0, 120.0, 90.0, 30.0],
                         "shadow_area_m2": [0.3, 2.0, 2.0, 2.0, 1.15], "lit_area_m2": [1.7, 0.0, 0.0, 0.0, 0.85]})
    got = curves.self_shadow_m2(rows)
    assert got[0] == 0.3
    assert np.isnan(got[1:4]).all()
    assert got[4] == pytest.approx(0.3, abs=1e-12)


def test_partial_days_are_marked_not_drawn_as_whole_days(tmp_path, monkeypatch):
    # 4 days at 60 s and one step more: day 4 has that lone step. It is no point of the daily line
    # (the false drop at the end), but a hollow marker with its range, said to be partial.
    out = write_run(str(tmp_path / "run"), steps=4 * 1440 + 1, step_s=60.0, power=True)
    figures = draw(out, monkeypatch, render=False)
    for name in ("lit_area", "power"):
        ax = figures.by_name(name).axes[0]
        main = [line for line in ax.get_lines() if line.get_label() == "wing_py"][0]
        x, y = main.get_xdata(), main.get_ydata()
        assert list(x) == [0.5, 1.5, 2.5, 3.5, 4.5]
        assert np.isfinite(y[:4]).all() and np.isnan(y[4])
        hollow = [line for line in ax.get_lines() if line.get_markerfacecolor() == "none"]
        assert hollow and all(list(line.get_xdata()) == [4.5] for line in hollow)
        assert [t.get_text() for t in ax.texts] == ["partial day: 1 of 1440 steps"]
        header, rows = read_csv(os.path.join(out, "curves", name + ".csv"))
        assert header[:3] == ["t_d", "steps", "complete"]
        assert [(r[1], r[2]) for r in rows] == [("1440", "1")] * 4 + [("1", "0")]
    # A step that does not divide the day: whole days differ by one step and are all complete.
    assert curves.partial_days({0: 12343, 1: 12342, 2: 12343, 3: 5}) == {0: False, 1: False, 2: False, 3: True}


DAILY_HEADER = ("day,day_start_utc,spacecraft,panel,steps,partial_day,energy_wh,mean_power_w,min_power_w,"
                "max_power_w,mean_lit_fraction,eclipse_time_s,first_step_t_s,last_step_t_s,mean_power_ideal_w,"
                "min_power_ideal_w,max_power_ideal_w,mean_self_shadow_area_m2,min_self_shadow_area_m2,"
                "max_self_shadow_area_m2,mean_lit_area_m2,min_lit_area_m2,max_lit_area_m2,"
                "mean_sun_panel_incidence_deg,min_sun_panel_incidence_deg,max_sun_panel_incidence_deg").split(",")


def test_long_run_panel_curves_come_from_daily_csv_without_timeseries_csv(tmp_path, monkeypatch):
    # A 4-day run at 60 s and one step more, its daily.csv with figures no timeseries row has (day d,
    # panel i: the mean 10 d + i, the range +-1), the run's own partial_day flag on day 4, and no
    # self-shadow on day 2 (the Sun never in front). timeseries.csv is gone: the per-day curves of
    # the panels are drawn from daily.csv alone, the faces still from faces.csv.
    out = write_run(str(tmp_path / "run"), steps=4 * 1440 + 1, step_s=60.0)
    os.remove(os.path.join(out, "timeseries.csv"))
    with open(os.path.join(out, "daily.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(DAILY_HEADER)
        for day in range(5):
            steps = 1 if day == 4 else 1440
            first = day * 86400.0
            for i, panel in enumerate(("wing_py", "wing_my")):
                mean = 10.0 * day + i

                def stat(offset=0.0):
                    return [f"{mean + o + offset:.9g}" for o in (0.0, -1.0, 1.0)]
                w.writerow([day, "", "sat", panel, steps, int(day == 4), "", "", "", "", 0.5, 0.0, f"{first:.3f}",
                            f"{first + 60.0 * (steps - 1):.3f}", "", "", ""] +
                           ([""] * 3 if day == 2 else stat(0.25)) + stat() + stat(100.0))
    figures = draw(out, monkeypatch, render=False)
    made = os.listdir(os.path.join(out, "curves"))
    assert "face_lit_fraction.csv" in made and "power.csv" not in made  # no electrical layout
    for name, offset, days in (("lit_area", 0.0, range(5)), ("sun_panel_incidence", 100.0, range(5)),
                               ("shadow_area", 0.25, (0, 1, 3, 4))):
        header, rows = read_csv(os.path.join(out, "curves", name + ".csv"))
        assert header[:3] == ["t_d", "steps", "complete"]
        assert [float(r[0]) for r in rows] == [d + 0.5 for d in days]
        assert [(r[1], r[2]) for r in rows] == [("1" if d == 4 else "1440", "0" if d == 4 else "1") for d in days]
        for i, panel in enumerate(("wing_py", "wing_my")):
            key = "sat / " + panel
            for r, d in zip(rows, days):
                mean = 10.0 * d + i + offset
                assert [float(r[header.index(key + s)]) for s in (" mean", " min", " max")] == \
                    [mean, mean - 1.0, mean + 1.0]
        ax = figures.by_name(name).axes[0]
        line = [ln for ln in ax.get_lines() if ln.get_label() == "wing_py"][0]
        assert list(line.get_xdata()) == [d + 0.5 for d in days]
        assert np.isnan(line.get_ydata()[-1])  # the partial day: a hollow marker, not the line
        assert [t.get_text() for t in ax.texts] == ["partial day: 1 of 1440 steps"]


def test_daily_csv_of_an_older_run_or_a_short_run_leaves_the_curves_on_timeseries_csv(tmp_path, monkeypatch):
    # A daily.csv without the curves' columns (written before them) is not used; nor is one of a
    # run of three days or less, which is drawn step by step.
    out = write_run(str(tmp_path / "run"), steps=4 * 1440 + 1, step_s=60.0)
    with open(os.path.join(out, "daily.csv"), "w", newline="") as f:
        csv.writer(f).writerows([DAILY_HEADER[:12], [0, "", "sat", "wing_py", 1440, 0] + [""] * 4 + [0.5, 0]])
    assert curves.read_daily(os.path.join(out, "daily.csv")) is None
    draw(out, monkeypatch, render=False)
    _, rows = read_csv(os.path.join(out, "curves", "lit_area.csv"))
    assert len(rows) == 5 and rows[0][1] == "1440"  # from timeseries.csv's rows
    short = write_run(str(tmp_path / "short"), steps=2 * 1440 + 1, step_s=60.0)
    with open(os.path.join(short, "daily.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(DAILY_HEADER)
        w.writerow([0, "", "sat", "wing_py", 1440, 0] + [""] * 4 + [0.5, 0, "0.000", "172800.000"] + [1.0] * 12)
    draw(short, monkeypatch, render=False)
    header, rows = read_csv(os.path.join(short, "curves", "lit_area.csv"))
    assert header[0] == "t_h" and len(rows) == 2 * 1440 + 1


FACE_DAILY_HEADER = ("day,day_start_utc,spacecraft,face,steps,partial_day,first_step_t_s,last_step_t_s,"
                     "mean_sun_incidence_deg,min_sun_incidence_deg,max_sun_incidence_deg,mean_lit_fraction,"
                     "min_lit_fraction,max_lit_fraction,mean_absorbed_flux_w_m2,min_absorbed_flux_w_m2,"
                     "max_absorbed_flux_w_m2").split(",")


def write_face_daily(out, days=5, last_steps=1, flux_faces=(FACES[0],)):
    """faces_daily.csv with figures no faces.csv row has: day d, face i the mean 10 d + i (the Sun
    incidence + 100, the absorbed flux + 1000, only for `flux_faces`), the range +-1; the last day
    partial with `last_steps`."""
    with open(os.path.join(out, "faces_daily.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(FACE_DAILY_HEADER)
        for day in range(days):
            steps = last_steps if day == days - 1 else 1440
            first = day * 86400.0
            for i, face in enumerate(FACES):
                mean = 10.0 * day + i

                def stat(offset):
                    return [f"{mean + o + offset:.9g}" for o in (0.0, -1.0, 1.0)]
                w.writerow([day, "", "sat", face, steps, int(day == days - 1), f"{first:.3f}",
                            f"{first + 60.0 * (steps - 1):.3f}"] + stat(100.0) + stat(0.0) +
                           (stat(1000.0) if face in flux_faces else [""] * 3))


def test_long_run_face_curves_come_from_faces_daily_csv_without_faces_csv(tmp_path, monkeypatch):
    # A 4-day run at 60 s and one step more, faces.csv gone: the body faces' per-day curves are drawn
    # from faces_daily.csv alone (its figures, its partial_day flag), the absorbed flux only for the
    # face that has it; the panels' still from timeseries.csv.
    out = write_run(str(tmp_path / "run"), steps=4 * 1440 + 1, step_s=60.0)
    os.remove(os.path.join(out, "faces.csv"))
    write_face_daily(out)
    figures = draw(out, monkeypatch, render=False)
    for name, offset, faces in (("sun_body_incidence", 100.0, FACES), ("face_lit_fraction", 0.0, FACES),
                                ("face_absorbed_flux", 1000.0, FACES[:1])):
        header, rows = read_csv(os.path.join(out, "curves", name + ".csv"))
        assert header[:3] == ["t_d", "steps", "complete"]
        assert [float(r[0]) for r in rows] == [d + 0.5 for d in range(5)]
        assert [(r[1], r[2]) for r in rows] == [("1" if d == 4 else "1440", "0" if d == 4 else "1") for d in range(5)]
        assert [h for h in header if h.endswith(" mean")] == ["sat / " + f + " mean" for f in faces]
        for i, face in enumerate(faces):
            for r, d in zip(rows, range(5)):
                mean = 10.0 * d + i + offset
                assert [float(r[header.index(f"sat / {face}" + s)]) for s in (" mean", " min", " max")] == \
                    [mean, mean - 1.0, mean + 1.0]
        ax = figures.by_name(name).axes[0]
        line = [ln for ln in ax.get_lines() if ln.get_label() == FACES[0]][0]
        assert list(line.get_xdata()) == [d + 0.5 for d in range(5)]
        assert np.isnan(line.get_ydata()[-1])  # the partial day: a hollow marker, not the line
    _, rows = read_csv(os.path.join(out, "curves", "lit_area.csv"))
    assert len(rows) == 5 and rows[0][1] == "1440"  # the panels from timeseries.csv


def test_faces_daily_csv_of_a_short_run_leaves_the_face_curves_on_faces_csv(tmp_path, monkeypatch):
    # A run of three days or less is drawn step by step from faces.csv, whatever faces_daily.csv says.
    out = write_run(str(tmp_path / "short"), steps=2 * 1440 + 1, step_s=60.0)
    write_face_daily(out, days=3)
    draw(out, monkeypatch, render=False)
    header, rows = read_csv(os.path.join(out, "curves", "face_lit_fraction.csv"))
    assert header[0] == "t_h" and len(rows) == 2 * 1440 + 1


@pytest.mark.skipif(not os.environ.get("UMBRA_EXE"), reason="needs UMBRA_EXE (the umbra executable)")
def test_umbra_plot_draws_a_long_runs_per_day_curves_from_daily_csv(tmp_path):
    # examples/year_run.json for 4 days and an hour at 10-minute steps (its bus with optical
    # properties): `umbra plot` draws the panels' and faces' per-day curves with timeseries.csv and
    # faces.csv cut to their headers, and they are the curves drawn from every row of the whole
    # tables (the run's daily.csv and faces_daily.csv removed): the same days, steps
    # and partial day, the means to daily.csv's 9 digits, the minima and maxima to the last bits.
    with open(os.path.join(ROOT, "examples", "year_run.json")) as f:
        scenario = json.load(f)
    scenario.update(duration_s=4 * 86400 + 3600, step_s=600)
    for panel in scenario["panels"]:
        panel["cells"] = [10, 5]
    scenario["body"][0]["optical"] = {"specular": 0.2, "diffuse": 0.3}  # the faces' absorbed flux too
    path = str(tmp_path / "days.json")
    with open(path, "w") as f:
        json.dump(scenario, f)
    out, ref = str(tmp_path / "out"), str(tmp_path / "ref")
    exe = os.environ["UMBRA_EXE"]
    subprocess.run([exe, "run", path, "--out", out, "--no-curves", "--quiet"], check=True, timeout=600)
    subprocess.run([exe, "run", path, "--out", ref, "--no-curves", "--quiet"], check=True, timeout=600)
    os.remove(os.path.join(ref, "daily.csv"))
    os.remove(os.path.join(ref, "faces_daily.csv"))
    run_curves(ref)
    for table in ("timeseries.csv", "faces.csv"):
        with open(os.path.join(out, table)) as f:
            header = f.readline()
        with open(os.path.join(out, table), "w") as f:
            f.write(header)
    subprocess.run([exe, "plot", out], check=True, capture_output=True, timeout=600)
    for name in ("shadow_area", "lit_area", "sun_panel_incidence", "sun_body_incidence", "face_lit_fraction",
                 "face_absorbed_flux"):
        assert os.path.getsize(os.path.join(out, "curves", name + ".png")) > 0
        got_header, got = read_csv(os.path.join(out, "curves", name + ".csv"))
        want_header, want = read_csv(os.path.join(ref, "curves", name + ".csv"))
        assert got_header == want_header and got_header[:3] == ["t_d", "steps", "complete"]
        assert len(got) == len(want) == 5
        assert [r[:3] for r in got] == [r[:3] for r in want]
        assert got[-1][2] == "0" and got[-1][1] == "7"  # the last hour: a partial day
        for g, w in zip(got, want):
            for col, (a, b) in enumerate(zip(g[3:], w[3:]), start=3):
                rel = 1e-8 if got_header[col].endswith(" mean") else 1e-12
                assert float(a) == pytest.approx(float(b), rel=rel, abs=1e-12), (name, got_header[col])


def offsets_and_legends(figures):
    """[(figure, axis, offset text)] of every axis that shows an offset or multiplier, and
    {figure: legend entries} over every legend of each figure."""
    offsets, entries = [], {}
    for fig in figures.figs:
        fig.canvas.draw()
        for ax in fig.axes:
            for axis in (ax.xaxis, ax.yaxis):
                if axis.get_offset_text().get_text():
                    offsets.append((fig.get_label(), ax.get_ylabel(), axis.get_offset_text().get_text()))
        legends = [ax.get_legend() for ax in fig.axes if ax.get_legend()] + list(fig.legends)
        entries[fig.get_label()] = sum(len(leg.get_texts()) for leg in legends)
    return offsets, entries


def test_no_offset_text_and_at_most_20_legend_entries(tmp_path, monkeypatch):
    # An incidence that changes by 0.006 deg about 35.61 deg (matplotlib would label it "+3.561e1")
    # and 40 body face groups (40 lines and a legend nobody can read).
    faces = [f"dish:n{i}" for i in range(40)]
    out = write_run(str(tmp_path / "run"), steps=100, step_s=60.0, faces=faces, flux=True, power=True,
                    srp=("sat",), incidence=lambda phase: 35.61 + 0.003 * math.cos(phase))
    figures = draw(out, monkeypatch, render=False)  # offsets_and_legends draws each figure once
    offsets, entries = offsets_and_legends(figures)
    assert not offsets
    assert max(entries.values()) <= 20, entries
    incidence = figures.by_name("sun_panel_incidence").axes[0]
    lo, hi = incidence.get_ylim()
    assert hi - lo >= 1.0  # drawn flat, not as a wave of 0.006 deg
    flux = figures.by_name("face_absorbed_flux").axes[0]
    assert [t.get_text() for t in flux.get_yticklabels()] == faces  # a heat map, a row per face
    assert any(isinstance(c, curves.matplotlib.collections.QuadMesh) for c in flux.collections)


@pytest.mark.skipif(not os.environ.get("UMBRA_EXE"), reason="needs UMBRA_EXE (the umbra executable)")
@pytest.mark.parametrize("example", ["default", "dish_srp"])
def test_examples_have_no_offset_text_and_short_legends(tmp_path, monkeypatch, example):
    # The default scenario's panel incidence (35.61 deg, +-0.002) and the dish's 62 face groups.
    out = str(tmp_path / example)
    args = [] if example == "default" else [os.path.join(ROOT, "examples", example + ".json")]
    umbra_run_without_curves(args, out)
    figures = draw(out, monkeypatch, render=False)  # offsets_and_legends draws each figure once
    offsets, entries = offsets_and_legends(figures)
    assert not offsets
    assert entries and max(entries.values()) <= 20, entries


CHROMIUM = os.environ.get("UMBRA_CHROMIUM", "/usr/bin/chromium")


def browse(page, tmp_path, width=1280, height=1000, extra=()):
    """The <body> tag's data- attributes of `page` (a file URL, with its #fragment) as headless
    chromium built it: the report's load script writes its checks there."""
    r = subprocess.run([CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                        "--disable-background-networking", "--disable-component-update", "--disable-sync",
                        f"--user-data-dir={tmp_path / 'profile'}", f"--window-size={width},{height}", *extra,
                        "--dump-dom", page], capture_output=True, text=True, timeout=120)
    body = re.search(r"<body[^>]*>", r.stdout)
    assert body, r.stderr[-2000:]
    return dict(re.findall(r'(data-[a-z-]+)="([^"]*)"', body.group(0)))


@pytest.mark.skipif(not os.environ.get("UMBRA_EXE") or not os.access(CHROMIUM, os.X_OK),
                    reason="needs UMBRA_EXE (the umbra executable) and chromium")
def test_report_shows_pictures_at_their_own_size_and_opens_them_full_size(tmp_path):
    # Issue 28: the report drew 1100 px curves at 520 px and 960 px renders at 480 px, their text
    # illegible, and nothing opened them larger. In a 1280 px wide window every curve and render
    # is shown at its own size; each is the target of its own link, and opened (#fig-NAME) it
    # covers the window at full size, its close link going back to where it was.
    out = str(tmp_path / "out")
    subprocess.run([os.environ["UMBRA_EXE"], "run", "--out", out, "--report", "--quiet"], check=True, timeout=600,
                   capture_output=True)
    page = open(os.path.join(out, "report.html")).read()
    figures = re.findall(r'<figure class="zoom (curve|render)" id="fig-([a-z_]+)">(.*?)</figure>', page, re.S)
    names = [name for _, name in [(k, n) for k, n, _ in figures]]
    assert names == ["shadow_area", "lit_area", "sun_body_incidence", "sun_panel_incidence", "face_lit_fraction",
                     "render_iso", "render_sun"]
    for kind, name, inner in figures:
        assert f'href="#fig-{name}"' in inner and f'href="#at-{name}"' in inner
        assert f'id="at-{name}"' in page
    url = "file://" + os.path.join(out, "report.html")
    checks = browse(url, tmp_path)
    assert checks["data-image-check"].startswith("ok ")
    assert float(checks["data-figure-scale"]) >= 0.999  # none shrunk
    # A 960 px render opened in a 900 px window: full size, over the whole window (it scrolls).
    position, scale, size, window = browse(url + "#fig-render_iso", tmp_path, 900, 700)["data-zoom"].split()
    assert position == "fixed" and float(scale) >= 0.999
    (w, h), (ww, wh) = ((int(v) for v in s.split("x")) for s in (size, window))
    assert w >= ww and h >= wh
    # Clicked open, clicked shut, opened again and shut with Esc: the report in a frame of a page
    # that clicks and reads its state (file: pages may read each other with this flag).
    harness = tmp_path / "clicks.html"
    harness.write_text(CLICKS.replace("REPORT", url))
    steps = browse("file://" + str(harness), tmp_path, extra=("--allow-file-access-from-files",
                                                              "--virtual-time-budget=5000"))["data-steps"]
    assert steps.split("|") == ["#fig-lit_area fixed", "#at-lit_area static", "#fig-lit_area fixed",
                                "#at-lit_area static"]


CLICKS = """<!doctype html><html><body><iframe id="f" src="REPORT" width="1200" height="800"></iframe><script>
var steps = [];
document.getElementById('f').addEventListener('load', function () {
  var w = this.contentWindow, fig = w.document.getElementById('fig-lit_area');
  var state = function () { steps.push(w.location.hash + ' ' + w.getComputedStyle(fig).position); };
  var actions = [function () { fig.querySelector('a.open').click(); },
                 function () { state(); fig.querySelector('img').click(); },
                 function () { state(); fig.querySelector('a.open').click(); },
                 function () { state(); w.document.dispatchEvent(new w.KeyboardEvent('keydown', {key: 'Escape'})); },
                 function () { state(); document.body.setAttribute('data-steps', steps.join('|')); }];
  var next = function (k) { actions[k](); if (k + 1 < actions.length) setTimeout(function () { next(k + 1); }, 50); };
  next(0);
});
</script></body></html>
"""


def test_earth_light_temperature_and_state_of_charge_curves_hold_every_row(tmp_path):
    # A run with earth_radiation, a thermal panel and a power_system: timeseries.csv's albedo, IR
    # and temperature columns and power_budget.csv's state of charge, each drawn with every row in
    # its CSV; the same run without them draws none of the three.
    plain = write_run(str(tmp_path / "plain"), steps=120, step_s=60.0, panels=("wing_py",))
    out = write_run(str(tmp_path / "run"), steps=120, step_s=60.0, panels=("wing_py",))
    path = os.path.join(out, "timeseries.csv")
    header, rows = read_csv(path)
    albedo = [120.0 + 50.0 * math.sin(0.1 * k) for k in range(len(rows))]
    ir = [210.0 + 5.0 * math.cos(0.05 * k) for k in range(len(rows))]
    temperature = [-20.0 + 0.5 * k for k in range(len(rows))]
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header + ["albedo_w_m2", "earth_ir_w_m2", "temperature_c"])
        for row, a, e, c in zip(rows, albedo, ir, temperature):
            w.writerow(row + [f"{a:.9g}", f"{e:.9g}", repr(c)])
    soc = [0.9 - 0.001 * k for k in range(len(rows))]
    with open(os.path.join(out, "power_budget.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow("time_utc,t_s,spacecraft,array_power_w,bus_power_w,load_w,battery_power_w,shunt_w,unmet_w,soc"
                   .split(","))
        for row, s in zip(rows, soc):
            w.writerow([row[0], row[1], "sat", 10, 9.5, 2, 7.5, 0, 0, repr(s)])
    run_curves(out)
    run_curves(plain)
    checks = {"earth_light": {"sat / wing_py": albedo, "sat / wing_py (Earth infrared)": ir},
              "panel_temperature": {"sat / wing_py": temperature},
              "state_of_charge": {"sat": soc}}
    for name, series in checks.items():
        assert os.path.exists(os.path.join(out, "curves", name + ".png")), name
        assert not os.path.exists(os.path.join(plain, "curves", name + ".png")), name
        got_header, got = read_csv(os.path.join(out, "curves", name + ".csv"))
        assert got_header == ["t_h", "eclipse"] + list(series), name
        assert len(got) == 120
        for col, values in enumerate(series.values(), start=2):
            for k, (row, v) in enumerate(zip(got, values)):
                assert float(row[0]) == pytest.approx(k * 60.0 / 3600.0, abs=1e-12)
                assert float(row[col]) == pytest.approx(v, rel=1e-8, abs=1e-12), (name, k)  # %.9g
