#include "umbra/scenario/run_files.hpp"

#include "internal/daily_stats.hpp"
#include "internal/scenario_inputs.hpp"
#include "internal/series_row.hpp"
#include "internal/table_output.hpp"
#include "umbra/model/error.hpp"
#include "umbra/model/output_file.hpp"
#include "umbra/version.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <string_view>
#include <system_error>

namespace umbra {

namespace {

using internal::RowFile;

constexpr const char* kFingerprintFile = ".umbra-run";

std::filesystem::path partial(const std::filesystem::path& file) { return file.string() + ".partial"; }
// Where a table made from the partial files at the end (TableOptions) is written before its rename.
std::filesystem::path unrenamed(const std::filesystem::path& file) { return file.string() + ".tmp"; }

// .umbra-run, as JSON a person wondering what a folder holds can read: the fingerprint, and the
// wall time the run's earlier segments spent (summary.json's run_seconds is their sum).
struct RunRecord {
  RunFingerprint fingerprint;
  double run_seconds = 0;
};

nlohmann::ordered_json fingerprint_json(const RunFingerprint& f) {
  nlohmann::ordered_json inputs = nlohmann::ordered_json::array();
  for (const ScenarioInput& i : f.inputs) inputs.push_back({{"key", i.key}, {"name", i.name}, {"hash", i.hash}});
  return {{"umbra", f.version},
          {"scenario_text", f.scenario_text},
          {"inputs", std::move(inputs)},
          {"method", std::string(to_string(f.method))},
          {"strings", f.strings},
          {"columns", f.tables.columns},
          {"format", std::string(to_string(f.tables.format))}};
}

std::string record_json(const RunFingerprint& f, double run_seconds) {
  nlohmann::ordered_json j = fingerprint_json(f);
  j["run_seconds"] = run_seconds;
  return j.dump(2) + "\n";
}

// None when the file is missing or not a record this version writes.
std::optional<RunRecord> read_record(const std::filesystem::path& file) {
  const std::optional<std::string> text = read_whole_file(file);
  if (!text) return std::nullopt;
  try {
    const nlohmann::json j = nlohmann::json::parse(*text);
    RunRecord r;
    RunFingerprint& f = r.fingerprint;
    f.version = j.at("umbra").get<std::string>();
    f.scenario_text = j.at("scenario_text").get<std::string>();
    for (const nlohmann::json& i : j.at("inputs")) {
      f.inputs.push_back(
          {i.at("key").get<std::string>(), i.at("name").get<std::string>(), i.at("hash").get<std::string>()});
    }
    const std::optional<SolverMethod> method = parse_solver_method(j.at("method").get<std::string>());
    if (!method) return std::nullopt;
    f.method = *method;
    f.strings = j.at("strings").get<bool>();
    f.tables.columns = j.at("columns").get<std::vector<std::string>>();
    const std::optional<TableFormat> format = kTableFormatNames.parse(j.at("format").get<std::string>());
    if (!format) return std::nullopt;
    f.tables.format = *format;
    r.run_seconds = j.at("run_seconds").get<double>();
    return r;
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
}

// A file's lines of StepRows, and where each step's end.
template <class Rows>
auto& text_of(Rows& rows, RowFile file) {
  switch (file) {
    case RowFile::series: return rows.series;
    case RowFile::faces: return rows.faces;
    case RowFile::srp: return rows.srp;
    case RowFile::strings: return rows.strings;
    case RowFile::power_budget: return rows.power_budget;
  }
  UMBRA_CHECK(false);
}
const std::vector<size_t>& ends_of(const StepRows& rows, RowFile file) {
  switch (file) {
    case RowFile::series: return rows.series_end;
    case RowFile::faces: return rows.faces_end;
    case RowFile::srp: return rows.srp_end;
    case RowFile::strings: return rows.strings_end;
    case RowFile::power_budget: return rows.power_budget_end;
  }
  UMBRA_CHECK(false);
}

}  // namespace

void StepRows::clear() {
  series.clear();
  faces.clear();
  srp.clear();
  strings.clear();
  power_budget.clear();
  series_end.clear();
  faces_end.clear();
  srp_end.clear();
  strings_end.clear();
  power_budget_end.clear();
}

bool writes_power_budget(const Scenario& scenario) {
  for (const SpacecraftConfig& sc : scenario.spacecraft) {
    if (sc.power_system) return true;
  }
  return false;
}

bool writes_srp(const Scenario& scenario) {
  for (const SpacecraftConfig& sc : scenario.spacecraft) {
    if (sc.spacecraft.srp) return true;
  }
  return false;
}

RowPrinter::RowPrinter(const Scenario& scenario, bool strings) : scenario_(scenario), strings_(strings) {
  for (const SpacecraftConfig& sc : scenario.spacecraft) receivers_.push_back(make_receivers(sc.spacecraft));
}

void RowPrinter::write(size_t sc_index, const StepState& st, const Illumination& result) {
  internal::CsvLine line;
  internal::print_step_rows(scenario_, sc_index, receivers_[sc_index], st, result, strings_, line,
                            [this](RowFile file, size_t, std::string_view row) {
                              std::string& text = text_of(rows_, file);
                              text.append(row);
                              text.push_back('\n');
                            });
  rows_.series_end.push_back(rows_.series.size());
  rows_.faces_end.push_back(rows_.faces.size());
  rows_.srp_end.push_back(rows_.srp.size());
  rows_.strings_end.push_back(rows_.strings.size());
  rows_.power_budget_end.push_back(rows_.power_budget.size());
}

WorstStep worst_step_of_run(const Scenario& scenario, const std::filesystem::path& dir) {
  const auto file = dir / "timeseries.csv";
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), "", "no complete run there (umbra run writes it)");
  std::string line;
  // The default table, or one with the optional columns too (--columns +beta_deg).
  const auto& whole = internal::series_schema(scenario);
  const auto& plain = internal::default_series_schema(scenario);
  const bool read = static_cast<bool>(std::getline(in, line));
  const auto* schema = line + "\n" == whole.header() ? &whole : line + "\n" == plain.header() ? &plain : nullptr;
  if (!read || !schema) {
    // A table cut by --columns has fewer of the columns, in their order: say so, not "another version".
    std::string names;
    for (const internal::ColumnInfo& c : internal::columns_of(internal::RowFile::series, scenario)) {
      if (("," + line + ",").find("," + c.name + ",") != std::string::npos)
        names += (names.empty() ? "" : ",") + c.name;
    }
    if (!line.empty() && names == line)
      throw InputError(file.string(), "line 1",
                       "the run kept only some columns (--columns); the worst step needs them all: run it again "
                       "without --columns");
    throw InputError(file.string(), "line 1", "not written by this version of umbra");
  }
  RunSummary summary(scenario);
  size_t number = 1;
  for (long long k = 0; k < scenario.step_count(); ++k) {
    for (size_t sc = 0; sc < scenario.spacecraft.size(); ++sc) {
      for (size_t i = 0; i < scenario.spacecraft[sc].spacecraft.panels.size(); ++i) {
        ++number;
        if (!std::getline(in, line) || in.eof())
          throw InputError(file.string(), "line " + std::to_string(number), "the run has fewer rows than its scenario");
        const std::optional<long long> step = internal::add_series_row(*schema, scenario, summary, line, sc, i);
        if (step != k) throw InputError(file.string(), "line " + std::to_string(number), "not a run of this scenario");
      }
    }
  }
  return summary.worst();
}

