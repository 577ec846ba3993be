#include "internal/electrical_reader.hpp"

#include "umbra/flight/solar_cell_grid.hpp"
#include "umbra/model/limits.hpp"

#include <array>
#include <iterator>
#include <stdexcept>
#include <string>

namespace umbra::internal {

namespace {

double positive_or(const JsonNode& node, const char* key, double fallback) {
  return node.has(key) ? node.at(key).as_positive() : fallback;
}

double number_or(const JsonNode& node, const char* key, double fallback) {
  return node.has(key) ? node.at(key).as_number() : fallback;
}

// The datasheet's keys: each optional, defaulting to the reference cell's value; the currents,
// voltages, area, irradiance and shunt must be positive, the temperature and its slopes any number.
struct CellKey {
  const char* key;
  double CellDatasheet::*value;
  bool positive;
};
// A table reads best as one (two keys a line).
// clang-format off
constexpr CellKey kCellKeys[] = {
    {"isc_a", &CellDatasheet::isc_a, true},                {"voc_v", &CellDatasheet::voc_v, true},
    {"imp_a", &CellDatasheet::imp_a, true},                {"vmp_v", &CellDatasheet::vmp_v, true},
    {"area_m2", &CellDatasheet::area_m2, true},            {"irradiance_w_m2", &CellDatasheet::irradiance_w_m2, true},
    {"temperature_c", &CellDatasheet::temperature_c, false}, {"disc_dt_a_k", &CellDatasheet::disc_dt_a_k, false},
    {"dvoc_dt_v_k", &CellDatasheet::dvoc_dt_v_k, false},   {"dimp_dt_a_k", &CellDatasheet::dimp_dt_a_k, false},
    {"dvmp_dt_v_k", &CellDatasheet::dvmp_dt_v_k, false},   {"shunt_ohm", &CellDatasheet::shunt_ohm, true},
};
// clang-format on

CellDatasheet parse_cell(const JsonNode& node) {
  std::array<const char*, std::size(kCellKeys)> keys{};
  for (size_t i = 0; i < keys.size(); ++i) keys[i] = kCellKeys[i].key;
  node.expect_object(keys);
  CellDatasheet c;
  for (const CellKey& k : kCellKeys) {
    c.*k.value = k.positive ? positive_or(node, k.key, c.*k.value) : number_or(node, k.key, c.*k.value);
  }
  return c;
}

// The layout's solar cells: electrical.solar_cells [Nu, Nv] when given, else the shadow grid's
// M x N cells. The strings then index these, l*Nu + k.
void read_solar_cells(const JsonNode& node, const Panel& panel, PanelElectrical& e) {
  const auto solar = node.find("solar_cells");
  if (!solar) return;
  if (!solar->json().is_array() || solar->size() != 2) {
    solar->fail("must be [solar cells along u, solar cells along v], two positive integers");
  }
  e.solar_cells_u = (*solar)[0].as_positive_int(Limits::kMaxSolarCellsPerPanel);
  e.solar_cells_v = (*solar)[1].as_positive_int(Limits::kMaxSolarCellsPerPanel);
  try {
    (void)SolarCellGrid(panel.cells_u, panel.cells_v, e.solar_cells_u, e.solar_cells_v);
  } catch (const std::invalid_argument& err) {
    solar->fail(err.what());
  }
}

double forward_drop(const JsonNode& node) {
  const double v = node.as_number();
  if (v < 0 || v > 10) node.fail("must be in [0, 10] V");
  return v;
}

}  // namespace

PanelElectrical parse_panel_electrical(const JsonNode& node, const Panel& panel) {
  node.expect_object({"strings", "solar_cells", "bypass", "blocking", "mode", "bus_voltage_v", "cell", "temperature_c",
                      "active_fraction"});
  PanelElectrical e;
  read_solar_cells(node, panel, e);
  const bool own_grid = e.solar_cells_u > 0;
  const int m = own_grid ? e.solar_cells_u : panel.cells_u, n = own_grid ? e.solar_cells_v : panel.cells_v;
  // The strings' messages say when the cells they count are the solar_cells.
  const std::string of_cells = own_grid ? " (solar_cells)" : "";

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
                   (own_grid ? " cells (solar_cells, index l*Nu + k)" : " cells (index j*M + i)"));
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
      block.fail(err.what() + of_cells);
    }
  } else {
    strings.expect_object({"layout", "cells_per_string"});
    const JsonNode per = strings.at("cells_per_string");
    const int k = per.as_positive_int(static_cast<long long>(m) * n);
    try {
      e.strings = make_strings(e.layout, k, m, n);
    } catch (const std::invalid_argument& err) {
      per.fail(err.what() + of_cells);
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
  if (auto mode = node.find("mode")) e.mode = mode->as_choice(kElectricalModeNames);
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
