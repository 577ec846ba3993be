#include "umbra/flight/tle.hpp"

#include "umbra/model/text_file.hpp"

#include <erfa.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <ostream>
#include <sstream>

namespace umbra {
namespace {

// Column layout (1-based, inclusive), from CelesTrak's "NORAD Two-Line Element Set Format" and
// Vallado et al. 2006 (AIAA 2006-6753), the format both SGP4-VER.TLE and Space-Track use.
constexpr int kLineLength = 69;  // column 69 is the checksum; anything after it is ignored
struct Field {
  int first;
  int last;
  const char* name;
};
constexpr Field kCatalog{3, 7, "catalogue number"};
constexpr Field kClassification{8, 8, "classification"};
constexpr Field kDesignator{10, 17, "international designator"};
constexpr Field kEpochYear{19, 20, "epoch year"};
constexpr Field kEpochDay{21, 32, "epoch day"};
constexpr Field kNdot{34, 43, "first derivative of mean motion"};
constexpr Field kNddot{45, 52, "second derivative of mean motion"};
constexpr Field kBstar{54, 61, "B* drag term"};
constexpr Field kEphemerisType{63, 63, "ephemeris type"};
constexpr Field kElementSet{65, 68, "element set number"};
constexpr Field kInclination{9, 16, "inclination"};
constexpr Field kRaan{18, 25, "right ascension of the node"};
constexpr Field kEccentricity{27, 33, "eccentricity"};
constexpr Field kArgPerigee{35, 42, "argument of perigee"};
constexpr Field kMeanAnomaly{44, 51, "mean anomaly"};
constexpr Field kMeanMotion{53, 63, "mean motion"};
constexpr Field kRevolution{64, 68, "revolution number"};
// Columns that separate the fields and must be blank: a shifted field shows up here first.
constexpr int kLine1Blanks[] = {2, 9, 18, 33, 44, 53, 62, 64};
constexpr int kLine2Blanks[] = {2, 8, 17, 26, 34, 43, 52};

std::string trim(std::string_view s) {
  size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return std::string(s.substr(b, e - b));
}

// One of the two lines, with what is needed to report an error in it.
class LineReader {
 public:
  LineReader(std::string_view text, int tle_line, const TleParseOptions& options)
      : text_(text), tle_line_(tle_line), options_(options) {
    while (!text_.empty() && (text_.back() == '\r' || text_.back() == '\n')) text_.remove_suffix(1);
  }

  [[noreturn]] void fail(int column, const std::string& reason) const {
    throw TleError(options_.source, tle_line_, options_.first_file_line + tle_line_ - 1, column, reason);
  }

  void check_shape() const {
    if (text_.empty() || text_[0] != static_cast<char>('0' + tle_line_)) {
      fail(1, "line " + std::to_string(tle_line_) + " must start with '" + std::to_string(tle_line_) + "'" +
                  (text_.empty() ? std::string(" (the line is empty)") : ", not '" + std::string(1, text_[0]) + "'"));
    }
    if (static_cast<int>(text_.size()) < kLineLength) {
      fail(static_cast<int>(text_.size()) + 1,
           "line has " + std::to_string(text_.size()) + " characters, needs " + std::to_string(kLineLength));
    }
    for (int c = 1; c <= kLineLength; ++c) {
      const unsigned char ch = static_cast<unsigned char>(text_[c - 1]);
      if (ch < 0x20 || ch > 0x7e) fail(c, "non-printable character");
    }
  }

  void check_blanks(const int* columns, size_t n) const {
    for (size_t k = 0; k < n; ++k) {
      if (text_[columns[k] - 1] != ' ') {
        fail(columns[k], "column " + std::to_string(columns[k]) + " must be blank (a field is shifted?)");
      }
    }
  }

  void check_checksum() const {
    const char c = text_[kLineLength - 1];
    if (!std::isdigit(static_cast<unsigned char>(c)))
      fail(kLineLength, "checksum must be a digit, not '" + std::string(1, c) + "'");
    const int expected = tle_checksum(text_);
    const int got = c - '0';
    if (options_.verify_checksum && got != expected) {
      fail(kLineLength, "checksum is " + std::to_string(got) + ", expected " + std::to_string(expected));
    }
  }

  std::string_view raw(const Field& f) const { return text_.substr(f.first - 1, f.last - f.first + 1); }

  // A blank field reads as 0 (old and analyst sets leave the element number or type empty).
  int integer(const Field& f) const {
    const std::string s = trim(raw(f));
    if (s.empty()) return 0;
    for (size_t k = 0; k < s.size(); ++k) {
      if (!std::isdigit(static_cast<unsigned char>(s[k]))) bad(f, "must be digits");
    }
    return std::stoi(s);
  }

