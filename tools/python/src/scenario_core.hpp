#pragma once
// ScenarioCore: the parsed scenario every binding works on (umbra.Scenario wraps one), shared by
// the results that need it, with the checks of the arguments that name a part of it.

#include "umbra/flight/time.hpp"
#include "umbra/scenario/scenario.hpp"

#include <pybind11/pybind11.h>

#include <memory>
#include <optional>
#include <string>

namespace umbra::python {

struct ScenarioCore {
  std::shared_ptr<const Scenario> scenario;
  std::string text;  ///< the JSON text it was parsed from: what the run's fingerprint covers

  const Scenario& s() const { return *scenario; }

  /// The index of a `spacecraft` argument; InputError naming `function` when out of range.
  size_t spacecraft_argument(const std::string& function, long long index) const;

  /// The instant of an `at` argument, by the library's rule for every front end (parse_instant:
  /// ISO-8601 UTC or seconds since the epoch, inside the run's span, none for a fixed Sun); its
  /// refusal names the function and the argument, as the other argument errors do.
  std::optional<Epoch> instant(const std::string& function, const std::optional<std::string>& at) const;
};

/// The Python class of ScenarioCore, to which each area's bindings add their methods.
using ScenarioClass = pybind11::class_<ScenarioCore, std::shared_ptr<ScenarioCore>>;

}  // namespace umbra::python
