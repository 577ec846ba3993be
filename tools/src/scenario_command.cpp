#include "commands.hpp"

#include "umbra/tools/cli.hpp"

#include <cstdio>
#include <ostream>

namespace umbra::cli {

int scenario_command(const ScenarioArgs& a, std::ostream& out, std::ostream& err) {
  if (a.print_default) {
    out << default_scenario_json();
    return kExitOk;
  }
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
      char line[256];
      std::snprintf(line, sizeof line,
                    "    panel %s: %.4g x %.4g m, %d x %d cells of %.4g x %.4g mm, steering %s, %s\n",
                    p.name.c_str(), p.length_m, p.width_m, p.cells_u, p.cells_v, 1e3 * p.cell_length_m(),
                    1e3 * p.cell_width_m(), std::string(to_string(sc.steering[i].type)).c_str(),
                    sc.electrical_of(i) ? "electrical model" : "no electrical model");
      out << line;
    }
  }
  return kExitOk;
}

}  // namespace umbra::cli
