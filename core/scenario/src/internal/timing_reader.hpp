#pragma once
// When the run is and what light it has: the `sun`, the `epoch`, `duration_s` and `step_s`, the
// `eclipse` model, and the spans of ephemeris files and attitude tables against the run.

#include "internal/json_reader.hpp"
#include "umbra/scenario/scenario.hpp"

namespace umbra::internal {

/// `sun`: the model, and for a fixed Sun its direction in the body frame.
void parse_sun(const JsonNode& root, Scenario& s);

/// `epoch`, `duration_s`, `step_s` and the step-count limit.
void parse_timing(const JsonNode& root, Scenario& s);

/// `eclipse`: the Earth's shadow model.
void parse_eclipse(const JsonNode& root, Scenario& s);

/// Ephemeris files and attitude tables cover a finite span: the whole run must lie inside it.
void check_spans(Scenario& s);

}  // namespace umbra::internal
