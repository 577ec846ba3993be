#pragma once
// The names of an enum, written once. Every enum whose values a scenario file, a command line, a
// request or a file format spells out has one table, declared next to the enum: it reads a name
// (parse), writes one (name, behind the enum's to_string) and lists the valid ones for messages,
// help texts and schemas. A new value is one new row, and every reader and front end knows it.
//
//   inline constexpr auto kEarthShapeNames =
//       enum_names<EarthShape>({{EarthShape::sphere, "sphere"}, {EarthShape::wgs84, "wgs84"}});
//
// The table is checked where it is written (enum_names is consteval): an empty name, or a value or
// a name listed twice, does not compile.

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace umbra {

template <class E>
using EnumName = std::pair<E, std::string_view>;

/// Names joined for a message or a help text: ", " gives "a, b, c"; with `last` = " or ",
/// "a, b or c". `names` is any range of strings.
template <class Names>
std::string join_names(const Names& names, std::string_view separator = ", ", std::string_view last = {}) {
  std::string out;
  const size_t n = std::size(names);
  size_t i = 0;
  for (const auto& name : names) {
    if (i > 0) out += i + 1 == n && !last.empty() ? last : separator;
    out += std::string_view(name);
    ++i;
  }
  return out;
}

template <class E, std::size_t N>
class EnumNames {
 public:
  consteval explicit EnumNames(const std::array<EnumName<E>, N>& entries) : entries_(entries) {
    for (std::size_t i = 0; i < N; ++i) {
      if (entries_[i].second.empty()) throw "EnumNames: a name is empty";
      for (std::size_t j = 0; j < i; ++j) {
        if (entries_[j].first == entries_[i].first) throw "EnumNames: a value is listed twice";
        if (entries_[j].second == entries_[i].second) throw "EnumNames: a name is listed twice";
      }
    }
  }

  /// The name of `value`; "?" for a value the table lacks (an integer cast to E).
  constexpr std::string_view name(E value) const {
    for (const auto& [v, n] : entries_) {
      if (v == value) return n;
    }
    return "?";
  }
  /// The value named `name` (exactly, case included); nullopt for any other text.
  constexpr std::optional<E> parse(std::string_view name) const {
    for (const auto& [v, n] : entries_) {
      if (n == name) return v;
    }
    return std::nullopt;
  }
  /// The values, in the table's order.
  constexpr std::array<E, N> values() const {
    std::array<E, N> out{};
    for (std::size_t i = 0; i < N; ++i) out[i] = entries_[i].first;
    return out;
  }
  /// The names, in the table's order (for CLI11's IsMember, a JSON Schema "enum").
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    out.reserve(N);
    for (const auto& entry : entries_) out.emplace_back(entry.second);
    return out;
  }
  /// The names joined as join_names does.
  std::string joined(std::string_view separator = ", ", std::string_view last = {}) const {
    return join_names(names(), separator, last);
  }

 private:
  std::array<EnumName<E>, N> entries_;
};

/// The table of `E`'s names, N deduced from the list.
template <class E, std::size_t N>
consteval EnumNames<E, N> enum_names(const EnumName<E> (&entries)[N]) {
  std::array<EnumName<E>, N> a{};
  for (std::size_t i = 0; i < N; ++i) a[i] = entries[i];
  return EnumNames<E, N>(a);
}

}  // namespace umbra
