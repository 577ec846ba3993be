#!/usr/bin/env python3
"""The curves of an `umbra run` output folder: the paper's Fig. 3 and more.

    python3 tools/plot/curves.py OUT_DIR

reads OUT_DIR/timeseries.csv and OUT_DIR/faces.csv and writes OUT_DIR/curves/shadow_area.png,
lit_area.png, sun_body_incidence.png and sun_panel_incidence.png (and power.png when some panel
has an electrical layout), face_lit_fraction.png (and face_absorbed_flux.png when the faces have
optical properties), and from OUT_DIR/srp.csv, when the run has one, srp_torque.png (the body-frame
torque components and magnitude) and srp_momentum.png (the magnitude of the angular momentum the
torque accumulates in GCRF, by the trapezoid rule as summary.json's): one line per (spacecraft,
panel), per body face group or per spacecraft and torque component, against hours
since the start of the run, with eclipse steps shaded grey. Runs longer than three days are drawn
per day instead (daily mean and range against days, from every step of the day), where the
orbit-by-orbit detail would be a solid block. A run of one step is drawn as bars: there is no time
axis. Next to every PNG the plotted series are written as CSV (curves/shadow_area.csv, ...): the
time axis and one column per plotted line, so they can be re-plotted elsewhere.
"""
import csv
import ctypes
import itertools
import math
import os
import sys

import matplotlib
import numpy as np
import pandas as pd

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402

# A curve needs few more points than a picture has pixels across (about 1000 here): longer runs (a
# year at 60 s is 525,600 steps) are drawn from every k-th step, k doubling as the run grows, so the
# points kept stay between MAX_POINTS and twice that whatever the length.
MAX_POINTS = 5000
# Rows parsed at a time: a year's timeseries.csv and faces.csv are ~0.5 GB and must not be held whole.
CHUNK_ROWS = 50000
# Runs longer than this are drawn per day: the daily mean as a line and the daily range as a band,
# because 15 orbits a day would otherwise fill the plot with a solid block of colour.
LONG_RUN_H = 72.0
DAY_S = 86400.0


def reuse_freed_memory():
    """Asks glibc to keep freed blocks of up to 64 MB for reuse. Each chunk's columns (~1 MB) are
    otherwise fresh mmap()ed pages, zeroed by the kernel and returned on free: for a year's CSVs
    that doubled the CPU time (2.6 s of it in the kernel). Memory stays bounded by the chunk size."""
    try:
        libc = ctypes.CDLL("libc.so.6")
    except OSError:
        return  # not glibc: the defaults are slower, not wrong
    m_trim_threshold, m_mmap_threshold = -1, -3  # malloc.h
    libc.mallopt(m_mmap_threshold, 64 << 20)
    libc.mallopt(m_trim_threshold, 128 << 20)


class _UpToLastNewline:
    """A text file read only up to its last newline: a torn last line of an interrupted run is
    skipped rather than parsed as a short, wrong row."""

    def __init__(self, f, limit):
        self._f = f
        self._left = limit

    def read(self, n=-1):
        if self._left <= 0:
            return ""
        n = self._left if n is None or n < 0 else min(n, self._left)
        text = self._f.read(n)
        self._left -= len(text)
        return text

    def __iter__(self):  # pandas checks for it to accept a file-like object
        return self


def _complete_length(path):
    """Characters of `path` up to and including its last newline (the file is ASCII)."""
    size = os.path.getsize(path)
    with open(path, "rb") as f:
        tail_start = max(0, size - 65536)
        f.seek(tail_start)
        tail = f.read()
    cut = tail.rfind(b"\n")
    return tail_start + cut + 1 if cut >= 0 else 0


