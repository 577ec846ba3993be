#pragma once
// What a run writes: timeseries.csv, faces.csv, (for spacecraft with an `srp` block) srp.csv and
// (on request) strings.csv streamed row by row in time order (a long run never holds its series in
// memory), and summary.json from the running totals (RunSummary). The CLI, the service, the Python
// module and MPI write through this one class, so their files are the same bytes.
//
// Nothing is lost when a run stops early: rows go to `<name>.partial` files that are renamed only
// when the run completes, and a later run with resume = true truncates them to their last complete
// step, rebuilds the totals from the rows kept (read back through the same row reader the totals
// use) and carries on, so its summary.json equals an uninterrupted run's.

#include "umbra/model/enum_names.hpp"
#include "umbra/model/output_file.hpp"
#include "umbra/scenario/run_summary.hpp"
#include "umbra/scenario/scenario.hpp"
#include "umbra/scenario/simulation.hpp"

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace umbra {

namespace internal {
enum class RowFile;  // the files and their row schemas (src/internal/series_row.hpp)
}  // namespace internal

/// The lines RunFiles writes for one spacecraft over consecutive steps, as bytes: printed where
/// the steps are solved (an MPI rank) and appended in step order by the one writer (RunFiles::append),
/// so a distributed run writes what one process writes.
struct StepRows {
  std::string series, faces, srp, strings, power_budget;  ///< every step's lines of each file, one step after another
  /// Per step: where its lines end in each text (step i spans [end[i-1], end[i])).
  std::vector<size_t> series_end, faces_end, srp_end, strings_end, power_budget_end;
  size_t steps() const { return series_end.size(); }
  void clear();
};

/// Prints each step it receives into StepRows, as RunFiles would write it. `strings`: strings.csv's
/// lines too. The steps must be solved with run_options()'s SolveOptions (faces on).
class RowPrinter final : public StepSink {
 public:
  RowPrinter(const Scenario& scenario, bool strings);
  void write(size_t spacecraft_index, const StepState& state, const Illumination& result) override;
  StepRows& rows() { return rows_; }

 private:
  const Scenario& scenario_;
  std::vector<std::vector<Receiver>> receivers_;  // per spacecraft, as its solver has them
  bool strings_;
  StepRows rows_;
};

/// The worst-shadowed step of the complete run of `scenario` in `dir` (RunSummary::worst()), read
/// back from its timeseries.csv through the row reader a resumed run uses: what `umbra plot
/// --report` needs to draw the report without solving the run again. Throws InputError when the
/// file is missing or was not written for this scenario.
WorstStep worst_step_of_run(const Scenario& scenario, const std::filesystem::path& dir);

/// Whether a run of `scenario` writes srp.csv: some spacecraft has an `srp` block.
bool writes_srp(const Scenario& scenario);
/// Whether a run of the scenario writes power_budget.csv: some spacecraft has a power_system.
bool writes_power_budget(const Scenario& scenario);

/// The format of the run's tables: CSV (timeseries.csv, ...) or NetCDF-4 (timeseries.nc, ...: CF
/// conventions, a time coordinate, one variable per column over time x spacecraft x panel).
enum class TableFormat { csv, netcdf };
inline constexpr auto kTableFormatNames =
    enum_names<TableFormat>({{TableFormat::csv, "csv"}, {TableFormat::netcdf, "netcdf"}});
inline std::string_view to_string(TableFormat f) { return kTableFormatNames.name(f); }

/// What the run's tables hold and how they are written. `columns` empty: every column; else only
/// the named ones in each table that has them, plus the time and the text columns that say which
/// row a line is (spacecraft, panel, face, string), which are always kept. The rows are streamed
/// whole into the partial files (the totals and --resume read them back) and the tables are cut to
/// the columns, or written as NetCDF, when the run completes.
struct TableOptions {
  std::vector<std::string> columns;
  TableFormat format = TableFormat::csv;
  bool whole_csv() const { return columns.empty() && format == TableFormat::csv; }
};

/// Throws InputError (location "--columns") for a column no table of the run has (RunFiles
/// writes timeseries.csv, faces.csv, srp.csv with writes_srp(), strings.csv with `strings`,
/// power_budget.csv with writes_power_budget()), naming it and listing each table's columns.
void check_table_options(const Scenario& scenario, const TableOptions& tables, bool strings);

/// The file name of a table of a run in `format`: "timeseries.csv" -> "timeseries.nc".
std::string table_file_name(const std::string& csv_name, TableFormat format);

/// What a run's rows depend on, kept in `.umbra-run` (JSON) beside the partial files, so that a
/// resumed run continues only the same run: the program that writes the rows, the scenario's text,
/// the content of every file it read (Scenario::inputs) and the options that change rows.
struct RunFingerprint {
  std::string version;        ///< of umbra
  std::string scenario_text;  ///< hash of the scenario's JSON text
  std::vector<ScenarioInput> inputs;
  SolverMethod method = SolverMethod::raytrace;
  bool strings = false;  ///< strings.csv too
  TableOptions tables;   ///< --columns, --format: a resumed run must write the same tables

  /// What differs in this run from `earlier`'s, one sentence each, naming the input or option
  /// ("body[0].file bus.obj changed since the interrupted run", "--method changed from raytrace to
  /// projection"); empty when nothing does.
  std::vector<std::string> changes_since(const RunFingerprint& earlier) const;

  /// As `.umbra-run` records it (without the time spent), on one line: equal texts, equal runs.
  std::string json() const;
};

/// The fingerprint of a run of `scenario` with `method` (and strings.csv with `strings`), its
/// tables as `tables` says.
RunFingerprint run_fingerprint(const Scenario& scenario, SolverMethod method, bool strings = false,
                               TableOptions tables = {});

class RunFiles final : public StepSink {
 public:
  /// Opens `dir`/timeseries.csv.partial and faces.csv.partial (creating dir), srp.csv.partial for
  /// writes_srp(), strings.csv.partial with `fingerprint.strings` and power_budget.csv.partial for
  /// writes_power_budget(). With `resume` the partial
  /// files of an earlier run with the same fingerprint are kept up to their last complete step (see
  /// resume_step()). Throws OutputError for unwritable folders and InputError when there is
  /// nothing to resume, or when the interrupted run's fingerprint differs (the message says what
  /// changed).
  RunFiles(const Scenario& scenario, const std::filesystem::path& dir, const RunFingerprint& fingerprint, bool resume);
  ~RunFiles() override;
  RunFiles(const RunFiles&) = delete;
  RunFiles& operator=(const RunFiles&) = delete;

  /// First step still to be solved: 0 for a fresh run.
  long long resume_step() const { return resume_step_; }

  void write(size_t spacecraft_index, const StepState& state, const Illumination& result) override;

  /// Writes step `step` of `rows` (printed by a RowPrinter for spacecraft `spacecraft_index` of this
  /// run's scenario) and adds it to the totals: what write() does with a step printed elsewhere.
  /// The caller keeps write()'s order: steps in time order, spacecraft in order within a step.
  void append(size_t spacecraft_index, const StepRows& rows, size_t step);

  /// Flushes the partial files (an interrupted run keeps them for --resume) and records in
  /// `.umbra-run` the time spent so far (this segment's since the files were opened, plus the
  /// earlier segments' of a resumed run). A run stopped by an error records it when destroyed.
  void flush();

  /// Completes the run: renames the CSVs to their final names (or writes the tables the
  /// fingerprint's TableOptions ask for from them, each atomically) and writes summary.json
  /// (atomically), returning its text. `info.run_seconds` is this segment's solve time: a resumed
  /// run's summary.json has it plus the earlier segments' (earlier_seconds()).
  std::string finish(const RunInfo& info);

  /// The wall time the interrupted segments before this one spent (0 for a fresh run).
  double earlier_seconds() const { return earlier_seconds_; }

  const RunSummary& summary() const { return summary_; }
  const WorstStep& worst() const { return summary_.worst(); }

 private:
  void resume_from_partial();
  void write_tables();
  void save_seconds();

  const Scenario& scenario_;
  std::filesystem::path dir_;
  RunFingerprint fingerprint_;
  /// One of the files streamed in step order, resumable.
  struct Stream {
    internal::RowFile file;
    std::vector<size_t> rows;  ///< per spacecraft: its rows of the file per step
    std::optional<OutputFile> out;
  };
  // timeseries.csv, faces.csv, then srp.csv when writes_srp() and strings.csv with fingerprint.strings
  std::vector<Stream> streams_;
  bool cut(const Stream& s) const;  ///< its table is written from the partial file, not the file renamed
  RowPrinter printer_;
  RunSummary summary_;
  long long resume_step_ = 0;
  double earlier_seconds_ = 0;
  std::chrono::steady_clock::time_point opened_;
  bool finished_ = false;
};

}  // namespace umbra
