#pragma once
// Scenario tests written as JSON: the parse, and a table of one-key edits each of which the reader
// must refuse with its key path. Header-only: the tests that include it link umbra::scenario and
// nlohmann_json.

#include "umbra/scenario/scenario.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <functional>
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

/// Each case's edit of `good`, read by parse, must be refused with an InputError at its key path.
template <class Parse>
void expect_each_key_refused(const std::vector<BadKey>& cases, const nlohmann::json& good, Parse parse) {
  for (const BadKey& c : cases) {
    nlohmann::json j = good;
    c.edit(j);
    EXPECT_TRUE(throws_input_error([&] { (void)parse(j); }, {.location = c.location, .words = {c.words}})) << c.what;
  }
}

}  // namespace umbra::test
