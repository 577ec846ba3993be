// umbra.Snapshot and Scenario.snapshot(): one instant of one spacecraft solved by the library's
// solve_instant, with the GIL released; the result is kept whole (Solved) and read through views.
#include "arguments.hpp"
#include "bindings.hpp"
#include "convert.hpp"
#include "solved.hpp"

#include "umbra/output/result_json.hpp"
#include "umbra/scenario/run.hpp"

#include <nlohmann/json.hpp>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace py = pybind11;

namespace umbra::python {

std::shared_ptr<Solved> solved_from(const ScenarioCore& core, size_t spacecraft, SolverMethod method) {
  auto out = std::make_shared<Solved>();
  const SpacecraftConfig& sc = core.s().spacecraft[spacecraft];
  out->scenario = core.scenario;
  out->method = method;
  out->spacecraft = spacecraft;
  out->spacecraft_name = sc.name;
  out->scenario_name = core.s().name;
  out->fixed_sun = core.s().sun.fixed();
  return out;
}

namespace {

py::object optional_vec3(bool present, const Vec3& v) {
  return present ? py::object(to_numpy(v)) : py::object(py::none());
}

std::shared_ptr<Solved> snapshot(const ScenarioCore& core, long long spacecraft, const std::optional<std::string>& at,
                                 const std::optional<long long>& step, const std::optional<std::string>& method,
                                 bool cells, bool faces, const std::optional<int>& threads) {
  const char* fn = "snapshot";
  check_threads(fn, threads);
  InstantRequest request;
  request.spacecraft = core.spacecraft_argument(fn, spacecraft);
  request.method = method_argument(fn, method);
  request.cells = cells;
  request.faces = faces;
  request.step = step;
  if (step && at) argument_error(fn, "step", "give either `at` or `step`, not both");
  auto out = solved_from(core, request.spacecraft, request.method.value_or(core.s().solver.method));
  std::shared_ptr<const Scenario> keep = core.scenario;
  {
    py::gil_scoped_release nogil;
    ThreadLimit limit(threads);
    request.at = core.instant(fn, at);
    Instant instant = solve_instant(*keep, request);
    out->state = std::move(instant.state);
    out->illumination = std::move(instant.illumination);
    out->method = instant.method;
  }
  return out;
}

// The CLI's JSON of the receivers and the SRP (faces_to_json) as Python lists and dicts; None when
// the instant was solved without faces.
py::object faces_json(const Solved& s, bool srp) {
  if (s.illumination.faces.empty() || !s.scenario) return py::none();
  const Instant instant{s.state, s.illumination, s.method};
  nlohmann::json total;
  const nlohmann::json faces = faces_to_json(*s.scenario, s.spacecraft, instant, total);
  return py::module_::import("json").attr("loads")((srp ? total : faces).dump());
}

}  // namespace

void bind_snapshot(py::module_& m, ScenarioClass& core) {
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
      "sun_body", [](const Solved& s) { return to_numpy(s.illumination.sun_body); },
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
  snap.def_property_readonly(
      "faces", [](const Solved& s) { return faces_json(s, false); },
      "Every receiver (body faces and panel sides), as `umbra snapshot --faces` JSON's `faces`: a list of\n"
      "dicts {name, kind, area_m2, lit_area_m2, lit_fraction, incidence_deg, normal_body,\n"
      "lit_centroid_body_m, absorbed_w_m2, srp_force_body_N, srp_torque_body_Nm} (and `earth` with\n"
      "earth_radiation). None when solved without faces (snapshot(faces=False)).");
  snap.def_property_readonly(
      "srp", [](const Solved& s) { return faces_json(s, true); },
      "The spacecraft's solar radiation pressure, as the JSON's `srp`: {pressure_pa, force_body_N,\n"
      "torque_body_Nm, center_of_mass_m, ...}; None without faces or without an `srp` block.");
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

  core.def("snapshot", &snapshot, py::arg("spacecraft"), py::arg("at"), py::arg("step"), py::arg("method"),
           py::arg("cells"), py::arg("faces"), py::arg("threads"));
  m.def(
      "_bench_solve_instant",
      [](const ScenarioCore& c, long long spacecraft, const std::optional<std::string>& method, bool cells, int repeats,
         const std::optional<int>& threads) {
        // The C++ path of snapshot() without Python: solve_instant `repeats` times, each timed.
        InstantRequest request;
        request.spacecraft = c.spacecraft_argument("_bench_solve_instant", spacecraft);
        request.method = method_argument("_bench_solve_instant", method);
        request.cells = cells;
        check_threads("_bench_solve_instant", threads);
        std::vector<double> seconds;
        {
          py::gil_scoped_release nogil;
          ThreadLimit limit(threads);
          for (int k = 0; k < repeats; ++k) {
            const auto t0 = std::chrono::steady_clock::now();
            const Instant instant = solve_instant(c.s(), request);
            seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
          }
        }
        return seconds;
      },
      py::arg("core"), py::arg("spacecraft"), py::arg("method"), py::arg("cells"), py::arg("repeats"),
      py::arg("threads"), "For bench/python_overhead.py: the seconds of `repeats` solve_instant calls made in C++.");
}

}  // namespace umbra::python