RunFiles::RunFiles(const Scenario& scenario, const std::filesystem::path& dir, const RunFingerprint& fingerprint,
                   bool resume)
    : scenario_(scenario),
      dir_(dir),
      fingerprint_(fingerprint),
      printer_(scenario, fingerprint.strings),
      summary_(scenario) {
  check_table_options(scenario, fingerprint.tables, fingerprint.strings);
  streams_.push_back({RowFile::series, {}, {}});
  streams_.push_back({RowFile::faces, {}, {}});
  if (writes_srp(scenario)) streams_.push_back({RowFile::srp, {}, {}});
  if (fingerprint.strings) streams_.push_back({RowFile::strings, {}, {}});
  if (writes_power_budget(scenario)) streams_.push_back({RowFile::power_budget, {}, {}});
  for (Stream& s : streams_) {
    for (const SpacecraftConfig& sc : scenario.spacecraft)
      s.rows.push_back(internal::rows_per_step(s.file, sc, make_receivers(sc.spacecraft)));
  }
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw OutputError(dir.string() + ": cannot create folder: " + ec.message());

  if (resume) {
    resume_from_partial();
  } else {
    write_file_atomically(dir / kFingerprintFile, record_json(fingerprint_, 0.0));
    for (Stream& s : streams_) {
      s.out.emplace(partial(dir / internal::file_name(s.file)));
      s.out->write(internal::header(s.file, scenario_));
    }
  }
  opened_ = std::chrono::steady_clock::now();  // this segment's time counts from here, as the solve's does
}