class Series:
    """What one CSV gives the plots, gathered in one streaming pass: for each value field and key,
    (1) the rows of every `stride`-th step (the lines of short runs) and (2) per day the count, sum,
    minimum and maximum over every step of that day (the daily statistics of long runs)."""

    def __init__(self, fields):
        self.fields = fields
        self.stride = 1
        self.kept = []  # DataFrames: step, t_s, key, eclipse, fields (rows of the kept steps)
        self.daily = []  # DataFrames: key, day, field_{n,sum,min,max} (per chunk, merged at the end)
        self.labels = []  # key id -> "spacecraft / panel"
        self.steps = 0
        self.t_first = None
        self.t_last = None

    def add(self, chunk, step):
        """`chunk`: rows with t_s, key, eclipse and the fields; `step`: each row's step index."""
        chunk = chunk.assign(step=step)
        if self.t_first is None:
            self.t_first = float(chunk["t_s"].iloc[0])
        self.t_last = float(chunk["t_s"].iloc[-1])
        self.steps = int(step[-1]) + 1
        self.kept.append(chunk[chunk["step"] % self.stride == 0])
        while self.steps // self.stride > 2 * MAX_POINTS:
            self.stride *= 2
            self.kept = [k[k["step"] % self.stride == 0] for k in self.kept]
        day = np.floor(chunk["t_s"].to_numpy() / DAY_S).astype(np.int64)
        groups = chunk.assign(day=day).groupby(["key", "day"], sort=False)[list(self.fields)]
        self.daily.append(groups.agg(["count", "sum", "min", "max"]))

    def span_h(self):
        return 0.0 if self.t_first is None else (self.t_last - self.t_first) / 3600.0

    def lines(self, field):
        """{key: (t_h, values)} at the kept steps, keys in first-seen order, empty values dropped
        (and none for a field the CSV does not have: an older run's faces.csv)."""
        if not self.kept or field not in self.fields:
            return {}
        rows = pd.concat(self.kept, ignore_index=True)
        out = {}
        for key, g in rows.groupby("key", sort=True):
            g = g[g[field].notna()]
            if len(g):
                out[self.labels[key]] = (g["t_s"].to_numpy() / 3600.0, g[field].to_numpy())
        return out

    def eclipse(self):
        """{t_h: any spacecraft not fully sunlit} at the kept steps."""
        if not self.kept:
            return {}
        rows = pd.concat(self.kept, ignore_index=True)
        dark = rows.groupby("t_s", sort=True)["eclipse"].any()
        return {t / 3600.0: bool(d) for t, d in dark.items()}

    def per_day(self, field):
        """{key: (day centres [d], min, mean, max, steps)} over every step of each day."""
        if not self.daily or field not in self.fields:
            return {}
        stats = pd.concat(self.daily)[field]
        merged = stats.groupby(level=[0, 1], sort=False).agg({"count": "sum", "sum": "sum", "min": "min", "max": "max"})
        out = {}
        for key in sorted(merged.index.get_level_values(0).unique()):
            g = merged.loc[key].sort_index()
            g = g[g["count"] > 0]
            if len(g):
                days = g.index.to_numpy()
                out[self.labels[key]] = (days + 0.5, g["min"].to_numpy(), (g["sum"] / g["count"]).to_numpy(),
                                         g["max"].to_numpy(), g["count"].to_numpy())
        return out


class _Keys:
    """Each distinct tuple of key fields an integer id in first-seen order, its label kept once."""

    def __init__(self):
        self.ids = {}

    def labels(self):
        return list(self.ids)


