#include "umbra/flight/time.hpp"

#include "umbra/model/error.hpp"

#include <erfa.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <stdexcept>
#include <string>

namespace umbra {
namespace {

constexpr std::int64_t kSecondsPerDay = 86400;
/// JD of the storage origin, 2000-01-01T00:00:00 TAI.
constexpr double kTaiOriginJd = 2451544.5;
constexpr int kMinYear = 1900;
constexpr int kMaxYear = 2200;

// Days from 1970-01-01 to y-m-d in the proleptic Gregorian calendar, and back. H. Hinnant,
// "chrono-Compatible Low-Level Date Algorithms" (days_from_civil / civil_from_days), exact for any
// int year.
std::int64_t days_from_civil(std::int64_t y, int m, int d) {
  y -= m <= 2;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const std::int64_t yoe = y - era * 400;
  const std::int64_t doy = (153 * (m > 2 ? m - 3 : m + 9) + 2) / 5 + d - 1;
  const std::int64_t doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + doe - 719468;
}

struct CivilDate {
  int year, month, day;
};

CivilDate civil_from_days(std::int64_t z) {
  z += 719468;
  const std::int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const std::int64_t doe = z - era * 146097;
  const std::int64_t yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const std::int64_t doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const std::int64_t mp = (5 * doy + 2) / 153;
  const int d = static_cast<int>(doy - (153 * mp + 2) / 5 + 1);
  const int m = static_cast<int>(mp < 10 ? mp + 3 : mp - 9);
  return {static_cast<int>(yoe + era * 400 + (m <= 2)), m, d};
}

const std::int64_t kDay2000 = days_from_civil(2000, 1, 1);

/// Day index (days since 2000-01-01) of a civil date.
std::int64_t day_index(int y, int m, int d) { return days_from_civil(y, m, d) - kDay2000; }

std::int64_t floor_div(std::int64_t a, std::int64_t b) {
  std::int64_t q = a / b;
  if ((a % b != 0) && ((a < 0) != (b < 0))) --q;
  return q;
}

bool is_leap_year(int y) { return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0; }

int days_in_month(int y, int m) {
  static constexpr std::array<int, 12> kDays = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  return m == 2 && is_leap_year(y) ? 29 : kDays[static_cast<size_t>(m - 1)];
}

// From 1972-01-01 on, TAI - UTC is a whole number of seconds that changes only at 0h UTC, so the
// UTC <-> TAI map is exact integer arithmetic on days and seconds. Before that (rubber seconds,
// 1960..1971, and "UTC = TAI" before 1960 by ERFA's convention) we go through ERFA's Julian Dates.
const std::int64_t kDay1972 = day_index(1972, 1, 1);

/// TAI - UTC [s] during UTC day `day` (>= kDay1972), from ERFA's leap-second table.
std::int64_t delta_at_s(std::int64_t day) {
  const CivilDate c = civil_from_days(day + kDay2000);
  double dat = 0;
  // Status +1 is ERFA's "dubious year" (more than 5 years after its release): the table is used as
  // it is, i.e. no leap seconds after the last one it knows. Negative statuses cannot occur for the
  // valid dates built here.
  const int status = eraDat(c.year, c.month, c.day, 0.0, &dat);
  UMBRA_CHECK(status >= 0);
  return static_cast<std::int64_t>(std::llround(dat));
}

/// TAI seconds since the origin at which UTC day `day` (>= kDay1972) starts.
std::int64_t utc_day_start_tai_s(std::int64_t day) { return day * kSecondsPerDay + delta_at_s(day); }

/// The TAI second at which UTC 1972-01-01T00:00:00 falls; the exact integer path applies from here.
const std::int64_t kTai1972 = utc_day_start_tai_s(kDay1972);

/// The UTC day (>= kDay1972) containing TAI second `tai_s` (>= kTai1972).
std::int64_t utc_day_of(std::int64_t tai_s) {
  // TAI - UTC is 10..37 s from 1972 on (later tables only grow it slowly): start near and step.
  std::int64_t day = std::max(floor_div(tai_s - 37, kSecondsPerDay), kDay1972);
  while (day > kDay1972 && utc_day_start_tai_s(day) > tai_s) --day;
  while (utc_day_start_tai_s(day + 1) <= tai_s) ++day;
  return day;
}

[[noreturn]] void reject(const std::string& reason) { throw std::invalid_argument(reason); }

std::string two(int v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%02d", v);
  return buf;
}

std::string ymd(int y, int m, int d) { return std::to_string(y) + "-" + two(m) + "-" + two(d); }

}  // namespace

std::ostream& operator<<(std::ostream& os, const JulianDate& jd) {
  const auto old = os.precision(17);
  os << "JD(" << jd.jd1 << " + " << jd.jd2 << ")";
  os.precision(old);
  return os;
}

Epoch::Epoch(std::int64_t tai_s, double tai_frac_s) : tai_s_(tai_s), tai_frac_s_(tai_frac_s) {
  // Normalise the fraction into [0, 1). Callers pass |fraction| < 2, so one step each way suffices,
  // and the floor below makes the result exact.
  const double whole = std::floor(tai_frac_s_);
  tai_s_ += static_cast<std::int64_t>(whole);
  tai_frac_s_ -= whole;
  if (tai_frac_s_ >= 1.0) {  // -1e-17 - floor(-1e-17) rounds to 1.0
    tai_frac_s_ = 0.0;
    ++tai_s_;
  }
}

Epoch Epoch::from_utc(int year, int month, int day, int hour, int minute, double second) {
  const auto where = [&] { return " in " + ymd(year, month, day) + " " + two(hour) + ":" + two(minute); };
  if (!std::isfinite(second)) reject("second is not a finite number");
  if (year < kMinYear || year > kMaxYear) {
    reject("year " + std::to_string(year) + " is outside the supported range " + std::to_string(kMinYear) + ".." +
           std::to_string(kMaxYear));
  }
  if (month < 1 || month > 12) reject("month " + std::to_string(month) + " is not in 1..12");
  const int dim = days_in_month(year, month);
  if (day < 1 || day > dim) {
    reject("day " + std::to_string(day) + " does not exist in " + std::to_string(year) + "-" + two(month) + " (" +
           std::to_string(dim) + " days)");
  }
  if (hour < 0 || hour > 23) reject("hour " + std::to_string(hour) + " is not in 0..23");
  if (minute < 0 || minute > 59) reject("minute " + std::to_string(minute) + " is not in 0..59");
  if (second < 0.0) reject("second is negative" + where());

  const std::int64_t d = day_index(year, month, day);
  // Length of this UTC day beyond 86400 s: +1 on the days that end in a (positive) leap second.
  const std::int64_t extra = d >= kDay1972 ? utc_day_start_tai_s(d + 1) - utc_day_start_tai_s(d) - kSecondsPerDay : 0;
  const bool last_minute = hour == 23 && minute == 59;
  if (second >= 60.0) {
    if (!last_minute || extra <= 0) {
      reject("second " + std::to_string(static_cast<int>(second)) +
             " is valid only at 23:59 on a day that ends in a leap second (" + ymd(year, month, day) +
             (last_minute ? " does not)" : " at " + two(hour) + ":" + two(minute) + " is not 23:59)"));
    }
    if (second >= 60.0 + static_cast<double>(extra)) reject("second must be below 61" + where());
  } else if (last_minute && second >= 60.0 + static_cast<double>(extra)) {
    // A negative leap second (never used so far) would make 23:59:59 not exist.
    reject("second " + std::to_string(second) + " does not exist" + where() + " (negative leap second)");
  }

  // ERFA validates too (and is the one that knows leap seconds for the pre-1972 path).
  double u1 = 0, u2 = 0;
  const int status = eraDtf2d("UTC", year, month, day, hour, minute, second, &u1, &u2);
  if (status < 0) reject("ERFA rejected the date (eraDtf2d status " + std::to_string(status) + ")");
  if (status & 2) reject("time is after the end of the UTC day" + where());

  if (d >= kDay1972) {
    const double whole = std::floor(second);
    const std::int64_t tai_s = utc_day_start_tai_s(d) + hour * 3600 + minute * 60 + static_cast<std::int64_t>(whole);
    return Epoch(tai_s, second - whole);
  }
  double a1 = 0, a2 = 0;
  if (eraUtctai(u1, u2, &a1, &a2) < 0) reject("ERFA could not convert this UTC date to TAI");
  return from_tai({a1, a2});
}

Epoch Epoch::from_iso8601(std::string_view text) {
  std::string quoted(1, '"');  // built by appending: GCC 12 warns (-Wrestrict) on "x" + string
  quoted.append(text).push_back('"');
  const auto fail = [&](const std::string& reason) -> void {
    reject("invalid UTC time " + quoted + ": " + reason +
           " (expected YYYY-MM-DDThh:mm:ss[.fff]Z, e.g. 2026-03-20T12:00:00Z)");
  };
  const auto digits = [&](size_t pos, size_t n, const char* field) {
    int v = 0;
    if (pos + n > text.size()) fail(std::string("too short: missing the ") + field);
    for (size_t i = pos; i < pos + n; ++i) {
      const char c = text[i];
      if (c < '0' || c > '9') fail(std::string("the ") + field + " must be " + std::to_string(n) + " digits");
      v = v * 10 + (c - '0');
    }
    return v;
  };
  const auto expect = [&](size_t pos, char c, const char* what) {
    if (pos >= text.size() || text[pos] != c) fail(std::string("expected '") + c + "' " + what);
  };

  const int year = digits(0, 4, "year");
  expect(4, '-', "after the year");
  const int month = digits(5, 2, "month");
  expect(7, '-', "after the month");
  const int day = digits(8, 2, "day");
  if (text.size() <= 10) fail("missing the time of day");
  if (text[10] != 'T' && text[10] != 't' && text[10] != ' ') fail("expected 'T' between the date and the time");
  const int hour = digits(11, 2, "hour");
  expect(13, ':', "after the hour");
  const int minute = digits(14, 2, "minute");
  expect(16, ':', "after the minute (seconds are required)");
  digits(17, 2, "second");
  size_t pos = 19;
  if (pos < text.size() && text[pos] == '.') {
    ++pos;
    const size_t first = pos;
    while (pos < text.size() && text[pos] >= '0' && text[pos] <= '9') ++pos;
    if (pos == first) fail("expected digits after the decimal point");
  }
  double second = 0;
  const auto [end, ec] = std::from_chars(text.data() + 17, text.data() + pos, second);
  if (ec != std::errc() || end != text.data() + pos) fail("the second is not a number");

  const std::string_view zone = text.substr(pos);
  if (zone.empty()) fail("missing the time zone: end with 'Z' for UTC");
  if (zone != "Z" && zone != "z" && zone != "+00:00") {
    if ((zone[0] == '+' || zone[0] == '-') && zone.size() == 6 && zone[3] == ':') {
      fail("UTC offset " + std::string(zone) + " is not accepted: give the time in UTC ('Z' or +00:00)");
    }
    fail("unexpected text \"" + std::string(zone) + "\" after the seconds");
  }
  try {
    return from_utc(year, month, day, hour, minute, second);
  } catch (const std::invalid_argument& e) {
    reject("invalid UTC time " + quoted + ": " + e.what());
  }
}

Epoch Epoch::from_tai(const JulianDate& tai) {
  if (!std::isfinite(tai.jd1) || !std::isfinite(tai.jd2)) reject("Julian Date is not finite");
  // Whole days first, then the remainder in seconds, so no step rounds a number much above a day.
  const double d1 = tai.jd1 - kTaiOriginJd;
  const double d1_whole = std::floor(d1);
  const double rest_s = ((d1 - d1_whole) + tai.jd2) * static_cast<double>(kSecondsPerDay);
  const double rest_whole = std::floor(rest_s);
  if (std::abs(d1_whole) > 1e12 || std::abs(rest_whole) > 1e15) reject("Julian Date out of range");
  return Epoch(static_cast<std::int64_t>(d1_whole) * kSecondsPerDay + static_cast<std::int64_t>(rest_whole),
               rest_s - rest_whole);
}

Epoch Epoch::from_tt(const JulianDate& tt) {
  double a1 = 0, a2 = 0;
  eraTttai(tt.jd1, tt.jd2, &a1, &a2);
  return from_tai({a1, a2});
}

Epoch Epoch::operator+(double seconds) const {
  // Durations of more than ~30 million years or NaN are bugs in the caller, not user input.
  UMBRA_CHECK(std::isfinite(seconds) && std::abs(seconds) < 1e15);
  const double whole = std::floor(seconds);  // seconds - floor(seconds) is exact in binary floating point
  return Epoch(tai_s_ + static_cast<std::int64_t>(whole), tai_frac_s_ + (seconds - whole));
}

double Epoch::operator-(const Epoch& other) const {
  return static_cast<double>(tai_s_ - other.tai_s_) + (tai_frac_s_ - other.tai_frac_s_);
}

bool Epoch::operator<(const Epoch& other) const {
  return tai_s_ < other.tai_s_ || (tai_s_ == other.tai_s_ && tai_frac_s_ < other.tai_frac_s_);
}

bool Epoch::operator==(const Epoch& other) const { return tai_s_ == other.tai_s_ && tai_frac_s_ == other.tai_frac_s_; }

JulianDate Epoch::tai() const {
  const std::int64_t days = floor_div(tai_s_, kSecondsPerDay);
  const std::int64_t sod = tai_s_ - days * kSecondsPerDay;
  return {kTaiOriginJd + static_cast<double>(days),
          (static_cast<double>(sod) + tai_frac_s_) / static_cast<double>(kSecondsPerDay)};
}

JulianDate Epoch::tt() const {
  const JulianDate a = tai();
  JulianDate t;
  eraTaitt(a.jd1, a.jd2, &t.jd1, &t.jd2);
  return t;
}

JulianDate Epoch::utc() const {
  const JulianDate a = tai();
  JulianDate u;
  // Status +1 ("dubious year") is accepted as documented; -1 needs a year before -4799.
  eraTaiutc(a.jd1, a.jd2, &u.jd1, &u.jd2);
  return u;
}

double Epoch::tai_minus_utc_s() const {
  if (tai_s_ >= kTai1972) return static_cast<double>(delta_at_s(utc_day_of(tai_s_)));
  const JulianDate u = utc();
  int y = 0, m = 0, d = 0;
  double fd = 0, dat = 0;
  if (eraJd2cal(u.jd1, u.jd2, &y, &m, &d, &fd) != 0) return 0.0;
  eraDat(y, m, d, fd, &dat);  // 0 with status +1 before 1960, ERFA's convention
  return dat;
}

std::string Epoch::iso8601_utc(int decimals) const {
  const int ndp = decimals < 0 ? 0 : (decimals > 9 ? 9 : decimals);
  std::int64_t unit = 1;  // sub-second units per second
  for (int i = 0; i < ndp; ++i) unit *= 10;

  // The UTC day (as a day index), the time into it and its length, in 10^-ndp s units.
  std::int64_t d = 0, units = 0, length = 0;
  if (tai_s_ >= kTai1972) {
    // Exact: find the UTC day and count from its start.
    d = utc_day_of(tai_s_);
    const std::int64_t start = utc_day_start_tai_s(d);
    length = (utc_day_start_tai_s(d + 1) - start) * unit;
    units = (tai_s_ - start) * unit + std::llround(tai_frac_s_ * static_cast<double>(unit));
  } else {
    // ERFA's quasi-JD, decoded with eraDtf2d's own convention: the day fraction is the time into the
    // day over the day's length, 86400 s + the step in TAI - UTC at its end (the 1961..1971 steps of
    // a fraction of a second; 0 before 1960). eraD2dtf is not used because it scales only steps
    // above 0.5 s and so does not invert eraDtf2d on those days (e.g. 1971-12-31, 0.107758 s).
    const JulianDate u = utc();
    int y = 0, m = 0, dd = 0;
    double fd = 0;
    if (eraJd2cal(u.jd1, u.jd2, &y, &m, &dd, &fd) != 0) return "(invalid UTC date)";
    d = day_index(y, m, dd);
    const CivilDate next = civil_from_days(d + 1 + kDay2000);
    double dat0 = 0, dat12 = 0, dat24 = 0;
    eraDat(y, m, dd, 0.0, &dat0);
    eraDat(y, m, dd, 0.5, &dat12);
    eraDat(next.year, next.month, next.day, 0.0, &dat24);
    const double day_s = static_cast<double>(kSecondsPerDay) + (dat24 - (2.0 * dat12 - dat0));
    length = std::llround(day_s * static_cast<double>(unit));
    units = std::llround(fd * day_s * static_cast<double>(unit));
  }
  // Round once (above), then carry into the next day.
  if (units >= length) {
    units -= length;
    ++d;
  }
  const CivilDate c = civil_from_days(d + kDay2000);
  int hour = 0, minute = 0;
  std::int64_t sec_units = 0;                   // seconds of the minute, in 10^-ndp s; >= 60 inside a leap second
  if (units >= (kSecondsPerDay - 60) * unit) {  // the day's last minute, which may hold second 60
    hour = 23;
    minute = 59;
    sec_units = units - (kSecondsPerDay - 60) * unit;
  } else {
    const std::int64_t s = units / unit;
    hour = static_cast<int>(s / 3600);
    minute = static_cast<int>((s % 3600) / 60);
    sec_units = units - (static_cast<std::int64_t>(hour) * 3600 + minute * 60) * unit;
  }

  char buf[64];
  const long long whole = static_cast<long long>(sec_units / unit);
  int n =
      std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02lld", c.year, c.month, c.day, hour, minute, whole);
  if (ndp > 0) {
    n += std::snprintf(buf + n, sizeof buf - static_cast<size_t>(n), ".%0*lld", ndp,
                       static_cast<long long>(sec_units % unit));
  }
  std::snprintf(buf + n, sizeof buf - static_cast<size_t>(n), "Z");
  return buf;
}

std::ostream& operator<<(std::ostream& os, const Epoch& t) { return os << t.iso8601_utc(3); }

}  // namespace umbra