void RunFiles::resume_from_partial() {
  const std::string where = dir_.string();
  if (!std::filesystem::exists(partial(dir_ / "timeseries.csv"))) {
    if (std::filesystem::exists(dir_ / table_file_name("timeseries.csv", fingerprint_.tables.format))) {
      throw InputError(where, "--resume", "the run there is already complete");
    }
    if (!std::filesystem::exists(dir_ / kFingerprintFile)) {
      throw InputError(where, "--resume", "no interrupted run to resume there");
    }
  }
  // What changed is said before what is missing: a resume with --strings added misses strings.csv.
  const std::optional<RunRecord> earlier = read_record(dir_ / kFingerprintFile);
  if (!earlier) {
    throw InputError(where, "--resume",
                     "cannot tell what the interrupted run there was (its " + std::string(kFingerprintFile) +
                         " is missing or from another version of umbra); run without --resume to start afresh");
  }
  if (const std::vector<std::string> changes = fingerprint_.changes_since(earlier->fingerprint); !changes.empty()) {
    std::string what;
    for (const std::string& c : changes) what += (what.empty() ? "" : "; ") + c;
    throw InputError(where, "--resume",
                     "cannot continue the interrupted run there: " + what +
                         " (undo the change, or run without --resume to start afresh)");
  }
  for (const Stream& s : streams_) {
    const auto file = partial(dir_ / internal::file_name(s.file));
    if (!std::filesystem::exists(file)) {
      throw InputError(file.string(), "--resume",
                       "missing: the interrupted run's files are incomplete; run without --resume to start afresh");
    }
  }
  earlier_seconds_ = earlier->run_seconds;

  // Every file is streamed twice (count the complete rows, then re-read that many), so resuming
  // a year-long run holds one row at a time, not the file. A killed run may leave half a line:
  // only lines that end in a newline count.
  auto open_after_header = [](const std::filesystem::path& file, const std::string& header, std::ifstream& in) {
    in.open(file, std::ios::binary);
    std::string line;
    if (!std::getline(in, line) || in.eof()) throw InputError(file.string(), "line 1", "missing header");
    if (line + "\n" != header) throw InputError(file.string(), "line 1", "not written by this version of umbra");
    return static_cast<std::uintmax_t>(line.size() + 1);
  };
  auto count_lines = [&](const std::filesystem::path& file, const std::string& header) {
    std::ifstream in;
    open_after_header(file, header, in);
    size_t n = 0;
    std::string line;
    while (std::getline(in, line) && !in.eof()) ++n;
    return n;
  };
  long long complete = scenario_.step_count();
  for (const Stream& s : streams_) {
    size_t per_step = 0;
    for (size_t rows : s.rows) per_step += rows;
    if (per_step == 0) continue;
    const auto file = partial(dir_ / internal::file_name(s.file));
    complete = std::min(complete, static_cast<long long>(count_lines(file, internal::header(s.file, scenario_)) / per_step));
  }

  // The totals are rebuilt from the rows kept, read back as RunFiles::append reads them; each file
  // is then cut after its last complete step and reopened to append.
  for (Stream& s : streams_) {
    const auto file = partial(dir_ / internal::file_name(s.file));
    std::ifstream in;
    std::uintmax_t end = open_after_header(file, internal::header(s.file, scenario_), in);
    std::string text;
    size_t line = 1;
    for (long long k = 0; k < complete; ++k) {
      for (size_t sc = 0; sc < s.rows.size(); ++sc) {
        for (size_t i = 0; i < s.rows[sc]; ++i) {
          std::getline(in, text);
          ++line;
          end += text.size() + 1;
          const auto step = internal::add_printed_row(scenario_, summary_, s.file, text, sc, i);
          if (!step) throw InputError(file.string(), "line " + std::to_string(line), "not a row of this file");
          if (*step != k) throw InputError(file.string(), "line " + std::to_string(line), "rows are not in step order");
        }
      }
    }
    in.close();
    std::error_code ec;
    std::filesystem::resize_file(file, end, ec);
    if (ec) throw OutputError(file.string() + ": cannot cut after its last complete step: " + ec.message());
    s.out.emplace(file, OutputFile::Mode::append);
  }
  resume_step_ = complete;
}

bool RunFiles::cut(const Stream& s) const {
  // A CSV table with every column of its partial file is the partial file renamed; any other is
  // written from it (cut to the kept columns, or NetCDF).
  const TableOptions& tables = fingerprint_.tables;
  const std::vector<internal::ColumnInfo> columns = internal::columns_of(s.file, scenario_);
  return tables.format == TableFormat::netcdf || internal::kept_columns(columns, tables).size() != columns.size();
}

