#include "umbra/flight/attitude.hpp"

#include "umbra/model/error.hpp"

#include <algorithm>
#include <cmath>
#include <ostream>
#include <stdexcept>
#include <string>

namespace umbra {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Wraps an angle into (-pi, pi].
double wrap_pi(double a) {
  a = std::remainder(a, kTwoPi);
  return a <= -std::numbers::pi ? a + kTwoPi : a;
}

// Any unit vector perpendicular to `a`.
Vec3 any_perpendicular(const Vec3& a) {
  const Vec3 trial = std::fabs(a.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  return a.cross(trial).normalized();
}

// The objective dot(R(axis, t) n, s) is c + A cos(t - t_best); this returns t_best and A.
struct Sinusoid {
  double best_rad;
  double amplitude;
};
Sinusoid about_axis(const Vec3& axis, const Vec3& n, const Vec3& s) {
  const Vec3 n_perp = n - axis * axis.dot(n);
  const double c = n_perp.dot(s);
  const double d = axis.cross(n_perp).dot(s);
  return {std::atan2(d, c), std::hypot(c, d)};
}

// The angle in the feasible window [lo, hi] closest (on the circle) to `best`: on a sinusoid
// c + A cos(t - best) that is also the maximiser within the window. `free_axis` means the window is
// the whole circle (no limits, no rate), where the answer is `best` itself.
double best_in_window(double best, double lo, double hi, bool wrap_result) {
  if (hi - lo >= kTwoPi) return wrap_result ? wrap_pi(best) : best;
  // Shift best into [lo, lo + 2 pi).
  double t = lo + std::fmod(std::fmod(best - lo, kTwoPi) + kTwoPi, kTwoPi);
  if (t <= hi) return wrap_result ? wrap_pi(t) : t;
  const double d_lo = std::fabs(wrap_pi(lo - best));
  const double d_hi = std::fabs(wrap_pi(hi - best));
  t = d_lo <= d_hi ? lo : hi;
  return wrap_result ? wrap_pi(t) : t;
}

// Feasible window for one axis: the angle limits intersected with the rate window around `prev`.
// A free axis (limits spanning the circle) is not clamped to [-pi, pi] by the rate window, so a
// rate-limited free hinge can turn through +-pi without a jump.
struct Window {
  double lo, hi;
  bool wrap;
};
Window window(double min_rad, double max_rad, double prev, double max_step) {
  const bool free = max_rad - min_rad >= kTwoPi - 1e-12;
  if (free) {
    if (!std::isfinite(max_step)) return {-std::numbers::pi, std::numbers::pi, true};
    return {prev - max_step, prev + max_step, true};
  }
  if (!std::isfinite(max_step)) return {min_rad, max_rad, false};
  return {std::max(min_rad, prev - max_step), std::min(max_rad, prev + max_step), false};
}

Mat3 rotation(const Vec3& axis, double angle) { return Eigen::AngleAxisd(angle, axis).toRotationMatrix(); }

}  // namespace

Eigen::Quaterniond quaternion_from_wxyz(double w, double x, double y, double z) {
  return Eigen::Quaterniond(w, x, y, z).normalized();
}

Mat3 align_two_axes(const Vec3& a, const Vec3& target, const Vec3& b, const Vec3& target2) {
  // Orthonormal triads on both sides: (a, a x b, a x (a x b)) in body axes maps onto the same
  // construction from (target, target2); the rotation is the product of the two frames.
  const Vec3 a1 = a.normalized();
  Vec3 a2 = a1.cross(b);
  a2 = a2.norm() > 1e-12 ? Vec3(a2.normalized()) : any_perpendicular(a1);
  const Vec3 t1 = target.normalized();
  Vec3 t2 = t1.cross(target2);
  t2 = t2.norm() > 1e-12 ? Vec3(t2.normalized()) : any_perpendicular(t1);
  Mat3 body, world;
  body << a1, a2, a1.cross(a2);
  world << t1, t2, t1.cross(t2);
  return world * body.transpose();  // body axes -> world directions
}

Eigen::Quaterniond AttitudeLaw::q_body_gcrf_at(const Epoch& t, const Vec3& r_m, const Vec3& v_mps,
                                               const Vec3& sun_gcrf_unit) const {
  switch (type) {
    case Type::history: UMBRA_CHECK(history != nullptr); return history->q_body_gcrf(t);
    case Type::inertial: return q_body_gcrf;
    case Type::nadir: {
      const Vec3 z = -r_m.normalized();
      const Vec3 y = -r_m.cross(v_mps).normalized();
      const Vec3 x = y.cross(z);
      Mat3 body_axes_in_gcrf;
      body_axes_in_gcrf << x, y, z;
      return Eigen::Quaterniond(Mat3(body_axes_in_gcrf.transpose())).normalized();
    }
    case Type::sun: {
      Vec3 target2 = Vec3::UnitZ();
      const Vec3 h = r_m.cross(v_mps);
      if (secondary == Secondary::orbit_normal && h.norm() > 0) target2 = h.normalized();
      // R maps body axes to GCRF directions; its transpose is the GCRF -> body change.
      const Mat3 r = align_two_axes(sun_axis_body, sun_gcrf_unit, secondary_axis_body, target2);
      return Eigen::Quaterniond(Mat3(r.transpose())).normalized();
    }
  }
  throw InternalError("unknown attitude type");
}

AttitudeProfile AttitudeProfile::single(const AttitudeLaw& law) {
  AttitudeProfile p;
  p.modes.push_back({0.0, law, std::nullopt, 0.5});
  return p;
}

const AttitudeMode& AttitudeProfile::mode_at(double t_s) const {
  UMBRA_CHECK(!modes.empty());
  // The first mode whose start is after t_s ends the search; the one before it is in force.
  const auto later = std::upper_bound(modes.begin() + 1, modes.end(), t_s,
                                      [](double t, const AttitudeMode& m) { return t < m.from_s; });
  return *(later - 1);
}

const AttitudeLaw& AttitudeProfile::law_at(double t_s, double sunlit_fraction) const {
  const AttitudeMode& mode = mode_at(t_s);
  return mode.eclipse_law && sunlit_fraction < mode.eclipse_below ? *mode.eclipse_law : mode.law;
}

Eigen::Quaterniond AttitudeProfile::target(const Epoch& t, double t_s, double sunlit_fraction, const Vec3& r_m,
                                           const Vec3& v_mps, const Vec3& sun_gcrf_unit) const {
  return law_at(t_s, sunlit_fraction).q_body_gcrf_at(t, r_m, v_mps, sun_gcrf_unit);
}

double attitude_angle(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  // |<a, b>| = cos(angle / 2) for unit quaternions; the absolute value takes the shorter way (q and
  // -q are one attitude). atan2 of the vector part keeps small angles accurate.
  const Eigen::Quaterniond d = a.conjugate() * b;
  return 2.0 * std::atan2(d.vec().norm(), std::abs(d.w()));
}

Eigen::Quaterniond slew_toward(const Eigen::Quaterniond& from, const Eigen::Quaterniond& to, double max_angle_rad) {
  const double angle = attitude_angle(from, to);
  if (!(angle > max_angle_rad)) return to;
  // Eigen's slerp follows the shorter arc at a constant rate about the relative rotation's axis:
  // the fraction max / angle of the way is a turn of exactly max_angle_rad about that axis.
  return from.slerp(max_angle_rad / angle, to).normalized();
}

bool Steering::free() const { return max_rad - min_rad >= kTwoPi - 1e-12 && !rate_limited(); }

HingeAngles steer(const Panel& panel, const Steering& steering, const Vec3& sun_body, const HingeAngles& previous,
                  double max_step_rad) {
  const Vec3 n0 = panel.normal();
  const Vec3 s = sun_body.normalized();
  HingeAngles out = previous;
  switch (steering.type) {
    case Steering::Type::fixed: return {};
    case Steering::Type::single_axis: {
      const Sinusoid f = about_axis(steering.axis_body, n0, s);
      // With the Sun along the hinge the objective is flat: hold the angle rather than jitter.
      if (f.amplitude < 1e-12) return previous;
      const Window w = window(steering.min_rad, steering.max_rad, previous.angle_rad, max_step_rad);
      out.angle_rad = best_in_window(f.best_rad, w.lo, w.hi, w.wrap);
      return out;
    }
    case Steering::Type::two_axis: {
      // n = R(a1, t1) R(a2, t2) n0 with a2 _|_ a1 and n0 _|_ a2. The inner rotation sweeps n over the
      // great circle _|_ a2, so n can reach s exactly when R(a1, t1) a2 _|_ s:
      //   cos t1 (a2.s) + sin t1 ((a1 x a2).s) = 0  ->  t1 = atan2(-(a2.s), (a1 x a2).s) (+ pi).
      // Of the two roots (each clamped to its window) keep the one whose best inner angle gives
      // the larger dot(n, s).
      const Vec3& a1 = steering.axis_body;
      const Vec3& a2 = steering.axis2_panel;
      const double root = std::atan2(-a2.dot(s), a1.cross(a2).dot(s));
      const Window w1 = window(steering.min_rad, steering.max_rad, previous.angle_rad, max_step_rad);
      double best_dot = -2.0;
      for (double candidate : {root, root + std::numbers::pi}) {
        const double t1 = best_in_window(candidate, w1.lo, w1.hi, w1.wrap);
        const Mat3 r1 = rotation(a1, t1);
        const Vec3 s_local = r1.transpose() * s;  // the Sun seen in the outer-rotated frame
        const Sinusoid f = about_axis(a2, n0, s_local);
        const Window w2 = window(steering.min2_rad, steering.max2_rad, previous.angle2_rad, max_step_rad);
        const double t2 = f.amplitude < 1e-12 ? previous.angle2_rad : best_in_window(f.best_rad, w2.lo, w2.hi, w2.wrap);
        const double d = (r1 * rotation(a2, t2) * n0).dot(s);
        if (d > best_dot + 1e-15) {
          best_dot = d;
          out = {t1, t2};
        }
      }
      return out;
    }
  }
  throw InternalError("unknown steering type");
}

Eigen::Isometry3d steering_pose(const Steering& steering, const HingeAngles& angles) {
  Mat3 r = Mat3::Identity();
  switch (steering.type) {
    case Steering::Type::fixed: return Eigen::Isometry3d::Identity();
    case Steering::Type::single_axis: r = rotation(steering.axis_body, angles.angle_rad); break;
    case Steering::Type::two_axis:
      // Both axes pass through the hinge point: a yoke whose inner gimbal sits on the outer axis.
      r = rotation(steering.axis_body, angles.angle_rad) * rotation(steering.axis2_panel, angles.angle2_rad);
      break;
  }
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = r;
  pose.translation() = steering.hinge_m - r * steering.hinge_m;
  return pose;
}

std::string_view to_string(AttitudeLaw::Secondary secondary) { return kAttitudeSecondaryNames.name(secondary); }
std::string_view to_string(Steering::Type type) { return kSteeringTypeNames.name(type); }

std::ostream& operator<<(std::ostream& os, AttitudeLaw::Secondary secondary) { return os << to_string(secondary); }
std::ostream& operator<<(std::ostream& os, Steering::Type type) { return os << to_string(type); }

std::ostream& operator<<(std::ostream& os, const Steering& s) {
  return os << "Steering{" << to_string(s.type) << ", axis=(" << s.axis_body.transpose() << "), hinge=("
            << s.hinge_m.transpose() << ")}";
}

}  // namespace umbra