def stream(path, key_fields, columns, keys):
    """Yields (chunk, t_s, step, key id) over the complete rows of `path`, CHUNK_ROWS at a time;
    `columns`: the value columns to read (those the header lacks are left out), `keys`: a _Keys."""
    header = pd.read_csv(path, nrows=0).columns.tolist()
    missing = [k for k in ("t_s",) + tuple(key_fields) if k not in header]
    if missing:
        raise ValueError(f"{path}: header lacks {', '.join(missing)}")
    usecols = ["t_s", *key_fields, *[c for c in columns if c in header]]
    # The keys as categories (a handful of names repeated a million times), each (spacecraft, panel)
    # pair an integer id in first-seen order, its label kept once in `keys`.
    dtypes = {k: "category" for k in key_fields}
    dtypes.update({c: np.float64 for c in usecols if c not in key_fields})
    last_t = None
    next_step = 0
    with open(path, newline="") as f:
        reader = pd.read_csv(_UpToLastNewline(f, _complete_length(path)), usecols=usecols, dtype=dtypes,
                             chunksize=CHUNK_ROWS, keep_default_na=False, na_values=[""])
        for chunk in reader:
            chunk = chunk[chunk["t_s"].notna()]
            if chunk.empty:
                continue
            t = chunk["t_s"].to_numpy()
            new_time = np.empty(len(t), dtype=bool)
            new_time[0] = last_t is None or t[0] != last_t
            new_time[1:] = t[1:] != t[:-1]
            step = next_step - 1 + np.cumsum(new_time)
            last_t, next_step = t[-1], int(step[-1]) + 1
            cats = [chunk[k].cat for k in key_fields]
            combined = np.zeros(len(t), dtype=np.int64)
            for c in cats:
                combined = combined * (len(c.categories) + 1) + c.codes.to_numpy()
            uniq, first, inverse = np.unique(combined, return_index=True, return_inverse=True)
            lut = np.empty(len(uniq), dtype=np.int64)
            for u in np.argsort(first):
                label = " / ".join(str(c.categories[c.codes.iat[first[u]]]) for c in cats)
                lut[u] = keys.ids.setdefault(label, len(keys.ids))
            yield chunk, t, step, lut[inverse.reshape(-1)]


def read_series(path, key_fields, value_fields):
    """One streaming pass over a CSV of rows in time order (several rows per time: one per key)."""
    header = pd.read_csv(path, nrows=0).columns.tolist()
    fields = tuple(f for f in value_fields if f in header)
    sunlit = "sunlit_fraction" in header
    series = Series(fields)
    keys = _Keys()
    for chunk, t, step, key in stream(path, key_fields, fields + (("sunlit_fraction",) if sunlit else ()), keys):
        eclipse = (chunk["sunlit_fraction"] < 1.0).to_numpy() if sunlit else np.zeros(len(t), dtype=bool)
        series.add(pd.DataFrame({"t_s": t, "key": key, "eclipse": eclipse,
                                 **{f: chunk[f].to_numpy() for f in fields}}), step)
    series.labels = keys.labels()
    return series


TORQUE_AXES = ("x", "y", "z")
TORQUE_BODY = tuple(f"torque_body_{a}_Nm" for a in TORQUE_AXES)
TORQUE_GCRF = tuple(f"torque_gcrf_{a}_Nm" for a in TORQUE_AXES)


class _Momentum:
    """Per key the angular momentum the torque accumulates, H(t_k) = sum over the steps so far of
    (T(t_{i-1}) + T(t_i)) / 2 (t_i - t_{i-1}) in GCRF: the trapezoid rule, so H at the last step is
    summary.json's srp.momentum (whose weights are half a step at the run's ends, a step between).
    Carried across chunks; NaN from the first step without a GCRF torque on (a fixed Sun)."""

    def __init__(self):
        self.last = {}  # key -> (t_s, torque[3], H[3])

    def magnitudes(self, t, key, torque):
        out = np.empty(len(t))
        for k in np.unique(key):
            rows = np.flatnonzero(key == k)
            tk, tau = t[rows], torque[rows]
            if k in self.last:
                t0, tau0, h0 = self.last[k]
                tk_all, tau_all = np.concatenate(([t0], tk)), np.vstack((tau0, tau))
            else:  # the first step: nothing accumulated yet, if there is a torque to accumulate
                h0 = np.zeros(3) if np.isfinite(tau[0]).all() else np.full(3, np.nan)
                tk_all, tau_all = tk, tau
            inc = (tau_all[1:] + tau_all[:-1]) / 2.0 * np.diff(tk_all)[:, None]
            h = h0 + np.cumsum(inc, axis=0)
            if k not in self.last:
                h = np.vstack((h0, h))
            out[rows] = np.linalg.norm(h, axis=1)
            self.last[k] = (tk[-1], tau[-1], h[-1])
        return out


