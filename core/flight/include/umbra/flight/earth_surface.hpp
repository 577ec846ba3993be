#pragma once
// What the Earth's surface (with its atmosphere and clouds, seen from space) reflects and emits:
// the albedo a (the share of the incident sunlight sent back to space) and the outgoing longwave
// exitance M (thermal infrared, W/m^2), as functions of the place and the date. The Earth is a
// sphere for radiation (earth_radiation.hpp) and every point is Lambertian: its albedo radiance is
// a S cos(theta_sun) / pi and its infrared radiance M / pi (docs/models.md, "Earth radiation").
//
// Models: constant; Knocke, Ries & Tapley (1988), the zonal second-degree model with a seasonal
// first-degree term that Orekit (KnockeRediffusedForceModel) and CNES PATRIUS (KnockeRiesModel)
// implement; and a latitude/longitude grid read from a CSV file (e.g. a CERES map).
//
// The models evaluate a batch of points for one instant, so that what depends on the date alone
// (Knocke's seasonal term) is computed once per step, not once per point.

#include "umbra/model/geometry.hpp"
#include "umbra/flight/time.hpp"

#include <iosfwd>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace umbra {

/// A point of the Earth's surface (a sphere), as a unit vector from the Earth's centre in the
/// Earth-fixed frame (x toward the Greenwich meridian on the equator, z the pole; see
/// earth_fixed_from_gcrf in earth_radiation.hpp). Latitude and longitude are geocentric.
struct EarthPoint {
  Vec3 unit_itrf = Vec3::UnitX();

  double sin_latitude() const { return unit_itrf.z(); }
  double latitude_rad() const;   ///< geocentric latitude, [-pi/2, pi/2]
  double longitude_rad() const;  ///< east longitude, (-pi, pi]
  /// The point at geocentric latitude and east longitude [rad].
  static EarthPoint from_lat_lon(double latitude_rad, double longitude_rad);
};

/// The Earth's albedo a in [0, 1] as a function of place and date.
class AlbedoModel {
 public:
  virtual ~AlbedoModel() = default;
  virtual std::string_view name() const = 0;
  /// out[i] = the albedo at points[i] at `t` (out.size() == points.size()).
  virtual void albedo(const Epoch& t, std::span<const EarthPoint> points, std::span<double> out) const = 0;
  /// One point (a convenience over the batch).
  double albedo_at(const EarthPoint& point, const Epoch& t) const;
};

/// The Earth's outgoing longwave exitance M [W/m^2] (its IR radiance is M / pi).
class EmissionModel {
 public:
  virtual ~EmissionModel() = default;
  virtual std::string_view name() const = 0;
  /// out[i] = the exitance at points[i] at `t`; `solar_flux_w_m2` is the flux S at the Earth's
  /// distance from the Sun, which emissivity models scale (M = e S / 4).
  virtual void exitance(const Epoch& t, double solar_flux_w_m2, std::span<const EarthPoint> points,
                        std::span<double> out) const = 0;
  double exitance_at(const EarthPoint& point, const Epoch& t, double solar_flux_w_m2) const;
};

/// The same albedo everywhere and always.
class ConstantAlbedo final : public AlbedoModel {
 public:
  /// Throws std::invalid_argument unless 0 <= value <= 1.
  explicit ConstantAlbedo(double value);
  std::string_view name() const override { return "constant"; }
  void albedo(const Epoch& t, std::span<const EarthPoint> points, std::span<double> out) const override;
  double value() const { return value_; }

 private:
  double value_;
};

/// The same outgoing longwave radiation everywhere and always (237 W/m^2 is the CERES global
/// annual mean, Loeb et al. 2018; Lambertian radiance OLR / pi).
class ConstantEmission final : public EmissionModel {
 public:
  /// Throws std::invalid_argument unless 0 <= olr_w_m2 <= 1e4 and finite.
  explicit ConstantEmission(double olr_w_m2);
  std::string_view name() const override { return "constant"; }
  void exitance(const Epoch& t, double solar_flux_w_m2, std::span<const EarthPoint> points,
                std::span<double> out) const override;
  double olr_w_m2() const { return olr_w_m2_; }

 private:
  double olr_w_m2_;
};

/// Knocke, Ries & Tapley (1988), "Earth radiation pressure effects on satellites", AIAA 88-4292:
///   a(phi, t) = a0 + a1(t) P1(sin phi) + a2 P2(sin phi),   a1 = c0 + c1 cos w(t - t0) + c2 sin w(t - t0)
///   e(phi, t) = e0 + e1(t) P1(sin phi) + e2 P2(sin phi),   e1 = k0 + k1 cos w(t - t0) + k2 sin w(t - t0)
/// with P1(x) = x, P2(x) = (3 x^2 - 1) / 2, phi the geocentric latitude, w = 2 pi / 365.25 d and
/// t0 = 1981-12-22T00:00:00 UTC (the December solstice of the fit's data year). The defaults are
/// the paper's: a0 = 0.34, c0 = 0, c1 = 0.10, c2 = 0, a2 = 0.29; e0 = 0.68, k0 = 0, k1 = -0.07,
/// k2 = 0, e2 = -0.18, as Orekit and PATRIUS have them. Signs: at t0 (northern winter) the northern
/// hemisphere reflects more (a1 = +0.10: snow, ice, a low Sun) and emits less (e1 = -0.07: cold);
/// half a year later the reverse. t - t0 is continuous (Orekit); PATRIUS truncates it to whole
/// days, which moves the seasonal term by less than 2 pi / 365 of c1 (< 0.002 of albedo).
struct KnockeCoefficients {
  double a0 = 0.34, c0 = 0.0, c1 = 0.10, c2 = 0.0, a2 = 0.29;
  double e0 = 0.68, k0 = 0.0, k1 = -0.07, k2 = 0.0, e2 = -0.18;
  double period_days = 365.25;  ///< of the seasonal term
};

