#pragma once
// SGP4 / SDP4: the NORAD analytical propagator for TLE mean elements, as revised by Vallado,
// Crawford, Hujsak and Kelso, "Revisiting Spacetrack Report #3", AIAA 2006-6753 (2006), with the
// WGS-72 constants the element sets are fitted with. Near-Earth orbits (period < 225 min) use SGP4
// with its drag and short-period terms; deep-space orbits add SDP4's lunar-solar secular and
// long-period terms and the 12 h / 24 h geopotential resonances. Output is in TEME (true equator,
// mean equinox of date); TlePropagator rotates it to GCRF.

#include "umbra/model/geometry.hpp"
#include "umbra/flight/orbit.hpp"
#include "umbra/flight/time.hpp"
#include "umbra/flight/tle.hpp"

#include <iosfwd>
#include <stdexcept>
#include <utility>
#include <string>

namespace umbra {

/// WGS-72 constants of SGP4 (Vallado et al. 2006, sec. "Gravitational constants"; the TLEs are
/// fitted with these, so they are not replaced by WGS 84).
struct Wgs72 {
  static constexpr double kMu_km3s2 = 398600.8;   ///< GM [km^3/s^2]
  static constexpr double kRadius_km = 6378.135;  ///< equatorial radius [km]
  static constexpr double kJ2 = 0.001082616;
  static constexpr double kJ3 = -0.00000253881;
  static constexpr double kJ4 = -0.00000165597;
};

/// The error codes of the 2006 revision (its sgp4 routine), kept with their numbers so they can be
/// matched against the published verification output.
enum class Sgp4Status {
  ok = 0,
  mean_eccentricity = 1,       ///< mean eccentricity left [-0.001, 1)
  mean_motion = 2,             ///< mean motion became <= 0
  perturbed_eccentricity = 3,  ///< eccentricity after the lunar-solar periodics left [0, 1]
  semi_latus_rectum = 4,       ///< semi-latus rectum became negative
  decayed = 6,                 ///< the orbit radius fell below one Earth radius
};

/// A short English description ("satellite has decayed (radius below 1 Earth radius)").
std::string describe(Sgp4Status status);
std::ostream& operator<<(std::ostream& os, Sgp4Status status);

/// "a": the AFSPC operational code's sidereal time and node wrap; "i": the improved forms of the
/// 2006 paper. The published tcppver.out is produced in "i" mode.
enum class Sgp4Mode { afspc, improved };

/// Which deep-space resonance, if any, the orbit is in (Vallado et al. 2006, dsinit).
enum class Sgp4Resonance { none = 0, synchronous_24h = 1, half_day_12h = 2 };

/// Position and velocity in TEME, in the paper's units.
struct TemeState {
  Sgp4Status status = Sgp4Status::ok;
  Vec3 r_km = Vec3::Zero();
  Vec3 v_kmps = Vec3::Zero();
  bool ok() const { return status == Sgp4Status::ok; }
};

/// SGP4 could not propagate: the elements are invalid or the satellite has decayed. An InputError
/// (the element set, or the run's span, is the user's), naming the TLE's origin: the scenario file
/// and key path when the TlePropagator was built from a scenario.
class Sgp4Error : public InputError {
 public:
  Sgp4Error(Sgp4Status status, std::string file, std::string location, std::string message)
      : InputError(std::move(file), std::move(location), std::move(message)), status_(status) {}
  Sgp4Status status() const { return status_; }

 private:
  Sgp4Status status_;
};

/// SGP4/SDP4 initialised from one element set. Immutable after construction: propagate() keeps
/// no state (the resonance integrator restarts from the epoch on every call, which gives the same
/// result as the paper's resumed integration because both step on the same 720-minute grid), so
/// one instance serves every thread.
class Sgp4 {
 public:
  explicit Sgp4(const TleElements& tle, Sgp4Mode mode = Sgp4Mode::improved);

  /// TEME state `minutes` after the element set's epoch. Never NaN: a failure is reported in
  /// status (with r, v zero for codes 1-4; for `decayed` r and v are the sub-surface values).
  TemeState propagate(double minutes) const;

  /// The status of the propagation to the epoch, done by the constructor (as sgp4init does).
  Sgp4Status epoch_status() const { return epoch_status_; }
  bool deep_space() const { return deep_space_; }
  Sgp4Resonance resonance() const { return irez_; }
  /// Brouwer ("un-Kozai'd") mean motion at epoch [rad/min].
  double mean_motion_rad_min() const { return no_unkozai_; }
  /// Greenwich sidereal angle at epoch that SGP4 uses for the resonance terms [rad].
  double gsto_rad() const { return gsto_; }

