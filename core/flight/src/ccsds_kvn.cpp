#include "internal/ccsds_kvn.hpp"

#include "umbra/model/output_file.hpp"
#include "umbra/model/text_file.hpp"

#include <erfa.h>
#include <erfam.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <sstream>
#include <stdexcept>

namespace umbra {

namespace {

/// Offset of each CCSDS time scale from TAI [s]: scale = TAI + offset.
double offset_from_tai_s(CcsdsTimeSystem ts) {
  switch (ts) {
    case CcsdsTimeSystem::tt: return 32.184;  // TT = TAI + 32.184 s (IAU 1991 resolution A4)
    case CcsdsTimeSystem::gps: return -19.0;  // GPS = TAI - 19 s (the 1980 origin's TAI - UTC)
    default: return 0.0;
  }
}

[[noreturn]] void reject(const std::string& reason) { throw std::invalid_argument(reason); }

bool is_leap(int y) { return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0; }

}  // namespace

std::string_view to_string(CcsdsTimeSystem ts) { return kCcsdsTimeSystemNames.name(ts); }

CcsdsTimeSystem parse_ccsds_time_system(std::string_view name) {
  if (const auto ts = kCcsdsTimeSystemNames.parse(name)) return *ts;
  reject("TIME_SYSTEM " + std::string(name) + " is not supported (use " + kCcsdsTimeSystemNames.joined(", ", " or ") +
         ")");
}

std::ostream& operator<<(std::ostream& os, CcsdsTimeSystem ts) { return os << to_string(ts); }

Epoch parse_ccsds_epoch(std::string_view text, CcsdsTimeSystem ts) {
  const std::string quoted =
      std::string("\"").append(text).append("\"");  // not "x" + string: GCC 12 -Wrestrict false positive
  const auto fail = [&](const std::string& why) -> void {
    reject("invalid epoch " + quoted + ": " + why + " (expected YYYY-MM-DDThh:mm:ss[.fff] or YYYY-DDDThh:mm:ss[.fff])");
  };
  const auto digits = [&](size_t pos, size_t n, const char* field) {
    int v = 0;
    if (pos + n > text.size()) fail(std::string("too short: missing the ") + field);
    for (size_t i = pos; i < pos + n; ++i) {
      if (text[i] < '0' || text[i] > '9')
        fail(std::string("the ") + field + " must be " + std::to_string(n) + " digits");
      v = v * 10 + (text[i] - '0');
    }
    return v;
  };
  if (!text.empty() && text.back() == 'Z') text.remove_suffix(1);  // the 'Z' is optional
  const int year = digits(0, 4, "year");
  if (text.size() < 5 || text[4] != '-') fail("expected '-' after the year");
  int month = 0, day = 0;
  size_t pos = 0;
  // Day-of-year form: four digits, '-', three digits, 'T'.
  if (text.size() > 8 && text[8] == 'T') {
    const int doy = digits(5, 3, "day of year");
    if (doy < 1 || doy > (is_leap(year) ? 366 : 365)) fail("day of year " + std::to_string(doy) + " does not exist");
    static constexpr int kDays[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
    int rest = doy;
    month = 1;
    while (true) {
      const int dim = kDays[month - 1] + (month == 2 && is_leap(year) ? 1 : 0);
      if (rest <= dim) break;
      rest -= dim;
      ++month;
    }
    day = rest;
    pos = 9;
  } else {
    month = digits(5, 2, "month");
    if (text.size() < 8 || text[7] != '-') fail("expected '-' after the month");
    day = digits(8, 2, "day");
    if (text.size() < 11 || text[10] != 'T') fail("expected 'T' between the date and the time");
    pos = 11;
  }
  const int hour = digits(pos, 2, "hour");
  if (text.size() <= pos + 2 || text[pos + 2] != ':') fail("expected ':' after the hour");
  const int minute = digits(pos + 3, 2, "minute");
  if (text.size() <= pos + 5 || text[pos + 5] != ':') fail("expected ':' after the minute");
  digits(pos + 6, 2, "second");
  size_t end = pos + 8;
  if (end < text.size() && text[end] == '.') {
    ++end;
    const size_t first = end;
    while (end < text.size() && text[end] >= '0' && text[end] <= '9') ++end;
    if (end == first) fail("expected digits after the decimal point");
  }
  if (end != text.size()) fail("unexpected text after the seconds");
  double second = 0;
  std::from_chars(text.data() + pos + 6, text.data() + end, second);

  if (ts == CcsdsTimeSystem::utc) return Epoch::from_utc(year, month, day, hour, minute, second);

  // The uniform scales have no leap seconds: a calendar date there is whole days plus seconds.
  if (hour > 23 || minute > 59 || second >= 60.0) fail("time of day out of range");
  double djm0 = 0, djm = 0;
  if (eraCal2jd(year, month, day, &djm0, &djm) != 0) fail("no such calendar date");
  const Epoch midnight = Epoch::from_tai({djm0, djm});  // exact: both parts are whole/half days
  const double sod = hour * 3600.0 + minute * 60.0;
  return midnight + sod + second - offset_from_tai_s(ts);
}

std::string format_ccsds_epoch(const Epoch& t, CcsdsTimeSystem ts, int decimals) {
  decimals = std::clamp(decimals, 0, 9);
  if (ts == CcsdsTimeSystem::utc) {
    std::string s = t.iso8601_utc(decimals);
    if (!s.empty() && s.back() == 'Z') s.pop_back();
    return s;
  }
  // Read the instant on the other scale as if it were TAI, then print TAI's calendar.
  const JulianDate jd = (t + offset_from_tai_s(ts)).tai();  // jd1: the preceding midnight
  std::int64_t unit = 1;
  for (int i = 0; i < decimals; ++i) unit *= 10;
  std::int64_t units = std::llround(jd.jd2 * 86400.0 * static_cast<double>(unit));
  double day0 = jd.jd1;
  if (units >= 86400 * unit) {
    units -= 86400 * unit;
    day0 += 1.0;
  }
  int y = 0, m = 0, d = 0;
  double fd = 0;
  eraJd2cal(day0, 0.0, &y, &m, &d, &fd);
  const std::int64_t s = units / unit;
  char buf[64];
  int n = std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d", y, m, d, static_cast<int>(s / 3600),
                        static_cast<int>((s % 3600) / 60), static_cast<int>(s % 60));
  if (decimals > 0) {
    std::snprintf(buf + n, sizeof buf - static_cast<size_t>(n), ".%0*lld", decimals,
                  static_cast<long long>(units % unit));
  }
  return buf;
}

namespace internal {

std::vector<KvnLine> kvn_lines(std::string_view text) {
  std::vector<KvnLine> out;
  int number = 0;
  size_t start = 0;
  while (start <= text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    ++number;
    std::string_view line = text.substr(start, end - start);
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) line.remove_suffix(1);
    while (!line.empty() && (line.front() == ' ' || line.front() == '\t')) line.remove_prefix(1);
    if (!line.empty()) out.push_back({number, std::string(line)});
    if (end == text.size()) break;
    start = end + 1;
  }
  return out;
}

std::string read_message_file(const std::filesystem::path& file, const char* kind) {
  return read_input_file(file, kind);
}

std::optional<Keyword> parse_keyword(const std::string& line) {
  if (line.rfind("COMMENT", 0) == 0 && (line.size() == 7 || line[7] == ' ' || line[7] == '\t')) {
    std::string rest = line.substr(7);
    while (!rest.empty() && (rest.front() == ' ' || rest.front() == '\t')) rest.erase(0, 1);
    return Keyword{"COMMENT", rest};
  }
  size_t i = 0;
  while (i < line.size() &&
         ((line[i] >= 'A' && line[i] <= 'Z') || (line[i] >= '0' && line[i] <= '9') || line[i] == '_'))
    ++i;
  if (i == 0) return std::nullopt;
  size_t j = i;
  while (j < line.size() && (line[j] == ' ' || line[j] == '\t')) ++j;
  if (j >= line.size() || line[j] != '=') {
    // Block delimiters (META_START, DATA_STOP, ...) are bare keywords.
    if (j == line.size()) return Keyword{line.substr(0, i), ""};
    return std::nullopt;
  }
  std::string value = line.substr(j + 1);
  while (!value.empty() && (value.front() == ' ' || value.front() == '\t')) value.erase(0, 1);
  return Keyword{line.substr(0, i), value};
}

std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

std::optional<double> parse_number(std::string_view field) {
  if (!field.empty() && field.front() == '+') field.remove_prefix(1);
  double v = 0;
  const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), v);
  if (ec != std::errc() || end != field.data() + field.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<int> parse_integer(std::string_view field, int lo, int hi) {
  const auto n = parse_number(field);
  if (!n || *n != std::floor(*n) || *n < lo || *n > hi) return std::nullopt;
  return static_cast<int>(*n);
}

void KvnSource::fail(int line, const std::string& message) const {
  throw InputError(name, "line " + std::to_string(line), message);
}

CcsdsTimeSystem parse_time_system(const KvnSource& src, const KvnLine& line, const std::string& value) {
  try {
    return parse_ccsds_time_system(value);
  } catch (const std::invalid_argument& e) {
    src.fail(line.number, e.what());
  }
}

Epoch parse_epoch_at(const KvnSource& src, const KvnLine& line, std::string_view text, CcsdsTimeSystem ts) {
  try {
    return parse_ccsds_epoch(text, ts);
  } catch (const std::invalid_argument& e) {
    src.fail(line.number, e.what());
  }
}

bool is_inertial_frame(const std::string& frame) { return frame == "EME2000" || frame == "GCRF" || frame == "ICRF"; }

Mat3 frame_to_gcrf(const std::string& frame) {
  if (frame != "EME2000") return Mat3::Identity();
  double rb[3][3], rp[3][3], rbp[3][3];
  eraBp06(ERFA_DJ00, 0.0, rb, rp, rbp);  // rb does not depend on the date
  Mat3 b;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) b(i, j) = rb[i][j];
  return b.transpose();
}

