#pragma once
// The Earth as a light source: the sunlight it reflects (albedo) and the infrared it emits, as
// seen from a spacecraft, turned into a DirectionalSource (umbra/model/radiation_source.hpp) that
// both solvers can shade direction by direction.
//
// The Earth is a sphere of radius 6378.137 km (kEarthRadiationRadius_m) whose points are
// Lambertian (earth_surface.hpp): albedo radiance a S cos(theta_sun) / pi where the point is sunlit
// (cos(theta_sun) > 0, the Sun taken from the Earth's centre), 0 on the night side; infrared
// radiance M / pi. The irradiance on a plate of normal n is the integral over the visible cap of
// L cos(theta_p) dOmega, which EarthCapQuadrature evaluates with a fixed set of directions:
//
//   E(n) ~ sum_i L(q_i) dOmega_i max(0, n . d_i),
//
// q_i the Earth point that direction d_i meets. Each direction's weight is L(q_i) dOmega_i per band.
// The quadrature and its error bound: EarthCapQuadrature below, and docs/models.md.

#include "umbra/model/geometry.hpp"
#include "umbra/model/radiation_source.hpp"
#include "umbra/flight/earth_surface.hpp"
#include "umbra/flight/orbit.hpp"
#include "umbra/flight/time.hpp"

#include <iosfwd>
#include <memory>
#include <span>
#include <vector>

namespace umbra {

/// The Earth's radius for radiation [m]: a sphere of the WGS 84 equatorial radius.
inline constexpr double kEarthRadiationRadius_m = kEarthEquatorialRadius_m;
/// Directions of the Earth cap quadrature unless the scenario says otherwise: within 0.5 % of the
/// closed forms from 400 km to GEO (docs/models.md, tests/earth_radiation_test.cpp).
inline constexpr int kDefaultEarthDirections = 256;

/// The solar flux at `sun_distance_m` from the Sun [W/m^2]: kSolarFluxAt1Au_W_m2 (1361 W/m^2,
/// power.hpp) times (1 au / d)^2. Non-positive or non-finite distances give 0.
double solar_flux_w_m2(double sun_distance_m);

/// The rotation from GCRF to the Earth-fixed frame at `t` (v_itrf = R v_gcrf): IAU 2006 frame bias
/// and precession (eraPmat06) followed by the Greenwich mean sidereal time (eraGmst06), with
/// UT1 = UTC. Nutation (< 20"), polar motion (< 1") and UT1 - UTC (< 0.9 s, 0.004 deg) are left
/// out: far below the resolution of any albedo map. Costs about a microsecond.
Mat3 earth_fixed_from_gcrf(const Epoch& t);

/// One cell of the cap quadrature. A direction at angle psi from nadir has u = 1 - cos(psi); the
/// cap's cone is u in [0, u_max], u_max = 1 - cos(rho) with sin(rho) = R / r, and solid angle
/// dOmega = 2 pi du, so a cell is a range of u / u_max and of azimuth.
struct CapCell {
  double u_fraction = 0;  ///< u / u_max of the cell's direction (the middle of its ring's solid angle)
  double cos_phi = 1;     ///< azimuth of the direction, from the reference direction
  double sin_phi = 0;
  double area_fraction = 0;  ///< the cell's share of the cone's solid angle
  int ring = 0;
};

/// Where the cap's cone lies for one spacecraft position.
struct CapFrame {
  bool visible = false;            ///< false when the spacecraft is inside the Earth or its position not finite
  Vec3 position_m = Vec3::Zero();  ///< spacecraft, GCRF
  double distance_m = 0;           ///< |position|
  Vec3 nadir = -Vec3::UnitZ();     ///< unit, toward the Earth's centre
  Vec3 e1 = Vec3::UnitX();         ///< azimuth 0: toward the reference direction, normal to nadir
  Vec3 e2 = Vec3::UnitY();         ///< nadir x e1
  double cap_u = 0;                ///< 1 - cos(rho), rho the cap's angular radius: sin(rho) = R / r
  double cone_solid_angle_sr = 0;  ///< 2 pi (1 - cos rho)
};

/// One direction of the quadrature.
struct CapSample {
  Vec3 direction = -Vec3::UnitZ();  ///< unit, from the spacecraft toward the Earth point, GCRF
  double solid_angle_sr = 0;        ///< the direction's share of the cone's solid angle
  Vec3 point_unit = Vec3::UnitZ();  ///< unit vector from the Earth's centre to the point it meets, GCRF
};

/// A deterministic quadrature of the visible Earth cap in `directions` directions: K rings about
/// nadir, ring k spanning u / u_max in [b(k / K), b((k + 1) / K)] with b(s) = 1 - (1 - s^2)^2 and
/// K = round(0.85 sqrt(D)) (equal-area rings near nadir, equal steps of the Earth-centre angle near
/// the limb, where the radiance has a square-root singularity in u: earth_radiation.cpp), each
/// ring cut into equal sectors, as many as its share of the solid angle times D (largest
/// remainders, so the total is D exactly): every cell has about the same solid angle. A cell's
/// direction is the middle of its ring's solid angle and of its sector; ring k's sectors start at
/// k times the golden angle, so no two rings line up. A fixed table: no random numbers, the same
/// directions for the same inputs in any thread, and the weights sum to the cone's solid angle.
/// Azimuth 0 points toward the Sun's side of the horizon, so for a given Sun elevation the pattern
/// sits the same way on the terminator at every step.
///
/// Error (tests/earth_radiation_test.cpp, EarthRadiation.ErrorTable prints it): the nadir plate's IR
/// is exact (its cos(psi) = 1 - u is linear in the solid angle); the albedo on a nadir plate at the
/// subsolar point and the IR on a plate with a horizontal normal are within 0.2 % at D = 256 from
/// 400 km to 35 786 km, falling about as D^-0.85 (docs/models.md has the table).
class EarthCapQuadrature {
 public:
  /// Throws std::invalid_argument unless 1 <= directions <= Limits::kMaxEarthDirections.
  explicit EarthCapQuadrature(int directions = kDefaultEarthDirections);