 private:
  void init_deep_space(double epoch_days, double& ecco, double& inclo, double& nodeo, double& argpo, double& mo);
  struct Secular {
    double em, argpm, inclm, mm, nodem, nm;
  };
  void deep_space_secular(double t, Secular& s) const;
  void lunar_solar_periodics(double t, double& ep, double& inclp, double& nodep, double& argpp, double& mp) const;

  Sgp4Mode mode_;
  Sgp4Status epoch_status_ = Sgp4Status::ok;
  bool deep_space_ = false;
  bool isimp_ = false;  // simplified drag (perigee below 220 km, and all deep-space orbits)
  // Epoch elements (after the deep-space epoch adjustment) and drag: Vallado et al. 2006, sgp4init.
  double bstar_ = 0, ecco_ = 0, argpo_ = 0, inclo_ = 0, mo_ = 0, nodeo_ = 0, no_unkozai_ = 0;
  double aycof_ = 0, con41_ = 0, cc1_ = 0, cc4_ = 0, cc5_ = 0, d2_ = 0, d3_ = 0, d4_ = 0, delmo_ = 0, eta_ = 0;
  double argpdot_ = 0, omgcof_ = 0, sinmao_ = 0, t2cof_ = 0, t3cof_ = 0, t4cof_ = 0, t5cof_ = 0;
  double x1mth2_ = 0, x7thm1_ = 0, mdot_ = 0, nodedot_ = 0, xlcof_ = 0, xmcof_ = 0, nodecf_ = 0, gsto_ = 0;
  // Deep space: lunar-solar periodic coefficients (dscom), secular rates and resonance (dsinit).
  double e3_ = 0, ee2_ = 0, se2_ = 0, se3_ = 0, sgh2_ = 0, sgh3_ = 0, sgh4_ = 0, sh2_ = 0, sh3_ = 0, si2_ = 0, si3_ = 0;
  double sl2_ = 0, sl3_ = 0, sl4_ = 0, xgh2_ = 0, xgh3_ = 0, xgh4_ = 0, xh2_ = 0, xh3_ = 0, xi2_ = 0, xi3_ = 0;
  double xl2_ = 0, xl3_ = 0, xl4_ = 0, zmol_ = 0, zmos_ = 0;
  Sgp4Resonance irez_ = Sgp4Resonance::none;
  double d2201_ = 0, d2211_ = 0, d3210_ = 0, d3222_ = 0, d4410_ = 0, d4422_ = 0, d5220_ = 0, d5232_ = 0;
  double d5421_ = 0, d5433_ = 0, dedt_ = 0, didt_ = 0, dmdt_ = 0, dnodt_ = 0, domdt_ = 0;
  double del1_ = 0, del2_ = 0, del3_ = 0, xfact_ = 0, xlamo_ = 0;
};

/// A TLE as a Propagator: SGP4/SDP4 in TEME, rotated to GCRF with ERFA (see tle_propagator's
/// definition for the frame chain and its accuracy). Time since the TLE epoch is counted in UTC
/// (leap seconds excluded), as the element sets are.
class TlePropagator final : public Propagator {
 public:
  /// Throws Sgp4Error if SGP4 fails already at the epoch (invalid elements). `file` and
  /// `location` say where the element set came from, for the errors (scenario file, key path).
  explicit TlePropagator(TleElements tle, std::string file = "<TLE>", std::string location = "",
                         Sgp4Mode mode = Sgp4Mode::improved);

  /// GCRF state; throws Sgp4Error naming the satellite, the time and the cause if SGP4 fails at t
  /// (decayed, or the eccentricity left its range). Use state_teme() for a non-throwing query.
  StateVector state_gcrf(const Epoch& t) const override;
  /// TEME state (km, km/s) with the SGP4 status; never throws.
  TemeState state_teme(const Epoch& t) const;
  /// Minutes from the TLE epoch to t, on the UTC time line.
  double minutes_since_epoch(const Epoch& t) const;

  const TleElements& elements() const { return tle_; }
  const Sgp4& model() const { return sgp4_; }

 private:
  TleElements tle_;
  Sgp4 sgp4_;
  std::string file_;
  std::string location_;
};

/// The rotation TEME -> GCRF at t: r_gcrf = M r_teme. Definition and accuracy at the definition.
Mat3 teme_to_gcrf(const Epoch& t);

}  // namespace umbra
