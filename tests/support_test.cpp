// The shared test fixtures in tests/support/ checked themselves: the seeded random numbers replay
// a pinned sequence, so that a seed means the same case on every platform.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "support/rng.hpp"

namespace umbra::test {
namespace {

TEST(Rng, EngineIsTheStandardMt19937_64) {
  // [rand.predef]: the 10000th output of a default-constructed mt19937_64 (seed 5489).
  Rng rng(5489);
  uint64_t x = 0;
  for (int i = 0; i < 10000; ++i) x = rng.next();
  EXPECT_EQ(x, 9981545732273789042ULL);
}

TEST(Rng, ReplaysAPinnedSequence) {
  // Exact values: uniform() is exact bit arithmetic, the same under every compiler and library.
  Rng rng(2024);
  EXPECT_EQ(rng.uniform(0, 1), 0x1.39b1c9e957cb2p-1);
  EXPECT_EQ(rng.uniform(0, 1), 0x1.96e50634f5cdbp-1);
  EXPECT_EQ(rng.uniform(0, 1), 0x1.10086ce6c6f18p-2);
  EXPECT_EQ(rng.integer(1, 6), 5);
  EXPECT_EQ(rng.integer(-3, 3), -2);
}

TEST(Rng, DrawsVectorCoordinatesLastFirst) {
  Rng a(7), b(7);
  const double first = a.uniform(0, 1);
  const double second = a.uniform(0, 1);
  const double third = a.uniform(0, 1);
  EXPECT_EQ(b.uniform_vec3(0, 1), Vec3(third, second, first));
  const double fourth = a.uniform(0, 1);
  const double fifth = a.uniform(0, 1);
  EXPECT_EQ(b.uniform_vec2(0, 1), Vec2(fifth, fourth));
}

TEST(Rng, StaysInItsRanges) {
  Rng rng(1);
  std::vector<int> seen(7, 0);
  for (int i = 0; i < 7000; ++i) {
    const double u = rng.uniform(-2.0, 3.0);
    ASSERT_GE(u, -2.0);
    ASSERT_LT(u, 3.0);
    const int k = rng.integer(-3, 3);
    ASSERT_GE(k, -3);
    ASSERT_LE(k, 3);
    ++seen[static_cast<size_t>(k + 3)];
    const int g = rng.log_integer(8, 200);
    ASSERT_GE(g, 8);
    ASSERT_LE(g, 200);
    ASSERT_NEAR(rng.unit_vector().norm(), 1.0, 1e-15);
  }
  // 1000 expected per value, standard deviation ~29: 850 is more than 5 sigma away.
  for (int count : seen) EXPECT_GT(count, 850);
}

TEST(Rng, NormalHasZeroMeanAndUnitVariance) {
  Rng rng(3);
  constexpr int kN = 100000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < kN; ++i) {
    const double x = rng.normal();
    ASSERT_TRUE(std::isfinite(x));
    sum += x;
    sum2 += x * x;
  }
  // Standard errors: 1 / sqrt(N) = 0.0032 for the mean, sqrt(2 / N) = 0.0045 for the variance;
  // the bounds are 5 of them.
  EXPECT_NEAR(sum / kN, 0.0, 0.016);
  EXPECT_NEAR(sum2 / kN - (sum / kN) * (sum / kN), 1.0, 0.023);
}

}  // namespace
}  // namespace umbra::test
