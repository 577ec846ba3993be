#include "umbra/scenario/compare.hpp"

#include "umbra/projection/contour_projection_solver.hpp"
#include "umbra/raytrace/embree_shadow_solver.hpp"

#include <chrono>
#include <cmath>

namespace umbra {

namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// A cell fraction this close to 0 or 1 counts as a cell the boundary does not cross: the exact
// per-cell areas are accumulated in double over the boundary, so interior cells carry rounding of
// about 1e-15, far below this.
constexpr double kInteriorTolerance = 1e-9;

}  // namespace

bool Comparison::within() const {
  for (const PanelComparison& p : panels) {
    if (!p.within()) return false;
  }
  return true;
}

Comparison compare_solvers(const Spacecraft& spacecraft, const BodyFrameState& state, int samples_per_cell) {
  Comparison c;
  const SolveOptions options{true};

  auto t0 = std::chrono::steady_clock::now();
  RaytraceOptions ray_options;
  ray_options.samples_per_cell = samples_per_cell;
  EmbreeShadowSolver ray(spacecraft, ray_options);
  c.raytrace_setup_ms = ms_since(t0);
  t0 = std::chrono::steady_clock::now();
  const Illumination by_ray = ray.solve(state, options);
  c.raytrace_ms = ms_since(t0);

  t0 = std::chrono::steady_clock::now();
  ContourProjectionSolver projection(spacecraft);
  c.projection_setup_ms = ms_since(t0);
  t0 = std::chrono::steady_clock::now();
  const Illumination exact = projection.solve(state, options);
  c.projection_ms = ms_since(t0);

  for (size_t p = 0; p < spacecraft.panels.size(); ++p) {
    const PanelIllumination& a = by_ray.panels[p];
    const PanelIllumination& b = exact.panels[p];
    PanelComparison pc;
    pc.name = a.name;
    pc.lit_raytrace = a.lit_fraction;
    pc.lit_projection = b.lit_fraction;
    pc.difference = a.lit_fraction - b.lit_fraction;
    const Panel panel =
        state.panel_poses.empty() ? spacecraft.panels[p] : spacecraft.panels[p].transformed(state.panel_poses[p]);
    pc.bound = raster_lit_fraction_bound(panel, samples_per_cell, projection.last_shadow()[p].boundary_segments(panel));
    for (size_t k = 0; k < a.cell_lit_fraction.size(); ++k) {
      const double ex = b.cell_lit_fraction[k];
      pc.max_cell_difference = std::max(pc.max_cell_difference, std::abs(a.cell_lit_fraction[k] - ex));
      const bool interior = ex < kInteriorTolerance || ex > 1.0 - kInteriorTolerance;
      if (interior && std::abs(a.cell_lit_fraction[k] - std::round(ex)) > 0.0) ++pc.interior_mismatches;
    }
    c.panels.push_back(pc);
  }
  return c;
}

}  // namespace umbra
