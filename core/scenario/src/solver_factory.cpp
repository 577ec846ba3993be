#include "umbra/scenario/solver_factory.hpp"

#include "umbra/model/sun_disk.hpp"
#include "umbra/projection/contour_projection_solver.hpp"
#include "umbra/raytrace/embree_shadow_solver.hpp"

namespace umbra {

namespace {

std::unique_ptr<ShadowSolver> make_point_sun_solver(SolverMethod method, const Scenario& scenario,
                                                    const Spacecraft& spacecraft) {
  if (method == SolverMethod::raytrace) {
    RaytraceOptions options;
    options.samples_per_cell = scenario.solver.samples_per_cell;
    options.adaptive = scenario.solver.adaptive;
    options.adaptive_spacing = scenario.solver.adaptive_spacing;
    options.face_samples_per_m2 = scenario.solver.face_samples_per_m2;
    return std::make_unique<EmbreeShadowSolver>(spacecraft, options);
  }
  return std::make_unique<ContourProjectionSolver>(spacecraft);
}

}  // namespace

std::unique_ptr<ShadowSolver> make_solver(SolverMethod method, const Scenario& scenario, const Spacecraft& spacecraft) {
  auto solver = make_point_sun_solver(method, scenario, spacecraft);
  if (!scenario.solver.sun_disk) return solver;
  SunDiskOptions disk;
  disk.samples = scenario.solver.sun_disk_samples;
  disk.seed = scenario.solver.sun_disk_seed;
  return std::make_unique<SunDiskSolver>(std::move(solver), spacecraft, disk);
}

}  // namespace umbra
