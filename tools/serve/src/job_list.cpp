#include "job_list.hpp"

#include "text.hpp"
#include "umbra/model/error.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <ctime>

namespace umbra::serve {

namespace {

constexpr const char* kSource = "request";
const std::vector<std::string> kStatuses = {"accepted", "running", "successful", "failed", "dismissed"};

[[noreturn]] void fail(const std::string& parameter, const std::string& message) {
  throw InputError(kSource, "query parameter " + parameter, message);
}

std::vector<std::string> split_commas(const std::string& text) {
  std::vector<std::string> parts;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t end = std::min(text.find(',', start), text.size());
    if (end > start) parts.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return parts;
}

long long integer(const std::string& parameter, const std::string& text, long long lo) {
  long long n = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), n);
  if (ec != std::errc() || end != text.data() + text.size() || n < lo) {
    fail(parameter, "'" + text + "' must be an integer of at least " + std::to_string(lo));
  }
  return n;
}

std::string encode(const std::string& text) {
  static const char* kHex = "0123456789ABCDEF";
  std::string out;
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (std::isalnum(u) || c == '-' || c == '_' || c == '.' || c == '~' || c == ':') {
      out += c;
    } else {
      out += '%';
      out += kHex[u >> 4];
      out += kHex[u & 15];
    }
  }
  return out;
}

std::string join(const std::vector<std::string>& values) {
  std::string out;
  for (const std::string& v : values) out += (out.empty() ? "" : ",") + v;
  return out;
}

}  // namespace

std::optional<double> parse_rfc3339(std::string_view text) {
  // date-time = YYYY-MM-DD ("T" / "t" / " ") HH:MM:SS [.frac] ("Z" / "z" / +HH:MM / -HH:MM)
  const auto digits = [&](size_t at, size_t n) -> std::optional<int> {
    if (at + n > text.size()) return std::nullopt;
    int v = 0;
    for (size_t i = at; i < at + n; ++i) {
      if (text[i] < '0' || text[i] > '9') return std::nullopt;
      v = v * 10 + (text[i] - '0');
    }
    return v;
  };
  if (text.size() < 20 || text[4] != '-' || text[7] != '-' || (text[10] != 'T' && text[10] != 't' && text[10] != ' ') ||
      text[13] != ':' || text[16] != ':') {
    return std::nullopt;
  }
  const auto y = digits(0, 4), mo = digits(5, 2), d = digits(8, 2), h = digits(11, 2), mi = digits(14, 2),
             s = digits(17, 2);
  if (!y || !mo || !d || !h || !mi || !s || *mo < 1 || *mo > 12 || *d < 1 || *d > 31 || *h > 23 || *mi > 59 ||
      *s > 60) {
    return std::nullopt;
  }
  size_t i = 19;
  double fraction = 0;
  if (i < text.size() && text[i] == '.') {
    double scale = 0.1;
    ++i;
    const size_t start = i;
    while (i < text.size() && text[i] >= '0' && text[i] <= '9') {
      fraction += (text[i] - '0') * scale;
      scale /= 10;
      ++i;
    }
    if (i == start) return std::nullopt;
  }
  int offset_s = 0;
  if (i < text.size() && (text[i] == 'Z' || text[i] == 'z')) {
    ++i;
  } else if (i < text.size() && (text[i] == '+' || text[i] == '-')) {
    const auto oh = digits(i + 1, 2), om = digits(i + 4, 2);
    if (!oh || !om || i + 3 >= text.size() || text[i + 3] != ':' || *oh > 23 || *om > 59) return std::nullopt;
    offset_s = (text[i] == '+' ? 1 : -1) * (*oh * 3600 + *om * 60);
    i += 6;
  } else {
    return std::nullopt;
  }
  if (i != text.size()) return std::nullopt;
  std::tm tm{};
  tm.tm_year = *y - 1900;
  tm.tm_mon = *mo - 1;
  tm.tm_mday = *d;
  tm.tm_hour = *h;
  tm.tm_min = *mi;
  tm.tm_sec = *s;
  return static_cast<double>(timegm(&tm)) + fraction - offset_s;
}