def read_srp(path):
    """srp.csv in one streaming pass: (torque, momentum). `torque` has one key per spacecraft and
    body-frame component ("sat / x", "sat / y", "sat / z" and "sat / |T|", the magnitude) with the
    field torque_Nm [N m]; `momentum` one key per spacecraft with momentum_Nms [N m s], the
    magnitude of the accumulated GCRF momentum (_Momentum), from every step whatever is plotted."""
    torque = Series(("torque_Nm",))
    momentum = Series(("momentum_Nms",))
    keys = _Keys()
    integrator = _Momentum()
    n_parts = len(TORQUE_AXES) + 1
    first_id = {}  # spacecraft id -> key id of its first torque series (x), in first-seen order
    for chunk, t, step, key in stream(path, ("spacecraft",), TORQUE_BODY + TORQUE_GCRF, keys):
        body = np.column_stack([chunk[c].to_numpy() for c in TORQUE_BODY])
        gcrf = np.column_stack([chunk[c].to_numpy() if c in chunk else np.full(len(t), np.nan)
                                for c in TORQUE_GCRF])
        no_dark = np.zeros(len(t), dtype=bool)
        momentum.add(pd.DataFrame({"t_s": t, "key": key, "eclipse": no_dark,
                                   "momentum_Nms": integrator.magnitudes(t, key, gcrf)}), step)
        parts = np.column_stack((body, np.linalg.norm(body, axis=1)))
        for k in np.unique(key):  # a spacecraft's four series get consecutive ids
            if int(k) not in first_id:
                first_id[int(k)] = n_parts * len(first_id)
        base = np.array([first_id.get(k, -1) for k in range(len(keys.ids))], dtype=np.int64)
        ids = base[key][:, None] + np.arange(n_parts)
        # Row-major: each row's four parts next to each other, so the rows stay in time order.
        torque.add(pd.DataFrame({"t_s": np.repeat(t, n_parts), "key": ids.reshape(-1),
                                 "eclipse": np.repeat(no_dark, n_parts), "torque_Nm": parts.reshape(-1)}),
                   np.repeat(step, n_parts))
    labels = keys.labels()
    names = TORQUE_AXES + ("|T|",)
    torque.labels = [""] * (n_parts * len(first_id))
    for k, first in first_id.items():
        for p in range(n_parts):
            torque.labels[first + p] = f"{labels[k]} / {names[p]}"
    momentum.labels = labels
    return torque, momentum


def shade_eclipses(ax, eclipse):
    """Grey bands over the eclipse steps, all in one PolyCollection: a year in a low orbit has
    thousands of eclipses, and one axvspan artist per band made the plots slow and memory-hungry."""
    times = sorted(eclipse)
    if len(times) < 2:
        return
    half = (times[1] - times[0]) / 2.0
    bands = []
    start = None
    for t in times + [None]:
        dark = t is not None and eclipse[t]
        if dark and start is None:
            start = t
        if not dark and start is not None:
            end = t if t is not None else times[-1]
            x0, x1 = start - half, end - half
            bands.append([(x0, 0.0), (x1, 0.0), (x1, 1.0), (x0, 1.0)])
            start = None
    if bands:
        # autolim=False: the bands span the axes' height (0 to 1 in axes units), which must not
        # stretch the data limits to 1 (a torque of 1e-7 N m was drawn as a flat line at 0).
        ax.add_collection(PolyCollection(bands, transform=ax.get_xaxis_transform(), facecolor="0.85",
                                         edgecolor="none", zorder=0), autolim=False)


# Identical curves (two mirrored wings, every panel at 0 W in eclipse) would hide each other in one
# style: each series gets its own line style and marker, markers staggered along the line, and a
# colour of its own up to 20 series (a colour map beyond), so no two series look alike.
LINE_STYLES = ("-", "--", "-.", (0, (1, 1)))
MARKERS = ("o", "s", "^", "v", "D", "x", "+", "P", "*", "<", ">")