/// t0 of the Knocke model: 1981-12-22T00:00:00 UTC.
Epoch knocke_reference_epoch();
/// The seasonal phase w (t - t0) [rad] at `t`.
double knocke_phase_rad(const KnockeCoefficients& c, const Epoch& t);
/// The formulas above at sin(latitude) and phase w (t - t0), clamped into [0, 1] (the paper's
/// coefficients stay inside it: albedo 0.195 ... 0.73, emissivity 0.43 ... 0.77).
double knocke_albedo(const KnockeCoefficients& c, double sin_latitude, double phase_rad);
double knocke_emissivity(const KnockeCoefficients& c, double sin_latitude, double phase_rad);

class KnockeAlbedo final : public AlbedoModel {
 public:
  explicit KnockeAlbedo(const KnockeCoefficients& c = {}) : c_(c) {}
  std::string_view name() const override { return "knocke"; }
  void albedo(const Epoch& t, std::span<const EarthPoint> points, std::span<double> out) const override;

 private:
  KnockeCoefficients c_;
};

/// Knocke's emissivity as exitance M = e S / 4 (the Earth in radiative balance re-emits the
/// sunlight it absorbs, S / 4 per m^2 of its surface on average; radiance e S / (4 pi)).
class KnockeEmission final : public EmissionModel {
 public:
  explicit KnockeEmission(const KnockeCoefficients& c = {}) : c_(c) {}
  std::string_view name() const override { return "knocke"; }
  void exitance(const Epoch& t, double solar_flux_w_m2, std::span<const EarthPoint> points,
                std::span<double> out) const override;

 private:
  KnockeCoefficients c_;
};

/// A latitude/longitude map of albedo (and optionally emissivity), read from a CSV file:
///
///   # comment lines start with '#'; blank lines are skipped
///   latitude_deg,longitude_deg,albedo[,emissivity]
///   -90,0,0.62,0.55
///   ...
///
/// The header line is required and names the columns exactly (the emissivity column is optional).
/// The nodes form a regular grid: every pair of the distinct latitudes and the distinct longitudes
/// given once, in any order (a missing or repeated node is an error). Latitudes in [-90, 90];
/// longitudes in [-180, 360), taken modulo 360 (so -180 and 180 are the same meridian, and giving
/// both is a repeat); albedo and emissivity in [0, 1]. Values between nodes are bilinear in
/// (latitude, longitude) degrees, periodic in longitude (across the 360 deg seam too); poleward of
/// the outermost latitude rows they are the nearest row's. One map holds for the whole run.
/// At most Limits::kMaxEarthGridNodes nodes.
class EarthGrid {
 public:
  /// Parses `text`; `file` names it in errors. Throws InputError(file, "line N", ...) for a bad
  /// line and InputError(file, "", ...) for a grid that is not complete.
  static EarthGrid parse(std::string_view text, const std::string& file);
  /// Reads and parses a file (read_input_file's size limit). Throws InputError.
  static EarthGrid read(const std::string& file);

  bool has_emissivity() const { return !emissivity_.empty(); }
  int latitudes() const { return static_cast<int>(lat_deg_.size()); }
  int longitudes() const { return static_cast<int>(lon_deg_.size()); }
  /// Bilinear values at a point (emissivity: only with has_emissivity()).
  double albedo(double latitude_deg, double longitude_deg) const;
  double emissivity(double latitude_deg, double longitude_deg) const;

 private:
  double interpolate(const std::vector<double>& values, double latitude_deg, double longitude_deg) const;
  std::vector<double> lat_deg_;  ///< increasing
  std::vector<double> lon_deg_;  ///< increasing, in [0, 360)
  double lat_step_ = 0;          ///< the spacing when uniform (the node is found by division), else 0
  double lon_step_ = 0;
  std::vector<double> albedo_;  ///< [i_lat * longitudes + i_lon]
  std::vector<double> emissivity_;
};

/// An EarthGrid's albedo.
class GridAlbedo final : public AlbedoModel {
 public:
  /// Throws std::invalid_argument for a null grid.
  explicit GridAlbedo(std::shared_ptr<const EarthGrid> grid);
  std::string_view name() const override { return "grid"; }
  void albedo(const Epoch& t, std::span<const EarthPoint> points, std::span<double> out) const override;

 private:
  std::shared_ptr<const EarthGrid> grid_;
};

/// An EarthGrid's emissivity as exitance e S / 4, like KnockeEmission.
class GridEmission final : public EmissionModel {
 public:
  /// Throws std::invalid_argument for a null grid or one without an emissivity column.
  explicit GridEmission(std::shared_ptr<const EarthGrid> grid);
  std::string_view name() const override { return "grid"; }
  void exitance(const Epoch& t, double solar_flux_w_m2, std::span<const EarthPoint> points,
                std::span<double> out) const override;

 private:
  std::shared_ptr<const EarthGrid> grid_;
};

std::ostream& operator<<(std::ostream& os, const EarthPoint& p);
std::ostream& operator<<(std::ostream& os, const KnockeCoefficients& c);

}  // namespace umbra
