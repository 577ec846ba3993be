"""Umbra from Python: sunlight and self-shadow on spacecraft solar panels.

The same engine as the `umbra` command line, in-process::

    import umbra
    scn = umbra.Scenario.default()              # or .from_file(path), .from_json(str | dict)
    snap = scn.snapshot(at="2026-03-20T06:00:00Z")
    snap.panels[0].lit_fraction, snap.panels[0].cells   # cells: numpy (N, M), no copy
    run = scn.run()                             # the whole time series
    run.timeseries                              # pandas.DataFrame of timeseries.csv
    run.write("umbra-out")                      # the files `umbra run` writes, byte for byte

Conventions (as in scenario files): SI units (m, m^2, s, W), angles in degrees, times in UTC.
Vectors named `*_body` are in the spacecraft's body frame, `*_gcrf` in the Geocentric Celestial
Reference Frame (Earth-centred inertial).

Every solve and run releases the GIL, so Python threads solve in parallel; Ctrl-C stops a long run
after the batch of steps in hand. Bad input raises `umbra.InputError` (a ValueError) whose text
is the CLI's message, key path included.
"""

from __future__ import annotations

import datetime as _dt
import json as _json
import numbers as _numbers
import os as _os
import shutil as _shutil
import tempfile as _tempfile
import warnings as _warnings
import weakref as _weakref

from . import _umbra
from ._progress import ProgressBar as _ProgressBar
from ._umbra import (
    Comparison,
    InputError,
    InternalError,
    OutputError,
    Panel,
    PanelComparison,
    Snapshot,
    StepIterator,
)

__version__ = _umbra.__version__  # the version the extension was built as (CMakeLists.txt)

__all__ = [
    "Comparison",
    "InputError",
    "InternalError",
    "OutputError",
    "Panel",
    "PanelComparison",
    "Run",
    "Scenario",
    "Snapshot",
    "StepIterator",
    "UmbraWarning",
    "default_scenario_json",
]


class UmbraWarning(UserWarning):
    """A non-fatal finding about a scenario (the CLI's `warning:` lines), e.g. dropped degenerate triangles."""


def default_scenario_json() -> str:
    """The embedded default scenario as JSON text (what `umbra scenario --print-default` prints)."""
    return _umbra.ScenarioCore.default().text


def _instant(at, function):
    """`at` as the text the library's instant rule reads (the CLI's --at): ISO-8601 UTC, or seconds
    since the scenario's epoch; None for none. The rule itself (the run's span, no instant for a
    fixed Sun) is the library's, so Python refuses what the CLI and the service refuse."""
    if at is None:
        return None
    if isinstance(at, str):
        return at
    if isinstance(at, _dt.datetime):
        if at.tzinfo is None:
            at = at.replace(tzinfo=_dt.timezone.utc)
        at = at.astimezone(_dt.timezone.utc)
        return at.strftime("%Y-%m-%dT%H:%M:%S.%fZ")
    if isinstance(at, _dt.timedelta):
        return repr(at.total_seconds())
    if isinstance(at, _numbers.Real) and not isinstance(at, bool):
        try:
            return repr(float(at))  # the shortest text that reads back as the same double
        except OverflowError:
            _umbra._raise_input_error(f"{function}()", "at", f"{at} seconds does not fit in a double")
    try:
        import numpy as np

        if isinstance(at, np.datetime64):
            return str(np.datetime_as_string(at.astype("datetime64[us]"), unit="us")) + "Z"
    except ImportError:  # pragma: no cover
        pass
    raise TypeError(
        f"{function}(): at must be None, an ISO-8601 UTC string, a datetime, or seconds since the "
        f"scenario's start, not {type(at).__name__}"
    )


def _progress_callback(progress, title, function):
    """(callback, bar) for a progress argument: False or None, no callback; True, a bar titled
    `title` (to be closed by the caller); a callable, itself."""
    if progress is True:
        bar = _ProgressBar(title)
        return bar, bar
    if callable(progress):
        return progress, None
    if progress not in (False, None):
        raise TypeError(f"{function}(): progress must be True, False or a callable(fraction)")
    return None, None


def _core_property(attribute, doc):
    """A read-only property that is the core object's `attribute`."""
    return property(lambda self: getattr(self._core, attribute), doc=doc)