std::string fixed(double value, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  return buf;
}

KvnHeader parse_kvn_header(const std::vector<KvnLine>& lines, const KvnSource& src, const KvnMessageKind& kind,
                           bool (*accepts)(const std::string& version), size_t& next) {
  const std::string name = kind.name;
  const std::string vers_key = "CCSDS_" + name + "_VERS";
  if (lines.empty()) src.fail(1, "empty file: an " + name + " starts with " + vers_key + " = " + kind.latest);
  KvnHeader header;
  {
    const auto kw = parse_keyword(lines[0].text);
    if (!kw || kw->key != vers_key) {
      src.fail(lines[0].number, "not an " + name + ": the first line must be " + vers_key + " = " + kind.latest);
    }
    if (!accepts(kw->value)) {
      src.fail(lines[0].number, vers_key + " " + kw->value + " is not supported (" + kind.versions + ")");
    }
    header.version = kw->value;
  }
  size_t i = 1;
  int header_end = lines[0].number;
  for (; i < lines.size(); ++i) {
    const auto kw = parse_keyword(lines[i].text);
    if (!kw) src.fail(lines[i].number, "expected a header keyword line (KEY = value), found \"" + lines[i].text + "\"");
    if (kw->key == "META_START") break;
    header_end = lines[i].number;
    if (kw->key == "COMMENT")
      header.comments.push_back(kw->value);
    else if (kw->key == "CREATION_DATE")
      header.creation_date = kw->value;
    else if (kw->key == "ORIGINATOR")
      header.originator = kw->value;
    else
      src.fail(lines[i].number, "unexpected keyword " + kw->key + " in the " + name + " header");
  }
  const int where = i < lines.size() ? lines[i].number : header_end;
  if (header.creation_date.empty()) src.fail(where, "the header lacks CREATION_DATE");
  if (header.originator.empty()) src.fail(where, "the header lacks ORIGINATOR");
  if (i == lines.size())
    src.fail(header_end, std::string("no META_START: the file has no ") + kind.segment + " segment");
  next = i;
  return header;
}

