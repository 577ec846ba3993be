#pragma once
// Time: one instant type, Epoch, kept on TAI (a uniform scale) so that adding SI seconds is exact
// across leap seconds. UTC and TT are derived on demand through ERFA (liberfa, the IAU SOFA
// algorithms), whose leap-second table is what says which UTC days end in 23:59:60.

#include <cstdint>
#include <iosfwd>
#include <string>
#include <string_view>

namespace umbra {

/// A two-part Julian Date, as ERFA takes and returns them: the date is jd1 + jd2 [days]. Splitting
/// keeps precision (one double holds a JD to ~40 us); Epoch puts the preceding midnight in jd1.
struct JulianDate {
  double jd1 = 0;
  double jd2 = 0;
  double value() const { return jd1 + jd2; }
};

std::ostream& operator<<(std::ostream& os, const JulianDate& jd);

/// An instant, stored on a uniform scale (TAI) so adding seconds is exact across leap seconds.
///
/// Stored as whole TAI seconds since 2000-01-01T00:00:00 TAI plus a fraction in [0, 1) s, so the
/// difference of two epochs and `t + dt` keep ~1e-16 s resolution over any span.
///
/// Accepted UTC range: years 1900..2200. UTC proper starts in 1960; for 1900..1959 ERFA (and so
/// Umbra) takes TAI - UTC = 0, and 1960..1971 use ERFA's "rubber second" drift formulae. From 1972
/// on TAI - UTC is an integer number of seconds from ERFA's leap-second table, which ends at the
/// library's build (the last entry is 2017-01-01, TAI - UTC = 37 s): later dates assume no further
/// leap seconds. ERFA flags years more than 5 after its release as "dubious"; Umbra accepts them.
class Epoch {
 public:
  /// 2000-01-01T00:00:00 TAI (= 1999-12-31T23:59:28 UTC): a defined value for default-built structs.
  Epoch() = default;

  /// Parses an ISO-8601 / RFC 3339 UTC date-time:
  ///   YYYY-MM-DD ('T' | 't' | ' ') hh:mm:ss [ '.' digits ] ('Z' | 'z' | "+00:00")
  /// e.g. "2026-03-20T12:00:00Z", "2026-03-20T12:00:00.125Z", "2026-03-20 12:00:00+00:00".
  /// All fields are required and zero-padded (4-digit year, 2-digit others). Any other UTC offset
  /// ("+08:00") is rejected, not converted: write the time in UTC. Calendar checks as from_utc().
  /// Throws std::invalid_argument with a short reason.
  static Epoch from_iso8601(std::string_view text);

  /// UTC calendar date and time of day; `second` may be fractional. Rejects impossible dates (Feb 30,
  /// hour 24, minute 60, second 60 on a day without a leap second, ...) and years outside
  /// 1900..2200 with std::invalid_argument; accepts 23:59:60.x on the days that end in a leap second.
  static Epoch from_utc(int year, int month, int day, int hour, int minute, double second);

  /// From a two-part Julian Date on the TAI scale.
  static Epoch from_tai(const JulianDate& tai);
  /// From a two-part Julian Date on the TT scale (TT = TAI + 32.184 s exactly).
  static Epoch from_tt(const JulianDate& tt);

  Epoch operator+(double seconds) const;  ///< later by `seconds` SI seconds
  Epoch operator-(double seconds) const { return *this + (-seconds); }
  Epoch& operator+=(double seconds) { return *this = *this + seconds; }
  double operator-(const Epoch& other) const;  ///< SI seconds from `other` to this
  bool operator<(const Epoch& other) const;
  bool operator==(const Epoch& other) const;
  bool operator>(const Epoch& other) const { return other < *this; }
  bool operator<=(const Epoch& other) const { return !(other < *this); }
  bool operator>=(const Epoch& other) const { return !(*this < other); }

  JulianDate tai() const;  ///< TAI, jd1 = the preceding TAI midnight
  JulianDate tt() const;   ///< TT = TAI + 32.184 s
  /// ERFA's UTC "quasi Julian Date": on a day ending in a leap second the day fraction runs over
  /// 86401 s, so it is not uniform there (see eraUtctai); use it only to talk to ERFA.
  JulianDate utc() const;

  /// TAI - UTC at this instant [s] (37 from 2017-01-01; fractional in 1960..1971; 0 before 1960).
  double tai_minus_utc_s() const;

  /// "2026-03-20T12:00:00.000Z": UTC, rounded to `decimals` digits of the second (clamped to 0..9;
  /// 0 prints no '.'), correct through a leap second ("2016-12-31T23:59:60.500Z").
  std::string iso8601_utc(int decimals = 3) const;

 private:
  Epoch(std::int64_t tai_s, double tai_frac_s);

  std::int64_t tai_s_ = 0;  ///< whole TAI seconds since 2000-01-01T00:00:00 TAI
  double tai_frac_s_ = 0;   ///< fraction of a second, in [0, 1)
};

std::ostream& operator<<(std::ostream& os, const Epoch& t);

/// A closed interval of time [begin, end].
struct TimeSpan {
  Epoch begin;
  Epoch end;
  bool contains(const Epoch& t) const { return !(t < begin) && !(end < t); }
};

}  // namespace umbra
