#pragma once
// Sun models: where the Sun is, seen from the Earth's centre, in GCRF.
//
// Two models behind one interface:
//  - PaperSun: the paper's mean sun / true sun construction (Cai et al., "Research on Spacecraft
//    Illumination", section II.A, eqs. 1-4), with the terms it leaves undefined filled from the
//    Astronomical Almanac's low-precision solar coordinates. About 0.01 deg (36") at worst.
//  - PreciseSun: ERFA's Earth ephemeris (eraEpv00) with light time and annual aberration: the
//    apparent geocentric Sun, good to a few milliarcseconds.

#include "umbra/model/constants.hpp"
#include "umbra/model/enum_names.hpp"
#include "umbra/model/geometry.hpp"
#include "umbra/flight/time.hpp"

#include <iosfwd>
#include <memory>
#include <string_view>
#include <vector>

namespace umbra {

/// Where the Sun is: `fixed` in the body frame (nothing moves, no epoch or orbit needed), or a
/// SunModel evaluated at each step's epoch: the paper's mean/true Sun or ERFA's.
enum class SunModelKind { fixed, paper, precise };
/// Their names, in scenario files (`sun.model`) and outputs; a SunModel's name() is its kind's.
inline constexpr auto kSunModelNames = enum_names<SunModelKind>(
    {{SunModelKind::fixed, "fixed"}, {SunModelKind::paper, "paper"}, {SunModelKind::precise, "precise"}});
std::string_view to_string(SunModelKind kind);

/// A model of the Sun's geocentric position.
class SunModel {
 public:
  virtual ~SunModel() = default;
  virtual std::string_view name() const = 0;
  /// Geocentric position of the Sun in GCRF (≈ J2000/EME2000), metres.
  virtual Vec3 position_gcrf_m(const Epoch& t) const = 0;
};

/// The intermediate quantities of the paper's eqs. (1)-(4), in radians, for tests and reports.
struct PaperSunAngles {
  double beijing_hour = 0;    ///< t_h: hour of the day in Beijing time, UTC+8 [h], in [0, 24)
  double lambda_m0 = 0;       ///< eq. (1): geographic longitude of the mean sun [rad]
  double alpha_m0 = 0;        ///< eq. (2): right ascension of the mean sun; identically 0, see sun.cpp
  double mean_longitude = 0;  ///< L: the mean sun's advance along the equator since the equinox [rad]
  double alpha_s = 0;         ///< the mean sun's right ascension on the date, alpha_m0 + L [rad]
  double delta_omega = 0;     ///< Delta-Omega: true minus mean sun in right ascension (-equation of time) [rad]
  double delta_delta = 0;     ///< Delta-delta: true minus mean sun in declination [rad]
  double lambda_t = 0;        ///< eq. (3): geographic longitude of the true sun (subsolar point) [rad]
  double phi_t = 0;           ///< eq. (3): geographic latitude of the true sun [rad]
  double alpha_t = 0;         ///< eq. (4): right ascension of the true sun, mean equinox of date [rad]
  double delta_t = 0;         ///< eq. (4): declination of the true sun, mean equator of date [rad]
  double distance_au = 0;     ///< Earth-Sun distance from the same low-precision formulae [au]
};

std::ostream& operator<<(std::ostream& os, const PaperSunAngles& a);

/// The paper's mean sun -> true sun model (eqs. 1-4), name "paper". Against PreciseSun, every hour
/// of 2026: max 0.0101 deg (36"), RMS 0.0050 deg (18"), distance within 13,000 km
/// (sun_test.cpp, PaperSun.ErrorOverAYear). Intended for 1950-2050, the formulae's stated range.
class PaperSun final : public SunModel {
 public:
  std::string_view name() const override { return kSunModelNames.name(SunModelKind::paper); }
  Vec3 position_gcrf_m(const Epoch& t) const override;
  /// The paper's angles at t (of date), before the rotation into GCRF.
  PaperSunAngles angles(const Epoch& t) const;
};

/// The apparent geocentric Sun from ERFA, name "precise". Includes: the Earth's heliocentric and
/// barycentric ephemeris (eraEpv00), light time (the Sun's barycentric position at the retarded
/// time), annual aberration (eraAb, from the Earth's barycentric velocity). Omits: gravitational
/// light deflection (none for light from the Sun's own centre), diurnal aberration and parallax
/// (geocentric by definition), TDB - TT (< 2 ms). See sun.cpp for the figures.
class PreciseSun final : public SunModel {
 public:
  std::string_view name() const override { return kSunModelNames.name(SunModelKind::precise); }
  Vec3 position_gcrf_m(const Epoch& t) const override;
  /// The geometric geocentric Sun (no light time, no aberration), GCRF [m]: for comparisons.
  Vec3 geometric_position_gcrf_m(const Epoch& t) const;
};

/// Any SunModel sampled once at nodes over a run's span and interpolated between them (cubic
/// Hermite on position and velocity), name as the model it wraps. The Sun's geocentric motion is
/// smooth on the scale of hours: its fastest terms are the year (r w^4 ~ 2.4e-16 m/s^4) and the
/// Earth's monthly wobble about the Earth-Moon barycentre (4,670 km at 27.3 d, ~2.3e-16 m/s^4), so
/// the Hermite remainder h^4/384 |x^(4)| is ~0.3 m at h = 6 h, 2e-12 rad in direction
/// (sun_test.cpp, InterpolatedSun.*: 0.36 m and 1.5e-12 rad at most over a year against PreciseSun). A year of
/// 60 s steps then costs 1,461 ephemeris nodes instead of 525,600 ERFA evaluations, which were
/// 70 % of such a run. Outside the span it forwards to the wrapped model. Immutable after
/// construction, so worker threads share it.
class InterpolatedSun final : public SunModel {
 public:
  static constexpr double kDefaultNodeSpacing_s = 6.0 * 3600.0;
  InterpolatedSun(std::unique_ptr<SunModel> exact, const Epoch& start, double span_s,
                  double node_spacing_s = kDefaultNodeSpacing_s);
  std::string_view name() const override { return exact_->name(); }
  Vec3 position_gcrf_m(const Epoch& t) const override;

