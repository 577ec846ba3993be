#pragma once
// What `umbra run` writes: timeseries.csv and faces.csv streamed row by row in time order (a long
// run never holds its series in memory), and summary.json from running totals.
//
// Nothing is lost when a run stops early: rows go to `<name>.partial` files that are renamed only
// when the run completes, and a later run with resume = true truncates them to their last complete
// step and carries on. The totals are accumulated from each row exactly as it was printed (the
// text is parsed back), so a resumed run rebuilds them from the partial file bit for bit and its
// summary.json equals an uninterrupted run's.

#include "umbra/scenario/scenario.hpp"
#include "umbra/scenario/simulation.hpp"

#include <nlohmann/json_fwd.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace umbra {

class RunWriter final : public StepSink {
 public:
  /// Opens `dir`/timeseries.csv.partial and faces.csv.partial (creating dir). `fingerprint`
  /// identifies the scenario and settings; with `resume` the partial files of an earlier run with
  /// the same fingerprint are kept up to their last complete step (see resume_step()). Throws
  /// OutputError for unwritable folders and InputError when there is nothing (or something else)
  /// to resume.
  RunWriter(const Scenario& scenario, const std::filesystem::path& dir, const std::string& fingerprint, bool resume);
  ~RunWriter() override;
  RunWriter(const RunWriter&) = delete;
  RunWriter& operator=(const RunWriter&) = delete;

  /// First step still to be solved: 0 for a fresh run.
  long long resume_step() const { return resume_step_; }

  void write(size_t spacecraft_index, const StepState& state, const Illumination& result) override;

  /// Also write `dir`/strings.csv: every string's voltage, current and power at every step, for
  /// panels with an electrical layout (not resumable: a resumed run's file holds the new steps).
  void write_strings_csv();

  /// Flushes the partial files (an interrupted run keeps them for --resume).
  void flush();

  /// Completes the run: renames the CSVs to their final names and writes summary.json (atomically),
  /// returning the summary.
  nlohmann::json finish(const nlohmann::json& extra);

  /// Step, spacecraft and panel of the worst-shadowed sunlit step (largest shadow fraction with the
  /// whole Sun up and in front of the panel), for masks and reports; step -1 when there is none.
  struct Worst {
    long long step = -1;
    size_t spacecraft = 0;
    size_t panel = 0;
    double shadow_fraction = 0;
  };
  const Worst& worst() const { return worst_; }

 private:
  struct Row;
  struct PanelTotals;
  struct SpacecraftTotals;

  void accumulate(const Row& row);
  void close_eclipse(SpacecraftTotals& tot, const char* exit_utc, double exit_t_s);
  void resume_from_partial();
  nlohmann::json power_summary(const PanelTotals& totals, const SpacecraftConfig& config) const;

  const Scenario& scenario_;
  std::filesystem::path dir_;
  std::string fingerprint_;
  std::FILE* series_ = nullptr;
  std::FILE* faces_ = nullptr;
  std::FILE* strings_ = nullptr;
  std::vector<std::vector<FaceGroup>> groups_;
  std::vector<SpacecraftTotals> totals_;
  Worst worst_;
  long long resume_step_ = 0;
  size_t rows_per_step_ = 0;
  size_t face_rows_per_step_ = 0;
};

}  // namespace umbra