class Scenario:
    """A parsed and validated scenario: spacecraft (body and panels), orbit, attitude, Sun, span.

    Build one with `Scenario.default()`, `Scenario.from_file(path)` or `Scenario.from_json(text or
    dict)`; docs/scenario.md describes the scenario file format. A Scenario is immutable and
    may be shared by threads: snapshot(), compare(), run() and steps() can run concurrently on it.

    Non-fatal findings are issued as `UmbraWarning` when the scenario is read and kept in
    `warnings`.
    """

    __slots__ = ("_core", "__weakref__")

    def __init__(self, core):
        """Use Scenario.default(), Scenario.from_file() or Scenario.from_json()."""
        if not isinstance(core, _umbra.ScenarioCore):
            raise TypeError("use Scenario.default(), Scenario.from_file(path) or Scenario.from_json(data)")
        self._core = core
        for w in core.warnings:
            _warnings.warn(f"{core.source}: {w}", UmbraWarning, stacklevel=3)

    # ----------------------------------------------------------------------------- construction

    @classmethod
    def default(cls) -> Scenario:
        """The embedded default scenario (the CLI's when no SCENARIO is given).

        A 1 x 1 x 1.5 m box bus in a 500 km sun-synchronous orbit, nadir-pointing, with two
        2 m x 1 m wings tracking the Sun about the body y axis, over one orbit.
        """
        return cls(_umbra.ScenarioCore.default())

    @classmethod
    def from_file(cls, path) -> Scenario:
        """Reads a scenario JSON file (str or os.PathLike).

        Files the scenario names (meshes, TLEs, CCSDS ephemerides) resolve against the file's
        folder, as with the CLI. The path as given is the scenario's `source` (in messages and in
        summary.json). Raises InputError for a missing or invalid file.
        """
        return cls(_umbra.ScenarioCore.from_file(_os.fspath(path)))

    @classmethod
    def from_json(cls, data, *, base_dir=None, source=None) -> Scenario:
        """A scenario from JSON text (str or bytes) or from Python objects (a dict).

        data:     JSON text, or a dict as json.load() would return it. In a dict, numpy arrays and
                  scalars may stand for lists and numbers, e.g. a body part
                  {"type": "triangles", "vertices_m": (V, 3) float array, "faces": (F, 3) int array};
                  they are read from their buffers in C++ (no .tolist(), no json.dumps()).
        base_dir: folder that relative "file" references resolve against (default: the current
                  folder).
        source:   how messages name this input (default "<json>" for text, "<dict>" for a dict).

        Raises InputError (syntax errors with line and column, bad keys with their key path).
        """
        base = _os.fspath(base_dir) if base_dir is not None else "."
        if isinstance(data, (bytes, bytearray)):
            data = bytes(data).decode("utf-8")
        if isinstance(data, str):
            return cls(_umbra.ScenarioCore.from_text(data, source or "<json>", base))
        if isinstance(data, dict):
            return cls(_umbra.ScenarioCore.from_object(data, source or "<dict>", base))
        raise TypeError(f"from_json(): data must be JSON text or a dict, not {type(data).__name__}")

    # ------------------------------------------------------------------------------- properties

    name = _core_property("name", "The scenario's name.")

    source = _core_property(
        "source", "Where it came from: the file path as given, '<default scenario>', '<json>' or '<dict>'."
    )

    epoch = _core_property(
        "epoch_utc", "The start of the run as ISO-8601 UTC text; None for a fixed-Sun scenario without one."
    )

    duration_s = _core_property("duration_s", "Span of the run [s] (0: a single step).")

    step_s = _core_property("step_s", "Time step [s].")

    step_count = _core_property("step_count", "Number of steps: floor(duration_s / step_s) + 1.")

    method = _core_property("method", "The scenario's shadow algorithm (solver.method): 'raytrace' or 'projection'.")

    sun_model = _core_property("sun_model", "'fixed', 'paper' or 'precise'.")

    spacecraft = _core_property("spacecraft", "The spacecraft's names, in scenario order.")

    def panels(self, spacecraft=None) -> list:
        """The panels of one spacecraft (default the first) as dicts: name, area_m2, length_m,
        width_m, cells_u (M, along u), cells_v (N, along v)."""
        return self._core.panels(self._spacecraft(spacecraft, "panels"))

    warnings = _core_property("warnings", "Non-fatal findings made while reading the scenario.")

    text = _core_property("text", "The scenario's JSON text (for a dict: as serialised for the parser).")

    def to_dict(self) -> dict:
        """The scenario's JSON as Python objects (json.loads(self.text))."""
        return _json.loads(self._core.text)

    def __repr__(self) -> str:
        return (
            f"<umbra.Scenario {self.name!r} from {self.source}: {len(self.spacecraft)} spacecraft, "
            f"{self.step_count} step(s) of {self.step_s:g} s, {self.method}>"
        )

    def _spacecraft(self, spacecraft, function) -> int:
        if spacecraft is None:
            return 0
        if isinstance(spacecraft, str):
            return self._core.spacecraft_index(spacecraft)
        if isinstance(spacecraft, _numbers.Integral) and not isinstance(spacecraft, bool):
            return int(spacecraft)
        raise TypeError(f"{function}(): spacecraft must be None, a name or an index, not {type(spacecraft).__name__}")

    # ---------------------------------------------------------------------------------- solving

    def snapshot(self, at=None, method=None, cells=True, threads=None, *, spacecraft=None, step=None,
                 faces=False) -> Snapshot:
        """Solves one instant of one spacecraft (the CLI's `umbra snapshot`).

        at:         the instant: None (the scenario's start), an ISO-8601 UTC string
                    ("2026-03-20T06:00:00Z"), a datetime (naive ones are taken as UTC), or seconds
                    (int/float, or a timedelta) since the scenario's start. The CLI's --at rule
                    applies: an instant outside the run's span, or any instant of a fixed-Sun
                    scenario (it has no time), raises InputError (key_path 'at').
        method:     'raytrace' or 'projection'; None: the scenario's solver.method.
        cells:      also solve the per-cell lit fractions (Panel.cells, shape (N, M)).
        threads:    limit the solve to this many threads (tbb::global_control for the call; with
                    several calls at once the smallest limit applies to all); None: all cores.
        spacecraft: name or index (default: the first).
        step:       instead of `at`, step k of the run (0-based), with the steering the run has
                    there (rate-limited hinges replayed from the start).
        faces:      also solve every receiver (Snapshot.faces) and the SRP (Snapshot.srp), as
                    `umbra snapshot --faces`.

        Each panel's irradiance_w_m2 and, with an electrical layout, power_w are evaluated as a run
        does at a step; a thermal panel's power at its plate's equilibrium temperature
        (Panel.temperature_c), a snapshot having no history.

        Panel steering is replayed from the start as a run has it. Returns a Snapshot; its panels'
        numbers equal `umbra snapshot --cells` JSON's. The GIL is released while solving.
        """
        at = _instant(at, "snapshot")
        if step is not None:
            if isinstance(step, bool) or not isinstance(step, _numbers.Integral):
                raise TypeError(f"snapshot(): step must be an integer, not {type(step).__name__}")
            step = int(step)
        return self._core.snapshot(
            self._spacecraft(spacecraft, "snapshot"), at, step, method, bool(cells), bool(faces), threads
        )

    def compare(self, at=None, *, samples=None, spacecraft=None, threads=None) -> Comparison:
        """Both shadow algorithms at one instant, each checking the other (`umbra compare`).

        at:         as for snapshot().
        samples:    k: the ray tracer's k x k rays per cell (None: the scenario's samples_per_cell).
        spacecraft: name or index (default: the first).
        threads:    as for snapshot().

        Returns a Comparison: per panel both lit fractions, their difference, the raster bound on
        it and the verdict ('ok' / 'EXCEEDS BOUND'). The GIL is released while solving.
        """
        at = _instant(at, "compare")
        return self._core.compare(
            self._spacecraft(spacecraft, "compare"), at, 0 if samples is None else int(samples), threads
        )

    def run(self, method=None, threads=None, progress=True, *, strings=False, out_dir=None) -> Run:
        """The whole time series over the scenario's span (the CLI's `umbra run`).

        method:   'raytrace' or 'projection'; None: the scenario's solver.method.
        threads:  as for snapshot(); None: all cores.
        progress: True: a progress bar on stderr; False: none; or a callable(fraction) called after
                  each batch of steps with the fraction done, in [0, 1] (an exception it raises
                  stops the run and is re-raised).
        strings:  also write strings.csv (every string's voltage, current and power per step).
        out_dir:  run into this folder (kept); default: a temporary folder, removed with the Run.

        The run is the library's run_to_files, writing timeseries.csv, faces.csv and summary.json
        exactly as `umbra run` does (not the masks, curves or report); the Run reads them back with
        pandas and json, and Run.write() copies them, so they are the CLI's bytes by construction.
        The GIL is released while the steps are solved; Ctrl-C (KeyboardInterrupt) stops the run
        after the batch of steps in hand (at most 256 steps) and is re-raised.
        """
        callback, bar = _progress_callback(progress, f"umbra run {self.name}", "run")
        temporary = out_dir is None
        directory = _tempfile.mkdtemp(prefix="umbra-run-") if temporary else _os.fspath(out_dir)
        try:
            info = self._core.run_to_dir(directory, method, threads, bool(strings), callback)
        except BaseException:
            if temporary:
                _shutil.rmtree(directory, ignore_errors=True)
            raise
        finally:
            if bar is not None:
                bar.close()
        return Run(self, directory, info, temporary)

    def srp_table(self, step_deg=5.0, method=None, threads=None, progress=False, *, spacecraft=None):
        """The SRP force and torque over attitude (the CLI's `umbra srp-table`), as a DataFrame.

        One row per Sun direction of an azimuth/elevation grid in the body frame, az -180 ... 180
        and el -90 ... 90 degrees in steps of step_deg (which must divide 180), both ends included,
        azimuth outer: the columns of srp_table.csv, azimuth_deg, elevation_deg, force_{x,y,z}
        in N per W/m^2 and torque_{x,y,z} about the centre of mass in N m per W/m^2 (multiply by the
        solar flux at the spacecraft), lit_area_m2 and cross_section_m2. Each direction is solved
        as a fixed Sun's first step with the scenario's solver, bounces and re-emission, the panels
        steered to their law's angle (docs/models.md, "The SRP attitude table").

        method, threads: as for run(). progress: False (default), True for a bar, or a
        callable(fraction). The GIL is released while the table is computed; Ctrl-C stops it after
        the batch of directions in hand and is re-raised.
        """
        import io
        import pandas as pd

        callback, bar = _progress_callback(progress, f"umbra srp-table {self.name}", "srp_table")
        try:
            text = self._core.srp_table_csv(float(step_deg), method, self._spacecraft(spacecraft, "srp_table"),
                                            threads, callback)
        finally:
            if bar is not None:
                bar.close()
        return pd.read_csv(io.StringIO(text), float_precision="round_trip")

    def steps(self, method=None, threads=None, *, cells=False, batch_steps=256) -> StepIterator:
        """The steps of the run as a stream, in bounded memory (for long runs).

        Yields one Snapshot per spacecraft per step, in time order; Snapshot.step is the step's
        index. Panels of an electrical layout carry power_w / power_ideal_w as in timeseries.csv.

        method:      as for run().
        threads:     as for snapshot(), while each batch is solved.
        cells:       keep the per-cell lit fractions (Panel.cells) of every step.
        batch_steps: steps solved in parallel at a time; memory holds one batch.

        The GIL is released while a batch is solved; Ctrl-C arrives between items.
        """
        return self._core.steps(method, bool(cells), threads, int(batch_steps))