 private:
  std::unique_ptr<SunModel> exact_;
  Epoch start_;
  double span_s_ = 0;
  double h_ = kDefaultNodeSpacing_s;
  std::vector<Vec3> position_m_;    ///< at start + i h
  std::vector<Vec3> velocity_mps_;  ///< d/dt of position_m_, by a central difference
};

/// Right ascension of the mean Sun in GCRF [rad, 0..2 pi): the fictitious Sun that moves uniformly
/// along the equator and keeps mean solar time (Newcomb's), on which the local times of
/// sun-synchronous orbits are counted. Of date it is GMST - (UT1 - 12 h) (IAU 2006 GMST, ERFA
/// eraGmst06; UT1 taken as UTC, < 0.9 s), the same 280.46 deg + 0.9856474 deg/day as the
/// Astronomical Almanac's mean longitude L; the direction is then rotated from the mean equator
/// of date into GCRF (0.36 deg of precession in 2026). The apparent Sun differs from it by the
/// equation of time, up to 16 minutes (4 deg).
double mean_sun_right_ascension_gcrf(const Epoch& t);

/// The RAAN [rad, 0..2 pi) whose ascending node lies at local mean solar time `local_time_h` [h]
/// at t: the local time of a node is 12 h + (RAAN - RA of the mean Sun) / (15 deg/h), so
/// RAAN = RA_mean_sun + 15 deg/h (local_time_h - 12 h). A descending node at L is an ascending
/// node at L + 12 h.
double raan_for_local_time(double local_time_h, const Epoch& t);

/// The local mean solar time [h, 0..24) of the node at `raan_rad` at t (raan_for_local_time
/// inverted).
double local_time_of_node(double raan_rad, const Epoch& t);

/// The model of `kind`: PaperSun or PreciseSun; throws std::invalid_argument for `fixed`, which has none.
std::unique_ptr<SunModel> make_sun_model(SunModelKind kind);

}  // namespace umbra