  // A decimal number with optional sign and point (" .00000023", "-.00000084", " 34.2682").
  double decimal(const Field& f, bool allow_blank = false) const {
    const std::string s = trim(raw(f));
    if (s.empty()) {
      if (allow_blank) return 0.0;
      bad(f, "is blank");
    }
    bool digit = false, point = false;
    for (size_t k = 0; k < s.size(); ++k) {
      const char c = s[k];
      if (std::isdigit(static_cast<unsigned char>(c))) {
        digit = true;
      } else if (c == '.' && !point) {
        point = true;
      } else if (!((c == '-' || c == '+') && k == 0)) {
        bad(f, "is not a decimal number");
      }
    }
    if (!digit) bad(f, "is not a decimal number");
    return std::strtod(s.c_str(), nullptr);
  }

  // The "assumed decimal point" exponent form: [sign] 5 digits, sign, 1 digit = +-0.ddddd e+-x
  // (" 28098-4" = 0.28098e-4, "-30915-6"). All blank reads as 0.
  double exponent_field(const Field& f) const {
    std::string s = trim(raw(f));
    if (s.empty()) return 0.0;
    double sign = 1.0;
    if (s[0] == '-' || s[0] == '+') {
      sign = s[0] == '-' ? -1.0 : 1.0;
      s.erase(0, 1);
    }
    // Space-Track pads short mantissas with blanks ("    0-0" style); read those as zeros.
    if (s.size() < 3) bad(f, "must be [sign]ddddd[sign]d (an assumed-decimal mantissa and exponent)");
    const std::string mantissa = s.substr(0, s.size() - 2);
    const char esign = s[s.size() - 2];
    const char edigit = s[s.size() - 1];
    if ((esign != '-' && esign != '+' && esign != ' ') || !std::isdigit(static_cast<unsigned char>(edigit))) {
      bad(f, "must be [sign]ddddd[sign]d (an assumed-decimal mantissa and exponent)");
    }
    double m = 0.0, scale = 0.1;
    for (char c : mantissa) {
      if (c == ' ') c = '0';
      if (!std::isdigit(static_cast<unsigned char>(c)))
        bad(f, "must be [sign]ddddd[sign]d (an assumed-decimal mantissa and exponent)");
      m += (c - '0') * scale;
      scale *= 0.1;
    }
    const int e = (edigit - '0') * (esign == '-' ? -1 : 1);
    return sign * m * std::pow(10.0, e);
  }

  int catalog() const {
    const std::string_view s = raw(kCatalog);
    // Alpha-5 (Space-Track, for numbers above 99999): a letter A-Z without I and O stands for
    // 10..33, then four digits.
    std::string digits(s.substr(1));
    int lead = 0;
    const char c0 = s[0];
    if (std::isdigit(static_cast<unsigned char>(c0)) || c0 == ' ') {
      lead = c0 == ' ' ? 0 : c0 - '0';
    } else if (c0 >= 'A' && c0 <= 'Z' && c0 != 'I' && c0 != 'O') {
      lead = 10 + (c0 - 'A') - (c0 > 'I' ? 1 : 0) - (c0 > 'O' ? 1 : 0);
    } else {
      bad(kCatalog, "must be five digits (or Alpha-5: a letter and four digits)");
    }
    for (char& c : digits) {
      if (c == ' ') c = '0';
      if (!std::isdigit(static_cast<unsigned char>(c)))
        bad(kCatalog, "must be five digits (or Alpha-5: a letter and four digits)");
    }
    return lead * 10000 + std::stoi(digits);
  }

  [[noreturn]] void bad(const Field& f, const std::string& what) const {
    fail(f.first, std::string(f.name) + " '" + std::string(raw(f)) + "' (columns " + std::to_string(f.first) + "-" +
                      std::to_string(f.last) + ") " + what);
  }

  double angle(const Field& f, double max_deg) const {
    const double v = decimal(f);
    if (!(v >= 0.0 && v <= max_deg))
      bad(f, "must be in [0, " + std::to_string(static_cast<int>(max_deg)) + "] degrees");
    return v;
  }