void RunFiles::write_tables() {
  // Written beside their names (`<table>.tmp`, synced), renamed by finish() after summary.json.
  const TableOptions& tables = fingerprint_.tables;
  for (const Stream& s : streams_) {
    if (!cut(s)) continue;
    const std::filesystem::path from = partial(dir_ / internal::file_name(s.file));
    const std::filesystem::path to = unrenamed(dir_ / table_file_name(internal::file_name(s.file), tables.format));
    const std::vector<size_t> kept = internal::kept_columns(internal::columns_of(s.file, scenario_), tables);
    if (tables.format == TableFormat::netcdf) {
      internal::write_netcdf_table(scenario_, {s.file, s.rows}, from, to, kept);
    } else {
      OutputFile out(to);
      internal::write_selected_csv(from, out, kept);
      out.sync();
    }
  }
}

RunFiles::~RunFiles() {
  // A run that stops on an error (a full disk) keeps its time too, when the disk still takes it.
  if (finished_) return;
  try {
    save_seconds();
  } catch (const OutputError&) {
  }
}

void RunFiles::save_seconds() {
  const double segment = std::chrono::duration<double>(std::chrono::steady_clock::now() - opened_).count();
  write_file_atomically(dir_ / kFingerprintFile, record_json(fingerprint_, earlier_seconds_ + segment));
}

void RunFiles::write(size_t sc_index, const StepState& st, const Illumination& result) {
  StepRows& rows = printer_.rows();
  rows.clear();
  printer_.write(sc_index, st, result);
  append(sc_index, rows, 0);
}

void RunFiles::append(size_t sc_index, const StepRows& rows, size_t step) {
  const auto slice = [step](const std::string& text, const std::vector<size_t>& end) {
    const size_t begin = step == 0 ? 0 : end[step - 1];
    return std::string_view(text).substr(begin, end[step] - begin);
  };
  // The totals are read back from the lines as printed, as a resumed run reads them.
  const auto write = [&](RowFile file, OutputFile& out) {
    const std::string_view text = slice(text_of(rows, file), ends_of(rows, file));
    out.write(text);
    size_t index = 0;
    for (size_t begin = 0; begin < text.size(); ++index) {
      const size_t end = text.find('\n', begin);
      const bool read =
          internal::add_printed_row(scenario_, summary_, file, text.substr(begin, end - begin), sc_index, index)
              .has_value();
      UMBRA_CHECK(read);
      begin = end + 1;
    }
  };
  for (Stream& s : streams_) write(s.file, *s.out);
}

void RunFiles::flush() {
  for (Stream& s : streams_) {
    if (s.out) s.out->flush();
  }
  save_seconds();
}

std::string RunFiles::finish(const RunInfo& info) {
  // What can fail for want of room (the last buffered rows, the fsyncs, summary.json's blocks)
  // happens while every CSV is still partial, so a full disk here leaves a run that --resume
  // completes; the renames, which need no room, come last, each synced (OutputFile::commit).
  for (Stream& s : streams_) s.out->sync();
  write_tables();
  RunInfo all = info;
  all.run_seconds += earlier_seconds_;
  const std::string text = summary_.json(all);
  write_file_atomically(dir_ / "summary.json", text);
  // The curves' daily aggregates, from the same totals (rebuilt from the partial files on resume);
  // a run of a day or less has none, and a daily.csv of an earlier run there is not its.
  // faces_daily.csv likewise for the body face groups.
  if (internal::writes_daily(scenario_)) {
    write_file_atomically(dir_ / "daily.csv", summary_.daily_csv());
    write_file_atomically(dir_ / "faces_daily.csv", summary_.faces_daily_csv());
  } else {
    std::error_code ec;
    std::filesystem::remove(dir_ / "daily.csv", ec);
    std::filesystem::remove(dir_ / "faces_daily.csv", ec);
  }
  // The tables written from the partial files take their place, then the partial files kept whole
  // are renamed; the cut ones' partial files go last, so a run stopped in between still has every
  // row for --resume to finish again (timeseries.csv's partial file is always cut: beta_deg).
  for (Stream& s : streams_) {
    if (!cut(s)) continue;
    const std::filesystem::path target = dir_ / table_file_name(internal::file_name(s.file), fingerprint_.tables.format);
    OutputFile(unrenamed(target), OutputFile::Mode::append).commit(target);
  }
  for (Stream& s : streams_) {
    if (!cut(s)) s.out->commit(dir_ / internal::file_name(s.file));
  }
  for (Stream& s : streams_) {
    if (!cut(s)) continue;
    s.out.reset();
    std::error_code ec;
    std::filesystem::remove(partial(dir_ / internal::file_name(s.file)), ec);
  }
  // A table of the other format left by an earlier run in this folder would pass for this run's.
  const TableFormat other = fingerprint_.tables.format == TableFormat::csv ? TableFormat::netcdf : TableFormat::csv;
  for (Stream& s : streams_) {
    std::error_code ec;
    std::filesystem::remove(dir_ / table_file_name(internal::file_name(s.file), other), ec);
  }
  finished_ = true;
  std::error_code ec;
  std::filesystem::remove(dir_ / kFingerprintFile, ec);
  return text;
}

}  // namespace umbra

