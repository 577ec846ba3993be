#pragma once
// Body attitude laws and panel steering laws. Attitude turns inertial (GCRF) vectors into the body
// frame; steering then sets each panel's hinge angle(s) from the body-frame Sun direction, and
// moves the panel rigidly before a solver sees it (the body's BVH and adjacency stay as built).

#include "umbra/model/enum_names.hpp"
#include "umbra/model/geometry.hpp"
#include "umbra/model/spacecraft.hpp"
#include "umbra/flight/time.hpp"

#include <iosfwd>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace umbra {

/// Quaternion from scalar-first components [w, x, y, z] (the scenario's convention), normalised.
Eigen::Quaterniond quaternion_from_wxyz(double w, double x, double y, double z);

/// An attitude given as a table over time (a CCSDS AEM file, ...): q_body_gcrf at any instant of
/// its span, interpolated by the implementation.
class AttitudeHistory {
 public:
  virtual ~AttitudeHistory() = default;
  virtual Eigen::Quaterniond q_body_gcrf(const Epoch& t) const = 0;
  virtual TimeSpan valid_span() const = 0;
};

/// How the body is oriented. q_body_gcrf rotates GCRF components into body components:
/// v_body = q_body_gcrf * v_gcrf (a passive frame change, written as Eigen's active rotation).
struct AttitudeLaw {
  enum class Type { inertial, nadir, sun, history };
  Type type = Type::inertial;
  Eigen::Quaterniond q_body_gcrf = Eigen::Quaterniond::Identity();  ///< inertial only
  /// sun: the body axis that points at the Sun, and a second body axis brought as close as
  /// possible to `secondary_target_gcrf` (default: the orbit normal when an orbit is known, else
  /// GCRF +Z).
  Vec3 sun_axis_body = Vec3::UnitX();
  Vec3 secondary_axis_body = Vec3::UnitZ();
  enum class Secondary { orbit_normal, north };
  Secondary secondary = Secondary::orbit_normal;
  std::shared_ptr<const AttitudeHistory> history;  ///< history only

  /// The rotation GCRF -> body at one instant, from the spacecraft state and the unit Sun vector.
  /// nadir (LVLH): +Z toward the Earth's centre, +Y against the orbit angular momentum, +X = Y x Z
  /// (along the velocity for a circular orbit).
  Eigen::Quaterniond q_body_gcrf_at(const Epoch& t, const Vec3& r_m, const Vec3& v_mps,
                                    const Vec3& sun_gcrf_unit) const;
};

/// One mode of an attitude schedule: from `from_s` (seconds since the run's epoch) until the next
/// mode begins the body flies `law`; with an `eclipse_law` it flies that one instead while the
/// Earth hides the Sun, i.e. while the sunlit fraction (eclipse.hpp, the scenario's eclipse model)
/// is below `eclipse_below` ("sun-pointing in sunlight, nadir in eclipse").
struct AttitudeMode {
  double from_s = 0;
  AttitudeLaw law;
  std::optional<AttitudeLaw> eclipse_law;
  double eclipse_below = 0.5;  ///< in (0, 1]: 0.5 switches in the middle of the penumbra
};

/// How the body is pointed over a run: modes in time order, and how it turns when the law in force
/// changes (a new mode, entering or leaving eclipse). With no rate limit it turns at once: each
/// step has exactly its law's attitude, and steps stay independent. With `max_rate_rad_s` the body
/// follows its law through slew_toward: from the previous step's attitude it turns about the
/// eigen-axis toward the law's attitude by at most max_rate_rad_s times the time since that step,
/// so a slew runs at that constant rate until it reaches the new law, and then tracks it (a law
/// that itself turns faster than the limit is followed with a lag). Each step then depends on the
/// step before, like rate-limited steering; the run's first step starts on its law.
struct AttitudeProfile {
  std::vector<AttitudeMode> modes;  ///< at least one; from_s increasing, the first at or before 0
  double max_rate_rad_s = std::numeric_limits<double>::infinity();

  /// A single law over the whole run.
  static AttitudeProfile single(const AttitudeLaw& law);
  bool rate_limited() const { return std::isfinite(max_rate_rad_s); }
  /// The mode in force at t_s: the last one begun by then (the first, before any has begun).
  const AttitudeMode& mode_at(double t_s) const;
  /// The law in force at t_s for a spacecraft whose sunlit fraction is `sunlit_fraction`.
  const AttitudeLaw& law_at(double t_s, double sunlit_fraction) const;
  /// The attitude the law in force asks for (before any slew), as AttitudeLaw::q_body_gcrf_at.
  Eigen::Quaterniond target(const Epoch& t, double t_s, double sunlit_fraction, const Vec3& r_m, const Vec3& v_mps,
                            const Vec3& sun_gcrf_unit) const;
};

