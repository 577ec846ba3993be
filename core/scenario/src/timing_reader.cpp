#include "internal/timing_reader.hpp"

#include "umbra/model/limits.hpp"

#include <algorithm>
#include <optional>
#include <stdexcept>

namespace umbra::internal {

void parse_sun(const JsonNode& root, Scenario& s) {
  const JsonNode sun = root.at("sun");
  if (!sun.json().is_object()) sun.fail("must be an object with a \"model\"");
  s.sun.model = sun.at("model").as_choice(kSunModelNames);
  if (s.sun.fixed()) {
    sun.expect_object({"model", "direction_body"});
    s.sun.direction_body = sun.at("direction_body").as_nonzero_vec3().normalized();
  } else {
    sun.expect_object({"model"});
  }
}

void parse_timing(const JsonNode& root, Scenario& s) {
  const bool fixed_sun = s.sun.fixed();
  if (auto epoch = root.find("epoch")) {
    try {
      s.epoch = Epoch::from_iso8601(epoch->as_string());
    } catch (const std::invalid_argument& e) {
      epoch->fail(e.what());
    }
  } else if (!fixed_sun) {
    root.at("epoch");  // throws: missing required key
  }
  if (auto d = root.find("duration_s")) {
    s.duration_s = d->as_number();
    if (s.duration_s < 0) d->fail("must not be negative");
  }
  if (auto st = root.find("step_s")) {
    s.step_s = st->as_positive();
    if (s.duration_s > 0 && s.step_s > s.duration_s) {
      s.warnings.push_back(st->path() + ": " + std::to_string(s.step_s) + " s is longer than the run (duration_s " +
                           std::to_string(s.duration_s) + " s): the run is its first instant only");
    }
  }
  if (static_cast<double>(s.duration_s) / s.step_s > static_cast<double>(Limits::kMaxSteps)) {
    (root.has("step_s") ? root.at("step_s") : root.at("duration_s"))
        .fail("the run would have more than " + std::to_string(Limits::kMaxSteps) + " steps");
  }
}

void parse_eclipse(const JsonNode& root, Scenario& s) {
  if (auto ecl = root.find("eclipse")) {
    ecl->expect_object({"model", "atmosphere_m", "earth"});
    if (ecl->has("model")) s.eclipse.model = ecl->at("model").as_choice(kEclipseModelNames);
    if (auto atm = ecl->find("atmosphere_m")) {
      s.eclipse.atmosphere_m = atm->as_number();
      if (s.eclipse.atmosphere_m < 0 || s.eclipse.atmosphere_m > 1e6) atm->fail("must be in [0, 1e6] m");
    }
    if (auto earth = ecl->find("earth")) s.eclipse.earth = earth->as_choice(kEarthShapeNames);
  }
}

void check_spans(Scenario& s) {
  const bool fixed_sun = s.sun.fixed();
  if (s.epoch && !fixed_sun) {
    const TimeSpan run{*s.epoch, *s.epoch + s.duration_s};
    for (const SpacecraftConfig& sc : s.spacecraft) {
      const std::string prefix = sc.key_path.empty() ? "" : sc.key_path + ".";
      auto check = [&](const std::optional<TimeSpan>& span, const char* key) {
        if (span && !(span->contains(run.begin) && span->contains(run.end))) {
          throw InputError(s.source, prefix + key,
                           "covers " + span->begin.iso8601_utc(3) + " to " + span->end.iso8601_utc(3) +
                               ", not the whole run " + run.begin.iso8601_utc(3) + " to " + run.end.iso8601_utc(3));
        }
      };
      if (sc.propagator) check(sc.propagator->valid_span(), "orbit");
      // An attitude table need only cover the part of the run its mode flies.
      const std::vector<AttitudeMode>& modes = sc.attitude.modes;
      for (size_t i = 0; i < modes.size(); ++i) {
        const double from = std::max(0.0, modes[i].from_s);
        const double until = i + 1 < modes.size() ? std::min(s.duration_s, modes[i + 1].from_s) : s.duration_s;
        if (from > s.duration_s) break;
        const std::string key = modes.size() > 1 ? "attitude.modes[" + std::to_string(i) + "]" : "attitude";
        for (const AttitudeLaw* law : {&modes[i].law, modes[i].eclipse_law ? &*modes[i].eclipse_law : nullptr}) {
          if (!law || !law->history) continue;
          const TimeSpan span = law->history->valid_span();
          if (!(span.contains(run.begin + from) && span.contains(run.begin + until))) {
            throw InputError(s.source, prefix + key,
                             "covers " + span.begin.iso8601_utc(3) + " to " + span.end.iso8601_utc(3) +
                                 ", not the part of the run it flies, " + (run.begin + from).iso8601_utc(3) + " to " +
                                 (run.begin + until).iso8601_utc(3));
          }
        }
      }
    }
  }
}

}  // namespace umbra::internal
