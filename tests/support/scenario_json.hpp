#pragma once
// Scenario tests written as JSON: the parse, and a table of one-key edits each of which the reader
// must refuse with its key path. Header-only: the tests that include it link umbra::scenario and
// nlohmann_json.

#include "umbra/scenario/scenario.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "support/input_error.hpp"

namespace umbra::test {

/// The scenario `j` as a file `file` in the current folder would give.
inline Scenario parse_scenario_json(const nlohmann::json& j, const std::string& file) {
  return parse_scenario(j.dump(), file, std::filesystem::path("."));
}

/// One defect in a good scenario, and the key path and words the refusal must name.
struct BadKey {
  const char* what;  ///< the defect, for the failure message
  std::function<void(nlohmann::json&)> edit;
  const char* location;
  const char* words;
};

/// Each case's edit of `good`, read by parse, must be refused with an InputError at its key path
/// (and, given `file`, naming that file).
template <class Parse>
void expect_each_key_refused(const std::vector<BadKey>& cases, const nlohmann::json& good, Parse parse,
                             std::optional<std::string> file = std::nullopt) {
  for (const BadKey& c : cases) {
    nlohmann::json j = good;
    c.edit(j);
    EXPECT_TRUE(throws_input_error([&] { (void)parse(j); }, {.file = file, .location = c.location, .words = {c.words}}))
        << c.what;
  }
}

/// A 1 m^2 plate facing a fixed Sun at 1 au, nothing shadowing it, with a thermal block (it reaches
/// (a S / (sigma (e_f + e_b)))^(1/4)); with `cells`, also an electrical layout of rows of 4 cells.
inline nlohmann::json sun_facing_thermal_plate(bool cells = false) {
  nlohmann::json j = nlohmann::json::parse(R"({
    "name": "plate", "duration_s": 7200, "step_s": 60,
    "sun": {"model": "fixed", "direction_body": [0, 0, 1]},
    "body": [{"type": "box", "name": "stub", "size_m": [0.1, 0.1, 0.1], "center_m": [0, 0, -5]}],
    "panels": [{"name": "plate", "origin_m": [0, 0, 0], "u": [1, 0, 0], "v": [0, 1, 0], "length_m": 1,
                "width_m": 1, "cells": [4, 4],
                "thermal": {"absorptance_front": 0.9, "absorptance_back": 0.2, "emissivity_front": 0.85,
                            "emissivity_back": 0.75, "heat_capacity_j_m2_k": 1500, "initial_c": -40}}]
  })");
  if (cells) j["panels"][0]["electrical"] = {{"strings", {{"layout", "rows"}, {"cells_per_string", 4}}}};
  return j;
}

}  // namespace umbra::test
