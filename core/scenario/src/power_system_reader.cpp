#include "internal/power_system_reader.hpp"

#include "umbra/model/limits.hpp"

#include <stdexcept>
#include <utility>
#include <vector>

namespace umbra::internal {

namespace {

double fraction_or(const JsonNode& node, const char* key, double fallback, bool zero_allowed) {
  const std::optional<JsonNode> k = node.find(key);
  if (!k) return fallback;
  const double v = k->as_number();
  if (v > 1 || (zero_allowed ? v < 0 : !(v > 0))) k->fail(zero_allowed ? "must be within [0, 1]" : "must be within (0, 1]");
  return v;
}

// "regulator": {"type": "mppt" | "direct", "efficiency": eta}, the type matching the panels' mode.
Regulator parse_regulator(const JsonNode& node, const SpacecraftConfig& sc) {
  node.expect_object({"type", "efficiency"});
  Regulator r;
  const JsonNode type = node.at("type");
  r.kind = type.as_choice(kRegulatorKindNames);
  r.efficiency = fraction_or(node, "efficiency", 1.0, false);
  const PanelElectrical::Mode wanted =
      r.kind == RegulatorKind::direct ? PanelElectrical::Mode::fixed_voltage : PanelElectrical::Mode::mpp;
  for (size_t i = 0; i < sc.spacecraft.panels.size(); ++i) {
    const PanelElectrical* e = sc.electrical_of(i);
    if (!e || e->mode == wanted) continue;
    // Appended piece by piece: GCC 12 warns (-Wrestrict, a false positive) on "literal" + a
    // temporary string, which CI's -Werror makes an error.
    std::string message = "\"";
    message.append(to_string(r.kind)).append("\" needs every panel's electrical.mode \"");
    message.append(to_string(wanted)).append("\"; panel '").append(sc.spacecraft.panels[i].name);
    message.append("' has \"").append(to_string(e->mode)).append("\"");
    type.fail(message);
  }
  return r;
}

// "load_w": W, or a schedule [[t_s, W], ...] from t = 0.
LoadProfile parse_load(const JsonNode& node) {
  if (node.json().is_number()) {
    const double w = node.as_number();
    if (w < 0) node.fail("must be >= 0 W");
    return LoadProfile::constant(w);
  }
  if (!node.json().is_array()) node.fail("must be a number of watts or a schedule [[t_s, W], ...]");
  if (node.size() == 0) node.fail("needs at least one [t_s, W] entry");
  if (node.size() > static_cast<size_t>(Limits::kMaxSteps)) node.fail("has more than " + std::to_string(Limits::kMaxSteps) + " entries");
  std::vector<std::pair<double, double>> entries;
  for (size_t i = 0; i < node.size(); ++i) {
    const JsonNode e = node[i];
    if (!e.json().is_array() || e.size() != 2) e.fail("must be a pair [t_s, W]");
    const double t = e[0].as_number();
    const double w = e[1].as_number();
    if (i == 0 && t != 0) e[0].fail("the schedule must start at t_s = 0");
    if (i > 0 && !(t > entries.back().first)) e[0].fail("must be after the entry before (times strictly increasing)");
    if (w < 0) e[1].fail("must be >= 0 W");
    entries.emplace_back(t, w);
  }
  return LoadProfile::schedule(std::move(entries));
}

Battery parse_battery(const JsonNode& node) {
  node.expect_object({"capacity_wh", "initial_soc", "charge_efficiency", "discharge_efficiency", "min_soc"});
  Battery b;
  b.capacity_wh = node.at("capacity_wh").as_positive();
  b.initial_soc = fraction_or(node, "initial_soc", 1.0, true);
  b.charge_efficiency = fraction_or(node, "charge_efficiency", 1.0, false);
  b.discharge_efficiency = fraction_or(node, "discharge_efficiency", 1.0, false);
  b.min_soc = fraction_or(node, "min_soc", 0.0, true);
  return b;
}

}  // namespace

PowerSystem parse_power_system(const JsonNode& node, const SpacecraftConfig& sc) {
  node.expect_object({"regulator", "load_w", "battery"});
  bool any = false;
  for (size_t i = 0; i < sc.spacecraft.panels.size(); ++i) any = any || sc.electrical_of(i) != nullptr;
  if (!any) node.fail("needs at least one panel with \"electrical\": the array's power is the sum of theirs");
  PowerSystem p;
  p.regulator = parse_regulator(node.at("regulator"), sc);
  p.load = parse_load(node.at("load_w"));
  p.battery = parse_battery(node.at("battery"));
  try {
    check(p);
  } catch (const std::invalid_argument& e) {
    node.fail(e.what());  // the checks above come first; this keeps the library's rule the last word
  }
  return p;
}

}  // namespace umbra::internal
