#pragma once
// Basic geometric value types. Everything is in SI units and radians inside the engine; degrees
// appear only at the edges (scenario files, printed results) in keys whose names say `_deg`.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <iosfwd>
#include <numbers>
#include <vector>

namespace umbra {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

/// A simple polygon in a 2D frame, vertices in order (either orientation), not closed by repetition.
using Polygon2 = std::vector<Vec2>;

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;

/// Signed area of a polygon by the shoelace formula: positive when counter-clockwise.
double signed_area(const Polygon2& polygon);

/// Angle between two non-zero vectors [rad], accurate near 0 and pi (atan2 form, not acos).
double angle_between(const Vec3& a, const Vec3& b);

std::ostream& operator<<(std::ostream& os, const Polygon2& polygon);

}  // namespace umbra