void write_kvn_header(std::ostream& os, const KvnMessageKind& kind, const KvnHeader& header) {
  os << "CCSDS_" << kind.name << "_VERS = " << header.version << "\n";
  for (const auto& c : header.comments) os << "COMMENT " << c << "\n";
  os << "CREATION_DATE = " << header.creation_date << "\n";
  os << "ORIGINATOR = " << header.originator << "\n";
}

void write_message_file(const std::filesystem::path& file, const std::string& text) {
  write_file_atomically(file, text);  // whole or not at all; a failure names the file and the reason
}

MetadataBlock read_metadata_block(const std::vector<KvnLine>& lines, size_t& i, const KvnSource& src,
                                  const KvnMessageKind& kind, const MetadataKeys& keys) {
  const auto listed = [](std::span<const char* const> list, const std::string& key) {
    return std::find_if(list.begin(), list.end(), [&](const char* k) { return key == k; }) != list.end();
  };
  MetadataBlock meta;
  const KvnLine& start = lines[i];
  meta.start_line = start.number;
  for (++i; i < lines.size(); ++i) {
    const KvnLine& line = lines[i];
    const auto kw = parse_keyword(line.text);
    if (!kw) {
      const bool data_like = line.text[0] >= '0' && line.text[0] <= '9';
      src.fail(line.number, "expected a metadata keyword line (KEY = value), found \"" + line.text + "\"" +
                                (data_like ? " (META_STOP missing?)" : ""));
    }
    if (kw->key == "META_STOP") {
      meta.stop_line = line.number;
      ++i;
      break;
    }
    if (kw->key == "COMMENT") {
      meta.comments.push_back(kw->value);
      continue;
    }
    if (listed(keys.delimiters, kw->key))
      src.fail(line.number, kw->key + " inside a metadata block (META_STOP missing?)");
    if (!listed(keys.allowed, kw->key))
      src.fail(line.number, std::string("unknown ") + kind.name + " metadata keyword " + kw->key);
    if (kw->value.empty()) src.fail(line.number, kw->key + " has no value");
    const auto [it, inserted] = meta.values.emplace(kw->key, MetaValue{kw->value, line});
    if (!inserted) {
      src.fail(line.number, kw->key + " is given twice (first on line " + std::to_string(it->second.line.number) + ")");
    }
  }
  if (meta.stop_line == 0) src.fail(start.number, "META_START without a matching META_STOP");
  for (const char* key : keys.required) {
    if (!meta.has(key)) src.fail(meta.stop_line, std::string("the metadata block lacks the required ") + key);
  }
  return meta;
}

