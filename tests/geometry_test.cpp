#include "umbra/model/geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace umbra {
namespace {

TEST(SignedArea, UnitSquareBothOrientations) {
  const Polygon2 ccw = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  const Polygon2 cw = {{0, 0}, {0, 1}, {1, 1}, {1, 0}};
  EXPECT_DOUBLE_EQ(signed_area(ccw), 1.0);
  EXPECT_DOUBLE_EQ(signed_area(cw), -1.0);
}

TEST(SignedArea, FarFromOriginKeepsPrecision) {
  // A 1 mm square 1000 km from the origin: the shoelace about the first vertex keeps ~1e-6 relative
  // accuracy where the naive sum of products would lose every digit.
  const double o = 1e6, h = 1e-3;
  const Polygon2 sq = {{o, o}, {o + h, o}, {o + h, o + h}, {o, o + h}};
  EXPECT_NEAR(signed_area(sq), h * h, 1e-6 * h * h);
}

TEST(SignedArea, DegenerateIsZero) {
  EXPECT_EQ(signed_area({}), 0.0);
  EXPECT_EQ(signed_area({{0, 0}, {1, 1}}), 0.0);
}

TEST(AngleBetween, AccurateNearZeroAndPi) {
  const Vec3 a(1, 0, 0);
  const double tiny = 1e-9;
  EXPECT_NEAR(angle_between(a, Vec3(1, tiny, 0)), tiny, 1e-20);
  EXPECT_NEAR(angle_between(a, Vec3(-1, tiny, 0)), std::numbers::pi - tiny, 1e-15);
  EXPECT_NEAR(angle_between(a, Vec3(0, 3, 0)), std::numbers::pi / 2, 1e-15);
}

}  // namespace
}  // namespace umbra