JobQuery parse_job_query(std::string_view target) {
  std::string bad;
  const auto pairs = parse_query(target, &bad);
  if (!pairs) throw InputError(kSource, "query parameter " + bad, "not percent-encoded UTF-8");
  JobQuery q;
  for (const auto& [key, value] : *pairs) {
    if (key == "limit") {
      q.limit = std::min(integer(key, value, 1), JobQuery::kMaxLimit);
    } else if (key == "offset") {
      q.offset = integer(key, value, 0);
    } else if (key == "type") {
      for (const std::string& t : split_commas(value)) q.types.push_back(t);
    } else if (key == "processID") {
      for (const std::string& p : split_commas(value)) q.process_ids.push_back(p);
    } else if (key == "status") {
      for (const std::string& s : split_commas(value)) {
        if (std::find(kStatuses.begin(), kStatuses.end(), s) == kStatuses.end()) {
          fail(key, "'" + s + "' is not a job status (accepted, running, successful, failed, dismissed)");
        }
        q.statuses.push_back(s);
      }
    } else if (key == "datetime") {
      q.datetime = true;
      const size_t slash = value.find('/');
      // The key by name, not the structured binding: Clang 14 (the fuzz build's) cannot capture
      // a binding in a lambda.
      const std::string& name = key;
      const auto bound = [&name](const std::string& text) -> std::optional<double> {
        if (text.empty() || text == "..") return std::nullopt;
        const auto t = parse_rfc3339(text);
        if (!t) fail(name, "'" + text + "' is not an RFC 3339 date-time (2026-01-02T03:04:05Z) or '..'");
        return t;
      };
      if (slash == std::string::npos) {
        if (value == ".." || value.empty()) fail(key, "an instant must be a date-time");
        q.created_from = q.created_to = bound(value);
      } else {
        q.created_from = bound(value.substr(0, slash));
        q.created_to = bound(value.substr(slash + 1));
        if (q.created_from && q.created_to && *q.created_from > *q.created_to) fail(key, "the interval ends before it starts");
      }
    } else if (key == "minDuration") {
      q.min_duration = static_cast<double>(integer(key, value, 0));
    } else if (key == "maxDuration") {
      q.max_duration = static_cast<double>(integer(key, value, 0));
    }
  }
  return q;
}

std::string JobQuery::query_string(long long at_offset) const {
  std::string q = "?limit=" + std::to_string(limit);
  if (!types.empty()) q += "&type=" + encode(join(types));
  if (!process_ids.empty()) q += "&processID=" + encode(join(process_ids));
  if (!statuses.empty()) q += "&status=" + encode(join(statuses));
  if (datetime) {
    const auto iso = [](const std::optional<double>& t) -> std::string {
      if (!t) return "..";
      const std::time_t s = static_cast<std::time_t>(std::floor(*t));
      std::tm tm{};
      gmtime_r(&s, &tm);
      char text[48];
      std::snprintf(text, sizeof text, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900, tm.tm_mon + 1,
                    tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<int>(std::lround((*t - s) * 1000) % 1000));
      return text;
    };
    q += "&datetime=" + encode(created_from == created_to ? iso(created_from) : iso(created_from) + "/" + iso(created_to));
  }
  if (min_duration) q += "&minDuration=" + std::to_string(static_cast<long long>(*min_duration));
  if (max_duration) q += "&maxDuration=" + std::to_string(static_cast<long long>(*max_duration));
  if (at_offset > 0) q += "&offset=" + std::to_string(at_offset);
  return q;
}

std::vector<JobStatus> select_jobs(const std::vector<JobStatus>& all, const JobQuery& q, double now, size_t& matched) {
  const auto listed = [](const std::vector<std::string>& values, const std::string& v) {
    return values.empty() || std::find(values.begin(), values.end(), v) != values.end();
  };
  std::vector<JobStatus> page;
  matched = 0;
  for (const JobStatus& s : all) {
    if (!listed(q.types, "process") || !listed(q.process_ids, s.process) || !listed(q.statuses, s.status)) continue;
    if (q.datetime) {
      const auto created = parse_rfc3339(s.created);
      if (!created || (q.created_from && *created < *q.created_from - 5e-4) ||
          (q.created_to && *created > *q.created_to + 5e-4)) {
        continue;
      }
    }
    if (q.min_duration || q.max_duration) {
      const auto started = parse_rfc3339(s.started);
      if (!started) continue;  // a job that has not started has no duration
      const auto finished = parse_rfc3339(s.finished);
      const double duration = (finished ? *finished : now) - *started;
      if ((q.min_duration && duration < *q.min_duration) || (q.max_duration && duration > *q.max_duration)) continue;
    }
    if (static_cast<long long>(matched) >= q.offset && static_cast<long long>(page.size()) < q.limit) {
      page.push_back(s);
    }
    ++matched;
  }
  return page;
}

}  // namespace umbra::serve