SegmentTimes read_segment_times(const MetadataBlock& meta, const KvnSource& src) {
  SegmentTimes times;
  const MetaValue& ts = meta.at("TIME_SYSTEM");
  times.time_system = parse_time_system(src, ts.line, ts.value);
  const auto epoch = [&](const char* key) {
    const MetaValue& mv = meta.at(key);
    return parse_epoch_at(src, mv.line, mv.value, times.time_system);
  };
  times.start = epoch("START_TIME");
  times.stop = epoch("STOP_TIME");
  if (times.stop < times.start) src.fail(meta.at("STOP_TIME").line.number, "STOP_TIME is before START_TIME");
  for (const char* key : {"USEABLE_START_TIME", "USEABLE_STOP_TIME"}) {
    if (!meta.has(key)) continue;
    const Epoch t = epoch(key);
    if (t < times.start || t > times.stop) {
      src.fail(meta.at(key).line.number, std::string(key) + " is outside START_TIME..STOP_TIME");
    }
    (std::string(key) == "USEABLE_START_TIME" ? times.useable_start : times.useable_stop) = t;
  }
  if (times.useable_start && times.useable_stop && *times.useable_stop < *times.useable_start) {
    src.fail(meta.at("USEABLE_STOP_TIME").line.number, "USEABLE_STOP_TIME is before USEABLE_START_TIME");
  }
  return times;
}

void parse_data_numbers(const KvnSource& src, const KvnLine& line, const std::vector<std::string_view>& fields,
                        double* out) {
  for (size_t k = 1; k < fields.size(); ++k) {
    const auto n = parse_number(fields[k]);
    if (!n)
      src.fail(line.number, "field " + std::to_string(k + 1) + " (\"" + std::string(fields[k]) + "\") is not a number");
    out[k - 1] = *n;
  }
}

void check_data_epoch(const KvnSource& src, const KvnLine& line, std::string_view text, const Epoch& t,
                      const Epoch* previous, int previous_line, const Epoch& start, const Epoch& stop) {
  if (previous && !(*previous < t)) {
    src.fail(line.number, "epoch " + std::string(text) + " is not after the previous data line's (line " +
                              std::to_string(previous_line) + ")");
  }
  if (t - start < -kEpochSlack_s || t - stop > kEpochSlack_s) {
    src.fail(line.number, "epoch " + std::string(text) + " is outside the segment's START_TIME..STOP_TIME");
  }
}

void write_metadata_start(std::ostream& os, const std::vector<std::string>& comments, const std::string& object_name,
                          const std::string& object_id) {
  os << "\nMETA_START\n";
  for (const auto& c : comments) os << "COMMENT " << c << "\n";
  os << "OBJECT_NAME = " << object_name << "\n";
  os << "OBJECT_ID = " << object_id << "\n";
}

void write_segment_times(std::ostream& os, CcsdsTimeSystem ts, const Epoch& start,
                         const std::optional<Epoch>& useable_start, const std::optional<Epoch>& useable_stop,
                         const Epoch& stop) {
  const auto epoch = [&](const Epoch& t) { return format_ccsds_epoch(t, ts, 6); };
  os << "TIME_SYSTEM = " << to_string(ts) << "\n";
  os << "START_TIME = " << epoch(start) << "\n";
  if (useable_start) os << "USEABLE_START_TIME = " << epoch(*useable_start) << "\n";
  if (useable_stop) os << "USEABLE_STOP_TIME = " << epoch(*useable_stop) << "\n";
  os << "STOP_TIME = " << epoch(stop) << "\n";
}

TimeSpan usable_span(const Epoch& start, const Epoch& stop, const std::optional<Epoch>& useable_start,
                     const std::optional<Epoch>& useable_stop, const Epoch* first_data, const Epoch* last_data) {
  TimeSpan span{useable_start.value_or(start), useable_stop.value_or(stop)};
  if (first_data && span.begin < *first_data) span.begin = *first_data;
  if (last_data && *last_data < span.end) span.end = *last_data;
  return span;
}

}  // namespace internal
}  // namespace umbra
