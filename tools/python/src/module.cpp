// _umbra: the compiled half of the Python module `umbra`. It wraps the run API of umbra::scenario
// (scenario.hpp, run.hpp, simulation.hpp) and re-implements none of it; the pure-Python package
// (tools/python/umbra/__init__.py) adds the argument conventions (datetimes, progress bars) and
// reads the run's files into pandas.
//
// Rules kept throughout:
//   - the GIL is released around every parse, solve and run, so Python threads solve in parallel;
//   - a long run checks for Ctrl-C (PyErr_CheckSignals, with the GIL taken back briefly) after
//     every batch of steps and cancels the run through RunOptions::cancel;
//   - per-cell results are handed out as read-only numpy views on the solver's buffer, kept alive
//     by a capsule that owns a reference to the solved instant (no copy of a 1000 x 1000 panel);
//   - umbra::InputError becomes umbra.InputError (a ValueError) carrying the key path.

#include "convert.hpp"

#include "umbra/model/error.hpp"
#include "umbra/model/text_file.hpp"
#include "umbra/scenario/run.hpp"
#include "umbra/scenario/scenario.hpp"
#include "umbra/scenario/simulation.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <tbb/global_control.h>

#include <atomic>
#include <chrono>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace py = pybind11;

namespace umbra::python {

namespace {

// ---------------------------------------------------------------------------------------------
// Errors

// The Python exception types, created at import (module-lifetime statics, as pybind11 documents).
PyObject* g_input_error = nullptr;
PyObject* g_output_error = nullptr;
PyObject* g_internal_error = nullptr;

[[noreturn]] void argument_error(const std::string& function, const std::string& argument, const std::string& message) {
  throw InputError(function + "()", argument, message);
}

// ---------------------------------------------------------------------------------------------
// Thread limit: tbb::global_control for the duration of one call.

class ThreadLimit {
 public:
  explicit ThreadLimit(const std::optional<int>& threads) {
    if (threads) control_.emplace(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(*threads));
  }

 private:
  std::optional<tbb::global_control> control_;
};

void check_threads(const std::string& function, const std::optional<int>& threads) {
  if (threads && (*threads < 1 || *threads > 1024)) {
    argument_error(function, "threads",
                   "must be an integer in 1 ... 1024 (or None: all cores), not " + std::to_string(*threads));
  }
}

std::optional<SolverMethod> method_argument(const std::string& function, const std::optional<std::string>& name) {
  if (!name) return std::nullopt;
  const auto m = parse_solver_method(*name);
  if (!m)
    argument_error(function, "method",
                   "must be \"raytrace\" or \"projection\" (or None: the scenario's), not \"" + *name + "\"");
  return m;
}

// ---------------------------------------------------------------------------------------------
// The scenario

struct ScenarioCore {
  std::shared_ptr<const Scenario> scenario;
  std::string text;  ///< the JSON text it was parsed from: what the run's fingerprint covers

  const Scenario& s() const { return *scenario; }

  size_t spacecraft_argument(const std::string& function, long long index) const {
    if (index < 0 || index >= static_cast<long long>(s().spacecraft.size())) {
      argument_error(function, "spacecraft",
                     "no spacecraft number " + std::to_string(index) + " (the scenario has " +
                         std::to_string(s().spacecraft.size()) + ")");
    }
    return static_cast<size_t>(index);
  }

