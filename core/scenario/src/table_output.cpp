#include "internal/table_output.hpp"

#include "umbra/model/error.hpp"

#include <algorithm>
#include <array>
#include <fstream>
#include <string_view>
#include <utility>

namespace umbra::internal {

std::string_view column_name(std::string_view entry) { return entry.starts_with('+') ? entry.substr(1) : entry; }

std::vector<size_t> kept_columns(const std::vector<ColumnInfo>& columns, const TableOptions& tables) {
  const std::vector<std::string>& selection = tables.columns;
  const bool plain =
      std::any_of(selection.begin(), selection.end(), [](const std::string& e) { return !e.starts_with('+'); });
  std::vector<size_t> kept;
  for (size_t i = 0; i < columns.size(); ++i) {
    const ColumnInfo& c = columns[i];
    const bool named = std::any_of(selection.begin(), selection.end(),
                                   [&c](const std::string& e) { return column_name(e) == c.name; });
    const bool by_default = !c.optional || tables.format == TableFormat::netcdf;
    const bool base = plain ? is_text(c.format) || c.name == "t_s" : by_default;
    if (base || named) kept.push_back(i);
  }
  return kept;
}

void write_selected_csv(const std::filesystem::path& from, OutputFile& to, const std::vector<size_t>& kept) {
  std::ifstream in(from, std::ios::binary);
  if (!in) throw OutputError(from.string() + ": cannot read the run's rows back");
  std::string line, cut;
  std::vector<std::string_view> fields;
  // The default table of a file with optional columns at its end keeps a prefix of the fields:
  // each line up to its kept-th comma, without splitting it (a year's timeseries is 1M lines).
  bool prefix = !kept.empty();
  for (size_t k = 0; k < kept.size(); ++k) prefix = prefix && kept[k] == k;
  if (prefix) {
    while (std::getline(in, line)) {
      size_t end = 0;
      for (size_t k = 0; k < kept.size() && end != std::string::npos; ++k) end = line.find(',', k == 0 ? 0 : end + 1);
      if (end != std::string::npos) line.resize(end);
      line.push_back('\n');
      to.write(line);
    }
    if (in.bad()) throw OutputError(from.string() + ": cannot read the run's rows back");
    return;
  }
  while (std::getline(in, line)) {
    fields.clear();
    for (size_t begin = 0;;) {
      const size_t end = std::min(line.find(',', begin), line.size());
      fields.push_back(std::string_view(line).substr(begin, end - begin));
      if (end == line.size()) break;
      begin = end + 1;
    }
    cut.clear();
    for (size_t k = 0; k < kept.size(); ++k) {
      if (k > 0) cut.push_back(',');
      if (kept[k] < fields.size()) cut.append(fields[kept[k]]);
    }
    cut.push_back('\n');
    to.write(cut);
  }
  if (in.bad()) throw OutputError(from.string() + ": cannot read the run's rows back");
}

ColumnUnit column_unit(const std::string& name) {
  // Longest suffixes first: "_w_m2" before "_m2", "_Nm" before "_m".
  static constexpr std::array<std::pair<std::string_view, std::string_view>, 12> kSuffixes{{
      {"_w_m2", "W m-2"},
      {"_m_s2", "m s-2"},
      {"_m2", "m2"},
      {"_deg", "degree"},
      {"_Nm", "N m"},
      {"_N", "N"},
      {"_w", "W"},
      {"_m", "m"},
      {"_c", "degC"},
      {"_v", "V"},
      {"_a", "A"},
      {"_s", "s"},
  }};
  ColumnUnit u{"1", name};
  for (const auto& [suffix, units] : kSuffixes) {
    if (name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
      u = {std::string(units), name.substr(0, name.size() - suffix.size())};
      break;
    }
  }
  std::replace(u.long_name.begin(), u.long_name.end(), '_', ' ');
  return u;
}

}  // namespace umbra::internal
