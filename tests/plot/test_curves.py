"""tools/plot/curves.py against independent references: the CSVs written next to the curves hold
the plotted series, the per-day statistics of long runs come from every step (issue 13, item 1),
and the pictures keep identical series apart (item 18). The report's electrical table must equal
summary.json (item 2); that part needs the `umbra` executable (UMBRA_EXE) and is skipped without.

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
FACES_HEADER = "time_utc,t_s,spacecraft,face,area_m2,sun_incidence_deg".split(",")
ORBIT_S = 5676.0  # a 500 km orbit: a long run's stride would sample it at nearly one phase


def write_run(out, steps, step_s, panels=("wing_py", "wing_my"), power=False, torn=False, seed=1):
    """A synthetic run folder: per step and panel a shadow area that follows the orbit plus noise."""
    rng = np.random.default_rng(seed)
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "timeseries.csv"), "w", newline="") as ts, \
            open(os.path.join(out, "faces.csv"), "w", newline="") as fc:
        w, wf = csv.writer(ts), csv.writer(fc)
        w.writerow(SERIES_HEADER)
        wf.writerow(FACES_HEADER)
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
            wf.writerow(["2026-03-20T00:00:00.000Z", f"{t:.3f}", "sat", "bus:+x", 1.5, f"{90 * sunlit:.6g}"])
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


def draw(out, monkeypatch):
    figures = Figures(monkeypatch)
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
