#pragma once
// `umbra compare`: both algorithms on identical input, each checking the other. The projection
// solver is exact; the ray tracer samples, so the two may differ by at most the bound of its
// sampling, worked out from the projection's exact shadow boundary: the raster bound of the panel
// cells (raster_lit_fraction_bound, umbra/model/illumination.hpp) and the sub-triangle bound of
// every receiver (triangle_sample_area_bound, umbra/model/receiver.hpp), and from the receivers'
// bounds, one on the spacecraft's SRP force and torque (model/srp.hpp).

#include "umbra/model/illumination.hpp"
#include "umbra/model/receiver.hpp"
#include "umbra/model/spacecraft.hpp"

#include <cmath>
#include <optional>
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
  /// Rounding allowance on top of the bound (not derived: see kRoundingRel in compare.cpp).
  double tolerance = 0;
  bool within() const { return std::abs(difference) <= bound + tolerance && interior_mismatches == 0; }
};

/// One receiver (a body face group or a panel side, receiver.hpp) by both solvers.
struct FaceComparison {
  std::string name;
  double area_m2 = 0;
  double raytrace_lit_m2 = 0;
  double projection_lit_m2 = 0;
  double difference_m2 = 0;  ///< raytrace_lit_m2 - projection_lit_m2
  /// Sum over the receiver's triangles of triangle_sample_area_bound() with the projection's exact
  /// boundary at the ray tracer's subdivision, times the Earth's sunlit fraction.
  double bound_m2 = 0;
  /// Rounding allowance on top of the bound (not derived: see kRoundingRel in compare.cpp).
  double tolerance_m2 = 0;
  double centroid_distance_m = 0;  ///< |lit centroid (rays) - lit centroid (projection)|
  /// Bound on centroid_distance_m that follows from bound_m2 (derivation in compare.cpp).
  double centroid_bound_m = 0;
  double tolerance_m = 0;  ///< rounding allowance on the centroid distance (not derived)
  bool within() const {
    return std::abs(difference_m2) <= bound_m2 + tolerance_m2 && centroid_distance_m <= centroid_bound_m + tolerance_m;
  }
};

/// The spacecraft's total SRP (body frame, about Spacecraft::srp's centre of mass) by both solvers,
/// with the bound on their difference that follows from the receivers' bounds.
struct SrpComparison {
  Vec3 raytrace_force_N = Vec3::Zero();
  Vec3 projection_force_N = Vec3::Zero();
  Vec3 raytrace_torque_Nm = Vec3::Zero();
  Vec3 projection_torque_Nm = Vec3::Zero();
  double force_difference_N = 0;    ///< |raytrace - projection|
  double torque_difference_Nm = 0;  ///< |raytrace - projection|
  double force_bound_N = 0;
  double torque_bound_Nm = 0;
  double force_tolerance_N = 0;  ///< rounding allowance (not derived)
  double torque_tolerance_Nm = 0;
  double pressure_pa = 0;
  bool within() const {
    return force_difference_N <= force_bound_N + force_tolerance_N &&
           torque_difference_Nm <= torque_bound_Nm + torque_tolerance_Nm;
  }
};

/// The Earth's light (BodyFrameState::earth) on one panel side by both solvers [W/m^2 per band].
/// The projection is exact for the source's directions; the rays sample each side on the Earth
/// grid (RaytraceOptions::earth_samples_per_m2), so per band
///   |E_rays - E_proj| <= sum_i w_i cos_i delta_i / A,
/// delta_i the sub-triangle bound (triangle_sample_area_bound) of the side's triangles at the Earth
/// grid's subdivision, with the projection's exact shadow boundary along direction i.
struct EarthComparison {
  std::string name;  ///< `<panel>:front` or `<panel>:back`
  BandIrradiance raytrace;
  BandIrradiance projection;
  BandIrradiance difference;  ///< raytrace - projection
  BandIrradiance bound;       ///< on |difference|, per band
  BandIrradiance unshadowed;  ///< sum_i w_i max(0, n . d_i): the side's light were nothing to shade it
  /// Rounding allowance on top of the bound: kRoundingRel (compare.cpp) of the side's unshadowed
  /// irradiance, per band (not derived).
  BandIrradiance tolerance;
  bool within() const {
    return std::abs(difference.solar_w_m2) <= bound.solar_w_m2 + tolerance.solar_w_m2 &&
           std::abs(difference.infrared_w_m2) <= bound.infrared_w_m2 + tolerance.infrared_w_m2;
  }
};

struct Comparison {
  std::vector<PanelComparison> panels;
  std::vector<FaceComparison> faces;  ///< every receiver, in ShadowSolver::receivers() order
  /// With an Earth source (BodyFrameState::earth): each panel's front then back, in panel order;
  /// empty otherwise.
  std::vector<EarthComparison> earth;
  /// With Spacecraft::srp and optical properties on every receiver; otherwise none.
  std::optional<SrpComparison> srp;
  double raytrace_ms = 0;  ///< one solve, after the solver was built
  double projection_ms = 0;
  double raytrace_setup_ms = 0;
  double projection_setup_ms = 0;
  bool within() const;  ///< every panel, every face and the SRP
};

struct CompareOptions {
  int samples_per_cell = 1;  ///< k x k rays per panel cell
  /// The ray tracer's receiver density (RaytraceOptions::face_samples_per_m2); the scenario's
  /// default (SolverConfig::face_samples_per_m2).
  double face_samples_per_m2 = kDefaultFaceSamplesPerM2;
  /// The ray tracer's Earth grid (RaytraceOptions::earth_samples_per_m2), for the Earth's bound.
  double earth_samples_per_m2 = kDefaultEarthSamplesPerM2;
  /// Radiation pressure flux / c for the SRP comparison [Pa]; the default is 1361 W/m^2 (the
  /// flux at 1 au) over c. compare_instant() passes the flux at the spacecraft's distance.
  double pressure_pa = 1361.0 / 299792458.0;
};

/// Builds both solvers for `spacecraft` and solves `state` with per-cell detail and every receiver.
Comparison compare_solvers(const Spacecraft& spacecraft, const BodyFrameState& state, const CompareOptions& options);
inline Comparison compare_solvers(const Spacecraft& spacecraft, const BodyFrameState& state, int samples_per_cell) {
  CompareOptions options;
  options.samples_per_cell = samples_per_cell;
  return compare_solvers(spacecraft, state, options);
}

}  // namespace umbra