def series_styles(n, line_styles=LINE_STYLES):
    """n distinct (colour, line style, marker) triples."""
    if n <= 10:
        colours = plt.get_cmap("tab10").colors[:n]
    elif n <= 20:
        colours = plt.get_cmap("tab20").colors[:n]
    else:
        colours = [plt.get_cmap("turbo")(x) for x in np.linspace(0.05, 0.95, n)]
    styles = itertools.cycle(line_styles)
    markers = itertools.cycle(MARKERS)
    return [(c, next(styles), next(markers)) for c in colours]


def staggered(points, index, count, markers=12):
    """markevery for series `index` of `count`: about `markers` markers evenly in time, each series
    shifted so that the markers of coinciding lines sit side by side, not on top of each other."""
    every = max(1, points // markers)
    return (index * every // max(1, count), every)


def legend_outside(ax, entries):
    """The legend right of the axes, never over the data; more columns when the entries are many."""
    if entries:
        ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0,
                  ncol=max(1, math.ceil(entries / 24)))


def write_csv(path, header, columns):
    """One column per entry of `columns` (equal lengths); NaN (no value) is written empty."""
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        for row in zip(*columns):
            w.writerow([cell(v) for v in row])


def cell(v):
    """Integers as they are, floats with every digit (repr), NaN as an empty field."""
    if isinstance(v, (int, np.integer)):
        return int(v)
    return "" if math.isnan(v) else repr(float(v))


def aligned(times, series):
    """The values of each {key: (t, y)} series on the union time axis `times` (NaN where absent)."""
    index = {t: i for i, t in enumerate(times)}
    cols = []
    for t, y in series:
        col = np.full(len(times), np.nan)
        col[[index[v] for v in t]] = y
        cols.append(col)
    return cols


# SI prefixes for an axis of tiny values (an SRP torque is micro-newton metres): the axis counts in
# the prefixed unit while the data and the CSVs stay in the SI unit.
PREFIXES = ((1.0, ""), (1e-3, "m"), (1e-6, "\u00b5"), (1e-9, "n"), (1e-12, "p"))


def si_prefix(peak):
    """(scale, prefix) with peak / scale in [1, 1000) where the prefixes reach; (1, "") for 0."""
    if not peak > 0 or not math.isfinite(peak):
        return 1.0, ""
    for scale, prefix in PREFIXES:
        if peak >= scale:
            return scale, prefix
    return PREFIXES[-1]


def plot(out_png, title, ylabel, data, field, eclipse, companion=None, companion_label="", unit=None):
    """One line per key of `data.lines(field)` (or per-day statistics for long runs), `eclipse`
    ({t_h: dark}) shaded; `companion` (another field, same keys) adds a dotted line in the same
    colour. Writes the PNG and, next to it, its CSV. `unit` (an SI unit, "N m"): the axis is
    labelled `ylabel [<prefix><unit>]` with the prefix that suits the largest value, and the CSV's
    columns say the unit, whose values stay unprefixed."""
    lines = data.lines(field)
    extra = data.lines(companion) if companion else {}
    out_csv = os.path.splitext(out_png)[0] + ".csv"
    if not lines:
        return
    names = []  # (key, field, label)
    for key in lines:
        names.append((key, field, key))
        if key in extra:
            names.append((key, companion, key + companion_label))
    # A companion is dotted in its series' colour: the series themselves are not dotted then.
    styles = dict(zip(lines, series_styles(len(lines), LINE_STYLES[:3] if extra else LINE_STYLES)))
    steps = data.steps
    fig, ax = plt.subplots(figsize=(10, 4), dpi=110, layout="constrained")
    csv_unit = f" [{unit}]" if unit else ""
    long_run = steps > 1 and data.span_h() > LONG_RUN_H
    if long_run:
        days = {field: data.per_day(field), companion: data.per_day(companion) if companion else {}}
    if unit:
        # The largest value drawn picks the prefix: a long run's daily ranges, else the kept steps.
        drawn = [v for d in days.values() for _, lo, _, hi, _ in d.values() for v in (lo, hi)] if long_run \
            else [y for d in (lines, extra) for _, y in d.values()]
        scale, prefix = si_prefix(max((float(np.nanmax(np.abs(y), initial=0.0)) for y in drawn), default=0.0))
        ylabel = f"{ylabel} [{prefix}{unit}]"
        if scale != 1.0:
            ax.yaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: f"{v / scale:g}"))
    if steps == 1:
        draw_single_instant(ax, title, ylabel, names, {field: lines, companion: extra}, styles, out_csv, csv_unit)
    elif long_run:
        draw_per_day(ax, title, ylabel, names, days, styles, out_csv, csv_unit)
    else:
        draw_lines(ax, title, ylabel, names, {field: lines, companion: extra}, styles, eclipse, out_csv, csv_unit)
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    legend_outside(ax, len(names) if steps > 1 else 0)
    fig.savefig(out_png)
    plt.close(fig)


