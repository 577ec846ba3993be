#pragma once
// The finite solar disk (issue 9, item 2). The paper traces parallel rays from a point Sun; the
// real Sun is a disk of 0.266 deg radius at 1 au, so a shadow edge at distance d from the panel
// has a penumbra 2 d tan(alpha) wide. SunDiskSolver gives any ShadowSolver that penumbra by
// solving once per direction of a quadrature over the disk and averaging: the ray tracer then
// traces D passes, each with one direction shared by all cells (coherent packets, culling and the
// adaptive mode all keep working), and the projection solver integrates each direction exactly,
// so its only error is the quadrature's.
//
// The disk is uniform (no limb darkening). Limb darkening concentrates the light toward the
// centre; with the linear law I(mu) = 1 - u (1 - mu) and u = 0.6 (roughly the Sun's over a solar
// cell's band) the penumbra profile is 9 % steeper in its middle and differs from the uniform
// disk's by at most 0.020 of the light (at 0.53 of the half-width from the middle); its width does
// not change. That 0.020 is below the D = 64 quadrature's 0.057 (below).
//
// Quadrature error. The D directions are one per stratum of equal solid angle (annuli), so the
// lit fraction behind a straight edge is the share of directions on one side of a line across
// the disk, against the true share of the disk's area. The largest such difference over edge
// orientations and offsets (the quadrature's half-plane discrepancy), measured exactly over the
// offsets for 720 orientations and seeds 0..9 (SunDisk.MeasuredHalfPlaneDiscrepancy in
// tests/sun_disk_test.cpp prints it), is
//   D = 16: 0.147, D = 64: 0.057 (mean over orientations 0.039), D = 256: 0.022, D = 1024: 0.008
// (about 1.3 D^-3/4) of a cell's lit fraction, and only in cells inside a penumbra; the totals
// of a panel err by that times the penumbra's share of the panel. With the projection solver
// this is the whole error (each direction is exact). The outermost directions lie beyond
// sqrt(1 - 1/D) of the disk's radius, so a penumbra's measured extent reaches 0.94 (D = 64) to
// 0.98 (D = 256) of 2 d tan(alpha).

#include "umbra/model/constants.hpp"
#include "umbra/model/geometry.hpp"
#include "umbra/model/illumination.hpp"
#include "umbra/model/spacecraft.hpp"

#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

namespace umbra {

/// Angular radius [rad] of the solar disk seen from `distance_m` from the Sun's centre:
/// asin(R_sun / d) with the IAU 2015 nominal solar radius (Resolution B3, 695 700 km,
/// kSunRadius_m); 0.2666 deg at 1 au.
double sun_angular_radius(double distance_m);

/// Settings of the quadrature over the solar disk.
struct SunDiskOptions {
  int samples = 64;        ///< D: directions per step, 1 ... 1024
  std::uint64_t seed = 0;  ///< picks the jitter; the same seed gives the same directions
};

/// The quadrature's points in the unit disk, one per stratum, all weighted 1/D. Stratum k is the
/// annulus between radii sqrt(k / D) and sqrt((k + 1) / D), 1/D of the disk's area; its point lies
/// at a radius jittered inside the annulus by a hash of (seed, k), at the angle turn + k g with g
/// the golden angle pi (3 - sqrt 5) (Vogel's sunflower spiral, 1979) and `turn` a hash of the seed.
/// The golden angle spreads every run of consecutive points evenly round the disk, so the strata
/// are balanced in angle too. Deterministic; different seeds give different points.
/// Throws std::invalid_argument unless 1 <= D <= 1024.
std::vector<Vec2> sun_disk_pattern(const SunDiskOptions& options);

/// Places `pattern` on the sky: the unit directions of a disk of angular radius `alpha_rad`
/// (0 < alpha < pi/2) around the unit vector `centre`, uniform in solid angle (a pattern point at
/// radius r goes to the angle theta from the centre with 1 - cos theta = r^2 (1 - cos alpha), so
/// every direction is within alpha of the centre and equal areas of the disk stay equal solid
/// angles). `out` is resized to the pattern's size; its capacity is reused.
void sun_disk_directions(const std::vector<Vec2>& pattern, const Vec3& centre, double alpha_rad,
                         std::vector<Vec3>& out);

/// A ShadowSolver that sees the Sun as a disk. Wraps another solver; with
/// state.sun_angular_radius_rad <= 0 it forwards the call unchanged (bit-identical to the inner
/// solver: the paper's parallel rays), and in full Earth eclipse too (every direction is dark). Otherwise it solves
/// once per direction of the quadrature, with sun_body replaced by that direction, and averages the shadow area, lit
/// area, lit fraction and every cell's lit fraction; the incidence stays the disk centre's. The irradiance therefore
/// uses the centre's cos(incidence) for the whole disk: the neglected covariance between the
/// direction's cosine and its visibility is below alpha tan(incidence) of the penumbra's share of
/// the light (0.8 % of it at 60 deg incidence for the real Sun).
///
/// Not thread-safe, like the solvers it wraps; no allocation in the steady state.
class SunDiskSolver final : public ShadowSolver {
 public:
  /// `spacecraft` gives the panels' normals, for the centre's incidence. Throws
  /// std::invalid_argument for a null solver or bad options.
  SunDiskSolver(std::unique_ptr<ShadowSolver> inner, const Spacecraft& spacecraft, const SunDiskOptions& options = {});

  std::string_view method() const override { return inner_->method(); }

  const SunDiskOptions& options() const { return options_; }
  /// The directions the last solve() used (empty when it forwarded a point Sun).
  const std::vector<Vec3>& last_directions() const { return directions_; }

 private:
  /// Solves every panel (not only those the disk's centre reaches) as the average over the disk.
  void solve_lit_panels(const SolveStep& step, Illumination& out) override;

  std::unique_ptr<ShadowSolver> inner_;
  SunDiskOptions options_;
  std::vector<Vec3> panel_normals_;  ///< at the scenario pose
  std::vector<Vec2> pattern_;
  std::vector<Vec3> directions_;
  BodyFrameState direction_state_;  ///< the step's state with one disk direction
  Illumination scratch_;            ///< one direction's result
  std::vector<Vec3> face_centroids_;  ///< each receiver's own centroid, for one left unlit by every direction
};

}  // namespace umbra
