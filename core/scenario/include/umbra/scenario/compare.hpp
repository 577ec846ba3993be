#pragma once
// `umbra compare`: both algorithms on identical input, each checking the other. The projection
// solver is exact; the ray tracer samples cells, so the two may differ by at most the raster bound
// of the ray grid (raster_lit_fraction_bound in umbra/model/illumination.hpp, from the exact
// shadow boundary).

#include "umbra/model/illumination.hpp"
#include "umbra/model/spacecraft.hpp"

#include <cmath>
#include <string>
#include <vector>

namespace umbra {

struct PanelComparison {
  std::string name;
  double lit_raytrace = 0;
  double lit_projection = 0;
  double difference = 0;           ///< lit_raytrace - lit_projection
  double bound = 0;                ///< raster bound on |difference|
  double max_cell_difference = 0;  ///< largest |cell_raytrace - cell_projection|
  /// Cells the exact shadow boundary does not reach (exact fraction 0 or 1) where the ray tracer
  /// says otherwise: a sample there can only be wrong through a solver bug.
  long long interior_mismatches = 0;
  bool within() const { return std::abs(difference) <= bound && interior_mismatches == 0; }
};

struct Comparison {
  std::vector<PanelComparison> panels;
  double raytrace_ms = 0;  ///< one solve, after the solver was built
  double projection_ms = 0;
  double raytrace_setup_ms = 0;
  double projection_setup_ms = 0;
  bool within() const;
};

/// Builds both solvers for `spacecraft` and solves `state` with per-cell detail.
Comparison compare_solvers(const Spacecraft& spacecraft, const BodyFrameState& state, int samples_per_cell);

}  // namespace umbra
