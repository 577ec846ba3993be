// umbra.Comparison and Scenario.compare(): both shadow algorithms at one instant, by the library's
// compare_instant, each checking the other.
#include "arguments.hpp"
#include "bindings.hpp"

#include "umbra/scenario/run.hpp"

#include <pybind11/stl.h>

#include <optional>
#include <string>

namespace py = pybind11;

namespace umbra::python {

namespace {

struct ComparisonResult {
  InstantComparison result;
  std::string scenario_name;
  std::string spacecraft_name;
  bool fixed_sun = false;
};

ComparisonResult compare(const ScenarioCore& core, long long spacecraft, const std::optional<std::string>& at,
                         int samples, const std::optional<int>& threads) {
  const char* fn = "compare";
  check_threads(fn, threads);
  ComparisonResult out;
  const size_t index = core.spacecraft_argument(fn, spacecraft);
  out.scenario_name = core.s().name;
  out.spacecraft_name = core.s().spacecraft[index].name;
  out.fixed_sun = core.s().sun.fixed();
  std::shared_ptr<const Scenario> keep = core.scenario;
  {
    py::gil_scoped_release nogil;
    ThreadLimit limit(threads);
    out.result = compare_instant(*keep, index, core.instant(fn, at), samples);
  }
  return out;
}

// A read-only Comparison property that is the library comparison's `field`.
template <class T>
void def_comparison_field(py::class_<ComparisonResult>& cmp, const char* name, T Comparison::*field, const char* doc) {
  cmp.def_property_readonly(
      name, [field](const ComparisonResult& c) { return c.result.comparison.*field; }, doc);
}

}  // namespace

void bind_compare(py::module_& m, ScenarioClass& core) {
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
  def_comparison_field(cmp, "panels", &Comparison::panels, "Per panel (list of PanelComparison).");
  cmp.def_property_readonly(
      "within_bound", [](const ComparisonResult& c) { return c.result.comparison.within(); },
      "True when every panel is within its bound.");
  def_comparison_field(cmp, "raytrace_ms", &Comparison::raytrace_ms, "One ray-tracing solve [ms], after its set-up.");
  def_comparison_field(cmp, "projection_ms", &Comparison::projection_ms,
                       "One projection solve [ms], after its set-up.");
  def_comparison_field(cmp, "raytrace_setup_ms", &Comparison::raytrace_setup_ms,
                       "Building the ray tracer (its BVH) [ms].");
  def_comparison_field(cmp, "projection_setup_ms", &Comparison::projection_setup_ms,
                       "Building the projection solver (its edge adjacency) [ms].");
  cmp.def("__repr__", [](const ComparisonResult& c) {
    return "<umbra.Comparison '" + c.scenario_name + "' / '" + c.spacecraft_name + "' " +
           (c.result.comparison.within() ? "within bound" : "EXCEEDS BOUND") + ">";
  });

  core.def("compare", &compare, py::arg("spacecraft"), py::arg("at"), py::arg("samples"), py::arg("threads"));
}

}  // namespace umbra::python
