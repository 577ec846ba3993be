// The bounds of PanelFrame: where the part of a box above the panel's plane can project. Checked
// against dense samples of the same boxes: every sampled point has the outcode bits the bound
// claims, and the shadow's bounding rectangle holds every sample.
#include "internal/panel_frame.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "support/rng.hpp"

namespace umbra {
namespace {

using test::Rng;

struct RandomCase {
  Panel panel;
  Vec3 sun;
  Vec3 lo;
  Vec3 hi;
};

RandomCase random_case(Rng& rng) {
  const Vec3 origin = rng.uniform_vec3(-1.0, 1.0);
  const Vec3 a = rng.uniform_vec3(-1.0, 1.0);
  const Vec3 b = rng.uniform_vec3(-1.0, 1.0);
  const Vec3 u = a.normalized();
  const Vec3 v = (b - b.dot(u) * u).normalized();
  const double length = rng.uniform(0.5, 2.0);
  const double width = rng.uniform(0.5, 2.0);
  const Panel panel = Panel::from_corner("p", origin, u, v, length, width, 1, 1);
  Vec3 sun = rng.uniform_vec3(-1.0, 1.0);
  const Vec3 n = panel.normal();
  if (sun.dot(n) < 0.1) sun += (0.1 - sun.dot(n) + rng.uniform(0.0, 1.0)) * n;  // the Sun in front
  const Vec3 c = rng.uniform_vec3(-2.5, 2.5);
  const Vec3 half = rng.uniform_vec3(0.05, 1.0);
  return {panel, sun.normalized(), c - half, c + half};
}

TEST(PanelFrame, BoxBoundsHoldEverySampledPointOfTheBox) {
  int shadow_beyond = 0;
  int shadow_reaches = 0;
  for (uint64_t seed = 1; seed <= 400; ++seed) {
    Rng rng(seed);
    const RandomCase rc = random_case(rng);
    const PanelFrame frame(rc.panel, rc.sun, 1e-12);
    const unsigned shadow = box_shadow_outcode(frame, rc.lo, rc.hi, 0.0);
    const Box2 bounds = box_shadow_bounds(frame, rc.lo, rc.hi);
    shadow_beyond += shadow != 0;
    shadow_reaches += shadow == 0;
    bool any_above = false;
    for (int i = 0; i < 2000; ++i) {
      const Vec3 t = rng.uniform_vec3(0.0, 1.0);
      const Vec3 x = rc.lo + (rc.hi - rc.lo).cwiseProduct(t);
      const Vec3 l = frame.local(x);
      if (l.z() <= frame.eps) continue;
      any_above = true;
      const Vec2 p = frame.project(l);
      EXPECT_EQ(outcode(p, frame.window) & shadow, shadow) << "seed " << seed;
      EXPECT_TRUE(bounds.exteriorDistance(p) <= 1e-9) << "seed " << seed;
    }
    if (any_above) {
      EXPECT_FALSE(bounds.isEmpty()) << "seed " << seed;
    }
  }
  // Each answer occurs often, so the checks above are not vacuous.
  EXPECT_GT(shadow_beyond, 60);
  EXPECT_GT(shadow_reaches, 60);
}

TEST(PanelFrame, ABoxCutByThePlaneBesideThePanelIsRejectedWhenItsUpperPartsShadowMisses) {
  // The floor panel [0, 2] x [0, 2] at z = 0; the box [-1, -0.1] x [0, 2] x [-1, 1] beside it.
  const Panel floor = Panel::from_corner("floor", Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY(), 2.0, 2.0, 1, 1);
  const Vec3 lo(-1.0, 0.0, -1.0);
  const Vec3 hi(-0.1, 2.0, 1.0);
  // The Sun toward -x: the upper half (z in (0, 1]) projects to x + z tan(theta), at most -0.1 +
  // tan(theta): beyond the left side up to 5.7 deg. The whole box would reach it at any tilt.
  for (double deg : {0.0, 3.0, 5.0, 6.5, 20.0}) {
    const double t = deg * std::numbers::pi / 180.0;
    const PanelFrame frame(floor, Vec3(-std::sin(t), 0.0, std::cos(t)), 1e-12);
    EXPECT_EQ(box_shadow_outcode(frame, lo, hi, 0.0), deg < 5.7 ? kOutLeft : 0u) << deg;
    EXPECT_EQ(outer_side(frame, box_shadow_bounds(frame, lo, hi)), static_cast<unsigned>(kOutLeft)) << deg;
  }
  // A box wholly under the plane casts nothing: every side's bit.
  const PanelFrame frame(floor, Vec3::UnitZ(), 1e-12);
  EXPECT_EQ(box_shadow_outcode(frame, Vec3(0, 0, -2), Vec3(1, 1, -1), 0.0), kOutAbove | kOutBelow | kOutLeft | kOutRight);
  // A shadow inside the window has no outer side.
  EXPECT_EQ(outer_side(frame, Box2(Vec2(0.5, 0.5), Vec2(1.5, 1.5))), 0u);
}

}  // namespace
}  // namespace umbra