/// The angle [rad, 0..pi] of the rotation that takes attitude `a` to attitude `b`.
double attitude_angle(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);

/// One step of an eigen-axis slew: `from` turned toward `to` about the axis of the rotation between
/// them (the shorter way) by max_angle_rad, or `to` itself when it is no farther than that.
Eigen::Quaterniond slew_toward(const Eigen::Quaterniond& from, const Eigen::Quaterniond& to, double max_angle_rad);

/// The names of scenario files' `attitude.type` (a history is what a CCSDS AEM file gives) and
/// `attitude.secondary`.
inline constexpr auto kAttitudeTypeNames = enum_names<AttitudeLaw::Type>({{AttitudeLaw::Type::inertial, "inertial"},
                                                                          {AttitudeLaw::Type::nadir, "nadir"},
                                                                          {AttitudeLaw::Type::sun, "sun"},
                                                                          {AttitudeLaw::Type::history, "aem"}});
inline constexpr auto kAttitudeSecondaryNames = enum_names<AttitudeLaw::Secondary>(
    {{AttitudeLaw::Secondary::orbit_normal, "orbit_normal"}, {AttitudeLaw::Secondary::north, "north"}});

/// Rotation that takes body axis `a` onto `target` and brings body axis `b` as close as possible to
/// `target2` (the classic two-vector "triad" construction). a and b must not be parallel; if target
/// and target2 are parallel, any perpendicular is used for the second.
Mat3 align_two_axes(const Vec3& a, const Vec3& target, const Vec3& b, const Vec3& target2);

/// A panel's steering law. Angles are radians about right-handed axes.
struct Steering {
  enum class Type { fixed, single_axis, two_axis };
  Type type = Type::fixed;
  Vec3 axis_body = Vec3::UnitY();      ///< hinge axis (single_axis) / outer axis (two_axis), unit
  Vec3 hinge_m = Vec3::Zero();         ///< a point on the hinge axis, body frame [m]
  Vec3 axis2_panel = Vec3::UnitX();    ///< two_axis: inner axis at zero outer angle, unit, _|_ axis
  double min_rad = -std::numbers::pi;  ///< angle limits; [-pi, pi] means free
  double max_rad = std::numbers::pi;
  double min2_rad = -std::numbers::pi;
  double max2_rad = std::numbers::pi;
  /// Largest angle change per second [rad/s]; infinity means none. With a limit the angle at a
  /// step depends on the previous one, so a run steers sequentially before it solves in parallel.
  double max_rate_rad_s = std::numeric_limits<double>::infinity();

  bool free() const;
  bool rate_limited() const { return std::isfinite(max_rate_rad_s); }
};

/// The names of scenario files' `steering.type`.
inline constexpr auto kSteeringTypeNames = enum_names<Steering::Type>({{Steering::Type::fixed, "fixed"},
                                                                       {Steering::Type::single_axis, "single_axis"},
                                                                       {Steering::Type::two_axis, "two_axis"}});

/// Hinge angles of one panel at one step (the second only for two_axis).
struct HingeAngles {
  double angle_rad = 0;
  double angle2_rad = 0;
};

/// The angles that maximise dot(n, sun) for the panel's steering law within its limits, starting
/// from `previous` and moving at most `max_step_rad` (infinity for none). fixed: zeros.
HingeAngles steer(const Panel& panel, const Steering& steering, const Vec3& sun_body, const HingeAngles& previous,
                  double max_step_rad = std::numeric_limits<double>::infinity());

/// The rigid pose that turns the scenario panel to the given hinge angles.
Eigen::Isometry3d steering_pose(const Steering& steering, const HingeAngles& angles);

std::string_view to_string(AttitudeLaw::Secondary secondary);
std::string_view to_string(Steering::Type type);
std::ostream& operator<<(std::ostream& os, AttitudeLaw::Secondary secondary);
std::ostream& operator<<(std::ostream& os, Steering::Type type);
std::ostream& operator<<(std::ostream& os, const Steering& steering);

}  // namespace umbra