class Run:
    """The result of Scenario.run(): the files `umbra run` writes, read back.

    Attributes: method ('raytrace' or 'projection'), steps (solved), solve_seconds (wall time of
    the solve), worst (the worst-shadowed sunlit step as a dict: step, spacecraft, panel,
    shadow_fraction, ...; None when no panel is shadowed so), directory (the folder holding the
    files; a temporary one is removed when the Run is garbage-collected).

    The tables are read lazily on first access: timeseries, faces, summary, strings.
    """

    #: What Run.write copies, when present: the files of `umbra run`.
    FILES = ("timeseries.csv", "faces.csv", "srp.csv", "summary.json", "strings.csv")

    def __init__(self, scenario, directory, info, temporary):
        self.scenario = scenario
        self.directory = directory
        self.method = info["method"]
        self.steps = info["steps_done"]
        self.solve_seconds = info["solve_seconds"]
        self.worst = info["worst"]
        self._cache = {}
        self._cleanup = _weakref.finalize(self, _shutil.rmtree, directory, True) if temporary else None

    def __repr__(self) -> str:
        return f"<umbra.Run {self.scenario.name!r}: {self.steps} steps, {self.method}, {self.solve_seconds:.3f} s>"

    def _path(self, name):
        return _os.path.join(self.directory, name)

    @property
    def timeseries(self):
        """pandas.DataFrame of timeseries.csv: exactly its columns, one row per (time, spacecraft,
        panel). time_utc is parsed to UTC datetimes (datetime64[ns, UTC]); numbers are read at full
        precision (float_precision='round_trip'); power_w / power_ideal_w are NaN for panels without
        an electrical layout; spacecraft and panel names stay strings."""
        if "timeseries" not in self._cache:
            self._cache["timeseries"] = _read_csv(
                self._path("timeseries.csv"), ("spacecraft", "panel"), ("power_w", "power_ideal_w")
            )
        return self._cache["timeseries"]

    @property
    def faces(self):
        """pandas.DataFrame of faces.csv: per body face group and step the sun-body incidence and
        the light it receives (time_utc, t_s, spacecraft, face, area_m2, sun_incidence_deg,
        lit_area_m2, lit_fraction, absorbed_flux_w_m2; the last NaN without optical properties)."""
        if "faces" not in self._cache:
            self._cache["faces"] = _read_csv(self._path("faces.csv"), ("spacecraft", "face"), ("absorbed_flux_w_m2",))
        return self._cache["faces"]

    @property
    def srp(self):
        """pandas.DataFrame of srp.csv (time_utc, t_s, spacecraft, SRP force and torque in body and
        GCRF axes, acceleration with a mass), or None when no spacecraft has an "srp" block."""
        if not _os.path.exists(self._path("srp.csv")):
            return None
        if "srp" not in self._cache:
            self._cache["srp"] = _read_csv(
                self._path("srp.csv"),
                ("spacecraft",),
                tuple(f"{q}_gcrf_{a}_{u}" for q, u in (("force", "N"), ("torque", "Nm"), ("accel", "m_s2")) for a in "xyz"),
            )
        return self._cache["srp"]

    @property
    def strings(self):
        """pandas.DataFrame of strings.csv (time_utc, t_s, spacecraft, panel, string index,
        voltage_v, current_a, power_w), or None when the run was made without strings=True."""
        if not _os.path.exists(self._path("strings.csv")):
            return None
        if "strings" not in self._cache:
            self._cache["strings"] = _read_csv(self._path("strings.csv"), ("spacecraft", "panel"), (), ("string",))
        return self._cache["strings"]

    @property
    def summary(self) -> dict:
        """summary.json's content as a dict (per spacecraft: eclipse intervals, sunlit time; per
        panel: mean/min lit fraction, lit time, energies, power)."""
        if "summary" not in self._cache:
            with open(self._path("summary.json"), encoding="utf-8") as f:
                self._cache["summary"] = _json.load(f)
        return self._cache["summary"]

    def write(self, out_dir) -> str:
        """Copies the run's files into out_dir (created if needed) and returns its path.

        The files are the ones the library wrote for this run, so timeseries.csv, faces.csv and
        summary.json are byte-identical to `umbra run`'s for the same scenario and method (except
        summary.json's run_seconds, the solve's wall time). masks/, curves/ and report.html, which
        the CLI adds, are not written.
        """
        out = _os.fspath(out_dir)
        _os.makedirs(out, exist_ok=True)
        for name in self.FILES:
            src = self._path(name)
            if _os.path.exists(src) and _os.path.abspath(src) != _os.path.abspath(_os.path.join(out, name)):
                _shutil.copyfile(src, _os.path.join(out, name))
        return out


