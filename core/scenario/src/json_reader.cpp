#include "internal/json_reader.hpp"

#include "umbra/model/limits.hpp"

#include <set>
#include <vector>

#include <algorithm>
#include <cmath>

namespace umbra::internal {

namespace {

const char* type_name(const nlohmann::json& v) {
  if (v.is_null()) return "null";
  if (v.is_boolean()) return "a boolean";
  if (v.is_number()) return "a number";
  if (v.is_string()) return "a string";
  if (v.is_array()) return "an array";
  if (v.is_object()) return "an object";
  return "an unsupported value";
}

// Levenshtein distance, for "did you mean" hints on misspelt keys.
size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string join_path(const std::string& base, const std::string& key) { return base.empty() ? key : base + "." + key; }

}  // namespace

void JsonNode::expect_object(std::initializer_list<const char*> allowed) const {
  expect_object(std::span<const char* const>(allowed.begin(), allowed.size()));
}

void JsonNode::expect_object(std::span<const char* const> allowed) const {
  if (!value_->is_object()) fail(std::string("must be an object, not ") + type_name(*value_));
  for (const auto& item : value_->items()) {
    const std::string& key = item.key();
    if (std::any_of(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; })) continue;
    std::string message = "unknown key '" + key + "'";
    const char* best = nullptr;
    size_t best_distance = 3;  // suggest only near misses
    for (const char* a : allowed) {
      const size_t d = edit_distance(key, a);
      if (d < best_distance) best_distance = d, best = a;
    }
    if (best) {
      message += " (did you mean '" + std::string(best) + "'?)";
    } else {
      message += "; allowed keys:";
      for (const char* a : allowed) message += std::string(" ") + a;
    }
    throw InputError(*source_, join_path(path_, key), message);
  }
}

void JsonNode::expect_array() const {
  if (!value_->is_array()) fail(std::string("must be an array, not ") + type_name(*value_));
}

JsonNode JsonNode::at(const char* key) const {
  if (!value_->is_object()) fail(std::string("must be an object, not ") + type_name(*value_));
  auto it = value_->find(key);
  if (it == value_->end()) throw InputError(*source_, join_path(path_, key), "missing required key");
  return JsonNode(*it, join_path(path_, key), *source_);
}

std::optional<JsonNode> JsonNode::find(const char* key) const {
  if (!value_->is_object()) return std::nullopt;
  auto it = value_->find(key);
  if (it == value_->end()) return std::nullopt;
  return JsonNode(*it, join_path(path_, key), *source_);
}

JsonNode JsonNode::operator[](size_t index) const {
  return JsonNode((*value_)[index], path_ + "[" + std::to_string(index) + "]", *source_);
}

std::string JsonNode::as_string() const {
  if (!value_->is_string()) fail(std::string("must be a string, not ") + type_name(*value_));
  return value_->get<std::string>();
}

std::string JsonNode::as_choice(std::initializer_list<const char*> choices) const {
  const std::string s = as_string();
  if (std::any_of(choices.begin(), choices.end(), [&](const char* c) { return s == c; })) return s;
  fail_choice(s, std::vector<std::string>(choices.begin(), choices.end()));
}

void JsonNode::fail_choice(const std::string& value, const std::vector<std::string>& choices) const {
  fail("'" + value + "' is not one of: " + join_names(choices, " "));
}

double JsonNode::as_number() const {
  if (!value_->is_number()) fail(std::string("must be a number, not ") + type_name(*value_));
  const double x = value_->get<double>();
  if (!std::isfinite(x)) fail("must be a finite number");
  return x;
}

double JsonNode::as_positive() const {
  const double x = as_number();
  if (!(x > 0)) fail("must be a positive number");
  return x;
}

long long JsonNode::as_integer() const {
  if (value_->is_number_unsigned()) {
    const auto u = value_->get<unsigned long long>();
    if (u > static_cast<unsigned long long>(std::numeric_limits<long long>::max())) fail("integer is out of range");
    return static_cast<long long>(u);
  }
  if (value_->is_number_integer()) return value_->get<long long>();
  if (value_->is_number_float()) {
    const double x = value_->get<double>();
    // 2.0 is accepted as 2 (JSON writers often print integral floats); 2.5 is not an integer.
    if (std::isfinite(x) && x == std::floor(x) && std::fabs(x) < 9.0e15) return static_cast<long long>(x);
  }
  fail(std::string("must be an integer, not ") + (value_->is_number() ? "a fractional number" : type_name(*value_)));
}

int JsonNode::as_positive_int(long long max) const {
  if (!value_->is_number()) fail("must be a positive integer");
  long long n = 0;
  try {
    n = as_integer();
  } catch (const InputError&) {
    fail("must be a positive integer");
  }
  if (n < 1) fail("must be a positive integer");
  if (n > max) fail("must be at most " + std::to_string(max));
  return static_cast<int>(n);
}