 private:
  std::string_view text_;
  int tle_line_;
  const TleParseOptions& options_;
};

}  // namespace

TleError::TleError(const std::string& source, int tle_line, int file_line, int column, const std::string& reason)
    : InputError(source, "line " + std::to_string(file_line) + (column > 0 ? ", column " + std::to_string(column) : ""),
                 reason),
      tle_line_(tle_line),
      column_(column),
      reason_(column > 0 ? reason + " (column " + std::to_string(column) + ")" : reason) {}

int tle_checksum(std::string_view line) {
  int sum = 0;
  const size_t n = std::min<size_t>(line.size(), kLineLength - 1);
  for (size_t k = 0; k < n; ++k) {
    const char c = line[k];
    if (c >= '0' && c <= '9') sum += c - '0';
    if (c == '-') sum += 1;
  }
  return sum % 10;
}

TleElements parse_tle(std::string_view line1, std::string_view line2, const TleParseOptions& options) {
  const LineReader l1(line1, 1, options);
  const LineReader l2(line2, 2, options);
  l1.check_shape();
  l2.check_shape();
  l1.check_checksum();
  l2.check_checksum();
  l1.check_blanks(kLine1Blanks, std::size(kLine1Blanks));
  l2.check_blanks(kLine2Blanks, std::size(kLine2Blanks));

  TleElements t;
  t.catalog_number = l1.catalog();
  const int catalog2 = l2.catalog();
  if (catalog2 != t.catalog_number) {
    l2.fail(kCatalog.first, "catalogue number " + std::to_string(catalog2) + " differs from line 1's " +
                                std::to_string(t.catalog_number));
  }
  t.classification = l1.raw(kClassification)[0];
  if (t.classification == ' ') t.classification = 'U';
  if (t.classification != 'U' && t.classification != 'C' && t.classification != 'S') {
    l1.bad(kClassification, "must be U, C or S");
  }
  t.international_designator = trim(l1.raw(kDesignator));

  const int yy = l1.integer(kEpochYear);
  if (trim(l1.raw(kEpochYear)).size() != 2) l1.bad(kEpochYear, "must be two digits");
  // Two-digit years: 57..99 are 1957..1999, 00..56 are 2000..2056 (Sputnik 1 is the first TLE).
  t.epoch_year = yy < 57 ? 2000 + yy : 1900 + yy;
  t.epoch_day = l1.decimal(kEpochDay);
  const bool leap = (t.epoch_year % 4 == 0 && t.epoch_year % 100 != 0) || t.epoch_year % 400 == 0;
  if (!(t.epoch_day >= 1.0 && t.epoch_day < (leap ? 367.0 : 366.0))) {
    l1.bad(kEpochDay,
           std::string("must be in [1, ") + (leap ? "367" : "366") + ") for " + std::to_string(t.epoch_year));
  }
  t.ndot_over_2_rev_day2 = l1.decimal(kNdot, true);
  t.nddot_over_6_rev_day3 = l1.exponent_field(kNddot);
  t.bstar_per_er = l1.exponent_field(kBstar);
  t.ephemeris_type = l1.integer(kEphemerisType);
  t.element_set_number = l1.integer(kElementSet);

  t.inclination_deg = l2.angle(kInclination, 180.0);
  t.raan_deg = l2.angle(kRaan, 360.0);
  {
    std::string e = trim(l2.raw(kEccentricity));
    if (e.empty()) l2.bad(kEccentricity, "is blank");
    for (char c : e) {
      if (!std::isdigit(static_cast<unsigned char>(c)))
        l2.bad(kEccentricity, "must be digits (an assumed leading decimal point)");
    }
    t.eccentricity = std::strtod(("0." + std::string(l2.raw(kEccentricity))).c_str(), nullptr);
  }
  t.arg_perigee_deg = l2.angle(kArgPerigee, 360.0);
  t.mean_anomaly_deg = l2.angle(kMeanAnomaly, 360.0);
  t.mean_motion_rev_day = l2.decimal(kMeanMotion);
  if (!(t.mean_motion_rev_day > 0.0)) l2.bad(kMeanMotion, "must be positive");
  t.revolution_number = l2.integer(kRevolution);

  // Epoch from the calendar: JD of Jan 1 0h of the year (ERFA's Gregorian calendar), plus the day.
  double djm0 = 0, djm = 0;
  if (eraCal2jd(t.epoch_year, 1, 1, &djm0, &djm) != 0) l1.bad(kEpochYear, "is not a valid year");
  // djm0 = 2400000.5 exactly, djm the integral MJD: the sum below is exact up to epoch_day's digits.
  t.epoch_days_since_1950 = (djm0 - 2433281.5) + djm + (t.epoch_day - 1.0);
  const double whole_day = std::floor(t.epoch_day);
  int y = 0, m = 0, d = 0;
  double frac = 0;
  eraJd2cal(djm0, djm + whole_day - 1.0, &y, &m, &d, &frac);
  try {
    t.epoch = Epoch::from_utc(y, m, d, 0, 0, 0.0) + (t.epoch_day - whole_day) * 86400.0;
  } catch (const std::invalid_argument& e) {
    l1.bad(kEpochYear, e.what());
  }
  return t;
}

std::vector<TleElements> parse_tle_text(std::string_view text, const TleParseOptions& options) {
  std::vector<std::pair<int, std::string>> lines;  // (file line, text), blank and '#' lines dropped
  int number = 0;
  size_t pos = 0;
  while (pos <= text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string line(text.substr(pos, end - pos));
    ++number;
    pos = end + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') {
      if (end == text.size()) break;
      continue;
    }
    lines.emplace_back(number, line);
    if (end == text.size()) break;
  }
  std::vector<TleElements> sets;
  size_t k = 0;
  auto starts = [&](size_t i, char c) {
    return i < lines.size() && lines[i].second.size() >= 2 && lines[i].second[0] == c && lines[i].second[1] == ' ';
  };
  while (k < lines.size()) {
    std::string name;
    if (!starts(k, '1')) {
      // A title line: "0 NAME" (Space-Track's 3le) or the bare name (CelesTrak).
      name = trim(lines[k].second);
      if (name.size() >= 2 && name[0] == '0' && name[1] == ' ') name = trim(name.substr(2));
      ++k;
      if (!starts(k, '1')) {
        const int at = k < lines.size() ? lines[k].first : number;
        throw TleError(options.source, 1, at, 1,
                       "expected line 1 of the element set '" + name + "' (a line starting with \"1 \")");
      }
    }
    if (k + 1 >= lines.size())
      throw TleError(options.source, 2, lines[k].first + 1, 0, "line 2 of the element set is missing");
    TleParseOptions o = options;
    o.first_file_line = lines[k].first;
    if (lines[k + 1].first != lines[k].first + 1) {
      throw TleError(options.source, 2, lines[k].first + 1, 1, "line 2 must follow line 1 directly");
    }
    TleElements t = parse_tle(lines[k].second, lines[k + 1].second, o);
    t.name = name;
    sets.push_back(std::move(t));
    k += 2;
  }
  return sets;
}

