#pragma once
// Seeded randomness that replays the same cases on every platform, so that a seed printed by a
// failing test names the same case everywhere. The engine is std::mt19937_64, whose sequence the
// standard fixes exactly ([rand.predef]: its 10000th output from the default seed is
// 9981545732273789042, pinned in support_test). The distributions are not taken from <random>:
// the standard leaves std::uniform_real_distribution, std::normal_distribution and the others to
// each library's own algorithm, and libstdc++, libc++ and MSVC do not draw the same numbers from
// the same engine. Here they are built from the raw 64-bit output by exact arithmetic.
//
// One more thing decides the cases: the order of the draws. C++ leaves the order in which a call's
// (or a constructor's) arguments are evaluated to the compiler, and GCC goes right to left where
// Clang goes left to right, so Vec3(rng.uniform(..), rng.uniform(..), rng.uniform(..)) is a
// different point under each. Draw once per statement, or through uniform_vec3() and its kin.
//
// uniform() and integer() are bit-exact everywhere. normal(), log_integer(), rotation() and
// small_rotation() also call std::log, std::exp, std::cos or std::sqrt on the way; IEEE 754 requires
// sqrt to be correctly rounded but not the others, so across math libraries those may differ in
// the last bit (and log_integer, very rarely, by one where a value lands on a rounding boundary).

#include "umbra/model/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace umbra::test {

class Rng {
 public:
  explicit Rng(uint64_t seed) : engine_(seed) {}

  /// The engine's next raw 64-bit output.
  uint64_t next() { return engine_(); }
  /// Uniform in [a, b): the top 53 bits as a double in [0, 1), exactly, then scaled.
  double uniform(double a, double b) { return a + (b - a) * static_cast<double>(engine_() >> 11) * 0x1p-53; }
  /// Uniform integer in [lo, hi] by reduction modulo the range: the bias, a relative excess of at
  /// most (hi - lo + 1) / 2^64 for some values, is below 2^-32 for any int range, far beneath
  /// what a test of a few thousand draws can see. (Kept so that cross_validation's seeds keep
  /// naming the cases they always have.)
  int integer(int lo, int hi) {
    return lo + static_cast<int>(engine_() % (static_cast<uint64_t>(static_cast<int64_t>(hi) - lo) + 1));
  }
  /// Log-uniform integer in [lo, hi]: grids from coarse to fine equally often.
  int log_integer(int lo, int hi) {
    const double x = std::exp(uniform(std::log(lo - 0.5), std::log(hi + 0.5)));
    return std::clamp(static_cast<int>(std::lround(x)), lo, hi);
  }
  bool chance(double p) { return uniform(0.0, 1.0) < p; }
  /// A point uniform in the box [lo, hi) coordinate by coordinate. The coordinates are drawn last
  /// first (z, then y, then x): the order GCC evaluates Vec3(uniform(), uniform(), uniform()) in,
  /// which is how cross_validation's seeds were drawn. The order of a constructor's arguments is
  /// the compiler's choice (Clang goes left to right), so draws are never made in one expression.
  Vec3 uniform_vec3(const Vec3& lo, const Vec3& hi) {
    const double z = uniform(lo.z(), hi.z());
    const double y = uniform(lo.y(), hi.y());
    const double x = uniform(lo.x(), hi.x());
    return {x, y, z};
  }
  Vec3 uniform_vec3(double lo, double hi) { return uniform_vec3(Vec3::Constant(lo), Vec3::Constant(hi)); }
  /// The same in the plane: y drawn first, then x.
  Vec2 uniform_vec2(const Vec2& lo, const Vec2& hi) {
    const double y = uniform(lo.y(), hi.y());
    const double x = uniform(lo.x(), hi.x());
    return {x, y};
  }
  Vec2 uniform_vec2(double lo, double hi) { return uniform_vec2(Vec2::Constant(lo), Vec2::Constant(hi)); }
  /// Standard normal by Box-Muller, one value per call (two uniforms; the sine partner is dropped
  /// so that no state but the engine's carries between calls). 1 - uniform is in (0, 1], so the
  /// logarithm is finite.
  double normal() {
    const double r = std::sqrt(-2.0 * std::log(1.0 - uniform(0.0, 1.0)));
    return r * std::cos(2.0 * std::numbers::pi * uniform(0.0, 1.0));
  }
  /// Three independent standard normals (z drawn first, as in uniform_vec3): an isotropic
  /// Gaussian vector.
  Vec3 normal_vec3() {
    const double z = normal();
    const double y = normal();
    const double x = normal();
    return {x, y, z};
  }
  /// A direction uniform on the unit sphere: normal_vec3() normalised (it is rotation invariant).
  Vec3 unit_vector() {
    for (;;) {
      const Vec3 g = normal_vec3();
      if (g.norm() > 1e-12) return g.normalized();
    }
  }
  /// Uniform rotation: a quaternion uniform in the unit 4-ball (rejection), normalised.
  Mat3 rotation() {
    for (;;) {
      Eigen::Vector4d q;
      for (int k = 3; k >= 0; --k) q[k] = uniform(-1, 1);  // last first, as in uniform_vec3
      const double n = q.norm();
      if (n > 0.1 && n < 1.0) return Eigen::Quaterniond(q.x(), q.y(), q.z(), q.w()).normalized().toRotationMatrix();
    }
  }
  /// Rotation by an angle uniform in [0, max_angle] about a uniformly random axis.
  Mat3 small_rotation(double max_angle) {
    Vec3 axis;
    do {
      axis = uniform_vec3(-1, 1);
    } while (axis.norm() < 0.1 || axis.norm() > 1.0);
    return Eigen::AngleAxisd(uniform(0, max_angle), axis.normalized()).toRotationMatrix();
  }

 private:
  std::mt19937_64 engine_;
};

}  // namespace umbra::test
