#include "request_json.hpp"

#include "text.hpp"
#include "umbra/model/error.hpp"
#include "umbra/model/limits.hpp"

#include <algorithm>

namespace umbra::serve {

namespace {

// nlohmann quotes the token it was reading ("last read: '...'"), which for a long string is all of
// it: keep its end, where the error is.
std::string cut_last_read(std::string what) {
  constexpr std::string_view kLastRead = "last read: '";
  constexpr size_t kKeep = 80;
  const size_t start = what.find(kLastRead);
  if (start == std::string::npos) return what;
  const size_t from = start + kLastRead.size();
  const size_t end = what.rfind('\'');
  if (end == std::string::npos || end <= from || end - from <= kKeep) return what;
  const std::string tail = utf8_suffix(std::string_view(what).substr(from, end - from), kKeep);
  return what.substr(0, from) + "..." + tail + what.substr(end);
}

}  // namespace

namespace {

std::string line_and_column(std::string_view text, size_t offset) {
  size_t line = 1, column = 1;
  for (size_t i = 0; i < std::min(offset, text.size()); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

}  // namespace

nlohmann::json parse_request_json(std::string_view text, const std::string& source) {
  // JSON text is UTF-8 (RFC 8259); said so, at the byte, before the parser says something vaguer.
  if (const size_t bad = invalid_utf8_at(text); bad < text.size()) {
    throw InputError(source, line_and_column(text, bad), "not UTF-8 (JSON text must be UTF-8)");
  }
  const auto depth_limit = [&](int depth, nlohmann::json::parse_event_t event, nlohmann::json&) {
    using E = nlohmann::json::parse_event_t;
    if ((event == E::object_start || event == E::array_start) && depth >= Limits::kMaxJsonDepth) {
      throw InputError(source, "",
                       "arrays and objects nested deeper than " + std::to_string(Limits::kMaxJsonDepth) +
                           " levels (the limit)");
    }
    return true;
  };
  try {
    return nlohmann::json::parse(text.begin(), text.end(), depth_limit);
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte is the 1-based offset of the failing character.
    const std::string what = e.what();
    const size_t colon = what.find(": ", what.find("parse error"));
    const std::string detail = colon == std::string::npos ? what : what.substr(colon + 2);
    throw InputError(source, line_and_column(text, e.byte > 0 ? e.byte - 1 : 0),
                     "malformed JSON: " + printable_utf8(cut_last_read(detail)));
  } catch (const nlohmann::json::exception& e) {
    // out_of_range (a number no double holds, '1e9999') carries no position of its own.
    const std::string what = e.what();
    const size_t bracket = what.find("] ");
    throw InputError(source, "",
                     "malformed JSON: " + printable_utf8(cut_last_read(bracket == std::string::npos ? what : what.substr(bracket + 2))));
  }
}

}  // namespace umbra::serve