def draw_lines(ax, title, ylabel, names, by_field, styles, eclipse, out_csv, csv_unit=""):
    shade_eclipses(ax, eclipse)
    n = len(styles)
    for i, (key, field, label) in enumerate(names):
        t, y = by_field[field][key]
        colour, ls, marker = styles[key]
        if field != names[0][1]:  # the companion: dotted, thinner, no marker
            ax.plot(t, y, lw=1.0, ls=":", color=colour, label=label)
        else:
            idx = list(styles).index(key)
            ax.plot(t, y, lw=1.3, ls=ls, color=colour, marker=marker, ms=4, markevery=staggered(len(t), idx, n),
                    label=label)
    ax.set_title(title + " (grey: Earth eclipse)")
    ax.set_xlabel("time since start [h]")
    times = sorted({v for key, field, _ in names for v in by_field[field][key][0]})
    cols = aligned(times, [by_field[field][key] for key, field, _ in names])
    dark = [int(eclipse.get(t, False)) for t in times]
    write_csv(out_csv, ["t_h", "eclipse"] + [label + csv_unit for _, _, label in names], [times, dark] + cols)


def draw_per_day(ax, title, ylabel, names, by_field, styles, out_csv, csv_unit=""):
    n = len(styles)
    header, columns, days = [], [], sorted({d for key, field, _ in names for d in by_field[field][key][0]})
    steps = np.zeros(len(days), dtype=np.int64)
    for key, field, label in names:
        d, lo, mean, hi, count = by_field[field][key]
        colour, ls, marker = styles[key]
        if field != names[0][1]:
            ax.plot(d, mean, lw=1.0, ls=":", color=colour, label=label + " (daily mean)")
        else:
            idx = list(styles).index(key)
            ax.plot(d, mean, lw=1.2, ls=ls, color=colour, marker=marker, ms=4, markevery=staggered(len(d), idx, n),
                    label=label)
            ax.fill_between(d, lo, hi, color=colour, alpha=0.15, lw=0)
        header += [label + csv_unit + " mean", label + csv_unit + " min", label + csv_unit + " max"]
        columns += aligned(days, [(d, mean), (d, lo), (d, hi)])
        steps = np.maximum(steps, np.nan_to_num(aligned(days, [(d, count)])[0]).astype(np.int64))
    ax.set_title(title + " - per day, every step: mean (line) and range (band)")
    ax.set_xlabel("time since start [d]")
    # `steps`: the steps in each day, so a last day of a few steps is seen for what it is.
    write_csv(out_csv, ["t_d", "steps"] + header, [days, steps] + columns)


def draw_single_instant(ax, title, ylabel, names, by_field, styles, out_csv, csv_unit=""):
    """A run of one step: one bar per series, no time axis to draw a line on."""
    t_h = by_field[names[0][1]][names[0][0]][0][0]
    values = [float(by_field[field][key][1][0]) for key, field, _ in names]
    colours = [styles[key][0] for key, _, _ in names]
    hatches = ["" if field == names[0][1] else "//" for _, field, _ in names]
    x = np.arange(len(names))
    ax.bar(x, values, color=colours, hatch=hatches, edgecolor="0.2")
    ax.set_xticks(x, [label for _, _, label in names], rotation=30 if len(names) > 4 else 0, ha="right"
                  if len(names) > 4 else "center", fontsize=8)
    ax.set_title(f"{title} - single instant (t = {t_h:g} h)")
    write_csv(out_csv, ["t_h"] + [label + csv_unit for _, _, label in names], [[t_h]] + [[v] for v in values])