  /// The instant of an `at` argument: ISO-8601 UTC text or seconds since the scenario's start.
  std::optional<Epoch> instant(const std::string& function, size_t spacecraft, const std::optional<std::string>& iso,
                               const std::optional<double>& seconds) const {
    if (iso) {
      try {
        return Epoch::from_iso8601(*iso);
      } catch (const std::invalid_argument& e) {
        argument_error(function, "at", e.what());
      }
    }
    if (seconds) {
      if (!std::isfinite(*seconds)) argument_error(function, "at", "seconds since the start must be finite");
      return SpacecraftTimeline(s(), spacecraft).start() + *seconds;
    }
    return std::nullopt;
  }
};

std::shared_ptr<ScenarioCore> make_core(std::string text, const std::string& source, const FileResolver& files) {
  auto core = std::make_shared<ScenarioCore>();
  {
    py::gil_scoped_release nogil;
    core->scenario = std::make_shared<const Scenario>(parse_scenario(text, source, files));
  }
  core->text = std::move(text);
  return core;
}

// ---------------------------------------------------------------------------------------------
// One solved instant of one spacecraft (a snapshot, or a step of a run)

struct Solved {
  StepState state;
  Illumination illumination;
  SolverMethod method = SolverMethod::raytrace;
  size_t spacecraft = 0;
  std::string spacecraft_name;
  std::string scenario_name;
  std::vector<std::string> panel_names;
  bool fixed_sun = false;
};

struct PanelView {
  std::shared_ptr<const Solved> owner;
  size_t index = 0;
  const PanelIllumination& p() const { return owner->illumination.panels[index]; }
};

py::array_t<double> vec3(const Vec3& v) {
  py::array_t<double> a(3);
  auto m = a.mutable_unchecked<1>();
  for (py::ssize_t i = 0; i < 3; ++i) m(i) = v[static_cast<int>(i)];
  return a;
}

py::object optional_vec3(bool present, const Vec3& v) { return present ? py::object(vec3(v)) : py::object(py::none()); }

// A datetime.datetime (UTC, aware) for an epoch. Python has no leap second: 23:59:60.x is shown
// as 23:59:59.999999.
py::object to_datetime(const Epoch& t) {
  std::string iso = t.iso8601_utc(6);  // 2026-03-20T12:00:00.000000Z
  if (iso.size() > 19 && iso.compare(17, 2, "60") == 0) iso = iso.substr(0, 17) + "59.999999Z";
  iso.back() = '+';
  iso += "00:00";
  return py::module_::import("datetime").attr("datetime").attr("fromisoformat")(iso);
}

// The read-only numpy view on a panel's cells: shape (N, M) = (cells_v, cells_u), C order, so
// cells[j, i] is cell_lit_fraction[j * M + i]. The capsule owns a reference to the instant.
py::object cells_view(const PanelView& v) {
  const PanelIllumination& p = v.p();
  if (p.cell_lit_fraction.empty()) return py::none();
  UMBRA_CHECK_OP(p.cell_lit_fraction.size(), ==, static_cast<size_t>(p.cells_u) * static_cast<size_t>(p.cells_v));
  auto* keep = new std::shared_ptr<const Solved>(v.owner);
  py::capsule base(keep, [](void* ptr) { delete static_cast<std::shared_ptr<const Solved>*>(ptr); });
  const auto row = static_cast<py::ssize_t>(sizeof(double)) * p.cells_u;
  py::array_t<double> a({static_cast<py::ssize_t>(p.cells_v), static_cast<py::ssize_t>(p.cells_u)},
                        {row, static_cast<py::ssize_t>(sizeof(double))}, p.cell_lit_fraction.data(), base);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

std::shared_ptr<Solved> solved_from(const ScenarioCore& core, size_t spacecraft, SolverMethod method) {
  auto out = std::make_shared<Solved>();
  const SpacecraftConfig& sc = core.s().spacecraft[spacecraft];
  out->method = method;
  out->spacecraft = spacecraft;
  out->spacecraft_name = sc.name;
  out->scenario_name = core.s().name;
  out->fixed_sun = core.s().sun.fixed();
  for (const Panel& p : sc.spacecraft.panels) out->panel_names.push_back(p.name);
  return out;
}

std::shared_ptr<Solved> snapshot(const ScenarioCore& core, long long spacecraft,
                                 const std::optional<std::string>& at_iso, const std::optional<double>& at_seconds,
                                 const std::optional<long long>& step, const std::optional<std::string>& method,
                                 bool cells, const std::optional<int>& threads) {
  const char* fn = "snapshot";
  check_threads(fn, threads);
  InstantRequest request;
  request.spacecraft = core.spacecraft_argument(fn, spacecraft);
  request.method = method_argument(fn, method);
  request.cells = cells;
  request.step = step;
  if (step && (at_iso || at_seconds)) argument_error(fn, "step", "give either `at` or `step`, not both");
  auto out = solved_from(core, request.spacecraft, request.method.value_or(core.s().solver.method));
  std::shared_ptr<const Scenario> keep = core.scenario;
  {
    py::gil_scoped_release nogil;
    ThreadLimit limit(threads);
    request.at = core.instant(fn, request.spacecraft, at_iso, at_seconds);
    Instant instant = solve_instant(*keep, request);
    out->state = std::move(instant.state);
    out->illumination = std::move(instant.illumination);
    out->method = instant.method;
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// compare

struct ComparisonResult {
  InstantComparison result;
  std::string scenario_name;
  std::string spacecraft_name;
  bool fixed_sun = false;
};

ComparisonResult compare(const ScenarioCore& core, long long spacecraft, const std::optional<std::string>& at_iso,
                         const std::optional<double>& at_seconds, int samples, const std::optional<int>& threads) {
  const char* fn = "compare";
  check_threads(fn, threads);
  if (samples < 0 || samples > 64)
    argument_error(fn, "samples", "must be in 1 ... 64 (or None: the scenario's samples_per_cell)");
  ComparisonResult out;
  const size_t index = core.spacecraft_argument(fn, spacecraft);
  out.scenario_name = core.s().name;
  out.spacecraft_name = core.s().spacecraft[index].name;
  out.fixed_sun = core.s().sun.fixed();
  std::shared_ptr<const Scenario> keep = core.scenario;
  {
    py::gil_scoped_release nogil;
    ThreadLimit limit(threads);
    out.result = compare_instant(*keep, index, core.instant(fn, index, at_iso, at_seconds), samples);
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// run_to_files

// Between two batches of a run: takes the GIL briefly, checks for Ctrl-C and calls the Python
// progress callable. An exception from either cancels the run and is re-raised after it.
class RunMonitor {
 public:
  explicit RunMonitor(py::object progress) : progress_(std::move(progress)) {}
  RunMonitor(const RunMonitor&) = delete;
  RunMonitor& operator=(const RunMonitor&) = delete;
  ~RunMonitor() {
    if (pending_) {
      py::gil_scoped_acquire gil;
      pending_.reset();
    }
  }

  const std::atomic<bool>* cancel() const { return &cancel_; }

  // Called on the thread that runs the steps, without the GIL.
  void between_batches(long long done, long long total) {
    py::gil_scoped_acquire gil;
    if (pending_) return;
    try {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      if (!progress_.is_none()) progress_(total > 0 ? static_cast<double>(done) / static_cast<double>(total) : 1.0);
    } catch (py::error_already_set& e) {
      pending_.emplace(std::move(e));
      cancel_.store(true);
    }
  }

  // With the GIL held, after the run: raise what stopped it.
  void rethrow() {
    if (!pending_) return;
    py::error_already_set e = std::move(*pending_);
    pending_.reset();
    throw e;
  }

 private:
  py::object progress_;
  std::atomic<bool> cancel_{false};
  std::optional<py::error_already_set> pending_;
};

py::dict run_to_dir(const ScenarioCore& core, const std::string& out_dir, const std::optional<std::string>& method,
                    const std::optional<int>& threads, bool strings, py::object progress) {
  const char* fn = "run";
  check_threads(fn, threads);
  RunRequest request;
  request.method = method_argument(fn, method);
  request.out_dir = out_dir;
  request.strings = strings;
  RunMonitor monitor(std::move(progress));
  request.cancel = monitor.cancel();
  request.progress = [&monitor](long long done, long long total) { monitor.between_batches(done, total); };
  RunResult result;
  std::shared_ptr<const Scenario> keep = core.scenario;
  {
    py::gil_scoped_release nogil;
    ThreadLimit limit(threads);
    result = run_to_files(*keep, request);
  }
  monitor.rethrow();
  py::dict out;
  out["method"] = std::string(to_string(result.method));
  out["first_step"] = result.first_step;
  out["steps_done"] = result.steps_done;
  out["steps_total"] = result.steps_total;
  out["solve_seconds"] = result.solve_seconds;
  out["complete"] = result.complete();
  if (result.complete() && result.worst.step >= 0) {
    const SpacecraftConfig& sc = core.s().spacecraft[result.worst.spacecraft];
    py::dict worst;
    worst["step"] = result.worst.step;
    worst["spacecraft"] = sc.name;
    worst["spacecraft_index"] = result.worst.spacecraft;
    worst["panel"] = sc.spacecraft.panels[result.worst.panel].name;
    worst["panel_index"] = result.worst.panel;
    worst["shadow_fraction"] = result.worst.shadow_fraction;
    out["worst"] = worst;
  } else {
    out["worst"] = py::none();
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// steps(): StepRunner as a Python iterator

class QueueSink final : public StepSink {
 public:
  QueueSink(const ScenarioCore& core, SolverMethod method, bool keep_cells) : keep_cells_(keep_cells) {
    for (size_t i = 0; i < core.s().spacecraft.size(); ++i) templates_.push_back(solved_from(core, i, method));
  }

  void write(size_t spacecraft_index, const StepState& state, const Illumination& result) override {
    auto s = std::make_shared<Solved>(*templates_[spacecraft_index]);
    s->state = state;
    s->illumination.sun_body = result.sun_body;
    s->illumination.sunlit_fraction = result.sunlit_fraction;
    s->illumination.panels.reserve(result.panels.size());
    for (const PanelIllumination& p : result.panels) {
      if (keep_cells_) {
        s->illumination.panels.push_back(p);
        continue;
      }
      PanelIllumination copy;
      copy.name = p.name;
      copy.area_m2 = p.area_m2;
      copy.shadow_area_m2 = p.shadow_area_m2;
      copy.lit_area_m2 = p.lit_area_m2;
      copy.lit_fraction = p.lit_fraction;
      copy.incidence_rad = p.incidence_rad;
      copy.cells_u = p.cells_u;
      copy.cells_v = p.cells_v;
      s->illumination.panels.push_back(std::move(copy));
    }
    queue.push_back(std::move(s));
  }

  std::deque<std::shared_ptr<Solved>> queue;

 private:
  bool keep_cells_;
  std::vector<std::shared_ptr<Solved>> templates_;
};

class StepIterator {
 public:
  StepIterator(std::shared_ptr<const ScenarioCore> core, const std::optional<std::string>& method, bool cells,
               const std::optional<int>& threads, int batch_steps)
      : core_(std::move(core)), threads_(threads) {
    const char* fn = "steps";
    check_threads(fn, threads);
    if (batch_steps < 1 || batch_steps > 1 << 20) argument_error(fn, "batch_steps", "must be in 1 ... 1048576");
    const Scenario& s = core_->s();
    method_ = method_argument(fn, method).value_or(s.solver.method);
    RunOptions options = run_options(s);  // as run_to_files: the power model's cells, the faces
    options.solve.cells = options.solve.cells || cells;
    options.batch_steps = batch_steps;
    sink_ = std::make_unique<QueueSink>(*core_, method_, cells);
    py::gil_scoped_release nogil;
    runner_ = std::make_unique<StepRunner>(s, solver_factory(s, method_), options);
  }

  std::shared_ptr<Solved> next() {
    std::shared_ptr<Solved> out;
    {
      py::gil_scoped_release nogil;
      std::lock_guard<std::mutex> lock(mutex_);
      if (sink_->queue.empty() && !runner_->finished()) {
        ThreadLimit limit(threads_);
        runner_->next_batch(*sink_);
      }
      if (!sink_->queue.empty()) {
        out = std::move(sink_->queue.front());
        sink_->queue.pop_front();
      }
    }
    if (!out) throw py::stop_iteration();
    return out;
  }

  long long total() const { return runner_->total_steps(); }
  long long solved() const { return runner_->done(); }
  std::string method() const { return std::string(to_string(method_)); }

 private:
  std::shared_ptr<const ScenarioCore> core_;
  std::optional<int> threads_;
  SolverMethod method_ = SolverMethod::raytrace;
  std::unique_ptr<QueueSink> sink_;
  std::unique_ptr<StepRunner> runner_;
  std::mutex mutex_;
};

// ---------------------------------------------------------------------------------------------

std::string panel_repr(const PanelView& v) {
  const PanelIllumination& p = v.p();
  return "<umbra.Panel '" + p.name + "' lit_fraction=" + py::repr(py::float_(p.lit_fraction)).cast<std::string>() +
         " cells=" + std::to_string(p.cells_v) + "x" + std::to_string(p.cells_u) +
         (p.cell_lit_fraction.empty() ? " (not solved per cell)" : "") + ">";
}

const PanelPower* panel_power(const PanelView& v, bool ideal) {
  const auto& all = ideal ? v.owner->state.power_ideal : v.owner->state.power;
  if (v.index >= all.size() || !all[v.index]) return nullptr;
  return &*all[v.index];
}

}  // namespace

}  // namespace umbra::python

PYBIND11_MODULE(_umbra, m) {
  using namespace umbra;
  using namespace umbra::python;

  m.doc() =
      "The compiled core of the umbra module; use `import umbra` (its classes and functions are documented there).";

  // Exceptions. InputError: bad input, with the file and the key path; a ValueError.
  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<OutputError> output_error(m, "OutputError", PyExc_OSError);
  static py::exception<InternalError> internal_error(m, "InternalError", PyExc_RuntimeError);
  g_input_error = input_error.ptr();
  g_output_error = output_error.ptr();
  g_internal_error = internal_error.ptr();
  input_error.doc() =
      "Bad input: a scenario that does not parse or validate, a missing file, a bad argument.\n\n"
      "A subclass of ValueError. str(e) is the message the umbra CLI prints, \"file: key path: what is wrong\".\n"
      "Attributes: file (the scenario's source, or the function for a bad argument), key_path (e.g.\n"
      "'panels[0].cells[1]', or 'line 3, column 5' for JSON syntax; may be ''), message (what is wrong).";
  // Class-level defaults, so an InputError raised from Python code has the attributes too.
  input_error.attr("file") = "";
  input_error.attr("key_path") = "";
  input_error.attr("message") = "";
  output_error.doc() = "A result could not be written (unwritable folder, full disk). A subclass of OSError.";
  internal_error.doc() =
      "A broken internal invariant: a bug in Umbra, never the user's input. A subclass of RuntimeError.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      py::object exc = py::reinterpret_borrow<py::object>(g_input_error)(py::str(e.what()));
      exc.attr("file") = e.file();
      exc.attr("key_path") = e.location();
      exc.attr("message") = e.message();
      PyErr_SetObject(g_input_error, exc.ptr());
    } catch (const OutputError& e) {
      PyErr_SetString(g_output_error, e.what());
    } catch (const InternalError& e) {
      PyErr_SetString(g_internal_error, e.what());
    }
  });
  m.def(
      "_bench_solve_instant",
      [](const ScenarioCore& core, long long spacecraft, const std::optional<std::string>& method, bool cells,
         int repeats, const std::optional<int>& threads) {
        // The C++ path of snapshot() without Python: solve_instant `repeats` times, each timed.
        InstantRequest request;
        request.spacecraft = core.spacecraft_argument("_bench_solve_instant", spacecraft);
        request.method = method_argument("_bench_solve_instant", method);
        request.cells = cells;
        check_threads("_bench_solve_instant", threads);
        std::vector<double> seconds;
        {
          py::gil_scoped_release nogil;
          ThreadLimit limit(threads);
          for (int k = 0; k < repeats; ++k) {
            const auto t0 = std::chrono::steady_clock::now();
            const Instant instant = solve_instant(core.s(), request);
            seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
          }
        }
        return seconds;
      },
      py::arg("core"), py::arg("spacecraft"), py::arg("method"), py::arg("cells"), py::arg("repeats"),
      py::arg("threads"), "For bench/python_overhead.py: the seconds of `repeats` solve_instant calls made in C++.");
  m.def(
      "_raise_input_error",
      [](const std::string& file, const std::string& key_path, const std::string& message) {
        throw InputError(file, key_path, message);
      },
      py::arg("file"), py::arg("key_path"), py::arg("message"), "Raises umbra.InputError(file, key_path, message).");

  // --- ScenarioCore ---
  py::class_<ScenarioCore, std::shared_ptr<ScenarioCore>> core(m, "ScenarioCore",
                                                               "A parsed, validated scenario (use umbra.Scenario).");
  core.def_static(
      "default",
      [] {
        auto c = std::make_shared<ScenarioCore>();
        c->text = std::string(default_scenario_json());
        py::gil_scoped_release nogil;
        c->scenario = std::make_shared<const Scenario>(default_scenario());
        return c;
      },
      "The embedded default scenario.");
  core.def_static(
      "from_file",
      [](const std::string& path) {
        std::string text;
        {
          py::gil_scoped_release nogil;
          text = read_input_file(path, "scenario");
        }
        // As load_scenario(): the path as given names the source; files resolve against its folder.
        const std::filesystem::path file(path);
        return make_core(
            std::move(text), path,
            directory_resolver(file.parent_path().empty() ? std::filesystem::path(".") : file.parent_path()));
      },
      py::arg("path"), "Reads and parses a scenario file.");
  core.def_static(
      "from_text",
      [](std::string text, const std::string& source, const std::string& base_dir) {
        return make_core(std::move(text), source, directory_resolver(base_dir));
      },
      py::arg("text"), py::arg("source"), py::arg("base_dir"), "Parses scenario JSON text.");
  core.def_static(
      "from_object",
      [](py::handle obj, const std::string& source, const std::string& base_dir) {
        std::string text = to_json(obj, source).dump(2);
        return make_core(std::move(text), source, directory_resolver(base_dir));
      },
      py::arg("obj"), py::arg("source"), py::arg("base_dir"),
      "Parses a scenario given as Python objects (dicts, lists, numbers, numpy arrays).");
  core.def_property_readonly("name", [](const ScenarioCore& c) { return c.s().name; });
  core.def_property_readonly("source", [](const ScenarioCore& c) { return c.s().source; });
  core.def_property_readonly("text", [](const ScenarioCore& c) { return c.text; });
  core.def_property_readonly("epoch_utc", [](const ScenarioCore& c) -> std::optional<std::string> {
    if (!c.s().epoch) return std::nullopt;
    return c.s().epoch->iso8601_utc(3);
  });
  core.def_property_readonly("duration_s", [](const ScenarioCore& c) { return c.s().duration_s; });
  core.def_property_readonly("step_s", [](const ScenarioCore& c) { return c.s().step_s; });
  core.def_property_readonly("step_count", [](const ScenarioCore& c) { return c.s().step_count(); });
  core.def_property_readonly("method",
                             [](const ScenarioCore& c) { return std::string(to_string(c.s().solver.method)); });
  core.def_property_readonly("samples_per_cell", [](const ScenarioCore& c) { return c.s().solver.samples_per_cell; });
  core.def_property_readonly("sun_model",
                             [](const ScenarioCore& c) { return std::string(to_string(c.s().sun.model)); });
  core.def_property_readonly("warnings", [](const ScenarioCore& c) { return c.s().warnings; });
  core.def_property_readonly("spacecraft", [](const ScenarioCore& c) {
    std::vector<std::string> names;
    for (const SpacecraftConfig& sc : c.s().spacecraft) names.push_back(sc.name);
    return names;
  });
  core.def(
      "panels",
      [](const ScenarioCore& c, long long spacecraft) {
        std::vector<py::dict> out;
        for (const Panel& p : c.s().spacecraft[c.spacecraft_argument("panels", spacecraft)].spacecraft.panels) {
          py::dict d;
          d["name"] = p.name;
          d["area_m2"] = p.area_m2();
          d["length_m"] = p.length_m;
          d["width_m"] = p.width_m;
          d["cells_u"] = p.cells_u;
          d["cells_v"] = p.cells_v;
          out.push_back(d);
        }
        return out;
      },
      py::arg("spacecraft"));
  core.def(
      "spacecraft_index", [](const ScenarioCore& c, const std::string& name) { return c.s().spacecraft_index(name); },
      py::arg("name"));
  core.def("snapshot", &snapshot, py::arg("spacecraft"), py::arg("at_iso"), py::arg("at_seconds"), py::arg("step"),
           py::arg("method"), py::arg("cells"), py::arg("threads"));
  core.def("compare", &compare, py::arg("spacecraft"), py::arg("at_iso"), py::arg("at_seconds"), py::arg("samples"),
           py::arg("threads"));
  core.def("run_to_dir", &run_to_dir, py::arg("out_dir"), py::arg("method"), py::arg("threads"), py::arg("strings"),
           py::arg("progress"));
  core.def(
      "steps",
      [](std::shared_ptr<ScenarioCore> c, const std::optional<std::string>& method, bool cells,
         const std::optional<int>& threads,
         int batch_steps) { return std::make_unique<StepIterator>(std::move(c), method, cells, threads, batch_steps); },
      py::arg("method"), py::arg("cells"), py::arg("threads"), py::arg("batch_steps"));

  // --- Snapshot / Panel ---
  py::class_<PanelView> panel(m, "Panel",
                              "One panel of a solved instant (Snapshot.panels): the paper's outputs, eq. (5)-(7).\n\n"
                              "Areas in m^2, angles in degrees. The cell grid is M = cells_u cells along the panel's\n"
                              "u edge (its length) by N = cells_v cells along v (its width).");
  panel.def_property_readonly(
      "name", [](const PanelView& v) { return v.p().name; }, "The panel's name in the scenario.");
  panel.def_property_readonly(
      "index", [](const PanelView& v) { return v.index; }, "Its index in the spacecraft's panels.");
  panel.def_property_readonly(
      "area_m2", [](const PanelView& v) { return v.p().area_m2; }, "P_a: the panel's area [m^2].");
  panel.def_property_readonly(
      "shadow_area_m2", [](const PanelView& v) { return v.p().shadow_area_m2; },
      "S_a: the area sunlight does not reach [m^2] (the Earth's penumbra included).");
  panel.def_property_readonly(
      "lit_area_m2", [](const PanelView& v) { return v.p().lit_area_m2; }, "I_a = P_a - S_a: the lit area [m^2].");
  panel.def_property_readonly(
      "lit_fraction", [](const PanelView& v) { return v.p().lit_fraction; }, "I_r = I_a / P_a, in [0, 1].");
  panel.def_property_readonly(
      "incidence_deg", [](const PanelView& v) { return v.p().incidence_rad * kRadToDeg; },
      "Angle between the Sun and the panel's lit-face normal [deg], in [0, 180].");
  panel.def_property_readonly(
      "hinge_deg",
      [](const PanelView& v) -> double {
        const auto& h = v.owner->state.hinges;
        return v.index < h.size() ? h[v.index].angle_rad * kRadToDeg : 0.0;
      },
      "The steering hinge angle [deg] (0 for a fixed panel).");
  panel.def_property_readonly(
      "hinge2_deg",
      [](const PanelView& v) -> double {
        const auto& h = v.owner->state.hinges;
        return v.index < h.size() ? h[v.index].angle2_rad * kRadToDeg : 0.0;
      },
      "The second hinge angle of two-axis steering [deg] (0 otherwise).");
  panel.def_property_readonly(
      "cells_u", [](const PanelView& v) { return v.p().cells_u; }, "M: cells along u.");
  panel.def_property_readonly(
      "cells_v", [](const PanelView& v) { return v.p().cells_v; }, "N: cells along v.");
  panel.def_property_readonly(
      "cells", &cells_view,
      "Per-cell lit fractions in [0, 1] as a read-only float64 numpy array of shape (N, M):\n"
      "cells[j, i] is cell i along u in row j along v, i.e. the CLI's cell_lit_fraction[j*M + i].\n"
      "A view on Umbra's own buffer (no copy), which it keeps alive. None when the instant was\n"
      "solved without per-cell detail (cells=False).");
  panel.def_property_readonly(
      "power_w",
      [](const PanelView& v) -> std::optional<double> {
        const PanelPower* p = panel_power(v, false);
        return p ? std::optional<double>(p->power_w) : std::nullopt;
      },
      "Electrical power at the operating point [W]: steps of a run (Scenario.steps) of panels with an\n"
      "electrical layout; None otherwise (snapshots do not evaluate power).");
  panel.def_property_readonly(
      "power_ideal_w",
      [](const PanelView& v) -> std::optional<double> {
        const PanelPower* p = panel_power(v, true);
        return p ? std::optional<double>(p->power_w) : std::nullopt;
      },
      "The same power with the lit area spread evenly over the cells (no mismatch) [W]; None as power_w.");
  panel.def("__repr__", &panel_repr);

  py::class_<Solved, std::shared_ptr<Solved>> snap(
      m, "Snapshot",
      "One solved instant of one spacecraft: Scenario.snapshot(), or one item of Scenario.steps().\n\n"
      "Vectors are numpy float64 arrays of 3. Frames: `body` is the spacecraft's body frame, `gcrf` the\n"
      "Geocentric Celestial Reference Frame (Earth-centred inertial).");
  snap.def_property_readonly(
      "scenario", [](const Solved& s) { return s.scenario_name; }, "The scenario's name.");
  snap.def_property_readonly(
      "spacecraft", [](const Solved& s) { return s.spacecraft_name; }, "The spacecraft's name.");
  snap.def_property_readonly(
      "spacecraft_index", [](const Solved& s) { return s.spacecraft; }, "The spacecraft's index in the scenario.");
  snap.def_property_readonly(
      "method", [](const Solved& s) { return std::string(to_string(s.method)); },
      "The shadow algorithm that solved it: 'raytrace' or 'projection'.");
  snap.def_property_readonly(
      "step",
      [](const Solved& s) -> std::optional<long long> {
        if (s.state.index < 0) return std::nullopt;
        return s.state.index;
      },
      "The step of the run (0-based), or None for an instant given by time.");
  snap.def_property_readonly(
      "t_s", [](const Solved& s) { return s.state.t_s; }, "Seconds since the scenario's start.");
  snap.def_property_readonly(
      "time_utc",
      [](const Solved& s) -> std::optional<std::string> {
        if (s.fixed_sun) return std::nullopt;
        return s.state.t.iso8601_utc(3);
      },
      "The instant as ISO-8601 UTC text (millisecond precision, as the CLI prints it); None for a fixed Sun.");
  snap.def_property_readonly(
      "time",
      [](const Solved& s) -> py::object {
        if (s.fixed_sun) return py::none();
        return to_datetime(s.state.t);
      },
      "The instant as an aware datetime.datetime in UTC (microseconds); None for a fixed Sun.");
  snap.def_property_readonly(
      "sun_body", [](const Solved& s) { return vec3(s.illumination.sun_body); },
      "Unit vector from the spacecraft toward the Sun, body frame.");
  snap.def_property_readonly(
      "sunlit_fraction", [](const Solved& s) { return s.illumination.sunlit_fraction; },
      "Fraction of the solar disk the Earth leaves visible, in [0, 1] (1: no eclipse).");
  snap.def_property_readonly(
      "sun_gcrf", [](const Solved& s) { return optional_vec3(!s.fixed_sun, s.state.sun_gcrf); },
      "Unit vector Earth centre -> Sun, GCRF; None for a fixed Sun.");
  snap.def_property_readonly(
      "sc_gcrf_m", [](const Solved& s) { return optional_vec3(!s.fixed_sun, s.state.sc_gcrf.r_m); },
      "Spacecraft position, GCRF [m]; None for a fixed Sun.");
  snap.def_property_readonly(
      "sc_gcrf_v_mps", [](const Solved& s) { return optional_vec3(!s.fixed_sun, s.state.sc_gcrf.v_mps); },
      "Spacecraft velocity, GCRF [m/s]; None for a fixed Sun.");
  snap.def_property_readonly(
      "sun_distance_m", [](const Solved& s) { return s.state.sun_distance_m; }, "Spacecraft -> Sun distance [m].");
  snap.def_property_readonly(
      "irradiance_w_m2", [](const Solved& s) { return solar_flux_w_m2(s.state); },
      "Solar irradiance on a plane facing the Sun at this distance, before shadow or eclipse [W/m^2].");
  snap.def_property_readonly(
      "panels",
      [](const std::shared_ptr<Solved>& s) {
        std::vector<PanelView> out;
        for (size_t i = 0; i < s->illumination.panels.size(); ++i) out.push_back(PanelView{s, i});
        return out;
      },
      "The panels, in scenario order (list of Panel).");
  snap.def(
      "panel",
      [](const std::shared_ptr<Solved>& s, const std::string& name) {
        for (size_t i = 0; i < s->illumination.panels.size(); ++i) {
          if (s->illumination.panels[i].name == name) return PanelView{s, i};
        }
        throw py::key_error("no panel '" + name + "'");
      },
      py::arg("name"), "The panel called `name` (KeyError if none).");
  snap.def("__repr__", [](const Solved& s) {
    std::string text =
        "<umbra.Snapshot '" + s.scenario_name + "' / '" + s.spacecraft_name + "' " + std::string(to_string(s.method));
    if (!s.fixed_sun) text += " at " + s.state.t.iso8601_utc(3);
    if (s.state.index >= 0) text += " (step " + std::to_string(s.state.index) + ")";
    return text + ", " + std::to_string(s.illumination.panels.size()) + " panel(s)>";
  });

  // --- Comparison ---
  py::class_<PanelComparison> pc(
      m, "PanelComparison",
      "Both algorithms on one panel (Scenario.compare): lit fractions, their difference and its bound.");
  pc.def_readonly("name", &PanelComparison::name, "The panel's name.");
  pc.def_readonly("lit_fraction_raytrace", &PanelComparison::lit_raytrace,
                  "Ray tracing's lit fraction (k x k rays per cell).");
  pc.def_readonly("lit_fraction_projection", &PanelComparison::lit_projection, "The exact (projection) lit fraction.");
  pc.def_readonly("difference", &PanelComparison::difference, "lit_fraction_raytrace - lit_fraction_projection.");
  pc.def_readonly("bound", &PanelComparison::bound, "The raster bound on |difference| from the exact shadow boundary.");
  pc.def_readonly("max_cell_difference", &PanelComparison::max_cell_difference,
                  "Largest per-cell |raytrace - projection|.");
  pc.def_readonly("interior_cell_mismatches", &PanelComparison::interior_mismatches,
                  "Cells the shadow boundary does not reach where the ray tracer disagrees (a solver bug if > 0).");
  pc.def_property_readonly("within_bound", &PanelComparison::within, "|difference| <= bound and no interior mismatch.");
  pc.def_property_readonly(
      "verdict", [](const PanelComparison& p) { return p.within() ? "ok" : "EXCEEDS BOUND"; },
      "'ok' or 'EXCEEDS BOUND', as `umbra compare` prints it.");
  pc.def("__repr__", [](const PanelComparison& p) {
    return "<umbra.PanelComparison '" + p.name + "' " + (p.within() ? "ok" : "EXCEEDS BOUND") + ">";
  });

  py::class_<ComparisonResult> cmp(
      m, "Comparison", "Both shadow algorithms at one instant, each checking the other (Scenario.compare).");
  cmp.def_property_readonly(
      "scenario", [](const ComparisonResult& c) { return c.scenario_name; }, "The scenario's name.");
  cmp.def_property_readonly(
      "spacecraft", [](const ComparisonResult& c) { return c.spacecraft_name; }, "The spacecraft's name.");
  cmp.def_property_readonly(
      "time_utc",
      [](const ComparisonResult& c) -> std::optional<std::string> {
        if (c.fixed_sun) return std::nullopt;
        return c.result.state.t.iso8601_utc(3);
      },
      "The instant, ISO-8601 UTC; None for a fixed Sun.");
  cmp.def_property_readonly(
      "samples_per_cell", [](const ComparisonResult& c) { return c.result.samples_per_cell; },
      "k: the ray tracer's k x k rays per cell.");
  cmp.def_property_readonly(
      "panels", [](const ComparisonResult& c) { return c.result.comparison.panels; },
      "Per panel (list of PanelComparison).");
  cmp.def_property_readonly(
      "within_bound", [](const ComparisonResult& c) { return c.result.comparison.within(); },
      "True when every panel is within its bound.");
  cmp.def_property_readonly(
      "raytrace_ms", [](const ComparisonResult& c) { return c.result.comparison.raytrace_ms; },
      "One ray-tracing solve [ms], after its set-up.");
  cmp.def_property_readonly(
      "projection_ms", [](const ComparisonResult& c) { return c.result.comparison.projection_ms; },
      "One projection solve [ms], after its set-up.");
  cmp.def_property_readonly(
      "raytrace_setup_ms", [](const ComparisonResult& c) { return c.result.comparison.raytrace_setup_ms; },
      "Building the ray tracer (its BVH) [ms].");
  cmp.def_property_readonly(
      "projection_setup_ms", [](const ComparisonResult& c) { return c.result.comparison.projection_setup_ms; },
      "Building the projection solver (its edge adjacency) [ms].");
  cmp.def("__repr__", [](const ComparisonResult& c) {
    return "<umbra.Comparison '" + c.scenario_name + "' / '" + c.spacecraft_name + "' " +
           (c.result.comparison.within() ? "within bound" : "EXCEEDS BOUND") + ">";
  });

  // --- Steps ---
  py::class_<StepIterator>(
      m, "StepIterator",
      "The steps of a run as a stream (Scenario.steps): each item is a Snapshot of one spacecraft at\n"
      "one step, in time order (spacecraft by spacecraft within a step). Steps are solved in parallel\n"
      "batches of `batch_steps`; memory holds one batch, whatever the run's length.")
      .def("__iter__", [](py::object self) { return self; })
      .def("__next__", &StepIterator::next)
      .def_property_readonly("total_steps", &StepIterator::total, "Steps in the run.")
      .def_property_readonly("solved_steps", &StepIterator::solved,
                             "Steps solved so far (a batch ahead of the items handed out).")
      .def_property_readonly("method", &StepIterator::method, "The shadow algorithm used.");
}
