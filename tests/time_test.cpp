#include "umbra/flight/time.hpp"

#include <erfa.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/rng.hpp"

// Truth values for UTC: the leap-second history of IERS Bulletin C (also USNO's tai-utc.dat):
// TAI - UTC = 10 s on 1972-01-01, 32 s from 1999-01-01, 33 s from 2006-01-01, 34 s from 2009-01-01,
// 35 s from 2012-07-01, 36 s from 2015-07-01 (leap second 2015-06-30T23:59:60), 37 s from
// 2017-01-01 (leap second 2016-12-31T23:59:60), none since. No leap second at the end of 2016-06-30.
// TT - TAI = 32.184 s exactly (IAU 1991 Resolution A4, recommendation IV).

namespace umbra {
namespace {

Epoch utc(const char* text) { return Epoch::from_iso8601(text); }

/// TT - UTC [s] from ERFA's two-part dates, subtracting part by part (both jd1 are the TAI midnight).
double tt_minus_utc_s(const Epoch& t) {
  const JulianDate tt = t.tt();
  const JulianDate u = t.utc();
  return ((tt.jd1 - u.jd1) + (tt.jd2 - u.jd2)) * 86400.0;
}

std::string rejection_reason(const std::string& text) {
  try {
    Epoch::from_iso8601(text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Epoch, LeapSecondAtEndOf2016IsValid) {
  const Epoch t = utc("2016-12-31T23:59:60Z");
  EXPECT_EQ(t.iso8601_utc(), "2016-12-31T23:59:60.000Z");
  EXPECT_EQ(utc("2016-12-31T23:59:60.5Z").iso8601_utc(), "2016-12-31T23:59:60.500Z");
  EXPECT_EQ(t.tai_minus_utc_s(), 36.0);  // the leap second still belongs to the old offset
  EXPECT_EQ(utc("2017-01-01T00:00:00Z") - t, 1.0);
}

TEST(Epoch, LeapSecondOnlyOnLeapSecondDays) {
  EXPECT_NO_THROW(utc("2015-06-30T23:59:60Z"));
  EXPECT_NO_THROW(utc("2015-06-30T23:59:60.999Z"));
  EXPECT_THROW(utc("2016-06-30T23:59:60Z"), std::invalid_argument);  // no leap second that day
  EXPECT_THROW(utc("2016-12-31T23:59:61Z"), std::invalid_argument);
  EXPECT_THROW(utc("2016-12-31T23:58:60Z"), std::invalid_argument);  // only in the day's last minute
  EXPECT_THROW(utc("2016-12-31T12:00:60Z"), std::invalid_argument);
  EXPECT_THROW(Epoch::from_utc(2016, 6, 30, 23, 59, 60.0), std::invalid_argument);
  EXPECT_NE(rejection_reason("2016-06-30T23:59:60Z").find("leap second"), std::string::npos);
}

TEST(Epoch, TaiMinusUtcFollowsTheLeapSecondTable) {
  EXPECT_EQ(utc("1972-01-01T00:00:00Z").tai_minus_utc_s(), 10.0);
  EXPECT_EQ(utc("2005-06-01T00:00:00Z").tai_minus_utc_s(), 32.0);
  EXPECT_EQ(utc("2006-06-01T00:00:00Z").tai_minus_utc_s(), 33.0);
  EXPECT_EQ(utc("2015-06-30T23:59:59Z").tai_minus_utc_s(), 35.0);
  EXPECT_EQ(utc("2015-07-01T00:00:00Z").tai_minus_utc_s(), 36.0);
  EXPECT_EQ(utc("2016-12-31T23:59:59Z").tai_minus_utc_s(), 36.0);
  EXPECT_EQ(utc("2017-01-01T00:00:00Z").tai_minus_utc_s(), 37.0);
  EXPECT_EQ(utc("2026-03-20T12:00:00Z").tai_minus_utc_s(), 37.0);
  // The TAI Julian Date itself: 2017-01-01T00:00:00 UTC = 00:00:37 TAI.
  const JulianDate tai = utc("2017-01-01T00:00:00Z").tai();
  EXPECT_EQ(tai.jd1, 2457754.5);
  EXPECT_NEAR(tai.jd2 * 86400.0, 37.0, 1e-9);
}

TEST(Epoch, TtMinusUtcAtKnownDates) {
  // TT - UTC = 32.184 + (TAI - UTC). The tolerance is the rounding of a day fraction in a double
  // (~1e-11 s per part), far below the microsecond asked here.
  EXPECT_NEAR(tt_minus_utc_s(utc("2017-01-01T00:00:00Z")), 69.184, 1e-6);
  EXPECT_NEAR(tt_minus_utc_s(utc("2026-03-20T12:00:00Z")), 69.184, 1e-6);
  EXPECT_NEAR(tt_minus_utc_s(utc("2006-07-14T06:30:00Z")), 65.184, 1e-6);  // TAI - UTC = 33 s in 2006
  EXPECT_NEAR(tt_minus_utc_s(utc("2005-07-14T06:30:00Z")), 64.184, 1e-6);  // 32 s in 1999..2005
  EXPECT_NEAR(tt_minus_utc_s(utc("2016-07-01T00:00:00Z")), 68.184, 1e-6);
  // On a leap-second day ERFA's UTC quasi-JD runs over 86401 s, so the JD difference is not TT - UTC
  // there; tai_minus_utc_s() is.
  EXPECT_DOUBLE_EQ(utc("2016-12-31T23:59:59Z").tai_minus_utc_s() + 32.184, 68.184);
  // TT - TAI exactly 32.184 s, through Epoch's own arithmetic.
  const Epoch t = utc("2026-03-20T12:00:00Z");
  EXPECT_NEAR(Epoch::from_tai(t.tt()) - t, 32.184, 1e-9);
}

TEST(Epoch, AddingOneSecondAcrossALeapSecondLandsOnSecond60) {
  const Epoch before = utc("2016-12-31T23:59:59Z");
  EXPECT_EQ((before + 1.0).iso8601_utc(), "2016-12-31T23:59:60.000Z");
  EXPECT_EQ((before + 2.0).iso8601_utc(), "2017-01-01T00:00:00.000Z");
  EXPECT_EQ(before + 1.0, utc("2016-12-31T23:59:60Z"));
  EXPECT_EQ(utc("2017-01-01T00:00:00Z") - before, 2.0);
  // A UTC day with a leap second lasts 86401 SI seconds; the day before it 86400.
  EXPECT_EQ(utc("2017-01-01T00:00:00Z") - utc("2016-12-31T00:00:00Z"), 86401.0);
  EXPECT_EQ(utc("2016-12-31T00:00:00Z") - utc("2016-12-30T00:00:00Z"), 86400.0);
  EXPECT_EQ((utc("2016-12-31T23:59:59.75Z") + 0.75).iso8601_utc(), "2016-12-31T23:59:60.500Z");
  EXPECT_EQ((utc("2015-06-30T23:59:59Z") + 1.5).iso8601_utc(1), "2015-06-30T23:59:60.5Z");
}

TEST(Epoch, FormattingRoundsAndCarries) {
  EXPECT_EQ(utc("2026-03-20T23:59:59.9996Z").iso8601_utc(3), "2026-03-21T00:00:00.000Z");
  EXPECT_EQ(utc("2016-12-31T23:59:59.9996Z").iso8601_utc(3), "2016-12-31T23:59:60.000Z");
  EXPECT_EQ(utc("2016-12-31T23:59:60.9996Z").iso8601_utc(3), "2017-01-01T00:00:00.000Z");
  EXPECT_EQ(utc("2026-12-31T23:59:59.4Z").iso8601_utc(0), "2026-12-31T23:59:59Z");
  EXPECT_EQ(utc("2026-03-20T12:00:00.125Z").iso8601_utc(), "2026-03-20T12:00:00.125Z");
  EXPECT_EQ(utc("2026-03-20T12:00:00.123456789Z").iso8601_utc(9), "2026-03-20T12:00:00.123456789Z");
  EXPECT_EQ(utc("2026-03-20T12:00:00Z").iso8601_utc(42), "2026-03-20T12:00:00.000000000Z");  // clamped
  std::ostringstream os;
  os << utc("2026-03-20T12:00:00Z");
  EXPECT_EQ(os.str(), "2026-03-20T12:00:00.000Z");
}

TEST(Epoch, AcceptedSpellings) {
  const Epoch z = utc("2026-03-20T12:00:00Z");
  EXPECT_EQ(utc("2026-03-20T12:00:00+00:00"), z);
  EXPECT_EQ(utc("2026-03-20t12:00:00z"), z);
  EXPECT_EQ(utc("2026-03-20 12:00:00Z"), z);
  EXPECT_EQ(utc("2026-03-20T12:00:00.000Z"), z);
  EXPECT_EQ(Epoch::from_utc(2026, 3, 20, 12, 0, 0.0), z);
  EXPECT_EQ(utc("2026-03-20T12:00:00.125Z") - z, 0.125);
  EXPECT_NO_THROW(utc("2000-02-29T00:00:00Z"));  // divisible by 400: leap year
  EXPECT_NO_THROW(utc("2024-02-29T00:00:00Z"));
  EXPECT_NO_THROW(utc("1900-01-01T00:00:00Z"));  // range ends
  EXPECT_NO_THROW(utc("2200-12-31T23:59:59.999Z"));
}

TEST(Epoch, MalformedOrImpossibleStringsAreRejected) {
  const std::vector<std::string> bad = {
      "",
      "2026-03-20",
      "2026-03-20T",
      "2026-03-20T12:00Z",    // seconds required
      "2026-03-20T12:00:00",  // zone required
      "2026-3-20T12:00:00Z",  // zero padding required
      "26-03-20T12:00:00Z",
      "2026/03/20T12:00:00Z",
      "2026-03-20X12:00:00Z",
      "2026-03-20T12:00:00.Z",  // digits after the point
      "2026-03-20T12:00:00,5Z",
      "2026-03-20T12:00:00ZZ",
      "2026-03-20T12:00:00Z ",
      " 2026-03-20T12:00:00Z",
      "2026-03-20T12:00:00+08:00",  // other offsets are not converted
      "2026-03-20T12:00:00-05:00",
      "2026-03-20T12:00:00-00:00",
      "2026-03-20T12:00:00+0000",
      "2026-02-30T00:00:00Z",  // Feb 30
      "2025-02-29T00:00:00Z",  // not a leap year
      "1900-02-29T00:00:00Z",  // divisible by 100, not 400
      "2026-04-31T00:00:00Z",
      "2026-13-01T00:00:00Z",
      "2026-00-10T00:00:00Z",
      "2026-03-00T00:00:00Z",
      "2026-03-20T24:00:00Z",  // 24:00 is not accepted
      "2026-03-20T23:60:00Z",
      "2026-03-20T23:59:60Z",  // no leap second that day
      "1899-12-31T23:59:59Z",  // outside 1900..2200
      "2201-01-01T00:00:00Z",
      "abcd-03-20T12:00:00Z",
      "2026-03-20T1a:00:00Z",
  };
  for (const std::string& text : bad) {
    EXPECT_THROW(utc(text.c_str()), std::invalid_argument) << '"' << text << '"';
  }
  // The reasons name the problem.
  EXPECT_NE(rejection_reason("2026-02-30T00:00:00Z").find("day 30"), std::string::npos);
  EXPECT_NE(rejection_reason("2026-03-20T12:00:00+08:00").find("+08:00"), std::string::npos);
  EXPECT_NE(rejection_reason("2026-03-20T12:00:00").find("time zone"), std::string::npos);
  EXPECT_NE(rejection_reason("1899-12-31T23:59:59Z").find("1900..2200"), std::string::npos);
  EXPECT_NE(rejection_reason("2026-13-01T00:00:00Z").find("month 13"), std::string::npos);
  // from_utc validates the same way.
  EXPECT_THROW(Epoch::from_utc(2026, 2, 29, 0, 0, 0.0), std::invalid_argument);
  EXPECT_THROW(Epoch::from_utc(2026, 1, 1, 0, 0, -0.5), std::invalid_argument);
  EXPECT_THROW(Epoch::from_utc(2026, 1, 1, 0, 0, std::nan("")), std::invalid_argument);
  EXPECT_THROW(Epoch::from_utc(2026, 1, 1, 0, 0, 60.0), std::invalid_argument);
}

TEST(Epoch, FutureDatesBeyondTheLeapSecondTableAreAccepted) {
  // ERFA 2.0 calls years after 2026 "dubious"; they are accepted with no further leap seconds.
  const Epoch t = utc("2030-06-01T00:00:00Z");
  EXPECT_EQ(t.tai_minus_utc_s(), 37.0);
  EXPECT_EQ(t.iso8601_utc(), "2030-06-01T00:00:00.000Z");
  EXPECT_EQ(utc("2031-01-01T00:00:00Z") - utc("2030-12-31T00:00:00Z"), 86400.0);
}

// A calendar date and time of day to the minute, in [first_year, last_year], drawn field by field
// (one draw per statement: the order in which a call's arguments are evaluated is the compiler's).
// Days stop at 28, so that every month has them.
struct CalendarMinute {
  int y, mo, d, h, mi;
};
CalendarMinute random_calendar_minute(test::Rng& rng, int first_year, int last_year) {
  CalendarMinute c{};
  c.y = rng.integer(first_year, last_year);
  c.mo = rng.integer(1, 12);
  c.d = rng.integer(1, 28);
  c.h = rng.integer(0, 23);
  c.mi = rng.integer(0, 59);
  return c;
}

TEST(Epoch, MatchesErfaUtcToTai) {
  // Epoch builds TAI by exact integer arithmetic from 1972 on and by ERFA before; both must agree
  // with eraDtf2d + eraUtctai to the resolution of a JD day fraction in a double (1e-10 s scale).
  test::Rng rng(20260320);  // fixed seed: replayable
  for (int k = 0; k < 2000; ++k) {
    const auto [y, mo, d, h, mi] = random_calendar_minute(rng, 1960, 2035);
    const double s = rng.uniform(0.0, 59.999);
    double u1 = 0, u2 = 0, a1 = 0, a2 = 0;
    ASSERT_GE(eraDtf2d("UTC", y, mo, d, h, mi, s, &u1, &u2), 0);
    ASSERT_GE(eraUtctai(u1, u2, &a1, &a2), 0);
    const JulianDate tai = Epoch::from_utc(y, mo, d, h, mi, s).tai();
    EXPECT_NEAR(((tai.jd1 - a1) + (tai.jd2 - a2)) * 86400.0, 0.0, 1e-6)
        << "seed 20260320, sample " << k << ": " << y << "-" << mo << "-" << d << " " << h << ":" << mi << ":" << s;
  }
}

TEST(Epoch, FormattingMatchesErfaD2dtf) {
  // iso8601_utc's exact path against ERFA's own formatter on its quasi-JD, for random instants.
  test::Rng rng(42);
  const Epoch base = utc("2000-01-01T00:00:00Z");
  for (int k = 0; k < 2000; ++k) {
    const Epoch t = base + rng.uniform(-8.0e8, 1.0e9);  // 1974 .. 2031 around 2000
    const JulianDate u = t.utc();
    int y = 0, mo = 0, d = 0, hmsf[4] = {0, 0, 0, 0};
    ASSERT_GE(eraD2dtf("UTC", 3, u.jd1, u.jd2, &y, &mo, &d, hmsf), 0);
    char expected[64];
    std::snprintf(expected, sizeof expected, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", y, mo, d, hmsf[0], hmsf[1], hmsf[2],
                  hmsf[3]);
    EXPECT_EQ(t.iso8601_utc(3), expected) << "seed 42, sample " << k;
  }
}

TEST(Epoch, IsoTextRoundTrips) {
  test::Rng rng(7);
  for (int k = 0; k < 1000; ++k) {
    const CalendarMinute c = random_calendar_minute(rng, 1900, 2200);
    const int s = rng.integer(0, 59);
    const int ms = rng.integer(0, 999);
    char text[64];
    std::snprintf(text, sizeof text, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", c.y, c.mo, c.d, c.h, c.mi, s, ms);
    EXPECT_EQ(utc(text).iso8601_utc(3), text) << "seed 7, sample " << k;
  }
}

TEST(Epoch, BeforeLeapSecondsUseErfasConventions) {
  // 1960..1971: ERFA's drift formulae, no leap seconds (USNO tai-utc.dat: from 1965-03-01,
  // TAI - UTC = 3.6401300 s + (MJD - 38761) x 0.001296 s; 1965-06-01 is MJD 38912); before 1960 UTC
  // is taken equal to TAI.
  const Epoch t = utc("1965-06-01T00:00:00Z");
  EXPECT_NEAR(t.tai_minus_utc_s(), 3.6401300 + (38912.0 - 38761.0) * 0.001296, 1e-6);
  EXPECT_EQ(t.iso8601_utc(), "1965-06-01T00:00:00.000Z");
  EXPECT_EQ(utc("1950-01-01T00:00:00Z").tai_minus_utc_s(), 0.0);
  EXPECT_EQ(utc("1950-01-01T00:00:00Z").iso8601_utc(), "1950-01-01T00:00:00.000Z");
  EXPECT_EQ(utc("1971-12-31T23:59:59.500Z").iso8601_utc(), "1971-12-31T23:59:59.500Z");
  // 1972-01-01 starts with the 0.107758 s step to TAI - UTC = 10 s exactly.
  EXPECT_NEAR(utc("1972-01-01T00:00:00Z") - utc("1971-12-31T23:59:59Z"), 1.107758, 1e-5);
}

TEST(Epoch, ArithmeticIsExactAndOrdered) {
  const Epoch t = utc("2026-03-20T12:00:00Z");
  EXPECT_EQ((t + 0.125) - t, 0.125);
  EXPECT_EQ((t + 1e8) - t, 1e8);
  EXPECT_EQ((t - 3600.0) + 3600.0, t);
  EXPECT_EQ((t + 0.1) - t, 0.1);  // the fraction is kept apart from the whole seconds
  EXPECT_TRUE(t < t + 1e-9);
  EXPECT_FALSE(t + 1e-9 < t);
  EXPECT_TRUE(t <= t);
  EXPECT_TRUE(t + 1.0 > t);
  Epoch u = t;
  u += 86400.0;
  EXPECT_EQ(u.iso8601_utc(), "2026-03-21T12:00:00.000Z");
  // Default: the storage origin, 2000-01-01T00:00:00 TAI.
  EXPECT_EQ(Epoch().tai().jd1, 2451544.5);
  EXPECT_EQ(Epoch().tai().jd2, 0.0);
  EXPECT_EQ(Epoch().iso8601_utc(), "1999-12-31T23:59:28.000Z");
  // TT Julian Dates round-trip (J2000.0 is 2000-01-01T11:58:55.816 UTC).
  EXPECT_EQ(Epoch::from_tt({2451545.0, 0.0}).iso8601_utc(), "2000-01-01T11:58:55.816Z");
  EXPECT_NEAR(Epoch::from_tt(t.tt()) - t, 0.0, 1e-9);
}

}  // namespace
}  // namespace umbra