std::vector<TleElements> load_tle_file(const std::filesystem::path& file, bool verify_checksum) {
  const std::string name = file.lexically_normal().string();
  const std::string text = read_input_file(file.lexically_normal(), "TLE");
  TleParseOptions options;
  options.verify_checksum = verify_checksum;
  options.source = name;
  std::vector<TleElements> sets = parse_tle_text(text, options);
  if (sets.empty()) throw InputError(name, "", "no element sets in the file");
  return sets;
}

namespace {
template <class Pred>
const TleElements* latest(const std::vector<TleElements>& sets, Pred pred) {
  const TleElements* best = nullptr;
  for (const TleElements& t : sets) {
    if (pred(t) && (best == nullptr || best->epoch < t.epoch)) best = &t;
  }
  return best;
}

std::string listing(const std::vector<TleElements>& sets) {
  std::string s;
  const size_t n = std::min<size_t>(sets.size(), 10);
  for (size_t k = 0; k < n; ++k) {
    s += (k ? ", " : "") + (sets[k].name.empty() ? std::string("(no name)") : "'" + sets[k].name + "'") + " " +
         std::to_string(sets[k].catalog_number);
  }
  if (sets.size() > n) s += ", ... (" + std::to_string(sets.size()) + " in all)";
  return s;
}
}  // namespace

const TleElements& find_tle_by_name(const std::vector<TleElements>& sets, std::string_view name,
                                    const std::string& source) {
  const std::string wanted = trim(name);
  if (const TleElements* t = latest(sets, [&](const TleElements& e) { return e.name == wanted; })) return *t;
  throw InputError(source, "", "no element set named '" + wanted + "' (have: " + listing(sets) + ")");
}

const TleElements& find_tle_by_catalog(const std::vector<TleElements>& sets, int catalog_number,
                                       const std::string& source) {
  if (const TleElements* t = latest(sets, [&](const TleElements& e) { return e.catalog_number == catalog_number; })) {
    return *t;
  }
  throw InputError(
      source, "",
      "no element set with catalogue number " + std::to_string(catalog_number) + " (have: " + listing(sets) + ")");
}

std::ostream& operator<<(std::ostream& os, const TleElements& t) {
  const auto flags = os.flags();
  const auto precision = os.precision();
  os << "TleElements{" << (t.name.empty() ? "" : "name='" + t.name + "', ") << "catalog=" << t.catalog_number
     << ", epoch=" << t.epoch << std::setprecision(10) << ", i_deg=" << t.inclination_deg << ", raan_deg=" << t.raan_deg
     << ", e=" << t.eccentricity << ", argp_deg=" << t.arg_perigee_deg << ", M_deg=" << t.mean_anomaly_deg
     << ", n_rev_day=" << t.mean_motion_rev_day << ", bstar=" << t.bstar_per_er << "}";
  os.flags(flags);
  os.precision(precision);
  return os;
}

}  // namespace umbra
