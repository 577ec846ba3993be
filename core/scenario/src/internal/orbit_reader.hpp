#pragma once
// A spacecraft's `orbit`: Keplerian elements (optionally with J2), a TLE (inline or from a file) or
// a CCSDS OEM ephemeris; each becomes the Propagator the run flies.

#include "internal/json_reader.hpp"
#include "umbra/flight/time.hpp"
#include "umbra/scenario/scenario.hpp"

#include <string>
#include <vector>

namespace umbra::internal {

/// `orbit` of `sc` for a run starting at `epoch`: the trajectory into `sc.propagator` and, for a
/// Keplerian orbit, its elements into `sc.orbit` and `sc.j2`.
void parse_orbit(const JsonNode& orbit, const FileResolver& files, const Epoch& epoch,
                 std::vector<std::string>& warnings, SpacecraftConfig& sc);

}  // namespace umbra::internal
