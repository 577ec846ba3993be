#pragma once
// What the cost estimates (cost.hpp) need to know of one spacecraft, worked out once: its cells,
// triangles and receivers, and the widths of what its rows and documents print. The run API keeps
// them per spacecraft in InstantSolver, so a service asking the same scenario again does not walk
// the mesh for every request; and the instants' placement, which both the solve and its estimate
// use.

#include "umbra/scenario/cost.hpp"
#include "umbra/scenario/run.hpp"

#include <cstddef>
#include <vector>

namespace umbra::internal {

struct CraftFigures {
  int panels = 0;
  long long cells = 0;
  long long largest_panel_cells = 0;
  long long triangles = 0;
  long long receiver_samples = 0;          ///< at the scenario's face_samples_per_m2
  long long largest_triangle_samples = 0;  ///< a triangle's samples are traced in one batch
  size_t receivers = 0;
  size_t receiver_name_bytes = 0;
  size_t panel_name_bytes = 0;
  /// One line per body face group in faces.csv: its fixed characters (name, area) and whether
  /// it has an absorbed flux.
  struct FaceRow {
    size_t fixed = 0;
    bool optical = false;
  };
  std::vector<FaceRow> face_rows;
  /// One line per panel in timeseries.csv: its fixed characters (name, hinge fields of a panel
  /// that does not turn about them) and its variable ones; the strings of its electrical layout.
  struct PanelRow {
    size_t name = 0;
    int turning_hinges = 0;  ///< 0 fixed, 1 single-axis, 2 two-axis
    bool power = false;
    size_t strings = 0;
  };
  std::vector<PanelRow> panel_rows;
  bool srp = false;
  bool mass = false;
  double largest_position_m = 0;  ///< |GCRF coordinate| over the run (sampled), 0 for a fixed Sun
};

CraftFigures craft_figures(const Scenario& scenario, size_t spacecraft);

WorkEstimate estimate_instant(const Scenario& scenario, const InstantRequest& request, const CraftFigures& figures,
                              const StepState* state);
/// The same for an instant not yet placed: placed here when that tightens the bound.
WorkEstimate estimate_unplaced_instant(const Scenario& scenario, const InstantRequest& request,
                                       const CraftFigures& figures);

/// Throws InputError naming the scenario for a spacecraft index outside it.
void check_spacecraft(const Scenario& scenario, size_t index);
/// Where the instant is, as a run has it (steering replayed); the solve is left to the caller.
Instant place_instant(const Scenario& scenario, const InstantRequest& request);

}  // namespace umbra::internal
