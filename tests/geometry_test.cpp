#include "umbra/model/geometry.hpp"
#include "umbra/model/shown_size.hpp"
#include "umbra/model/spacecraft.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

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

TEST(Panel, FromCornerSetsEveryField) {
  const Panel p = Panel::from_corner("wing", Vec3(0, 0.55, -0.5), Vec3::UnitY(), Vec3::UnitZ(), 2.0, 1.0, 8, 4);
  EXPECT_EQ(p.name, "wing");
  EXPECT_EQ(p.origin_m, Vec3(0, 0.55, -0.5));
  EXPECT_EQ(p.u, Vec3::UnitY());
  EXPECT_EQ(p.v, Vec3::UnitZ());
  EXPECT_EQ(p.normal(), Vec3::UnitX());
  EXPECT_EQ(p.length_m, 2.0);
  EXPECT_EQ(p.width_m, 1.0);
  EXPECT_EQ(p.cells_u, 8);
  EXPECT_EQ(p.cells_v, 4);
}

TEST(Panel, FromCornerRefusesWhatIsNotAPanel) {
  const Vec3 o = Vec3::Zero(), x = Vec3::UnitX(), y = Vec3::UnitY();
  const double inf = std::numeric_limits<double>::infinity();
  // A rotated frame is unit and orthogonal only to rounding, far inside the 1e-9 allowed.
  const Mat3 r = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  EXPECT_NO_THROW(Panel::from_corner("p", o, r.col(0), r.col(1), 1, 1, 1, 1));
  EXPECT_NO_THROW(Panel::from_corner("p", o, Vec3(1 + 5e-10, 0, 0), y, 1, 1, 1, 1));
  EXPECT_THROW(Panel::from_corner("p", o, Vec3(1 + 2e-9, 0, 0), y, 1, 1, 1, 1), std::invalid_argument);
  EXPECT_THROW(Panel::from_corner("p", o, x, 2 * y, 1, 1, 1, 1), std::invalid_argument);
  EXPECT_THROW(Panel::from_corner("p", o, x, Vec3(0.6, 0.8, 0), 1, 1, 1, 1), std::invalid_argument);
  EXPECT_THROW(Panel::from_corner("p", o, x, x, 1, 1, 1, 1), std::invalid_argument);
  EXPECT_THROW(Panel::from_corner("p", o, x, y, 0, 1, 1, 1), std::invalid_argument);
  EXPECT_THROW(Panel::from_corner("p", o, x, y, 1, -1, 1, 1), std::invalid_argument);
  EXPECT_THROW(Panel::from_corner("p", o, x, y, inf, 1, 1, 1), std::invalid_argument);
  EXPECT_THROW(Panel::from_corner("p", o, x, y, 1, 1, 0, 1), std::invalid_argument);
  EXPECT_THROW(Panel::from_corner("p", o, x, y, 1, 1, 1, -3), std::invalid_argument);
  EXPECT_THROW(Panel::from_corner("p", Vec3(std::nan(""), 0, 0), x, y, 1, 1, 1, 1), std::invalid_argument);
}

}  // namespace
// Issue 28 item 19: sizes from float32 mesh vertices are shown to the digits a float32 holds.
TEST(ShownSize, RoundsFloat32NoiseToSevenDigits) {
  const double from_mesh = static_cast<double>(0.1f) * static_cast<double>(0.3f);
  EXPECT_NE(from_mesh, 0.03);
  EXPECT_EQ(shown_size(from_mesh), 0.03);
  EXPECT_EQ(shown_size(static_cast<double>(2.0f - 2.0f * 1.0f / (1 << 24))), 2.0);
  EXPECT_EQ(shown_size(0.3 * 0.34), 0.102);  // double's own noise: 0.10200000000000001
  EXPECT_EQ(shown_size(1.234567891), 1.234568);
  EXPECT_EQ(shown_size(2.0), 2.0);
  EXPECT_EQ(shown_size(0.0), 0.0);
  EXPECT_EQ(shown_size(1e-9 / 3), 3.333333e-10);
  EXPECT_TRUE(std::isinf(shown_size(std::numeric_limits<double>::infinity())));
  EXPECT_TRUE(std::isnan(shown_size(std::numeric_limits<double>::quiet_NaN())));
}

}  // namespace umbra
