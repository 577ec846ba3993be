#include "commands.hpp"

#include "umbra/model/error.hpp"
#include "umbra/scenario/orbit_summary.hpp"
#include "umbra/tools/cli.hpp"

#include <cmath>
#include <cstdio>
#include <optional>
#include <ostream>
#include <string>

namespace umbra::cli {

namespace {

// The orbit as the library summarises it (orbit_summary.hpp); nothing for a fixed Sun.
void print_orbit(const Scenario& s, size_t index, std::ostream& out) {
  const std::optional<OrbitSummary> o = orbit_summary(s, index);
  if (!o) return;
  char line[256];
  if (o->elliptic) {
    const long long ltan_min = std::llround(o->ltan_h * 60.0) % (24 * 60);
    std::snprintf(line, sizeof line,
                  "    orbit: period %.2f min, perigee %.1f km, apogee %.1f km, inclination %.2f deg, "
                  "LTAN %02lld:%02lld (osculating at the epoch)\n",
                  o->period_s / 60.0, o->perigee_altitude_m / 1e3, o->apogee_altitude_m / 1e3,
                  o->inclination_rad * kRadToDeg, ltan_min / 60, ltan_min % 60);
    out << line;
  } else {
    out << "    orbit: not a closed orbit at the epoch\n";
  }
  std::snprintf(line, sizeof line,
                "    over the run: eclipse %.1f %% of the steps (umbra %.1f %%), beta %.1f to %.1f deg (%lld steps)\n",
                100.0 * o->eclipse_fraction, 100.0 * o->umbra_fraction, o->min_beta_rad * kRadToDeg,
                o->max_beta_rad * kRadToDeg, o->steps_sampled);
  out << line;
}

}  // namespace

int scenario_command(const ScenarioArgs& a, std::ostream& out, std::ostream& err) {
  if (a.print_default) {
    out << default_scenario_json();
    return kExitOk;
  }
  if (a.check_file.empty())
    throw InputError("umbra scenario", "", "give --print-default or --check FILE (umbra scenario --help)");
  const Scenario s = load_scenario(a.check_file);
  for (const std::string& w : s.warnings) err << "warning: " << s.source << ": " << w << "\n";
  out << s.source << ": ok: scenario '" << s.name << "', " << s.step_count() << " step(s)\n";
  for (const SpacecraftConfig& sc : s.spacecraft) {
    size_t triangles = 0;
    for (const BodyPart& p : sc.spacecraft.parts) triangles += p.mesh.faces().size();
    out << "  " << sc.name << ": " << sc.spacecraft.parts.size() << " body part(s), " << triangles << " triangles, "
        << sc.spacecraft.panels.size() << " panel(s)\n";
    // What panels_from_mesh found, and how each panel is gridded and steered.
    for (size_t i = 0; i < sc.spacecraft.panels.size(); ++i) {
      const Panel& p = sc.spacecraft.panels[i];
      const PanelElectrical* e = sc.electrical_of(i);
      std::string power = e ? "electrical model" : "no electrical model";
      if (e && e->solar_cells_u > 0) {
        power += " on " + std::to_string(e->solar_cells_u) + " x " + std::to_string(e->solar_cells_v) + " solar cells";
      }
      char line[256];
      std::snprintf(line, sizeof line,
                    "    panel %s: %.4g x %.4g m, %d x %d cells of %.4g x %.4g mm, steering %s, %s\n", p.name.c_str(),
                    p.length_m, p.width_m, p.cells_u, p.cells_v, 1e3 * p.cell_length_m(), 1e3 * p.cell_width_m(),
                    std::string(to_string(sc.steering[i].type)).c_str(), power.c_str());
      out << line;
    }
    print_orbit(s, static_cast<size_t>(&sc - s.spacecraft.data()), out);
  }
  return kExitOk;
}

}  // namespace umbra::cli
