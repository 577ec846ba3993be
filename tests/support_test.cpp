// The shared test fixtures in tests/support/ checked themselves: the seeded random numbers replay
// a pinned sequence (so a seed means the same case on every platform), the comparison helpers
// point at the first difference, and the refusal check says what a refusal got wrong.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/compare.hpp"
#include "support/input_error.hpp"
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

TEST(SameText, NamesTheFirstDifferingLine) {
  EXPECT_TRUE(same_text("a\nb\nc\n", "a\nb\nc\n"));
  const ::testing::AssertionResult r = same_text("a\nb\nc\n", "a\nB\nc\n");
  ASSERT_FALSE(r);
  EXPECT_NE(std::string(r.message()).find("line 2 (of 3 and 3 lines)"), std::string::npos) << r.message();
  EXPECT_NE(std::string(r.message()).find("\"b\\n\""), std::string::npos) << r.message();
  EXPECT_NE(std::string(r.message()).find("\"B\\n\""), std::string::npos) << r.message();
  // One text ends early: the other's next line is shown against the end.
  const ::testing::AssertionResult shorter = same_text("a\n", "a\nmore\n");
  EXPECT_NE(std::string(shorter.message()).find("line 2 (of 1 and 2 lines)"), std::string::npos) << shorter.message();
  EXPECT_NE(std::string(shorter.message()).find("(end of text)"), std::string::npos) << shorter.message();
  // A missing final newline or a stray carriage return shows in the quoted lines.
  EXPECT_NE(std::string(same_text("x", "x\n").message()).find("\"x\\n\""), std::string::npos);
  EXPECT_NE(std::string(same_text("x\r\n", "x\n").message()).find("\\r"), std::string::npos);
}

TEST(SameBytes, NamesTheFirstDifferingOffset) {
  EXPECT_TRUE(same_bytes(std::string("\x00\x01", 2), std::string("\x00\x01", 2)));
  const ::testing::AssertionResult r = same_bytes(std::string("\x00\x01\x02", 3), std::string("\x00\x01\xff", 3));
  ASSERT_FALSE(r);
  EXPECT_NE(std::string(r.message()).find("offset 2: 0x2 vs 0xff"), std::string::npos) << r.message();
  EXPECT_NE(std::string(same_bytes("ab", "abc").message()).find("offset 2: (end) vs 0x63"), std::string::npos);
}

TEST(SameValues, CountsAndNamesTheFirstDifference) {
  EXPECT_TRUE(same_values(std::vector<double>{1, 0.5, 0}, std::vector<double>{1, 0.5, 0}));
  const ::testing::AssertionResult r =
      same_values(std::vector<double>{1, 0.5, 0, 1}, std::vector<double>{1, 0.25, 0, 0});
  ASSERT_FALSE(r);
  EXPECT_NE(std::string(r.message()).find("2 of 4 elements differ, the first at index 1: 0.5 vs 0.25"),
            std::string::npos)
      << r.message();
  EXPECT_NE(
      std::string(same_values(std::vector<int>{1}, std::vector<int>{1, 2}).message()).find("sizes differ: 1 and 2"),
      std::string::npos);
}

TEST(ThrowsInputError, ChecksWhatTheRefusalSays) {
  const auto refuse = [] { throw InputError("bad.txt", "line 3", "field 2 is not a number"); };
  EXPECT_TRUE(throws_input_error(refuse, {.file = "bad.txt", .location = "line 3", .words = {"not a number"}}));
  EXPECT_TRUE(throws_input_error(refuse, {}));  // unset fields are not checked
  const auto message = [](const ::testing::AssertionResult& r) { return std::string(r.message()); };
  EXPECT_NE(message(throws_input_error(refuse, {.location = "line 4"})).find("location is 'line 3', expected 'line 4'"),
            std::string::npos);
  EXPECT_NE(message(throws_input_error(refuse, {.file = "other.txt"})).find("file is 'bad.txt'"), std::string::npos);
  EXPECT_NE(message(throws_input_error(refuse, {.words = {"number", "negative"}})).find("lacks 'negative'"),
            std::string::npos);
  EXPECT_NE(message(throws_input_error([] {}, {})).find("accepted the input"), std::string::npos);
  EXPECT_NE(message(throws_input_error([] { throw std::logic_error("bug"); }, {})).find("another exception"),
            std::string::npos);
  const auto two_lines = [] { throw InputError("f", "", "first\nsecond"); };
  EXPECT_TRUE(throws_input_error(two_lines, {}));
  EXPECT_FALSE(throws_input_error(two_lines, {.one_line = true}));
}

TEST(Edited, ReplacesTheFirstOccurrence) { EXPECT_EQ(edited("A = 1\nB = 1\n", "= 1", "= 2"), "A = 2\nB = 1\n"); }

}  // namespace
}  // namespace umbra::test
