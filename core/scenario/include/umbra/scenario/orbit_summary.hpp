#pragma once
// What a spacecraft's orbit looks like over a run, before anything is solved: period, perigee and
// apogee, inclination, the local time of the ascending node, the eclipse fraction and the beta
// angle's range. `umbra scenario --check` prints it; any front end may.

#include "umbra/scenario/scenario.hpp"

#include <optional>

namespace umbra {

/// Steps orbit_summary evaluates at most.
inline constexpr long long kMaxSummarySamples = 100000;

struct OrbitSummary {
  /// Osculating elements at the epoch (from the propagator's state there); all 0 and `elliptic`
  /// false when that state is not on a closed orbit (an ephemeris of an escape).
  bool elliptic = true;
  double period_s = 0;              ///< two-body period 2 pi sqrt(a^3 / mu)
  double perigee_altitude_m = 0;    ///< a (1 - e) - the Earth's equatorial radius
  double apogee_altitude_m = 0;     ///< a (1 + e) - the Earth's equatorial radius
  double inclination_rad = 0;       ///< to the GCRF equator
  double ltan_h = 0;                ///< local mean solar time of the ascending node (local_time_of_node)
  /// Over the run's steps (every step, or evenly spaced ones for a long run: `steps_sampled`).
  double eclipse_fraction = 0;      ///< of the steps with the Sun partly or wholly hidden (sunlit fraction < 1)
  double umbra_fraction = 0;        ///< of the steps with the whole Sun hidden (sunlit fraction 0)
  double min_beta_rad = 0;          ///< beta_angle (orbit.hpp) of the geocentric Sun
  double max_beta_rad = 0;
  long long steps_sampled = 0;
};

/// The summary of spacecraft `index`'s orbit over the scenario's run, from the same timeline a run
/// flies (its Sun model and eclipse options); none for a fixed Sun, which has no orbit. At most
/// kMaxSummarySamples steps are evaluated, evenly spaced, so a year of one-second steps is checked
/// in about a second.
std::optional<OrbitSummary> orbit_summary(const Scenario& scenario, size_t index);

}  // namespace umbra