namespace umbra {

std::vector<std::string> RunFingerprint::changes_since(const RunFingerprint& earlier) const {
  std::vector<std::string> out;
  if (version != earlier.version) {
    out.push_back("umbra " + earlier.version + " wrote the partial files, this is " + version);
  }
  if (scenario_text != earlier.scenario_text) out.push_back("the scenario text changed since the interrupted run");
  const auto find = [](const std::vector<ScenarioInput>& in, const std::string& key) {
    return std::find_if(in.begin(), in.end(), [&key](const ScenarioInput& i) { return i.key == key; });
  };
  for (const ScenarioInput& now : inputs) {
    const auto then = find(earlier.inputs, now.key);
    if (then == earlier.inputs.end()) {
      out.push_back(now.key + " " + now.name + " was not read by the interrupted run");
    } else if (then->name != now.name) {
      out.push_back(now.key + " names " + now.name + ", the interrupted run's named " + then->name);
    } else if (then->hash != now.hash) {
      out.push_back(now.key + " " + now.name + " changed since the interrupted run");
    }
  }
  for (const ScenarioInput& then : earlier.inputs) {
    if (find(inputs, then.key) == inputs.end()) out.push_back(then.key + " " + then.name + " is no longer read");
  }
  if (method != earlier.method) {
    out.push_back("--method changed from " + std::string(to_string(earlier.method)) + " to " +
                  std::string(to_string(method)));
  }
  if (strings != earlier.strings) {
    out.push_back(strings ? "--strings is given now but was not to the interrupted run"
                          : "--strings was given to the interrupted run but not now");
  }
  if (tables.columns != earlier.tables.columns) {
    out.push_back("--columns changed from '" + join_names(earlier.tables.columns, ",") + "' to '" +
                  join_names(tables.columns, ",") + "'");
  }
  if (tables.format != earlier.tables.format) {
    out.push_back("--format changed from " + std::string(to_string(earlier.tables.format)) + " to " +
                  std::string(to_string(tables.format)));
  }
  return out;
}

std::string RunFingerprint::json() const { return fingerprint_json(*this).dump(); }

RunFingerprint run_fingerprint(const Scenario& scenario, SolverMethod method, bool strings, TableOptions tables) {
  RunFingerprint f;
  f.version = UMBRA_VERSION;  // umbra/version.hpp: the one version string
  f.scenario_text = internal::hash_text(scenario.text_hash);
  f.inputs = scenario.inputs;
  f.method = method;
  f.strings = strings;
  f.tables = std::move(tables);
  return f;
}

std::string table_file_name(const std::string& csv_name, TableFormat format) {
  if (format == TableFormat::csv) return csv_name;
  return std::filesystem::path(csv_name).replace_extension(".nc").string();
}

void check_table_options(const Scenario& scenario, const TableOptions& tables, bool strings) {
  if (tables.columns.empty()) return;
  std::vector<RowFile> files{RowFile::series, RowFile::faces};
  if (writes_srp(scenario)) files.push_back(RowFile::srp);
  if (strings) files.push_back(RowFile::strings);
  if (writes_power_budget(scenario)) files.push_back(RowFile::power_budget);
  for (const std::string& entry : tables.columns) {
    const std::string_view name = internal::column_name(entry);
    bool found = false;
    for (RowFile file : files) {
      for (const internal::ColumnInfo& c : internal::columns_of(file, scenario)) found = found || c.name == name;
    }
    if (found) continue;
    std::string valid;
    for (RowFile file : files) {
      std::vector<std::string> names;
      for (const internal::ColumnInfo& c : internal::columns_of(file, scenario)) names.push_back(c.name);
      valid += std::string(valid.empty() ? "" : "; ") + internal::file_name(file) + ": " + join_names(names);
    }
    throw InputError(scenario.source, "--columns",
                     "no table of this run has a column '" + std::string(name) + "' (the columns are " + valid +
                         "; '+name' adds a column to the default ones)");
  }
}

}  // namespace umbra
