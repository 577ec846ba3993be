#pragma once
// What a run writes: timeseries.csv, faces.csv and (for spacecraft with an `srp` block) srp.csv
// streamed row by row in time order (a long run never holds its series in memory), strings.csv on
// request, and summary.json from the running
// totals (RunSummary). The CLI, the service and the Python module write through this one class,
// so their files are the same bytes.
//
// Nothing is lost when a run stops early: rows go to `<name>.partial` files that are renamed only
// when the run completes, and a later run with resume = true truncates them to their last complete
// step, rebuilds the totals from the rows kept (read back through the same row reader the totals
// use) and carries on, so its summary.json equals an uninterrupted run's.

#include "umbra/scenario/run_summary.hpp"
#include "umbra/scenario/scenario.hpp"
#include "umbra/scenario/simulation.hpp"

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace umbra {

/// The lines RunFiles writes for one spacecraft over consecutive steps, as bytes: printed where
/// the steps are solved (an MPI rank) and appended in step order by the one writer (RunFiles::append),
/// so a distributed run writes what one process writes.
struct StepRows {
  std::string series, faces, srp, strings;  ///< every step's lines of each file, one step after another
  /// Per step: where its lines end in each text (step i spans [end[i-1], end[i])).
  std::vector<size_t> series_end, faces_end, srp_end, strings_end;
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
  void print_strings(bool on) { strings_ = on; }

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

class RunFiles final : public StepSink {
 public:
  /// Opens `dir`/timeseries.csv.partial and faces.csv.partial (creating dir). `fingerprint`
  /// identifies the scenario and settings; with `resume` the partial files of an earlier run with
  /// the same fingerprint are kept up to their last complete step (see resume_step()). Throws
  /// OutputError for unwritable folders and InputError when there is nothing (or something else)
  /// to resume.
  RunFiles(const Scenario& scenario, const std::filesystem::path& dir, const std::string& fingerprint, bool resume);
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

  /// Also write `dir`/strings.csv: every string's voltage, current and power at every step, for
  /// panels with an electrical layout (not resumable: a resumed run's file holds the new steps).
  void write_strings_csv();

  /// Flushes the partial files (an interrupted run keeps them for --resume).
  void flush();

  /// Completes the run: renames the CSVs to their final names and writes summary.json
  /// (atomically), returning its text.
  std::string finish(const RunInfo& info);

  const RunSummary& summary() const { return summary_; }
  const WorstStep& worst() const { return summary_.worst(); }

 private:
  void resume_from_partial();

  const Scenario& scenario_;
  std::filesystem::path dir_;
  std::string fingerprint_;
  /// One of the files streamed in step order, resumable: its rows per step (over all spacecraft).
  struct Stream {
    const char* name;
    const char* header;
    size_t rows_per_step = 0;
    std::FILE* file = nullptr;
  };
  std::vector<Stream> streams_;  // timeseries.csv, faces.csv, then srp.csv when writes_srp()
  std::vector<size_t> face_rows_;  // per spacecraft: its rows of faces.csv per step
  std::FILE* strings_ = nullptr;
  RowPrinter printer_;
  RunSummary summary_;
  long long resume_step_ = 0;
};

/// The run's fingerprint for resume: FNV-1a over the scenario's text and the settings that change
/// the rows, as 16 hex digits. A resumed run refuses another scenario's partial files.
std::string run_fingerprint(const Scenario& scenario, SolverMethod method);

}  // namespace umbra
