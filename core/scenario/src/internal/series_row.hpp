#pragma once
// The rows of the run's CSV files: timeseries.csv (a step's panel), faces.csv (a step's body face
// group), srp.csv (a step's spacecraft) and strings.csv (a step's string of cells), each one
// RowSchema (row_schema.hpp), the table in series_row.cpp. RunFiles prints and resumes through
// them, RunSummary reads the printed rows back through them.

#include "internal/daily_stats.hpp"
#include "internal/row_schema.hpp"
#include "umbra/scenario/run_summary.hpp"
#include "umbra/scenario/simulation.hpp"
#include "umbra/scenario/spacecraft_srp.hpp"

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace umbra::internal {

/// What one row of each file is printed from. An empty `utc` is a fixed-Sun run's: no time, so
/// the inertial-frame fields are left empty too.
struct SeriesSource {
  const std::string& utc;
  const StepState& state;
  const std::string& spacecraft;
  size_t panel;
  const PanelIllumination& result;
};
struct FaceSource {
  const std::string& utc;
  const StepState& state;
  const std::string& spacecraft;
  const FaceIllumination& face;
  const std::optional<OpticalProperties>& optical;  ///< none: no absorbed flux (an empty field)
};
struct SrpSource {
  const std::string& utc;
  const StepState& state;
  const std::string& spacecraft;
  const StepSrp& srp;
};
struct StringSource {
  const std::string& utc;
  const StepState& state;
  const std::string& spacecraft;
  const std::string& panel;
  size_t string;
  const OperatingPoint& point;
};

struct BudgetSource {
  const std::string& utc;
  const StepState& state;
  const std::string& spacecraft;
  const PowerBudgetStep& step;
};

/// A daily.csv row (daily_stats.hpp): one day of a panel, written when the run completes.
struct DailySource {
  const std::string& day_start_utc;
  const std::string& spacecraft;
  const std::string& panel;
  const DayFigures& day;
};

/// A faces_daily.csv row (daily_stats.hpp): one day of a body face group.
struct FaceDailySource {
  const std::string& day_start_utc;
  const std::string& spacecraft;
  const std::string& face;
  const FaceDayFigures& day;
};

/// A strings.csv row as read back: resume checks its step.
struct StringRow {
  long long step = 0;
  double t_s = 0;
};

/// timeseries.csv's columns for `scenario` as the partial file has them: albedo_w_m2 and
/// earth_ir_w_m2 only with earth_radiation, temperature_c only when some panel has a "thermal" key,
/// so a run without them prints what it printed before those keys existed; last the optional
/// beta_deg (the default CSV table leaves it out: table_output.hpp kept_columns).
const RowSchema<SeriesSource, TimeseriesRow>& series_schema(const Scenario& scenario);
/// The same columns without the optional ones: what the default timeseries.csv table has.
const RowSchema<SeriesSource, TimeseriesRow>& default_series_schema(const Scenario& scenario);
const RowSchema<FaceSource, FaceRow>& face_schema(const Scenario& scenario);
const RowSchema<SrpSource, SrpRow>& srp_schema(const Scenario& scenario);
const RowSchema<StringSource, StringRow>& string_schema();
/// power_budget.csv: one row per step of a spacecraft with a power_system.
const RowSchema<BudgetSource, PowerBudgetRow>& budget_schema();

/// daily.csv: one row per (day, spacecraft, panel) of a run longer than a day; the Earth's light's
/// and the temperature's columns only with their scenario keys (as timeseries.csv's).
const RowSchema<DailySource, DayFigures>& daily_schema(const Scenario& scenario);
/// faces_daily.csv: one row per (day, spacecraft, body face group) of a run longer than a day.
const RowSchema<FaceDailySource, FaceDayFigures>& face_daily_schema();

/// The files a run streams, one row schema each.
enum class RowFile { series, faces, srp, strings, power_budget };
const char* file_name(RowFile file);  ///< "timeseries.csv", ...
const std::string& header(RowFile file, const Scenario& scenario);

/// A column of a file: its name and how it prints (is_text: a column that says which row a line is).
struct ColumnInfo {
  std::string name;
  Format format;
  bool optional = false;  ///< RowSchema::Column::optional: not in the default CSV table
};
/// The columns of `file` for `scenario`, in the file's order: what its header lists.
std::vector<ColumnInfo> columns_of(RowFile file, const Scenario& scenario);

/// How many rows of `file` one step of a spacecraft has (its panels, its body face groups, one SRP
/// row with an `srp` block, its strings of cells, one budget row with a `power_system`); `receivers` are its make_receivers().
size_t rows_per_step(RowFile file, const SpacecraftConfig& spacecraft, const std::vector<Receiver>& receivers);

/// Where print_step_rows hands each line (without its newline): its file and its index among the
/// step's rows of that file.
using RowSink = std::function<void(RowFile file, size_t index, std::string_view line)>;

/// Prints every row of one step of spacecraft `sc` (solved with faces against `receivers`), file by
/// file in file order; strings.csv's rows only with `strings`.
void print_step_rows(const Scenario& scenario, size_t sc, const std::vector<Receiver>& receivers,
                     const StepState& state, const Illumination& result, bool strings, CsvLine& line,
                     const RowSink& sink);

/// Reads a printed row of `file` back (row `index` of its step, spacecraft `sc`) and adds it to
/// `summary` (strings.csv's rows to nothing). Returns the row's step from its t_s, or nullopt when
/// the line is not a row of that file (another number of fields).
std::optional<long long> add_printed_row(const Scenario& scenario, RunSummary& summary, RowFile file,
                                         std::string_view line, size_t sc, size_t index);

/// add_printed_row for a timeseries row printed with `schema` (series_schema, or the default
/// table's default_series_schema), panel `panel` of spacecraft `sc`.
std::optional<long long> add_series_row(const RowSchema<SeriesSource, TimeseriesRow>& schema, const Scenario& scenario,
                                        RunSummary& summary, std::string_view line, size_t sc, size_t panel);

}  // namespace umbra::internal
