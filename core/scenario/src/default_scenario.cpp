#include "umbra/scenario/scenario.hpp"

namespace umbra {

// A small satellite over one orbit: a 1 x 1 x 1.5 m box bus, nadir-pointing (LVLH: +Z to the
// Earth, +X along the velocity, -Y along the orbit normal), with two 2 m x 1 m wings on yokes along
// +y and -y that track the Sun about the y axis (the paper's single-axis experiment). The orbit is
// sun-synchronous at 500 km; at the March 2026 equinox with RAAN 35 deg the Sun is about 35 deg
// out of the orbit plane on the -y side, so rays from the root of the +y wing pass through the bus
// while the -y wing is never shadowed; the orbit also crosses the Earth's shadow.
std::string_view default_scenario_json() {
  return R"json({
  "name": "default-smallsat",
  "epoch": "2026-03-20T00:00:00Z",
  "duration_s": 5700,
  "step_s": 60,
  "sun": {"model": "precise"},
  "eclipse": {"model": "conical"},
  "orbit": {"type": "keplerian", "a_m": 6878137, "e": 0.001, "i_deg": 97.4,
            "raan_deg": 35, "argp_deg": 0, "ta_deg": 0, "j2": true},
  "attitude": {"type": "nadir"},
  "body": [
    {"type": "box", "name": "bus", "size_m": [1.0, 1.0, 1.5], "center_m": [0.0, 0.0, 0.0]}
  ],
  "panels": [
    {"name": "wing_py", "origin_m": [0.0, 0.55, -0.5], "u": [0, 1, 0], "v": [0, 0, 1],
     "length_m": 2.0, "width_m": 1.0, "cells": [200, 100],
     "steering": {"type": "single_axis", "axis": [0, 1, 0], "hinge_m": [0, 0.55, 0]}},
    {"name": "wing_my", "origin_m": [0.0, -2.55, -0.5], "u": [0, 1, 0], "v": [0, 0, 1],
     "length_m": 2.0, "width_m": 1.0, "cells": [200, 100],
     "steering": {"type": "single_axis", "axis": [0, 1, 0], "hinge_m": [0, -0.55, 0]}}
  ],
  "solver": {"method": "raytrace", "samples_per_cell": 1}
}
)json";
}

Scenario default_scenario() { return parse_scenario(default_scenario_json(), "<default scenario>", "."); }

}  // namespace umbra
