#include "umbra/scenario/scenario.hpp"

#include "internal/attitude_reader.hpp"
#include "internal/body_reader.hpp"
#include "internal/constellation.hpp"
#include "internal/earth_radiation_reader.hpp"
#include "internal/electrical_reader.hpp"
#include "internal/json_reader.hpp"
#include "internal/optical_reader.hpp"
#include "internal/orbit_reader.hpp"
#include "internal/panel_placement.hpp"
#include "internal/panel_reader.hpp"
#include "internal/power_system_reader.hpp"
#include "internal/scenario_inputs.hpp"
#include "internal/solver_reader.hpp"
#include "internal/thermal_reader.hpp"
#include "internal/timing_reader.hpp"
#include "umbra/model/error.hpp"
#include "umbra/model/text_file.hpp"

#include <algorithm>
#include <cmath>
#include <set>

namespace umbra {

namespace {

using internal::JsonNode;

// One spacecraft: `node` is either the document root (single spacecraft) or spacecraft[i].
SpacecraftConfig parse_spacecraft(const JsonNode& node, const FileResolver& files, const std::optional<Epoch>& epoch,
                                  std::vector<std::string>& warnings, long long& triangles) {
  const bool fixed_sun = !epoch.has_value();
  SpacecraftConfig sc;
  sc.key_path = node.path();
  sc.name = node.has("name") ? node.at("name").as_string() : std::string("spacecraft");
  const JsonNode body = node.at("body");
  body.expect_array();
  std::vector<internal::MeshPanel> mesh_panels;  // from "panels_from_mesh", after the "panels" list
  for (size_t i = 0; i < body.size(); ++i) {
    BodyPart part = internal::parse_body_part(body[i], i, files, warnings, mesh_panels);
    triangles += static_cast<long long>(part.mesh.faces().size());
    if (!part.mesh.empty()) sc.spacecraft.parts.push_back(std::move(part));
    if (triangles > Limits::kMaxTriangles) {
      body[i].fail("the scenario has more than " + std::to_string(Limits::kMaxTriangles) + " triangles in all");
    }
  }

  // Panels from mesh files count too: with some, "panels" may be left out.
  const nlohmann::json no_panels = nlohmann::json::array();
  const JsonNode panels =
      node.has("panels") || mesh_panels.empty()
          ? node.at("panels")
          : JsonNode(no_panels, node.path().empty() ? "panels" : node.path() + ".panels", node.source());
  panels.expect_array();
  if (panels.size() + mesh_panels.size() == 0) panels.fail("needs at least one panel");
  if (panels.size() + mesh_panels.size() > static_cast<size_t>(Limits::kMaxPanels)) {
    panels.fail("more than " + std::to_string(Limits::kMaxPanels) + " panels");
  }
  std::set<std::string> names;
  std::vector<std::string> panel_keys;  // where each panel was given, for the SRP's message
  for (size_t i = 0; i < panels.size(); ++i) {
    Panel p = internal::parse_panel(panels[i]);
    internal::warn_if_large(std::max(p.length_m, p.width_m), panels[i].path() + " (panel '" + p.name + "')",
                            "are length_m and width_m in metres?", warnings);
    if (!names.insert(p.name).second) panels[i].at("name").fail("duplicate panel name '" + p.name + "'");
    sc.steering.push_back(panels[i].has("steering") ? internal::parse_steering(panels[i].at("steering"), p) : Steering{});
    sc.steering_keys.push_back(panels[i].path() + ".steering");
    panel_keys.push_back(panels[i].path());
    if (auto el = panels[i].find("electrical")) {
      sc.electrical.resize(i + 1);
      sc.electrical[i] = internal::parse_panel_electrical(*el, p);
    }
    if (auto th = panels[i].find("thermal")) {
      sc.thermal.resize(i + 1);
      sc.thermal[i] = internal::parse_panel_thermal(*th);
    }
    sc.spacecraft.panels.push_back(std::move(p));
  }
  for (internal::MeshPanel& mp : mesh_panels) {
    if (!names.insert(mp.panel.name).second) {
      throw InputError(node.source(), mp.key, "panel name '" + mp.panel.name + "' from the mesh is taken already");
    }
    sc.steering.push_back(mp.steering);  // fixed (body-mounted) unless the entry steers it
    sc.steering_keys.push_back(mp.key + ".steering (" + mp.origin + ")");
    panel_keys.push_back(mp.key + " (" + mp.origin + ")");
    if (mp.electrical) {
      sc.electrical.resize(sc.spacecraft.panels.size() + 1);
      sc.electrical.back() = std::move(mp.electrical);
    }
    sc.spacecraft.panels.push_back(std::move(mp.panel));
  }

  if (auto orbit = node.find("orbit")) {
    if (fixed_sun) orbit->fail("an orbit needs a moving Sun: set sun.model to \"precise\" or \"paper\" with an epoch");
    internal::parse_orbit(*orbit, files, *epoch, warnings, sc);
  } else if (!fixed_sun) {
    node.at("orbit");  // throws: missing required key
  }
  if (auto ps = node.find("power_system")) sc.power_system = internal::parse_power_system(*ps, sc);
  if (auto srp = node.find("srp"))
    sc.spacecraft.srp = internal::parse_srp(*srp, node.path().empty() ? "" : node.path() + ".", sc.spacecraft,
                                            panel_keys, warnings);
  AttitudeLaw nadir;
  nadir.type = AttitudeLaw::Type::nadir;
  sc.attitude = AttitudeProfile::single(nadir);
  if (auto att = node.find("attitude")) {
    if (fixed_sun) att->fail("with sun.model \"fixed\" the Sun is given in the body frame; an attitude has no effect");
    sc.attitude = internal::parse_attitude(*att, files, *epoch, warnings);
  }
  return sc;
}

// `constellation` (constellation.cpp): the template parsed once as a spacecraft, then copied into
// every member with the member's name and orbit.
void add_constellation(const JsonNode& node, const JsonNode& root, const FileResolver& files,
                       const std::optional<Epoch>& epoch, Scenario& s, long long& triangles) {
  for (const char* key : {"spacecraft", "body", "panels", "orbit", "attitude", "srp", "power_system"}) {
    if (root.has(key)) root.at(key).fail("cannot be given with \"constellation\" (its template holds the spacecraft)");
  }
  if (!epoch) node.fail("needs a moving Sun: set sun.model to \"precise\" or \"paper\" with an epoch");
  const internal::Constellation c = internal::parse_constellation(node, s.name, files, *epoch, s.warnings);
  const JsonNode tmpl(c.spacecraft_template, node.path() + ".template", node.source());
  const SpacecraftConfig proto = parse_spacecraft(tmpl, files, epoch, s.warnings, triangles);
  if (triangles * static_cast<long long>(c.members.size()) > Limits::kMaxTriangles) {
    tmpl.fail("the constellation has more than " + std::to_string(Limits::kMaxTriangles) + " triangles in all");
  }
  for (const internal::ConstellationMember& m : c.members) {
    SpacecraftConfig sc = proto;
    sc.name = m.name;
    sc.orbit = m.elements;
    sc.j2 = m.j2;
    sc.propagator = m.propagator;
    sc.key_path = node.path();
    s.spacecraft.push_back(std::move(sc));
  }
}

// `spacecraft` (a list) or the single spacecraft's keys at the top level.
void parse_all_spacecraft(const JsonNode& root, const FileResolver& files, Scenario& s) {
  const bool fixed_sun = s.sun.fixed();
  // The epoch that orbits start from, set only when the Sun moves (a fixed Sun has no orbit).
  const std::optional<Epoch> moving_sun_epoch = fixed_sun ? std::nullopt : s.epoch;
  long long triangles = 0;
  if (auto constellation = root.find("constellation")) {
    add_constellation(*constellation, root, files, moving_sun_epoch, s, triangles);
    return;
  }
  if (auto list = root.find("spacecraft")) {
    for (const char* key : {"body", "panels", "orbit", "attitude", "srp", "power_system"}) {
      if (root.has(key)) root.at(key).fail("belongs inside each entry of \"spacecraft\" when that list is given");
    }
    list->expect_array();
    if (list->size() == 0) list->fail("needs at least one spacecraft");
    if (list->size() > static_cast<size_t>(Limits::kMaxSpacecraft)) {
      list->fail("more than " + std::to_string(Limits::kMaxSpacecraft) + " spacecraft");
    }
    std::set<std::string> names;
    for (size_t i = 0; i < list->size(); ++i) {
      const JsonNode entry = (*list)[i];
      entry.expect_object({"name", "body", "panels", "orbit", "attitude", "srp", "power_system"});
      const JsonNode name = entry.at("name");
      if (!internal::is_safe_name(name.as_string())) name.fail("must be 1-64 characters of letters, digits, '_', '-' or '.'");
      if (!names.insert(name.as_string()).second) name.fail("duplicate spacecraft name '" + name.as_string() + "'");
      s.spacecraft.push_back(parse_spacecraft(entry, files, moving_sun_epoch, s.warnings, triangles));
    }
  } else {
    SpacecraftConfig sc = parse_spacecraft(root, files, moving_sun_epoch, s.warnings, triangles);
    sc.name = s.name;
    s.spacecraft.push_back(std::move(sc));
  }
}

}  // namespace

std::string_view to_string(SolverMethod method) { return kSolverMethodNames.name(method); }

std::optional<SolverMethod> parse_solver_method(std::string_view name) { return kSolverMethodNames.parse(name); }

bool SpacecraftConfig::carries_state() const {
  if (power_system) return true;
  for (const auto& t : thermal) {
    if (t) return true;
  }
  return false;
}

long long Scenario::step_count() const { return static_cast<long long>(std::floor(duration_s / step_s + 1e-9)) + 1; }

size_t Scenario::spacecraft_index(const std::string& wanted) const {
  for (size_t i = 0; i < spacecraft.size(); ++i) {
    if (spacecraft[i].name == wanted) return i;
  }
  std::string known;
  for (const auto& sc : spacecraft) known += (known.empty() ? "" : ", ") + sc.name;
  throw InputError(source, "spacecraft", "no spacecraft named '" + wanted + "' (have: " + known + ")");
}

Scenario parse_scenario(std::string_view json_text, const std::string& source, const std::filesystem::path& base_dir) {
  return parse_scenario(json_text, source, directory_resolver(base_dir));
}

Scenario parse_scenario(std::string_view json_text, const std::string& source, const FileResolver& files) {
  const nlohmann::json doc = internal::parse_json_text(json_text, source);
  const JsonNode root(doc, "", source);
  root.expect_object({"name", "epoch", "duration_s", "step_s", "sun", "eclipse", "solver", "spacecraft", "body",
                      "panels", "orbit", "attitude", "srp", "power_system", "constellation", "earth_radiation"});

  internal::InputLog inputs;  // what resolve() reads, into s.inputs
  Scenario s;
  s.source = source;
  s.text_hash = 1469598103934665603ULL;
  for (unsigned char c : json_text) s.text_hash = (s.text_hash ^ c) * 1099511628211ULL;
  s.name = root.has("name") ? root.at("name").as_string() : std::string("unnamed");
  internal::parse_sun(root, s);
  internal::parse_timing(root, s);
  internal::parse_eclipse(root, s);
  internal::parse_earth_radiation(root, files, s);
  parse_all_spacecraft(root, files, s);
  internal::check_spans(s);
  internal::check_panel_placement(s);
  internal::parse_solver(root, s);
  s.inputs = inputs.take();
  return s;
}

Scenario load_scenario(const std::filesystem::path& file) {
  const std::string text = read_input_file(file, "scenario");
  return parse_scenario(text, file.string(),
                        file.parent_path().empty() ? std::filesystem::path(".") : file.parent_path());
}

}  // namespace umbra