def _read_csv(path, text_columns, optional_numbers, integer_columns=()):
    """A run's CSV with pandas: names as str, integer_columns as int64, every other column but
    time_utc as float64 (whatever its values look like), at full precision."""
    import pandas as pd

    with open(path, encoding="utf-8") as f:
        header = f.readline().rstrip("\n").split(",")
    dtype = {}
    for c in header:
        if c in text_columns:
            dtype[c] = str
        elif c in integer_columns:
            dtype[c] = "int64"
        elif c != "time_utc":
            dtype[c] = "float64"
    df = pd.read_csv(
        path,
        dtype=dtype,
        keep_default_na=False,
        na_values={c: [""] for c in optional_numbers},
        float_precision="round_trip",
    )
    if "time_utc" in df.columns:
        df["time_utc"] = _utc_times(df["time_utc"])
    return df


def _utc_times(column):
    import pandas as pd

    fmt = "%Y-%m-%dT%H:%M:%S.%fZ"
    try:
        return pd.to_datetime(column, format=fmt, utc=True)
    except ValueError:
        # A leap second (23:59:60.x), which pandas cannot hold: shown as 23:59:59.999999999.
        fixed = column.str.replace(r"T23:59:60\.\d+Z$", "T23:59:59.999999999Z", regex=True)
        return pd.to_datetime(fixed, format=fmt, utc=True)