# Every curve main() may draw, each as NAME.png and NAME.csv in OUT_DIR/curves.
CURVES = ("shadow_area", "lit_area", "sun_body_incidence", "sun_panel_incidence", "power", "face_lit_fraction",
          "face_absorbed_flux", "srp_torque", "srp_momentum")


def main():
    if len(sys.argv) != 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    out = sys.argv[1]
    reuse_freed_memory()
    curves = os.path.join(out, "curves")
    os.makedirs(curves, exist_ok=True)
    # A curve this run does not have (no srp.csv, no optical properties, no electrical layout)
    # must not survive from an earlier run into the same folder: the report embeds what is there.
    for name in CURVES:
        for ext in (".png", ".csv"):
            if os.path.exists(os.path.join(curves, name + ext)):
                os.remove(os.path.join(curves, name + ext))
    panel_fields = ("shadow_area_m2", "lit_area_m2", "sun_panel_incidence_deg", "power_w", "power_ideal_w")
    panels = read_series(os.path.join(out, "timeseries.csv"), ("spacecraft", "panel"), panel_fields)
    faces = read_series(os.path.join(out, "faces.csv"), ("spacecraft", "face"),
                        ("sun_incidence_deg", "lit_fraction", "absorbed_flux_w_m2"))
    # The face rows carry no eclipse flag: every plot is shaded from the panels' rows.
    eclipse = panels.eclipse()
    path = lambda name: os.path.join(curves, name + ".png")  # noqa: E731
    plot(path("shadow_area"), "Shadow area", "shadow area [m$^2$]", panels, "shadow_area_m2", eclipse)
    plot(path("lit_area"), "Illuminated area", "lit area [m$^2$]", panels, "lit_area_m2", eclipse)
    plot(path("sun_body_incidence"), "Sun-body incidence", "incidence [deg]", faces, "sun_incidence_deg", eclipse)
    plot(path("sun_panel_incidence"), "Sun-panel incidence", "incidence [deg]", panels, "sun_panel_incidence_deg",
         eclipse)
    # Electrical power (panels with an "electrical" layout): solid at the operating point, dotted
    # with the lit area spread evenly, so the gap is the mismatch loss that the lit area hides.
    if "power_w" in panels.fields:  # plot() draws nothing when the column is empty throughout
        plot(path("power"), "Electrical power (dotted: no mismatch)", "power [W]", panels, "power_w", eclipse,
             companion="power_ideal_w", companion_label=" (lit area spread evenly)")
    # The body faces' own light (issue 18): where sensors and radiators go. Faces without optical
    # properties have no absorbed flux, and plot() draws nothing for a column empty throughout.
    plot(path("face_lit_fraction"), "Lit fraction of the body faces", "lit fraction", faces, "lit_fraction", eclipse)
    plot(path("face_absorbed_flux"), "Absorbed solar flux on the body faces", "absorbed flux [W/m$^2$]", faces,
         "absorbed_flux_w_m2", eclipse)
    # The SRP torque and the momentum it accumulates (spacecraft with an "srp" block): what sizes
    # the reaction wheels. A fixed Sun has no inertial frame, hence no momentum curve.
    srp_csv = os.path.join(out, "srp.csv")
    if os.path.exists(srp_csv):
        torque, momentum = read_srp(srp_csv)
        plot(path("srp_torque"), "SRP torque, body frame (x, y, z and magnitude)", "torque", torque, "torque_Nm",
             eclipse, unit="N m")
        plot(path("srp_momentum"), "SRP momentum, |integral of T dt| in GCRF",
             "momentum", momentum, "momentum_Nms", eclipse, unit="N m s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
