#pragma once
// Validating access to a parsed JSON document. Every accessor knows its key path, so any error
// names the file and the exact place (`panels[0].cells[1]: must be a positive integer`). All
// scenario modules read their keys through this, so the error wording is the same everywhere.

#include "umbra/model/enum_names.hpp"
#include "umbra/model/error.hpp"
#include "umbra/model/geometry.hpp"

#include <nlohmann/json.hpp>

#include <span>

#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

namespace umbra::internal {

class JsonNode {
 public:
  JsonNode(const nlohmann::json& value, std::string path, const std::string& source)
      : value_(&value), path_(std::move(path)), source_(&source) {}

  const nlohmann::json& json() const { return *value_; }
  const std::string& path() const { return path_; }
  const std::string& source() const { return *source_; }

  [[noreturn]] void fail(const std::string& message) const { throw InputError(*source_, path_, message); }

  /// Requires an object whose keys are all among `allowed`; a stray key is an error that suggests
  /// the closest allowed key, because a misspelt optional key would otherwise be silently ignored.
  void expect_object(std::initializer_list<const char*> allowed) const;
  void expect_object(std::span<const char* const> allowed) const;
  void expect_array() const;

  bool has(const char* key) const { return value_->is_object() && value_->contains(key); }
  /// The member `key`; a missing key is an error.
  JsonNode at(const char* key) const;
  std::optional<JsonNode> find(const char* key) const;
  size_t size() const { return value_->size(); }
  JsonNode operator[](size_t index) const;

  std::string as_string() const;
  /// A string from a closed set of choices.
  std::string as_choice(std::initializer_list<const char*> choices) const;
  /// A name of an enum's table (enum_names.hpp), as its value; any other string is an error that
  /// lists the table's names.
  template <class E, std::size_t N>
  E as_choice(const EnumNames<E, N>& names) const {
    const std::string s = as_string();
    if (const std::optional<E> value = names.parse(s)) return *value;
    fail_choice(s, names.names());
  }
  double as_number() const;    ///< finite
  double as_positive() const;  ///< finite and > 0
  long long as_integer() const;
  int as_positive_int(long long max) const;  ///< 1 <= n <= max
  Vec3 as_vec3() const;                      ///< three finite numbers
  Vec3 as_nonzero_vec3() const;
  Vec3 as_positive_vec3() const;

 private:
  [[noreturn]] void fail_choice(const std::string& value, const std::vector<std::string>& choices) const;

  const nlohmann::json* value_;
  std::string path_;
  const std::string* source_;
};

/// A direction: any non-zero vector, normalised.
Vec3 parse_unit_axis(const JsonNode& node);

/// Parses JSON text, turning a syntax error into an InputError with line and column.
nlohmann::json parse_json_text(std::string_view text, const std::string& source);

}  // namespace umbra::internal