Vec3 JsonNode::as_vec3() const {
  if (!value_->is_array() || value_->size() != 3) fail("must be an array of three numbers");
  return {(*this)[0].as_number(), (*this)[1].as_number(), (*this)[2].as_number()};
}

Vec3 JsonNode::as_nonzero_vec3() const {
  const Vec3 v = as_vec3();
  if (!(v.norm() > 0) || !std::isfinite(v.norm())) fail("must be a non-zero vector of finite length");
  return v;
}

Vec3 JsonNode::as_positive_vec3() const {
  if (!value_->is_array() || value_->size() != 3) fail("must be an array of three positive numbers");
  return {(*this)[0].as_positive(), (*this)[1].as_positive(), (*this)[2].as_positive()};
}

namespace {

// Where the parser is, as a key path (`panels[0].cells[1]`), and the keys each open object has
// had: nlohmann keeps the last of two equal keys silently, and reports a number too large for a
// double without a position, so both are caught here with the path.
class KeyPathTracker {
 public:
  explicit KeyPathTracker(const std::string& source) : source_(&source) {}

  bool on_event(nlohmann::json::parse_event_t event, const nlohmann::json& parsed) {
    using E = nlohmann::json::parse_event_t;
    switch (event) {
      case E::object_start:
      case E::array_start:
        count_element();
        // Bounded while parsing: whatever walks the document later (a copy, a dump) recurses.
        if (frames_.size() >= static_cast<size_t>(Limits::kMaxJsonDepth)) {
          throw InputError(*source_, path(false),
                           "arrays and objects nested deeper than " + std::to_string(Limits::kMaxJsonDepth) +
                               " levels (the limit)");
        }
        frames_.push_back(Frame{event == E::array_start, {}, -1, {}});
        break;
      case E::object_end:
      case E::array_end:
        if (!frames_.empty()) frames_.pop_back();
        break;
      case E::key: {
        Frame& f = frames_.back();
        f.key = parsed.get<std::string>();
        if (!f.seen.insert(f.key).second) {
          throw InputError(
              *source_, path(false),
              "duplicate key '" + f.key + "': a JSON object takes each key once (only the last would count)");
        }
        break;
      }
      case E::value: count_element(); break;
    }
    return true;
  }

  /// The path of the element being read; `pending` when its value has not been reported yet (an
  /// error inside the value), so an array's next index is meant.
  std::string path(bool pending) const {
    std::string out;
    for (size_t i = 0; i < frames_.size(); ++i) {
      const Frame& f = frames_[i];
      if (f.array) {
        const long index = pending && i + 1 == frames_.size() ? f.index + 1 : f.index;
        out += "[" + std::to_string(std::max(0L, index)) + "]";
      } else if (!f.key.empty()) {
        out += (out.empty() ? "" : ".") + f.key;
      }
    }
    return out;
  }

 private:
  struct Frame {
    bool array = false;
    std::string key;  // objects: the key whose value is being read
    long index = -1;  // arrays: the element being read
    std::set<std::string> seen;
  };
  void count_element() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
  }
  const std::string* source_;
  std::vector<Frame> frames_;
};

}  // namespace

nlohmann::json parse_json_text(std::string_view text, const std::string& source) {
  KeyPathTracker tracker(source);
  try {
    return nlohmann::json::parse(text.begin(), text.end(),
                                 [&](int, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
                                   return tracker.on_event(event, parsed);
                                 });
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte is the 1-based offset of the failing character; turn it into line and column.
    size_t line = 1, column = 1;
    const size_t end = std::min(e.byte > 0 ? e.byte - 1 : 0, text.size());
    for (size_t i = 0; i < end; ++i) {
      if (text[i] == '\n')
        ++line, column = 1;
      else
        ++column;
    }
    std::string what = e.what();
    // nlohmann's message is "[json.exception.parse_error.101] parse error at line L, column C: ..."
    const size_t colon = what.find(": ", what.find("parse error"));
    std::string detail = colon == std::string::npos ? what : what.substr(colon + 2);
    throw InputError(source, "line " + std::to_string(line) + ", column " + std::to_string(column),
                     "invalid JSON: " + detail);
  } catch (const nlohmann::json::exception& e) {
    // Other reader errors (a number literal too large for a double, 406) carry no position of
    // their own; the tracker knows which key was being read, and their text quotes the literal.
    std::string what = e.what();
    const size_t bracket = what.find("] ");
    throw InputError(source, tracker.path(true),
                     "invalid JSON: " + (bracket == std::string::npos ? what : what.substr(bracket + 2)));
  }
}

Vec3 parse_unit_axis(const JsonNode& node) { return node.as_nonzero_vec3().normalized(); }

}  // namespace umbra::internal
