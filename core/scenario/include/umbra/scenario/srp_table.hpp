#pragma once
// The SRP of a spacecraft as a table over the Sun's direction in its body frame, for the orbit
// tools that read one (GMAT's SPADSRPFile, STK's tabulated area vectors, or any CSV reader): for
// every azimuth/elevation of a grid, the force and the torque about the centre of mass, with the
// scenario's solver, bounces and re-emission, per unit solar flux.
//
// Definition. The Sun's direction from the spacecraft in the body frame is
//   s(az, el) = (cos el cos az, cos el sin az, sin el),
// az in [-180, 180] and el in [-90, 90] degrees, both ends included, in steps of step_deg (which
// must divide 180). At each s the spacecraft is solved as a fixed-Sun scenario's first step would
// be (SpacecraftTimeline::state_toward): the Sun 1 au away, no eclipse, every articulated panel
// turned straight to its steering law's best angle for s (no rate limit), the solar disk of 1 au
// when solver.sun_disk is on. The table holds F / Phi and T / Phi, the step's SRP force and torque
// (step_srp: the direct light, the reflections with srp.bounces > 1, the re-emission) divided by the
// flux Phi that produced them, in N per W/m^2 and N m per W/m^2: everything scales with the flux, so
// a tool multiplies by the flux at the spacecraft, Phi(r) = 1361 W/m^2 (1 au / r)^2, and by its
// eclipse factor. The SPAD file holds c F / Phi [m^2] (GMAT's and SPAD's area vector, F = P A).

#include "umbra/model/geometry.hpp"
#include "umbra/scenario/scenario.hpp"

#include <atomic>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace umbra {

struct SrpTableRequest {
  size_t spacecraft = 0;
  double step_deg = 5.0;               ///< grid step [deg]: divides 180, at least Limits::kMinSrpTableStepDeg
  std::optional<SolverMethod> method;  ///< none: the scenario's solver.method
  const std::atomic<bool>* cancel = nullptr;  ///< checked between batches of directions
  /// Called after each batch with (directions done, directions in all); may be empty.
  std::function<void(long long, long long)> progress;
};

struct SrpTableRow {
  double azimuth_deg = 0.0;
  double elevation_deg = 0.0;
  Vec3 force_per_flux = Vec3::Zero();   ///< F / Phi, body frame [N / (W/m^2)]
  Vec3 torque_per_flux = Vec3::Zero();  ///< T / Phi about the centre of mass, body frame [N m / (W/m^2)]
  double lit_area_m2 = 0.0;             ///< sum of the receivers' lit areas [m^2]
  double cross_section_m2 = 0.0;        ///< the intercepted power / Phi: sum of lit area x cos(incidence) [m^2]
};

struct SrpTable {
  std::string scenario;   ///< Scenario::name
  std::string spacecraft; ///< its name
  SolverMethod method = SolverMethod::projection;
  int bounces = 1;
  Reemission reemission = Reemission::none;
  double step_deg = 5.0;
  Vec3 center_of_mass_m = Vec3::Zero();
  /// Azimuth outer (-180 first), elevation inner (-90 first): (360 / step + 1) x (180 / step + 1)
  /// rows, SPAD's order. Azimuth 180 repeats -180 and each pole repeats over the azimuths: the
  /// distinct directions are solved once and copied.
  std::vector<SrpTableRow> rows;
  bool complete = false;  ///< false when cancelled (rows then incomplete)
  long long directions = 0;  ///< distinct directions solved
};

/// s(az, el) as above, unit; exact (0 or +-1 components) where az or el is a multiple of 90 deg.
Vec3 sun_direction_body(double azimuth_deg, double elevation_deg);

/// Throws InputError for a spacecraft index out of range, a spacecraft without an `srp` block, a
/// step out of range (below Limits::kMinSrpTableStepDeg, above 90) or not dividing 180, and, with
/// `spad`, a step that is not whole degrees: what srp_table() and srp_table_spad() refuse, for a
/// front end that wants to refuse before it starts (a service job).
void check_srp_table_request(const Scenario& scenario, const SrpTableRequest& request, bool spad = false);

/// The table, in parallel (oneTBB, one solver and tracer per thread), bit-identical for any thread
/// count. Throws as check_srp_table_request().
SrpTable srp_table(const Scenario& scenario, const SrpTableRequest& request);

/// srp_table.csv: a header line, then one line per row (the columns' units in their names).
std::string srp_table_csv(const SrpTable& table);

/// The table as a SPAD file ("Analysis Type: Area", the force as an area vector c F / Phi [m^2]
/// indexed by the Sun's direction from the spacecraft, as GMAT's SPADFileReader reads it). Throws
/// InputError ("--format spad") when the step is not a whole number of degrees: GMAT and STK read
/// integer steps only.
std::string srp_table_spad(const SrpTable& table);

/// Writes `dir`/srp_table.csv and, with `spad`, `dir`/srp_table.spad (each to a `.partial` file,
/// then renamed, so a reader never sees half a table), making `dir` if needed; returns the paths
/// written. Throws OutputError naming the file that cannot be written, InputError as
/// srp_table_spad does (before anything is written).
std::vector<std::filesystem::path> write_srp_table(const SrpTable& table, const std::filesystem::path& dir,
                                                   bool spad);

}  // namespace umbra
