#pragma once
// A CSV file's row as one table of columns: each column's name (with its unit: `_deg`, `_m2`),
// how its number is printed, what it prints from a step, and where a reader of the printed row
// keeps it. The one table writes the header and the rows and reads the rows back (the statistics
// and --resume read what was printed), so a column is added in one line and the reader cannot
// drift from the writer. The tables themselves are in series_row.cpp.

#include <algorithm>
#include <charconv>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

namespace umbra::internal {

/// How a column prints a number: printf's %.<precision>g (general) or %.<precision>f (fixed).
struct Format {
  std::chars_format style = std::chars_format::general;
  int precision = 0;
};
constexpr Format general(int precision) { return {std::chars_format::general, precision}; }
constexpr Format fixed(int precision) { return {std::chars_format::fixed, precision}; }
/// The shortest text that reads back as the same double (to_chars without a precision): for the
/// state a resumed run continues from (a temperature, a state of charge), which must round-trip.
inline constexpr Format kRoundTrip{std::chars_format::general, -1};
inline constexpr Format kText{};  ///< a text or integer column (no number format)
/// A text column (the time, a spacecraft's, panel's or face's name, a string's index): what says
/// which row a line is, never a figure, so a column selection always keeps it.
constexpr bool is_text(Format f) { return f.style == kText.style && f.precision == kText.precision; }

/// One field's value: nothing (an empty field: no power model, no inertial frame), a number
/// (printed in the column's Format), a text or an index.
using Value = std::variant<std::monostate, double, std::string_view, size_t>;

// One CSV line, its numbers written by std::to_chars with a precision, which the standard
// specifies as printf's %.<p>g / %.<p>f: the same bytes as snprintf, 5-10x faster. Formatting
// with snprintf was 60 % of a year-long run (perf: __printf_fp_l, hack_digit, __mpn_divrem), more
// than solving the year with the projection solver.
class CsvLine {
 public:
  void clear() {
    text_.clear();
    first_ = true;
  }
  CsvLine& text(std::string_view v) {
    separator();
    text_.append(v);
    return *this;
  }
  CsvLine& number(double v, Format format);
  CsvLine& integer(size_t v);
  CsvLine& value(const Value& v, Format format);
  /// The line without its newline (for parsing it back).
  std::string_view fields() const { return text_; }

 private:
  void separator() {
    if (!first_) text_.push_back(',');
    first_ = false;
  }
  std::string text_;
  bool first_ = true;
};

/// A printed number read back: the exact double that printed as it (correctly rounded, as
/// to_chars wrote it); 0 for an empty or unreadable field.
double read_number(std::string_view field);

/// A column's reader that keeps the field in `Member` of the row (double, std::string or
/// std::optional<double>, which an empty field leaves empty): `into<&TimeseriesRow::t_s>`.
template <class T>
struct MemberOf;
template <class R, class V>
struct MemberOf<V R::*> {
  using Row = R;
  using Type = V;
};
template <auto Member>
void into(std::string_view field, typename MemberOf<decltype(Member)>::Row& row) {
  using Type = typename MemberOf<decltype(Member)>::Type;
  if constexpr (std::is_same_v<Type, double>) {
    row.*Member = read_number(field);
  } else if constexpr (std::is_same_v<Type, std::string>) {
    row.*Member = std::string(field);
  } else {
    static_assert(std::is_same_v<Type, std::optional<double>>, "into<>: a double, string or optional<double> member");
    row.*Member = field.empty() ? std::nullopt : std::optional<double>(read_number(field));
  }
}

/// The columns of one file: rows printed from a `Source` (what one row is made of: a step and a
/// panel, face, spacecraft or string) and read back into a `Row` (the fields the statistics use).
template <class Source, class Row>
class RowSchema {
 public:
  struct Column {
    const char* name;
    Format format;
    Value (*value)(const Source&);
    void (*read)(std::string_view field, Row& row) = nullptr;  ///< none: the readers do not need it
    /// An optional column: in the partial file (the totals and --resume read it) and in NetCDF,
    /// but in a CSV table only when --columns names it, so the default CSV stays as it was.
    bool optional = false;
  };

  explicit RowSchema(std::vector<Column> columns) : columns_(std::move(columns)) {
    for (const Column& c : columns_) header_ += std::string(header_.empty() ? "" : ",") + c.name;
    header_ += '\n';
  }

  /// The header line, with its newline.
  const std::string& header() const { return header_; }
  size_t size() const { return columns_.size(); }
  const std::vector<Column>& columns() const { return columns_; }

  /// Prints `source`'s row into `line` (without the newline).
  void print(CsvLine& line, const Source& source) const {
    line.clear();
    for (const Column& c : columns_) line.value(c.value(source), c.format);
  }

  /// Reads a printed row's fields into `row`; false when the line has another number of fields.
  bool read(std::string_view line, Row& row) const {
    size_t column = 0, begin = 0;
    for (;; ++column) {
      const size_t end = std::min(line.find(',', begin), line.size());
      if (column >= columns_.size()) return false;
      if (columns_[column].read) columns_[column].read(line.substr(begin, end - begin), row);
      if (end == line.size()) break;
      begin = end + 1;
    }
    return column + 1 == columns_.size();
  }

 private:
  std::vector<Column> columns_;
  std::string header_;
};

}  // namespace umbra::internal
