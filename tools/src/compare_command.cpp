#include "commands.hpp"

#include "umbra/output/compare.hpp"
#include "umbra/scenario/run.hpp"
#include "umbra/tools/cli.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <ostream>

namespace umbra::cli {

int compare_command(const CompareArgs& a, std::ostream& out, std::ostream& err) {
  const Scenario s = load(a.common.scenario_file, err);
  const size_t index = a.spacecraft.empty() ? 0 : s.spacecraft_index(a.spacecraft);
  const InstantComparison ic = compare_instant(s, index, parse_instant(a.at, s), a.samples);
  const StepState& st = ic.state;
  const Comparison& c = ic.comparison;
  const int k = ic.samples_per_cell;
  if (a.json) {
    out << instant_comparison_to_json(s, index, ic).dump(2) << "\n";
  } else {
    out << "umbra compare: scenario '" << s.name << "', spacecraft '" << s.spacecraft[index].name << "'";
    if (!s.sun.fixed()) out << " at " << st.t.iso8601_utc(3);
    out << ", " << k << "x" << k << " rays per cell, " << ic.face_samples_per_m2 << " face samples per m^2\n\n";
    char line[512];
    std::snprintf(line, sizeof line, "%-16s %12s %12s %12s %11s %10s %9s  %s\n", "panel", "lit_raytrace", "lit_exact",
                  "difference", "bound", "max_cell", "interior", "verdict");
    out << line;
    for (const PanelComparison& p : c.panels) {
      std::snprintf(line, sizeof line, "%-16s %12.8f %12.8f %12.3e %11.3e %10.4f %9lld  %s\n", p.name.c_str(),
                    p.lit_raytrace, p.lit_projection, p.difference, p.bound, p.max_cell_difference,
                    p.interior_mismatches, p.within() ? "ok" : "EXCEEDS BOUND");
      out << line;
    }
    // Areas here (the panel table's lit columns are fractions), and the lit centroids' distance:
    // each header says what its column holds and in which unit.
    std::snprintf(line, sizeof line, "\n%-22s %10s %15s %15s %13s %11s %12s %16s  %s\n", "face", "area_m2",
                  "lit_raytrace_m2", "lit_exact_m2", "difference_m2", "bound_m2", "centroid_d_m", "centroid_bound_m",
                  "verdict");
    out << line;
    for (const FaceComparison& f : c.faces) {
      std::snprintf(line, sizeof line, "%-22s %10.5f %15.8f %15.8f %13.3e %11.3e %12.3e %16.3e  %s\n", f.name.c_str(),
                    f.area_m2, f.raytrace_lit_m2, f.projection_lit_m2, f.difference_m2, f.bound_m2,
                    f.centroid_distance_m, f.centroid_bound_m, f.within() ? "ok" : "EXCEEDS BOUND");
      out << line;
    }
    if (!c.earth.empty()) {
      std::snprintf(line, sizeof line, "\n%-22s %12s %12s %11s %11s %12s %12s %11s %11s  %s\n", "earth [W/m^2]",
                    "alb_raytrace", "alb_exact", "difference", "bound", "ir_raytrace", "ir_exact", "difference",
                    "bound", "verdict");
      out << line;
      for (const EarthComparison& e : c.earth) {
        std::snprintf(line, sizeof line, "%-22s %12.6f %12.6f %11.3e %11.3e %12.6f %12.6f %11.3e %11.3e  %s\n",
                      e.name.c_str(), e.raytrace.solar_w_m2, e.projection.solar_w_m2, e.difference.solar_w_m2,
                      e.bound.solar_w_m2, e.raytrace.infrared_w_m2, e.projection.infrared_w_m2,
                      e.difference.infrared_w_m2, e.bound.infrared_w_m2, e.within() ? "ok" : "EXCEEDS BOUND");
        out << line;
      }
    }
    if (c.srp) {
      const SrpComparison& r = *c.srp;
      std::snprintf(line, sizeof line,
                    "\nsrp: |force| %.6e N, difference %.3e N, bound %.3e N; |torque| %.6e N m, difference %.3e N m, "
                    "bound %.3e N m  %s\n",
                    r.projection_force_N.norm(), r.force_difference_N, r.force_bound_N, r.projection_torque_Nm.norm(),
                    r.torque_difference_Nm, r.torque_bound_Nm, r.within() ? "ok" : "EXCEEDS BOUND");
      out << line;
    }
    std::snprintf(line, sizeof line, "\nsolve: raytrace %.3f ms, projection %.3f ms (setup %.3f / %.3f ms)\n",
                  c.raytrace_ms, c.projection_ms, c.raytrace_setup_ms, c.projection_setup_ms);
    out << line;
  }
  return c.within() ? kExitOk : kExitDisagree;
}

}  // namespace umbra::cli
