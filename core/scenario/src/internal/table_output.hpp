#pragma once
// The run's tables as TableOptions asks for them (run_files.hpp), made from the complete partial
// CSVs when a run finishes: cut to the selected columns (write_selected_csv) or written as NetCDF-4
// (write_netcdf_table). The partial CSVs keep every column: the totals and --resume read them.

#include "internal/series_row.hpp"
#include "umbra/model/output_file.hpp"
#include "umbra/scenario/run_files.hpp"

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace umbra::internal {

/// The columns of `columns` a run's `tables` keep, as indices in order. Without --columns: every
/// column but the optional ones in CSV (the default table), every column in NetCDF. `+name` entries
/// add to that default set; with any plain name the table is the text columns (is_text), t_s and
/// the named columns (plain or `+`).
std::vector<size_t> kept_columns(const std::vector<ColumnInfo>& columns, const TableOptions& tables);

/// A --columns entry's column name: "+beta_deg" -> "beta_deg".
std::string_view column_name(std::string_view entry);

/// Copies the complete CSV `from` (header first) into `to`, each line cut to the `kept` fields.
/// Throws OutputError when `from` cannot be read.
void write_selected_csv(const std::filesystem::path& from, OutputFile& to, const std::vector<size_t>& kept);

/// One table's layout: its file, and per spacecraft its rows per step (rows_per_step).
struct TableLayout {
  RowFile file;
  std::vector<size_t> rows;
};

/// Writes the complete CSV `from` of `layout` (a run of `scenario`, step after step, spacecraft
/// after spacecraft) to `to` as NetCDF-4 with the `kept` columns, reading a chunk of steps at a
/// time. `to` is left whole or an error is thrown (OutputError; InputError for a CSV that is not
/// the run's rows); the caller renames it into place.
void write_netcdf_table(const Scenario& scenario, const TableLayout& layout, const std::filesystem::path& from,
                        const std::filesystem::path& to, const std::vector<size_t>& kept);

/// The CF unit of a column from its name's unit suffix ("_w_m2": "W m-2", "_deg": "degree"; "1"
/// for a fraction or a unit vector) and its long_name (the name without that suffix, in words).
struct ColumnUnit {
  std::string units;
  std::string long_name;
};
ColumnUnit column_unit(const std::string& name);

}  // namespace umbra::internal
