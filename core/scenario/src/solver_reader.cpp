#include "internal/solver_reader.hpp"

#include "umbra/model/limits.hpp"

#include <cstdint>

namespace umbra::internal {

void parse_solver(const JsonNode& root, Scenario& s) {
  if (auto solver = root.find("solver")) {
    solver->expect_object({"method", "samples_per_cell", "adaptive", "adaptive_spacing", "sun_disk", "sun_disk_samples",
                           "sun_disk_seed", "face_samples_per_m2"});
    if (auto density = solver->find("face_samples_per_m2")) {
      s.solver.face_samples_per_m2 = density->as_positive();
      if (s.solver.face_samples_per_m2 > Limits::kMaxFaceSamplesPerM2) {
        density->fail("must not exceed " + std::to_string(static_cast<long long>(Limits::kMaxFaceSamplesPerM2)) +
                      " (1 mm pitch)");
      }
    }
    if (solver->has("method")) s.solver.method = solver->at("method").as_choice(kSolverMethodNames);
    if (auto adaptive = solver->find("adaptive")) {
      if (!adaptive->json().is_boolean()) adaptive->fail("must be true or false");
      s.solver.adaptive = adaptive->json().get<bool>();
    }
    if (auto spacing = solver->find("adaptive_spacing")) {
      s.solver.adaptive_spacing = spacing->as_positive_int(1024);
      // Blocks are whole 4 x 4 ray packets, so the lattice pitch is a multiple of 4.
      if (s.solver.adaptive_spacing % 4 != 0) spacing->fail("must be a multiple of 4");
    }
    if (auto disk = solver->find("sun_disk")) {
      if (!disk->json().is_boolean()) disk->fail("must be true or false");
      s.solver.sun_disk = disk->json().get<bool>();
    }
    if (auto samples = solver->find("sun_disk_samples")) {
      s.solver.sun_disk_samples = samples->as_positive_int(Limits::kMaxSunDiskSamples);
    }
    if (auto seed = solver->find("sun_disk_seed")) {
      // Any 64-bit seed; JSON keeps integers up to 2^64 - 1 exactly (a double would round them).
      if (!seed->json().is_number_unsigned()) seed->fail("must be a non-negative integer");
      s.solver.sun_disk_seed = seed->json().get<std::uint64_t>();
    }
    if (solver->has("samples_per_cell")) {
      const JsonNode k = solver->at("samples_per_cell");
      s.solver.samples_per_cell = k.as_positive_int(Limits::kMaxSamplesPerCell);
      for (const SpacecraftConfig& sc : s.spacecraft) {
        for (const Panel& p : sc.spacecraft.panels) {
          const long long samples =
              static_cast<long long>(p.cell_count()) * s.solver.samples_per_cell * s.solver.samples_per_cell;
          if (samples > Limits::kMaxSamplesPerPanel) {
            k.fail("panel '" + p.name + "' would need " + std::to_string(samples) + " rays, more than the limit of " +
                   std::to_string(Limits::kMaxSamplesPerPanel));
          }
        }
      }
    }
  }
}

}  // namespace umbra::internal