  int size() const { return static_cast<int>(cells_.size()); }
  int rings() const { return rings_; }
  const std::vector<CapCell>& cells() const { return cells_; }

  /// The cone seen from `r_sc_gcrf_m`, azimuth 0 toward `reference_gcrf` projected on the plane
  /// normal to nadir (a fixed direction stands in when the reference is along nadir, within 1e-9).
  CapFrame frame(const Vec3& r_sc_gcrf_m, const Vec3& reference_gcrf) const;
  /// Cell k's direction in that cone (requires frame.visible).
  CapSample sample(const CapFrame& frame, int k) const;
  /// Cells first .. first + out.size() - 1 into `out`: sample() for each, with what depends only
  /// on the ring (the angle from nadir, the distance to the point met) computed once per ring.
  void samples(const CapFrame& frame, int first, std::span<CapSample> out) const;

 private:
  std::vector<CapCell> cells_;
  int rings_ = 0;
};

/// What EarthRadiation needs of one instant; at() fills the two derived members.
struct EarthRadiationInput {
  Epoch t;
  Vec3 r_sc_gcrf_m = Vec3::Zero();   ///< spacecraft position
  Vec3 r_sun_gcrf_m = Vec3::Zero();  ///< geocentric Sun
  double solar_flux_w_m2 = 0;        ///< S at the Earth's distance from the Sun
  Mat3 itrf_from_gcrf = Mat3::Identity();

  /// S = solar_flux_w_m2(|r_sun|) and the Earth-fixed rotation earth_fixed_from_gcrf(t).
  static EarthRadiationInput at(const Epoch& t, const Vec3& r_sc_gcrf_m, const Vec3& r_sun_gcrf_m);
};

/// The Earth's albedo and infrared as a DirectionalSource. Immutable after construction; the
/// const methods may be called from any number of threads and allocate nothing beyond `out`.
class EarthRadiation {
 public:
  /// Either model may be null: no albedo (solar band 0) or no infrared (infrared band 0).
  /// Throws std::invalid_argument for a bad direction count.
  EarthRadiation(std::shared_ptr<const AlbedoModel> albedo, std::shared_ptr<const EmissionModel> emission,
                 int directions = kDefaultEarthDirections);

  /// The Earth seen from the spacecraft: quadrature().size() directions in GCRF, each weighted by
  /// the radiance at the Earth point it meets times its solid angle (solar band: albedo; infrared
  /// band: emission). Every direction is kept, night-side ones with a zero solar weight, so the count
  /// is the same at every step. Empty when the spacecraft is inside the Earth or its position is
  /// not finite. `out`'s storage is reused.
  void source_gcrf(const EarthRadiationInput& in, DirectionalSource& out) const;
  DirectionalSource source_gcrf(const EarthRadiationInput& in) const;

  const EarthCapQuadrature& quadrature() const { return quadrature_; }
  const AlbedoModel* albedo_model() const { return albedo_.get(); }
  const EmissionModel* emission_model() const { return emission_.get(); }

 private:
  std::shared_ptr<const AlbedoModel> albedo_;
  std::shared_ptr<const EmissionModel> emission_;
  EarthCapQuadrature quadrature_;
};

std::ostream& operator<<(std::ostream& os, const CapFrame& f);
std::ostream& operator<<(std::ostream& os, const CapSample& s);

}  // namespace umbra
