#!/usr/bin/env python3
"""The curves of an `umbra run` output folder: the paper's Fig. 3 and more.

    python3 tools/plot/curves.py OUT_DIR

reads OUT_DIR/timeseries.csv and OUT_DIR/faces.csv and writes OUT_DIR/curves/shadow_area.png (the
self-shadow: drawn only where the Sun is in front of the panel and outside eclipse, so the Earth's
shadow is not drawn as the whole panel in shadow), lit_area.png, sun_body_incidence.png and
sun_panel_incidence.png (and power.png when some panel has an electrical layout, earth_light.png
with the Earth's albedo and infrared on the panel fronts when the run has earth_radiation,
panel_temperature.png when some panel has a thermal key, and state_of_charge.png from
OUT_DIR/power_budget.csv when the run has one),
face_lit_fraction.png (and face_absorbed_flux.png when the faces have optical properties), and
from OUT_DIR/srp.csv, when the run has one, srp_torque.png (the body-frame torque components and
magnitude) and srp_momentum.png (the magnitude of the angular momentum the torque accumulates in
GCRF, by the trapezoid rule as summary.json's), against hours since the start of the run.

One spacecraft: one axes, a line per panel, face group or component, its eclipse steps grey. Up to
MAX_MULTIPLES spacecraft: one axes each, sharing their axes, each grey over its own eclipses. More
(a constellation): per panel or face a heat map with a row per spacecraft, a white bar in it over
that spacecraft's eclipses, and below them the fraction of the spacecraft in eclipse. More than
MAX_LINES series in one axes (a dish's 62 face groups): a heat map with a row per series. Runs
longer than three days are drawn per day instead (daily mean and range against days, from every
step of the day; a partial day, such as the run's last lone step, as a hollow marker off the line),
where the orbit-by-orbit detail would be a solid block; the panels' per-day figures then come from
OUT_DIR/daily.csv, the daily statistics the run wrote itself (timeseries.csv is not read for them),
or from timeseries.csv for an output folder without one, and the body faces' from
OUT_DIR/faces_daily.csv likewise (faces.csv is not read for them), or from faces.csv without one.
A run of one step is drawn as bars: there is no time axis. Next to every PNG the plotted series are written as CSV (curves/shadow_area.csv,
...): the time axis, the eclipse flag of each spacecraft and one column per plotted series, so
they can be re-plotted elsewhere.
"""
import csv
import ctypes
import itertools
import math
import os
import sys
import textwrap

