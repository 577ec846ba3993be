#pragma once
// Two-line element sets (TLE): the fixed-column text format of NORAD / Space-Track mean elements,
// parsed with checksum verification. The column layout is the one documented by CelesTrak
// ("NORAD Two-Line Element Set Format", T.S. Kelso) and by Vallado et al. 2006 (AIAA 2006-6753,
// appendix). The elements are SGP4 mean elements (WGS-72, TEME); sgp4.hpp propagates them.

#include "umbra/model/error.hpp"
#include "umbra/flight/time.hpp"

#include <filesystem>
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

namespace umbra {

/// One element set, as printed (degrees, revolutions per day), plus its epoch as an Epoch.
struct TleElements {
  std::string name;                      ///< title line of a 3-line set ("0 " stripped); may be empty
  int catalog_number = 0;                ///< NORAD catalogue number (line 1 and line 2, columns 3-7)
  char classification = 'U';             ///< U, C or S
  std::string international_designator;  ///< "98067A"; may be blank in old or analyst sets
  int epoch_year = 2000;                 ///< four digits (57..99 -> 19xx, 00..56 -> 20xx)
  double epoch_day = 1.0;                ///< day of the year with fraction, 1.0 = Jan 1 00:00 UTC
  Epoch epoch;                           ///< the same instant (UTC)
  double ndot_over_2_rev_day2 = 0;       ///< first derivative of mean motion / 2 [rev/day^2]
  double nddot_over_6_rev_day3 = 0;      ///< second derivative of mean motion / 6 [rev/day^3]
  double bstar_per_er = 0;               ///< B* drag term [1 / Earth radii]
  int ephemeris_type = 0;
  int element_set_number = 0;
  double inclination_deg = 0;
  double raan_deg = 0;  ///< right ascension of the ascending node (TEME)
  double eccentricity = 0;
  double arg_perigee_deg = 0;
  double mean_anomaly_deg = 0;
  double mean_motion_rev_day = 0;  ///< Kozai mean motion [rev/day]
  int revolution_number = 0;       ///< revolution number at epoch
  /// Days from 1949-12-31T00:00 UTC (JD 2433281.5) to the epoch, the time origin SGP4 uses for
  /// its sidereal time and lunar-solar arguments; computed from the calendar, not through Epoch.
  double epoch_days_since_1950 = 0;
};

std::ostream& operator<<(std::ostream& os, const TleElements& tle);

/// A malformed element set. what() reads "source: line N, column M: reason"; tle_line() is 1 or 2
/// (which of the two element lines, whatever its line number in a file), column() 1-based or 0.
class TleError : public InputError {
 public:
  TleError(const std::string& source, int tle_line, int file_line, int column, const std::string& reason);
  int tle_line() const { return tle_line_; }
  int column() const { return column_; }
  /// The reason alone, with the column ("checksum is 7, expected 3 (column 69)").
  const std::string& reason() const { return reason_; }

 private:
  int tle_line_;
  int column_;
  std::string reason_;
};

struct TleParseOptions {
  /// Check the modulo-10 checksum in column 69. Off only for hand-edited test sets (the synthetic
  /// cases 33333-33335 of SGP4-VER.TLE carry wrong checksums).
  bool verify_checksum = true;
  std::string source = "<TLE>";  ///< names the input in errors
  int first_file_line = 1;       ///< file line number of line 1, for messages
};

/// The checksum of a TLE line: the sum of its digits in columns 1-68, with '-' counting 1, mod 10.
int tle_checksum(std::string_view line);

/// Parses one element set from its two lines (trailing '\r' and anything past column 69 are
/// ignored). Throws TleError naming the line and column: wrong line number, bad checksum,
/// malformed or out-of-range field, catalogue numbers that differ between the lines.
TleElements parse_tle(std::string_view line1, std::string_view line2, const TleParseOptions& options = {});

/// Parses a file's text holding any number of 2-line or 3-line (title + 2 lines) element sets.
/// Blank lines and lines starting with '#' are skipped. Title lines may start with "0 ".
std::vector<TleElements> parse_tle_text(std::string_view text, const TleParseOptions& options = {});

/// Reads and parses a TLE file (size-limited like scenario files); errors name the file.
std::vector<TleElements> load_tle_file(const std::filesystem::path& file, bool verify_checksum = true);

/// The set whose title is `name` (case-sensitive, surrounding blanks ignored). If several share it,
/// the one with the latest epoch. Throws InputError(source, "", ...) listing the names if none is.
const TleElements& find_tle_by_name(const std::vector<TleElements>& sets, std::string_view name,
                                    const std::string& source);
/// The set with this catalogue number (the latest epoch if several). Throws InputError otherwise.
const TleElements& find_tle_by_catalog(const std::vector<TleElements>& sets, int catalog_number,
                                       const std::string& source);

}  // namespace umbra
