// umbra.Panel: one panel of a solved instant, a view into the library's PanelIllumination (no
// copy); its cells are a read-only numpy view on the solver's buffer, kept alive by a capsule
// that owns a reference to the solved instant (no copy of a 1000 x 1000 panel either).
#include "bindings.hpp"
#include "solved.hpp"

#include "umbra/model/error.hpp"
#include "umbra/model/geometry.hpp"
#include "umbra/model/shown_size.hpp"
#include "umbra/scenario/panel_power.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>

namespace py = pybind11;

namespace umbra::python {

namespace {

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

// One of the panel's hinge angles at the snapshot [deg]; 0 for a panel without steering.
double hinge_deg(const PanelView& v, double HingeAngles::*angle) {
  const auto& h = v.owner->state.hinges;
  return v.index < h.size() ? h[v.index].*angle * kRadToDeg : 0.0;
}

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

// The Earth's light on one side as the snapshot JSON gives it; None without earth_radiation (the
// step then has no Earth source), so that such a scenario's panels read as before.
py::object earth_light(const PanelView& v, bool front) {
  if (v.owner->state.body.earth.empty()) return py::none();
  const BandIrradiance& e = front ? v.p().earth_front : v.p().earth_back;
  py::dict d;
  d["albedo_w_m2"] = e.solar_w_m2;
  d["ir_w_m2"] = e.infrared_w_m2;
  return d;
}

// The panel's power at the operating point (ideal: with the lit area spread evenly) [W]; None
// where the step evaluated none.
std::optional<double> power_w(const PanelView& v, bool ideal) {
  const PanelPower* p = panel_power(v, ideal);
  return p ? std::optional<double>(p->power_w) : std::nullopt;
}

// A read-only Panel property that is the solved panel's `field`.
template <class T>
void def_panel_field(py::class_<PanelView>& panel, const char* name, T PanelIllumination::*field, const char* doc) {
  panel.def_property_readonly(
      name, [field](const PanelView& v) { return v.p().*field; }, doc);
}

}  // namespace

void bind_panel(py::module_& m) {
  py::class_<PanelView> panel(m, "Panel",
                              "One panel of a solved instant (Snapshot.panels): the paper's outputs, eq. (5)-(7).\n\n"
                              "Areas in m^2, angles in degrees. The cell grid is M = cells_u cells along the panel's\n"
                              "u edge (its length) by N = cells_v cells along v (its width).");
  def_panel_field(panel, "name", &PanelIllumination::name, "The panel's name in the scenario.");
  panel.def_property_readonly(
      "index", [](const PanelView& v) { return v.index; }, "Its index in the spacecraft's panels.");
  panel.def_property_readonly(
      "area_m2", [](const PanelView& v) { return shown_size(v.p().area_m2); },
      "P_a: the panel's area [m^2], to the 7 significant digits a mesh's float32 vertices hold (as the JSON).");
  def_panel_field(panel, "shadow_area_m2", &PanelIllumination::shadow_area_m2,
                  "S_a: the area sunlight does not reach [m^2] (the Earth's penumbra included).");
  def_panel_field(panel, "lit_area_m2", &PanelIllumination::lit_area_m2, "I_a = P_a - S_a: the lit area [m^2].");
  def_panel_field(panel, "lit_fraction", &PanelIllumination::lit_fraction, "I_r = I_a / P_a, in [0, 1].");
  panel.def_property_readonly(
      "incidence_deg", [](const PanelView& v) { return v.p().incidence_rad * kRadToDeg; },
      "Angle between the Sun and the panel's lit-face normal [deg], in [0, 180].");
  panel.def_property_readonly(
      "hinge_deg", [](const PanelView& v) { return hinge_deg(v, &HingeAngles::angle_rad); },
      "The steering hinge angle [deg] (0 for a fixed panel).");
  panel.def_property_readonly(
      "hinge2_deg", [](const PanelView& v) { return hinge_deg(v, &HingeAngles::angle2_rad); },
      "The second hinge angle of two-axis steering [deg] (0 otherwise).");
  def_panel_field(panel, "cells_u", &PanelIllumination::cells_u, "M: cells along u.");
  def_panel_field(panel, "cells_v", &PanelIllumination::cells_v, "N: cells along v.");
  panel.def_property_readonly(
      "cells", &cells_view,
      "Per-cell lit fractions in [0, 1] as a read-only float64 numpy array of shape (N, M):\n"
      "cells[j, i] is cell i along u in row j along v, i.e. the CLI's cell_lit_fraction[j*M + i].\n"
      "A view on Umbra's own buffer (no copy), which it keeps alive. None when the instant was\n"
      "solved without per-cell detail (cells=False).");
  panel.def_property_readonly(
      "power_w", [](const PanelView& v) { return power_w(v, false); },
      "Electrical power at the operating point [W] of a panel with an electrical layout; None without one.\n"
      "A thermal panel's is taken at its temperature: in a snapshot its plate's equilibrium temperature\n"
      "(temperature_c), in Scenario.steps the temperature the run carried into the step.");
  panel.def_property_readonly(
      "power_ideal_w", [](const PanelView& v) { return power_w(v, true); },
      "The same power with the lit area spread evenly over the cells (no mismatch) [W]; None as power_w.");
  panel.def_property_readonly(
      "irradiance_w_m2", [](const PanelView& v) { return panel_irradiance_w_m2(v.owner->state, v.p()); },
      "The Sun's irradiance on the panel's plane, the Earth's eclipse included, before the spacecraft's own\n"
      "shadows: flux x max(0, cos incidence) x sunlit_fraction [W/m^2] (timeseries.csv's irradiance_w_m2).");
  panel.def_property_readonly(
      "temperature_c",
      [](const PanelView& v) -> std::optional<double> {
        const auto& t = v.owner->state.temperature_c;
        return v.index < t.size() ? t[v.index] : std::nullopt;
      },
      "A panel with a \"thermal\" key: its plate's temperature [C]. In a snapshot (no history) the\n"
      "equilibrium under the instant's light with the cells' power taken out, at which power_w is taken\n"
      "(the JSON's temperature_basis \"equilibrium\"); in Scenario.steps the run's, at the end of the step.\n"
      "None without a thermal key.");
  panel.def_property_readonly(
      "earth_front", [](const PanelView& v) { return earth_light(v, true); },
      "The Earth's light on the front (the cell side), mean over it, the spacecraft's shadows included:\n"
      "{'albedo_w_m2': ..., 'ir_w_m2': ...} [W/m^2] (the snapshot JSON's earth_front); None without\n"
      "earth_radiation in the scenario.");
  panel.def_property_readonly(
      "earth_back", [](const PanelView& v) { return earth_light(v, false); },
      "The same on the back; None without earth_radiation.");
  panel.def("__repr__", &panel_repr);
}

}  // namespace umbra::python