import matplotlib
import numpy as np
import pandas as pd

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402
from matplotlib.collections import LineCollection, PolyCollection  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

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
    minimum and maximum over every step of that day (the daily statistics of long runs), with the
    number of steps each day has, so that a partial day (the run's last lone step) is seen as one."""

    def __init__(self, fields):
        self.fields = fields
        self.stride = 1
        self.kept = []  # DataFrames: step, t_s, key, eclipse, fields (rows of the kept steps)
        self.daily = []  # DataFrames: key, day, field_{n,sum,min,max} (per chunk, merged at the end)
        self.day_rows = []  # Series: rows per (key, day), per chunk
        self.labels = []  # key id -> "spacecraft / panel" (the CSV's column names)
        self.parts = []  # key id -> ("spacecraft", "panel"): the spacecraft first, what the plots group by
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
        groups = chunk.assign(day=day).groupby(["key", "day"], sort=False)
        self.daily.append(groups[list(self.fields)].agg(["count", "sum", "min", "max"]))
        self.day_rows.append(groups.size())

    def span_h(self):
        return 0.0 if self.t_first is None else (self.t_last - self.t_first) / 3600.0

    def lines(self, field):
        """{key id: (t_h, values)} at the kept steps, in first-seen order. A value missing at some
        steps stays NaN there (a gap in the line, not a jump across it); a key without any value is
        left out (and every key for a field the CSV does not have: an older run's faces.csv)."""
        if not self.kept or field not in self.fields:
            return {}
        rows = pd.concat(self.kept, ignore_index=True)
        out = {}
        for key, g in rows.groupby("key", sort=True):
            if g[field].notna().any():
                out[int(key)] = (g["t_s"].to_numpy() / 3600.0, g[field].to_numpy())
        return out

    def eclipse(self):
        """{spacecraft: {t_h: not fully sunlit}} at the kept steps, each spacecraft from its own rows."""
        if not self.kept:
            return {}
        rows = pd.concat(self.kept, ignore_index=True)
        spacecraft = np.array([p[0] for p in self.parts], dtype=object)[rows["key"].to_numpy()]
        dark = rows.assign(sc=spacecraft).groupby(["sc", "t_s"], sort=True)["eclipse"].any()
        out = {}
        for (sc, t), d in dark.items():
            out.setdefault(sc, {})[t / 3600.0] = bool(d)
        return out

    def day_steps(self):
        """{day: steps in it}: every key has a row at every step, so the most rows any key has."""
        if not self.day_rows:
            return {}
        rows = pd.concat(self.day_rows).groupby(level=[0, 1]).sum()
        return {int(d): int(n) for d, n in rows.groupby(level=1).max().items()}

    def partial_days(self):
        """{day: True for a partial day}, from the days' step counts (partial_days())."""
        return partial_days(self.day_steps())

    def per_day(self, field):
        """{key id: (day centres [d], min, mean, max, values)} over every step of each day."""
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
                out[int(key)] = (days + 0.5, g["min"].to_numpy(), (g["sum"] / g["count"]).to_numpy(),
                                 g["max"].to_numpy(), g["count"].to_numpy())
        return out


class _Keys:
    """Each distinct tuple of key fields an integer id in first-seen order, its label ("sat / wing_py")
    and its parts (("sat", "wing_py"): the spacecraft first) kept once."""

    def __init__(self):
        self.ids = {}
        self.parts = []

    def add(self, parts):
        label = " / ".join(parts)
        if label not in self.ids:
            self.ids[label] = len(self.ids)
            self.parts.append(tuple(parts))
        return self.ids[label]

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
                lut[u] = keys.add([str(c.categories[c.codes.iat[first[u]]]) for c in cats])
            yield chunk, t, step, lut[inverse.reshape(-1)]


def read_series(path, key_fields, value_fields, derived=()):
    """One streaming pass over a CSV of rows in time order (several rows per time: one per key).
    `derived`: (name, columns, function) triples, each a field computed per chunk from columns of
    the CSV (a header without one of them: no such field)."""
    header = pd.read_csv(path, nrows=0).columns.tolist()
    derived = tuple(d for d in derived if all(c in header for c in d[1]))
    fields = tuple(f for f in value_fields if f in header) + tuple(name for name, _, _ in derived)
    sunlit = "sunlit_fraction" in header
    read = set(f for f in value_fields if f in header) | {c for _, cols, _ in derived for c in cols}
    read |= {"sunlit_fraction"} if sunlit else set()
    series = Series(fields)
    keys = _Keys()
    for chunk, t, step, key in stream(path, key_fields, tuple(sorted(read)), keys):
        eclipse = (chunk["sunlit_fraction"] < 1.0).to_numpy() if sunlit else np.zeros(len(t), dtype=bool)
        values = {f: chunk[f].to_numpy() for f in fields if f in chunk}
        values.update({name: function(chunk) for name, _, function in derived})
        series.add(pd.DataFrame({"t_s": t, "key": key, "eclipse": eclipse, **values}), step)
    series.labels = keys.labels()
    series.parts = keys.parts
    return series


# daily.csv's figures (core/scenario daily_stats.hpp) for the fields the per-day curves draw: its
# columns mean_<name>, min_<name> and max_<name>, each over the day's steps that have the field.
DAILY_FIGURES = {"self_shadow_m2": "self_shadow_area_m2", "lit_area_m2": "lit_area_m2",
                 "sun_panel_incidence_deg": "sun_panel_incidence_deg", "power_w": "power_w",
                 "power_ideal_w": "power_ideal_w", "albedo_w_m2": "albedo_w_m2", "earth_ir_w_m2": "earth_ir_w_m2",
                 "temperature_c": "temperature_c"}
# faces_daily.csv's, for the body face groups' per-day curves (faces.csv's fields of the same names).
FACE_DAILY_FIGURES = {"sun_incidence_deg": "sun_incidence_deg", "lit_fraction": "lit_fraction",
                      "absorbed_flux_w_m2": "absorbed_flux_w_m2"}
DAILY_KEYS = ("day", "spacecraft", "steps", "partial_day", "first_step_t_s", "last_step_t_s")


class DailySeries:
    """A long run's panels as its daily.csv gives them (or its body face groups as faces_daily.csv
    does): per (spacecraft, panel or face) and day the mean, minimum and maximum of each field over
    every step of the day, which the run computed from its rows (a resumed or MPI run's the same),
    with the day's steps and the run's own partial_day flag. What Series gives the per-day plots,
    without reading timeseries.csv (faces.csv)."""

    def __init__(self, frame, key_field="panel", figures=DAILY_FIGURES):
        keys = _Keys()
        frame = frame.assign(key=[keys.add((sc, p)) for sc, p in zip(frame["spacecraft"], frame[key_field])])
        self.frame = frame.sort_values(["key", "day"], kind="stable")
        self.figures = figures
        self.fields = tuple(f for f, name in figures.items() if "mean_" + name in frame.columns)
        self.labels = keys.labels()
        self.parts = keys.parts
        self.stride = 1
        self.t_first = float(frame["first_step_t_s"].min())
        self.t_last = float(frame["last_step_t_s"].max())
        self.steps = int(frame[frame["key"] == 0]["steps"].sum())

    def span_h(self):
        return (self.t_last - self.t_first) / 3600.0

    def per_day(self, field):
        """{key id: (day centres [d], min, mean, max, steps)} over the days that have the field."""
        if field not in self.fields:
            return {}
        name = self.figures[field]
        out = {}
        for key, g in self.frame.groupby("key", sort=True):
            g = g[g["mean_" + name].notna()]
            if len(g):
                out[int(key)] = (g["day"].to_numpy() + 0.5, g["min_" + name].to_numpy(), g["mean_" + name].to_numpy(),
                                 g["max_" + name].to_numpy(), g["steps"].to_numpy())
        return out

    def lines(self, field):
        """{key id: (day centres, daily means)}: which keys have the field (the plots draw per_day)."""
        return {k: (v[0], v[2]) for k, v in self.per_day(field).items()}

    def day_steps(self):
        return {int(d): int(n) for d, n in self.frame.groupby("day")["steps"].max().items()}

    def partial_days(self):
        return {int(d): bool(p) for d, p in self.frame.groupby("day")["partial_day"].max().items()}

    def eclipse(self):
        return {}  # the per-day curves draw no eclipse bands


def read_daily(path, key_field="panel", figures=DAILY_FIGURES, needs="mean_lit_area_m2"):
    """daily.csv (or with key_field "face", FACE_DAILY_FIGURES and needs "mean_lit_fraction",
    faces_daily.csv) as a DailySeries, or None: no such file (a run of a day or less, or one written
    before the file existed), a daily.csv written before the per-day curves' columns were, or no
    rows (the curves then read timeseries.csv or faces.csv)."""
    if not os.path.exists(path):
        return None
    header = pd.read_csv(path, nrows=0).columns.tolist()
    if not all(c in header for c in DAILY_KEYS + (key_field, needs)):
        return None
    frame = pd.read_csv(path, dtype={"spacecraft": str, key_field: str}, keep_default_na=False, na_values=[""],
                        float_precision="round_trip")
    return DailySeries(frame, key_field, figures) if len(frame) else None


def self_shadow_m2(chunk):
    """The panel's own shadow, apart from the Earth's: where the Sun is in front of the panel and the
    spacecraft is not in full eclipse, the area the spacecraft's parts shade (in the penumbra the
    row's lit area carries the Earth's share f: the geometric lit area is lit / f); NaN elsewhere,
    where the row's shadow_area_m2 is the whole panel because no sunlight reaches it at all."""
    f = chunk["sunlit_fraction"].to_numpy()
    incidence = chunk["sun_panel_incidence_deg"].to_numpy()
    shadow = chunk["shadow_area_m2"].to_numpy()
    lit = chunk["lit_area_m2"].to_numpy()
    out = np.full(len(f), np.nan)
    up = (f > 0.0) & (incidence < 90.0)
    sunlit = up & (f >= 1.0)
    out[sunlit] = shadow[sunlit]  # the row's own value, not recomputed: exact
    penumbra = up & (f < 1.0)
    area = shadow[penumbra] + lit[penumbra]
    out[penumbra] = np.clip(area - lit[penumbra] / f[penumbra], 0.0, area)
    return out


SELF_SHADOW = ("self_shadow_m2", ("sunlit_fraction", "sun_panel_incidence_deg", "shadow_area_m2", "lit_area_m2"),
               self_shadow_m2)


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
    torque.parts = [()] * (n_parts * len(first_id))
    for k, first in first_id.items():
        for p in range(n_parts):
            torque.labels[first + p] = f"{labels[k]} / {names[p]}"
            torque.parts[first + p] = (labels[k], names[p])
    momentum.labels = labels
    momentum.parts = [(sc, "|H|") for sc in labels]
    return torque, momentum


def eclipse_bands(eclipse):
    """[(x0, x1)] [h] of the eclipse steps of {t_h: dark}: each step stands for the half step either
    side of it, so a band runs from half a step before its first dark step to half a step before
    the first sunlit one (or half a step beyond the last step, for a run that ends in eclipse)."""
    times = sorted(eclipse)
    if len(times) < 2:
        return []
    half = (times[1] - times[0]) / 2.0
    bands, start = [], None
    for t in times + [None]:
        dark = t is not None and eclipse[t]
        if dark and start is None:
            start = t
        if not dark and start is not None:
            end = t if t is not None else times[-1] + 2.0 * half
            bands.append((start - half, end - half))
            start = None
    return bands


def shade_eclipses(ax, eclipse):
    """Grey bands over the eclipse steps, all in one PolyCollection: a year in a low orbit has
    thousands of eclipses, and one axvspan artist per band made the plots slow and memory-hungry."""
    bands = [[(x0, 0.0), (x1, 0.0), (x1, 1.0), (x0, 1.0)] for x0, x1 in eclipse_bands(eclipse)]
    if bands:
        # autolim=False: the bands span the axes' height (0 to 1 in axes units), which must not
        # stretch the data limits to 1 (a torque of 1e-7 N m was drawn as a flat line at 0).
        ax.add_collection(PolyCollection(bands, transform=ax.get_xaxis_transform(), facecolor=ECLIPSE_GREY,
                                         edgecolor="none", zorder=0, label="eclipse"), autolim=False)


# Identical curves (two mirrored wings, every panel at 0 W in eclipse) would hide each other in one
# style: each series gets its own line style and marker, markers staggered along the line, and a
# colour of its own up to 20 series (a colour map beyond), so no two series look alike.
LINE_STYLES = ("-", "--", "-.", (0, (1, 1)))
MARKERS = ("o", "s", "^", "v", "D", "x", "+", "P", "*", "<", ">")
ECLIPSE_GREY = "0.85"
# Up to this many spacecraft are drawn one axes each (small multiples, shared axes, each shaded by
# its own eclipses); more (a constellation) are summarised: per panel, face or component the mean
# over the spacecraft as a line, their minimum to maximum as a band, and below it the fraction of
# the spacecraft in eclipse.
MAX_MULTIPLES = 6
# More series than this in one axes (a dish of 62 face groups) are drawn as a heat map, one row
# each, instead of lines no legend can tell apart. With the legend's few other entries (eclipse,
# band, partial days, the dotted companion) a legend then never has more than 20 entries.
MAX_LINES = 16
# Axes count as they are labelled: no "+3.561e1" offset and no "1e-7" multiplier beside the ticks
# (SI-prefixed axes have their own formatter).
matplotlib.rcParams["axes.formatter.useoffset"] = False
matplotlib.rcParams["axes.formatter.limits"] = (-9, 9)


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
    """The values of each (t, y) series on the union time axis `times` (NaN where absent)."""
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


class Track:
    """One drawn series: its name (in the legend, or a heat map's row label), x and y, for a long run
    the daily minimum and maximum as a band and which days are `partial` (drawn as hollow markers,
    not joined to the line), a dotted `companion` (x, y) in its colour, and for a heat map's row of
    its own spacecraft that spacecraft's eclipses {t_h: dark}."""

    def __init__(self, name, x, y, lo=None, hi=None, partial=None, companion=None, eclipse=None):
        self.name, self.x, self.y, self.lo, self.hi = name, np.asarray(x), np.asarray(y), lo, hi
        self.partial = np.zeros(len(self.x), dtype=bool) if partial is None else np.asarray(partial, dtype=bool)
        self.companion = companion
        self.eclipse = eclipse or {}

    def values(self):
        """Every value the track draws (for the axis's SI prefix and the heat map's range)."""
        parts = [self.y] + [v for v in (self.lo, self.hi) if v is not None]
        if self.companion is not None:
            parts.append(np.asarray(self.companion[1]))
        return np.concatenate(parts)


class Pane:
    """One axes of a figure: a title (its spacecraft, or its panel in a summary), its tracks, and
    the eclipses {t_h: dark} of the spacecraft it shows (none when its rows have their own)."""

    def __init__(self, title, tracks, eclipse=None):
        self.title, self.tracks, self.eclipse = title, tracks, eclipse or {}


def sub_name(parts):
    """What a series is within its spacecraft: the panel, face or component."""
    return " / ".join(parts[1:]) if len(parts) > 1 else parts[0]


def by_spacecraft(keys, parts):
    """{spacecraft: [key id, ...]} in first-seen order."""
    out = {}
    for k in keys:
        out.setdefault(parts[k][0], []).append(k)
    return out


def partial_days(day_steps):
    """{day: True for a partial day}: fewer steps than a whole day has (the most any day of the run
    has, less one for a step that does not divide the day evenly): the run's last lone step is one."""
    full = max(day_steps.values(), default=0)
    return {d: n < full - 1 for d, n in day_steps.items()}


def plot(out_png, title, ylabel, data, field, eclipse, companion=None, companion_label="", unit=None,
         min_span=None, heat_range=(None, None), cmap="viridis", note=""):
    """The curve of `field` for every key of `data`, written as `out_png` and, next to it, its CSV.

    One spacecraft: one axes, a line per key, its eclipses ({spacecraft: {t_h: dark}}) in grey. Up
    to MAX_MULTIPLES spacecraft: one axes each (shared axes), each shaded by its own eclipses. More
    (a constellation): per panel, face or component a heat map with one row per spacecraft, each
    row marked over its own eclipses, and below them the fraction of the spacecraft in eclipse.
    More than MAX_LINES series in an axes: a heat map too. Runs over LONG_RUN_H hours: per-day
    mean, minimum and maximum from every step, partial days marked; a one-step run: bars.
    `companion` (another field, same keys) adds a dotted line in the same colour. `unit` (an SI
    unit, "N m"): the axis is labelled `ylabel [<prefix><unit>]` with the prefix that suits the
    largest value, and the CSV's columns say the unit, whose values stay unprefixed. `min_span`:
    the least range the value axis shows (an angle that changes by 0.004 deg is drawn flat, not as
    a wave); `heat_range`, `cmap`: a heat map's colour scale; `note`: a second title line."""
    lines = data.lines(field)
    if not lines:
        return
    extra = data.lines(companion) if companion else {}
    out_csv = os.path.splitext(out_png)[0] + ".csv"
    name = os.path.splitext(os.path.basename(out_png))[0]
    csv_unit = f" [{unit}]" if unit else ""
    if data.steps == 1:
        fig, ax = plt.subplots(figsize=(10, 4), dpi=110, layout="constrained")
        fig.set_label(name)
        draw_single_instant(ax, title, data, lines, extra, companion_label, out_csv, csv_unit)
        ax.set_ylabel(ylabel + csv_unit)
        ax.grid(True, alpha=0.3)
        fig.savefig(out_png)
        plt.close(fig)
        return
    long_run = data.span_h() > LONG_RUN_H
    groups = by_spacecraft(lines, data.parts)
    summary = len(groups) > MAX_MULTIPLES
    days, cdays, day_steps, partial = {}, {}, {}, {}
    if long_run:
        days, cdays = data.per_day(field), data.per_day(companion) if companion else {}
        day_steps = data.day_steps()
        partial = data.partial_days()

    def track(k, label):
        sc = data.parts[k][0]
        if long_run:
            d, lo, mean, hi, _ = days[k]
            comp = None
            if k in cdays:  # its daily mean, partial days left out as the line's are
                cd, cmean = cdays[k][0], cdays[k][2]
                comp = (cd, np.where([partial[int(math.floor(v))] for v in cd], np.nan, cmean))
            return Track(label, d, mean, lo, hi, [partial[int(math.floor(v))] for v in d], comp)
        t, y = lines[k]
        return Track(label, t, y, companion=extra.get(k), eclipse=eclipse.get(sc, {}))

    fraction = None
    if summary:
        rows = {}
        for k in lines:
            rows.setdefault(sub_name(data.parts[k]), []).append(track(k, data.parts[k][0]))
        panes = [Pane(sub, tracks) for sub, tracks in rows.items()]
        if not long_run:
            fraction = eclipse_fraction(eclipse, list(groups), sorted({v for t, _ in lines.values() for v in t}))
    else:
        panes = [Pane(sc, [track(k, sub_name(data.parts[k])) for k in keys], None if long_run else eclipse.get(sc))
                 for sc, keys in groups.items()]
    names = list(dict.fromkeys(tr.name for p in panes for tr in p.tracks))
    heat = summary or len(names) > MAX_LINES
    has_companion = any(tr.companion is not None for p in panes for tr in p.tracks)
    styles = dict(zip(names, series_styles(len(names), LINE_STYLES[:3] if has_companion else LINE_STYLES)))

    fig, axes, fraction_ax = figure_for(panes, heat, fraction is not None)
    fig.set_label(name)
    values = np.concatenate([tr.values() for p in panes for tr in p.tracks])
    scale = 1.0
    if unit:
        # The largest value drawn picks the prefix: a long run's daily ranges, else the kept steps.
        scale, prefix = si_prefix(float(np.nanmax(np.abs(values), initial=0.0)))
        ylabel = f"{ylabel} [{prefix}{unit}]"
    prefixed = matplotlib.ticker.FuncFormatter(lambda v, _: f"{v / scale:g}")
    if heat:
        finite = values[np.isfinite(values)]
        lo = heat_range[0] if heat_range[0] is not None else (float(finite.min()) if len(finite) else 0.0)
        hi = heat_range[1] if heat_range[1] is not None else (float(finite.max()) if len(finite) else 1.0)
        for ax, pane in zip(axes, panes):
            mesh = draw_heat(ax, pane, cmap, lo, max(hi, lo + 1e-12), len(panes) > 1 or summary)
        bar = fig.colorbar(mesh, ax=axes, fraction=0.04, pad=0.01, aspect=30)
        bar.set_label(ylabel + (" (daily mean)" if long_run else ""))
        if scale != 1.0:
            bar.ax.yaxis.set_major_formatter(prefixed)
    else:
        for ax, pane in zip(axes, panes):
            draw_tracks(ax, pane, styles, len(panes) > 1)
            ax.set_ylabel(ylabel)
            ax.grid(True, alpha=0.3)
            if scale != 1.0:
                ax.yaxis.set_major_formatter(prefixed)
        if min_span:
            lo, hi = axes[0].get_ylim()
            if hi - lo < min_span:
                mid = 0.5 * (lo + hi)
                axes[0].set_ylim(mid - 0.5 * min_span, mid + 0.5 * min_span)
        legend(axes[0], panes, styles, companion_label, long_run, len(panes) > 1)
    if fraction is not None:
        draw_fraction(fraction_ax, *fraction)
    mark_partial_days(axes[0], day_steps, partial)
    (fraction_ax or axes[-1]).set_xlabel("time since start [d]" if long_run else "time since start [h]")
    notes = [note] if note else []
    if long_run:
        notes.append("per day, from every step: " + ("mean" if heat else "mean (line) and range (band)"))
    if summary:
        notes.append(f"{len(groups)} spacecraft, one row each")
        if not long_run:
            notes.append("white bars: its eclipses; below: the fraction in eclipse")
    elif heat and not long_run and any(p.eclipse for p in panes):
        notes.append("white bars: Earth eclipse")
    what = title + (f": {panes[0].title}" if len(panes) == 1 and not summary else "")
    fig.suptitle("\n".join([what] + textwrap.wrap("; ".join(notes), 110)), fontsize=11)

    if long_run:
        write_per_day_csv(out_csv, data, days, cdays, lines, companion_label, day_steps, partial, csv_unit)
    else:
        write_lines_csv(out_csv, data, lines, extra, companion_label, eclipse, groups, csv_unit, fraction)
    fig.savefig(out_png)
    plt.close(fig)


def eclipse_fraction(eclipse, spacecraft, times):
    """(t_h, fraction of `spacecraft` in eclipse at each time) from {spacecraft: {t_h: dark}}."""
    frac = []
    for t in times:
        flags = [eclipse[sc][t] for sc in spacecraft if t in eclipse.get(sc, {})]
        frac.append(sum(flags) / len(flags) if flags else math.nan)
    return np.asarray(times), np.asarray(frac)


# A heat map row is 11 px (0.1 in at 110 dpi), room for its 7 pt label, up to this many rows; more
# rows share this height and label every k-th row.
HEAT_ROW_IN = 0.1
HEAT_ROWS_FULL = 80


def heat_row_height(rows):
    return HEAT_ROW_IN if rows <= HEAT_ROWS_FULL else HEAT_ROW_IN * HEAT_ROWS_FULL / rows


def figure_for(panes, heat, fraction):
    """The figure and its axes: one per pane (shared x; shared y for lines), a strip below for the
    eclipse fraction. Heights follow the content, so a heat map's rows stay readable."""
    heights = []
    for p in panes:
        if heat:
            heights.append(max(0.9, heat_row_height(len(p.tracks)) * len(p.tracks) + 0.3))
        else:
            heights.append(3.0 if len(panes) == 1 else 1.9)
    if fraction:
        heights.append(0.9)
    fig = plt.figure(figsize=(10, sum(heights) + 1.1), dpi=110, layout="constrained")
    grid = fig.add_gridspec(len(heights), 1, height_ratios=heights)
    axes = [fig.add_subplot(grid[0])]
    for i in range(1, len(panes)):
        axes.append(fig.add_subplot(grid[i], sharex=axes[0], sharey=None if heat else axes[0]))
    fraction_ax = fig.add_subplot(grid[len(panes)], sharex=axes[0]) if fraction else None
    for ax in axes[:-1] + ([axes[-1]] if fraction else []):
        ax.tick_params(labelbottom=False)
    return fig, axes, fraction_ax


def draw_tracks(ax, pane, styles, titled):
    shade_eclipses(ax, pane.eclipse)
    names = list(styles)
    for tr in pane.tracks:
        colour, ls, marker = styles[tr.name]
        idx = names.index(tr.name)
        ax.plot(tr.x, np.where(tr.partial, np.nan, tr.y), lw=1.3, ls=ls, color=colour, marker=marker, ms=4,
                markevery=staggered(len(tr.x), idx, len(names)), label=tr.name)
        if tr.lo is not None:
            ax.fill_between(tr.x, np.where(tr.partial, np.nan, tr.lo), np.where(tr.partial, np.nan, tr.hi),
                            color=colour, alpha=0.15, lw=0)
        if tr.partial.any():
            p = tr.partial
            lo = tr.lo[p] if tr.lo is not None else tr.y[p]
            hi = tr.hi[p] if tr.hi is not None else tr.y[p]
            ax.errorbar(tr.x[p], tr.y[p], yerr=[tr.y[p] - lo, hi - tr.y[p]], ls="none", marker=marker, ms=6,
                        mfc="none", color=colour, capsize=3, lw=1.0)
        if tr.companion is not None:
            ax.plot(tr.companion[0], tr.companion[1], lw=1.0, ls=":", color=colour, label=tr.name + " (dotted)")
    if titled:
        ax.set_title(pane.title, fontsize=9, loc="left")


def centre_edges(x):
    """Cell edges around centres `x` (increasing): midway between neighbours, half a spacing out."""
    x = np.asarray(x, dtype=float)
    if len(x) == 1:
        return np.array([x[0] - 0.5, x[0] + 0.5])
    mid = 0.5 * (x[1:] + x[:-1])
    return np.concatenate(([x[0] - (mid[0] - x[0])], mid, [x[-1] + (x[-1] - mid[-1])]))


def draw_heat(ax, pane, cmap, lo, hi, titled):
    """One row per track, time across, the value as colour (no value: mid grey); eclipses marked in
    every row (the pane's spacecraft's) or in each row its own (a summary's spacecraft)."""
    n = len(pane.tracks)
    x = sorted({v for tr in pane.tracks for v in tr.x})
    z = np.ma.masked_invalid(np.vstack(aligned(x, [(tr.x, tr.y) for tr in pane.tracks])))
    colours = plt.get_cmap(cmap).copy()
    colours.set_bad("0.5")
    mesh = ax.pcolormesh(centre_edges(x), np.arange(n + 1), z, cmap=colours, vmin=lo, vmax=hi, shading="flat")
    ax.set_ylim(n, 0)
    every = max(1, math.ceil(HEAT_ROW_IN / heat_row_height(n)))
    ax.set_yticks(np.arange(0, n, every) + 0.5, [tr.name for tr in pane.tracks][::every], fontsize=7)
    ax.tick_params(axis="y", length=0)
    # 2 pt of an 11 px row (0.1 in = 7.2 pt), thinner in proportion where rows are thinner.
    width = 2.0 * heat_row_height(n) / HEAT_ROW_IN
    mark_row_eclipses(ax, [(pane.eclipse or tr.eclipse, i) for i, tr in enumerate(pane.tracks)], width)
    if titled:
        ax.set_title(pane.title, fontsize=9, loc="left")
    return mesh


def mark_row_eclipses(ax, rows, width_pt):
    """A white bar along the top of each (eclipse {t_h: dark}, row) row of a heat map over its
    eclipse steps: it marks the eclipse and leaves the row's colour readable. All segments in one
    LineCollection (hatching the cells took seconds to draw for a constellation)."""
    segments = [[(x0, row + 0.22), (x1, row + 0.22)] for eclipse, row in rows for x0, x1 in eclipse_bands(eclipse)]
    if segments:
        ax.add_collection(LineCollection(segments, colors="white", linewidths=width_pt, zorder=3, label="eclipse",
                                         capstyle="butt"), autolim=False)


def draw_fraction(ax, t, frac):
    ax.fill_between(t, 0.0, frac, step="mid", color="0.55", lw=0)
    ax.set_ylim(0.0, 1.0)
    ax.set_yticks([0.0, 0.5, 1.0])
    ax.set_ylabel("in eclipse")
    ax.grid(True, alpha=0.3)


def legend(ax, panes, styles, companion_label, long_run, several):
    """One legend for the figure, right of the top axes: each series name once (a panel has the
    same style in every spacecraft's axes), then what the grey, the bands, hollow markers and
    dotted lines mean where the figure has them."""
    handles = [Line2D([], [], color=c, ls=ls, marker=m, ms=4, lw=1.3, label=name)
               for name, (c, ls, m) in styles.items()]
    tracks = [tr for p in panes for tr in p.tracks]
    if any(eclipse_bands(p.eclipse) for p in panes):
        handles.append(Patch(facecolor=ECLIPSE_GREY, label="Earth eclipse" + (" (each its own)" if several else "")))
    if long_run and any(tr.lo is not None for tr in tracks):
        handles.append(Patch(facecolor="0.5", alpha=0.3, label="band: daily min to max"))
    if any(tr.partial.any() for tr in tracks):
        handles.append(Line2D([], [], ls="none", marker="o", mfc="none", color="0.3", label="hollow: partial day"))
    if any(tr.companion is not None for tr in tracks):
        handles.append(Line2D([], [], ls=":", color="0.3", lw=1.0, label="dotted: " + companion_label.strip(" ()")))
    ax.legend(handles=handles, fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)


def mark_partial_days(ax, day_steps, partial):
    """Above the top axes, at each partial day ({day: partial}): how many steps it has, of a whole day's."""
    full = max(day_steps.values(), default=0)
    for day, is_partial in sorted(partial.items()):
        if is_partial:
            ax.annotate(f"partial day: {day_steps[day]} of {full} steps", xy=(day + 0.5, 1.0),
                        xycoords=("data", "axes fraction"), xytext=(0, 2), textcoords="offset points", ha="center",
                        va="bottom", fontsize=7, color="0.3")


def write_lines_csv(out_csv, data, lines, extra, companion_label, eclipse, groups, csv_unit, fraction=None):
    """t_h, the eclipse flag of each spacecraft ("eclipse" for one, "eclipse <spacecraft>" for
    several, and first the fraction in eclipse for a summary), one column per series (its companion
    beside it), named by their full labels ("sat / wing_py")."""
    times = sorted({v for t, _ in lines.values() for v in t})
    header, cols = [], []
    for k in lines:
        header.append(data.labels[k] + csv_unit)
        cols.append(lines[k])
        if k in extra:
            header.append(data.labels[k] + companion_label + csv_unit)
            cols.append(extra[k])
    spacecraft = list(groups)
    dark_header = ["eclipse"] if len(spacecraft) == 1 else [f"eclipse {sc}" for sc in spacecraft]
    # A spacecraft without panels has no eclipse flag in any row: its column is empty, not "sunlit".
    dark = [[int(eclipse[sc].get(t, False)) for t in times] if sc in eclipse else [math.nan] * len(times)
            for sc in spacecraft]
    if fraction is not None:
        dark_header.insert(0, "eclipse fraction")
        dark.insert(0, aligned(times, [fraction])[0])
    write_csv(out_csv, ["t_h"] + dark_header + header, [times] + dark + aligned(times, cols))


def write_per_day_csv(out_csv, data, days, cdays, lines, companion_label, day_steps, partial, csv_unit):
    """t_d (day centre), steps (in that day), complete (0: a partial day), per series mean, min, max."""
    all_days = sorted({d for v in days.values() for d in v[0]})
    header, columns = [], []
    for k in lines:
        for by, suffix in ((days, ""), (cdays, companion_label)):
            if k not in by:
                continue
            d, lo, mean, hi, _ = by[k]
            label = data.labels[k] + suffix + csv_unit
            header += [label + " mean", label + " min", label + " max"]
            columns += aligned(all_days, [(d, mean), (d, lo), (d, hi)])
    day = [int(math.floor(d)) for d in all_days]
    write_csv(out_csv, ["t_d", "steps", "complete"] + header,
              [all_days, [day_steps.get(d, 0) for d in day], [int(not partial.get(d, False)) for d in day]] + columns)


def draw_single_instant(ax, title, data, lines, extra, companion_label, out_csv, csv_unit=""):
    """A run of one step: one bar per series, no time axis to draw a line on."""
    names = []
    for k in lines:
        names.append((data.labels[k], lines[k]))
        if k in extra:
            names.append((data.labels[k] + companion_label, extra[k]))
    t_h = float(next(iter(lines.values()))[0][0])
    values = [float(y[0]) for _, (_, y) in names]
    styles = series_styles(len(lines))
    colours, hatches, i = [], [], -1
    for k in lines:
        i += 1
        colours.append(styles[i][0])
        hatches.append("")
        if k in extra:
            colours.append(styles[i][0])
            hatches.append("//")
    x = np.arange(len(names))
    ax.bar(x, values, color=colours, hatch=hatches, edgecolor="0.2")
    ax.set_xticks(x, [label for label, _ in names], rotation=30 if len(names) > 4 else 0, ha="right"
                  if len(names) > 4 else "center", fontsize=8 if len(names) <= 20 else 6)
    ax.set_title(f"{title} - single instant (t = {t_h:g} h)")
    write_csv(out_csv, ["t_h"] + [label + csv_unit for label, _ in names], [[t_h]] + [[v] for v in values])


# Every curve main() may draw, each as NAME.png and NAME.csv in OUT_DIR/curves.
CURVES = ("shadow_area", "lit_area", "sun_body_incidence", "sun_panel_incidence", "power", "earth_light",
          "panel_temperature", "state_of_charge", "face_lit_fraction", "face_absorbed_flux", "srp_torque",
          "srp_momentum")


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
    panel_fields = ("lit_area_m2", "sun_panel_incidence_deg", "power_w", "power_ideal_w", "albedo_w_m2",
                    "earth_ir_w_m2", "temperature_c")
    # A long run's panels are drawn per day from the daily.csv the run wrote: its figures over every
    # step, without streaming the whole timeseries.csv (a year's is ~0.5 GB).
    panels = read_daily(os.path.join(out, "daily.csv"))
    if panels is None or panels.span_h() <= LONG_RUN_H:
        panels = read_series(os.path.join(out, "timeseries.csv"), ("spacecraft", "panel"), panel_fields,
                             derived=(SELF_SHADOW,))
    # The body faces likewise from faces_daily.csv (a year's faces.csv is ~0.5 GB too).
    faces = read_daily(os.path.join(out, "faces_daily.csv"), "face", FACE_DAILY_FIGURES, "mean_lit_fraction")
    if faces is None or faces.span_h() <= LONG_RUN_H:
        faces = read_series(os.path.join(out, "faces.csv"), ("spacecraft", "face"),
                            ("sun_incidence_deg", "lit_fraction", "absorbed_flux_w_m2"))
    # The face rows carry no eclipse flag: every plot is shaded from the panels' rows, each
    # spacecraft by its own.
    eclipse = panels.eclipse()
    path = lambda name: os.path.join(curves, name + ".png")  # noqa: E731
    # The shadow the spacecraft casts on its own panels, apart from the Earth's: drawn only where
    # the Sun is in front of the panel and outside eclipse (where the whole panel is dark for
    # another reason), so eclipse is the grey band, never a jump to "all shadow".
    plot(path("shadow_area"), "Self-shadow area", "self-shadow area [m$^2$]", panels, "self_shadow_m2", eclipse,
         note="the Sun in front of the panel, outside eclipse (gaps: the Sun behind it)")
    plot(path("lit_area"), "Illuminated area", "lit area [m$^2$]", panels, "lit_area_m2", eclipse)
    plot(path("sun_body_incidence"), "Sun-body incidence", "incidence [deg]", faces, "sun_incidence_deg", eclipse,
         min_span=1.0, heat_range=(0.0, 180.0), cmap="twilight_shifted")
    plot(path("sun_panel_incidence"), "Sun-panel incidence", "incidence [deg]", panels, "sun_panel_incidence_deg",
         eclipse, min_span=1.0, heat_range=(0.0, 180.0), cmap="twilight_shifted")
    # Electrical power (panels with an "electrical" layout): solid at the operating point, dotted
    # with the lit area spread evenly, so the gap is the mismatch loss that the lit area hides.
    if "power_w" in panels.fields:  # plot() draws nothing when the column is empty throughout
        plot(path("power"), "Electrical power", "power [W]", panels, "power_w", eclipse,
             companion="power_ideal_w", companion_label=" (lit area spread evenly)", heat_range=(0.0, None))
    # The Earth's light on the panels' fronts (a run with earth_radiation): the albedo solid, the
    # infrared dotted; and the plates' temperature (panels with a "thermal" key). A run without
    # those keys has no such columns, and plot() draws nothing for a column it lacks.
    plot(path("earth_light"), "Earth albedo on the panel fronts", "irradiance [W/m$^2$]", panels, "albedo_w_m2",
         eclipse, companion="earth_ir_w_m2", companion_label=" (Earth infrared)", heat_range=(0.0, None))
    plot(path("panel_temperature"), "Panel temperature", "temperature [$^\\circ$C]", panels, "temperature_c",
         eclipse, min_span=1.0, cmap="coolwarm")
    # The battery's state of charge at the end of each step (spacecraft with a power_system).
    budget_csv = os.path.join(out, "power_budget.csv")
    if os.path.exists(budget_csv):
        budget = read_series(budget_csv, ("spacecraft",), ("soc",))
        plot(path("state_of_charge"), "Battery state of charge", "state of charge", budget, "soc", eclipse,
             min_span=0.01, heat_range=(0.0, 1.0))
    # The body faces' own light (issue 18): where sensors and radiators go. Faces without optical
    # properties have no absorbed flux, and plot() draws nothing for a column empty throughout.
    plot(path("face_lit_fraction"), "Lit fraction of the body faces", "lit fraction", faces, "lit_fraction", eclipse,
         heat_range=(0.0, 1.0))
    plot(path("face_absorbed_flux"), "Absorbed solar flux on the body faces", "absorbed flux [W/m$^2$]", faces,
         "absorbed_flux_w_m2", eclipse, heat_range=(0.0, None), cmap="inferno")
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
