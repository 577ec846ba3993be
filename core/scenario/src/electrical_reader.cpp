#include "internal/electrical_reader.hpp"

#include <stdexcept>

namespace umbra::internal {

namespace {

double positive_or(const JsonNode& node, const char* key, double fallback) {
  return node.has(key) ? node.at(key).as_positive() : fallback;
}

double number_or(const JsonNode& node, const char* key, double fallback) {
  return node.has(key) ? node.at(key).as_number() : fallback;
}

CellDatasheet parse_cell(const JsonNode& node) {
  node.expect_object({"isc_a", "voc_v", "imp_a", "vmp_v", "area_m2", "irradiance_w_m2", "temperature_c", "disc_dt_a_k",
                      "dvoc_dt_v_k", "dimp_dt_a_k", "dvmp_dt_v_k", "shunt_ohm"});
  CellDatasheet c;
  c.isc_a = positive_or(node, "isc_a", c.isc_a);
  c.voc_v = positive_or(node, "voc_v", c.voc_v);
  c.imp_a = positive_or(node, "imp_a", c.imp_a);
  c.vmp_v = positive_or(node, "vmp_v", c.vmp_v);
  c.area_m2 = positive_or(node, "area_m2", c.area_m2);
  c.irradiance_w_m2 = positive_or(node, "irradiance_w_m2", c.irradiance_w_m2);
  c.temperature_c = number_or(node, "temperature_c", c.temperature_c);
  c.disc_dt_a_k = number_or(node, "disc_dt_a_k", c.disc_dt_a_k);
  c.dvoc_dt_v_k = number_or(node, "dvoc_dt_v_k", c.dvoc_dt_v_k);
  c.dimp_dt_a_k = number_or(node, "dimp_dt_a_k", c.dimp_dt_a_k);
  c.dvmp_dt_v_k = number_or(node, "dvmp_dt_v_k", c.dvmp_dt_v_k);
  c.shunt_ohm = positive_or(node, "shunt_ohm", c.shunt_ohm);
  return c;
}

double forward_drop(const JsonNode& node) {
  const double v = node.as_number();
  if (v < 0 || v > 10) node.fail("must be in [0, 10] V");
  return v;
}

}  // namespace

PanelElectrical parse_panel_electrical(const JsonNode& node, const Panel& panel) {
  node.expect_object({"strings", "bypass", "blocking", "mode", "bus_voltage_v", "cell", "temperature_c", "active_fraction"});
  PanelElectrical e;
  const int m = panel.cells_u, n = panel.cells_v;

  const JsonNode strings = node.at("strings");
  if (!strings.json().is_object()) strings.fail("must be an object with a \"layout\"");
  const JsonNode layout = strings.at("layout");
  e.layout = layout.as_choice({"rows", "columns", "serpentine", "blocks", "list"});
  if (e.layout == "list") {
    strings.expect_object({"layout", "cells"});
    const JsonNode lists = strings.at("cells");
    lists.expect_array();
    if (lists.size() == 0) lists.fail("needs at least one string");
    std::vector<bool> used(static_cast<size_t>(m) * static_cast<size_t>(n), false);
    for (size_t s = 0; s < lists.size(); ++s) {
      const JsonNode list = lists[s];
      list.expect_array();
      if (list.size() == 0) list.fail("a string needs at least one cell");
      std::vector<int> cells;
      for (size_t k = 0; k < list.size(); ++k) {
        const JsonNode idx = list[k];
        const long long c = idx.as_integer();
        if (c < 0 || c >= static_cast<long long>(used.size())) {
          idx.fail("cell index " + std::to_string(c) + " is outside the panel's " + std::to_string(used.size()) +
                   " cells (index j*M + i)");
        }
        if (used[static_cast<size_t>(c)]) idx.fail("cell " + std::to_string(c) + " is in more than one string");
        used[static_cast<size_t>(c)] = true;
        cells.push_back(static_cast<int>(c));
      }
      e.strings.push_back(std::move(cells));
    }
  } else if (e.layout == "blocks") {
    strings.expect_object({"layout", "block"});
    const JsonNode block = strings.at("block");
    if (!block.json().is_array() || block.size() != 2) block.fail("must be [cells along u, cells along v]");
    const int bu = block[0].as_positive_int(m), bv = block[1].as_positive_int(n);
    try {
      e.strings = make_strings("blocks", 0, m, n, bu, bv);
    } catch (const std::invalid_argument& err) {
      block.fail(err.what());
    }
  } else {
    strings.expect_object({"layout", "cells_per_string"});
    const JsonNode per = strings.at("cells_per_string");
    const int k = per.as_positive_int(static_cast<long long>(m) * n);
    try {
      e.strings = make_strings(e.layout, k, m, n);
    } catch (const std::invalid_argument& err) {
      per.fail(err.what());
    }
  }

  if (auto bypass = node.find("bypass")) {
    bypass->expect_object({"cells_per_diode", "v_forward"});
    e.cells_per_diode = bypass->at("cells_per_diode").as_positive_int(static_cast<long long>(m) * n);
    if (auto vf = bypass->find("v_forward")) e.bypass_v_forward = forward_drop(*vf);
  }
  if (auto blocking = node.find("blocking")) {
    blocking->expect_object({"v_forward"});
    e.blocking = true;
    if (auto vf = blocking->find("v_forward")) e.blocking_v_forward = forward_drop(*vf);
  }
  if (auto mode = node.find("mode")) {
    e.mode = mode->as_choice({"mpp", "fixed_voltage"}) == "mpp" ? PanelElectrical::Mode::mpp
                                                                : PanelElectrical::Mode::fixed_voltage;
  }
  if (e.mode == PanelElectrical::Mode::fixed_voltage) {
    e.bus_voltage_v = node.at("bus_voltage_v").as_positive();
  } else if (node.has("bus_voltage_v")) {
    node.at("bus_voltage_v").fail("applies only with \"mode\": \"fixed_voltage\"");
  }
  if (auto t = node.find("temperature_c")) {
    e.temperature_c = t->as_number();
    if (e.temperature_c < -200 || e.temperature_c > 200) t->fail("must be in [-200, 200] C");
  }
  if (auto af = node.find("active_fraction")) {
    e.active_fraction = af->as_positive();
    if (e.active_fraction > 1) af->fail("must be in (0, 1]");
  }
  if (auto cell = node.find("cell")) e.cell = parse_cell(*cell);
  // The fit (at the panel's temperature) must succeed now, not in the middle of a run.
  try {
    (void)PanelPowerModel(e, panel);
  } catch (const std::invalid_argument& err) {
    (node.has("cell") ? node.at("cell") : node).fail(err.what());
  }
  return e;
}

}  // namespace umbra::internal
