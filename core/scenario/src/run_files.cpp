#include "umbra/scenario/run_files.hpp"

#include "internal/timeseries_csv.hpp"
#include "umbra/model/error.hpp"

#include <cstdio>
#include <fstream>
#include <string_view>
#include <system_error>

namespace umbra {

namespace {

using internal::CsvLine;
using internal::kFacesHeader;
using internal::kSeriesHeader;
using internal::kSrpHeader;

constexpr const char* kFingerprintFile = ".umbra-run";

std::filesystem::path partial(const std::filesystem::path& file) { return file.string() + ".partial"; }

}  // namespace

void StepRows::clear() {
  series.clear();
  faces.clear();
  srp.clear();
  strings.clear();
  series_end.clear();
  faces_end.clear();
  srp_end.clear();
  strings_end.clear();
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
  const SpacecraftConfig& sc = scenario_.spacecraft[sc_index];
  const std::vector<Receiver>& receivers = receivers_[sc_index];
  UMBRA_CHECK_OP(result.faces.size(), ==, receivers.size());
  // A fixed Sun has no time: time_utc stays empty rather than an invented J2000.
  const std::string utc = scenario_.sun.fixed() ? std::string() : st.t.iso8601_utc(3);
  CsvLine line;
  const auto add = [&line](std::string& text) {
    text.append(line.fields());
    text.push_back('\n');
  };
  for (size_t i = 0; i < result.panels.size(); ++i) {
    const PanelIllumination& p = result.panels[i];
    internal::format_series_row(line, utc, st, sc.name, i, p);
    add(rows_.series);
    const bool has_power = i < st.power.size() && st.power[i] && i < st.power_ideal.size() && st.power_ideal[i];
    if (has_power && strings_) {
      const PanelPower& pw = *st.power[i];
      for (size_t k = 0; k < pw.strings.size(); ++k) {
        line.clear();
        line.text(utc).fixed(st.t_s, 3).text(sc.name).text(p.name).integer(k);
        line.general(pw.strings[k].voltage_v, 9).general(pw.strings[k].current_a, 9).general(pw.strings[k].power_w, 9);
        add(rows_.strings);
      }
    }
  }
  // faces.csv: the body's receivers; the panels' sides are in timeseries.csv (front) and srp.csv.
  for (size_t r = 0; r < receivers.size(); ++r) {
    if (receivers[r].kind != ReceiverKind::body_face) continue;
    internal::format_face_row(line, utc, st, sc.name, result.faces[r], receivers[r].optical);
    add(rows_.faces);
  }
  if (const auto srp = step_srp(scenario_, sc, receivers, st, result)) {
    internal::format_srp_row(line, utc, st, sc.name, *srp);
    add(rows_.srp);
  }
  rows_.series_end.push_back(rows_.series.size());
  rows_.faces_end.push_back(rows_.faces.size());
  rows_.srp_end.push_back(rows_.srp.size());
  rows_.strings_end.push_back(rows_.strings.size());
}

WorstStep worst_step_of_run(const Scenario& scenario, const std::filesystem::path& dir) {
  const auto file = dir / "timeseries.csv";
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), "", "no complete run there (umbra run writes it)");
  std::string line;
  if (!std::getline(in, line) || line + "\n" != internal::kSeriesHeader)
    throw InputError(file.string(), "line 1", "not written by this version of umbra");
  RunSummary summary(scenario);
  size_t number = 1;
  for (long long k = 0; k < scenario.step_count(); ++k) {
    for (size_t sc = 0; sc < scenario.spacecraft.size(); ++sc) {
      for (size_t i = 0; i < scenario.spacecraft[sc].spacecraft.panels.size(); ++i) {
        ++number;
        if (!std::getline(in, line) || in.eof())
          throw InputError(file.string(), "line " + std::to_string(number), "the run has fewer rows than its scenario");
        const TimeseriesRow row = internal::parse_series_row(line, sc, i, scenario.step_s);
        if (row.step != k)
          throw InputError(file.string(), "line " + std::to_string(number), "not a run of this scenario");
        summary.add(row);
      }
    }
  }
  return summary.worst();
}

RunFiles::RunFiles(const Scenario& scenario, const std::filesystem::path& dir, const std::string& fingerprint,
                   bool resume)
    : scenario_(scenario), dir_(dir), fingerprint_(fingerprint), printer_(scenario, false), summary_(scenario) {
  streams_.push_back({"timeseries.csv", kSeriesHeader});
  streams_.push_back({"faces.csv", kFacesHeader});
  if (writes_srp(scenario)) streams_.push_back({"srp.csv", kSrpHeader});
  for (const SpacecraftConfig& sc : scenario.spacecraft) {
    size_t faces = 0;
    for (const Receiver& r : make_receivers(sc.spacecraft)) faces += r.kind == ReceiverKind::body_face;
    face_rows_.push_back(faces);
    streams_[0].rows_per_step += sc.spacecraft.panels.size();
    streams_[1].rows_per_step += faces;
    if (streams_.size() > 2 && sc.spacecraft.srp) ++streams_[2].rows_per_step;
  }
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw OutputError(dir.string() + ": cannot create folder: " + ec.message());

  if (resume) {
    resume_from_partial();
    return;
  }
  {
    std::ofstream f(dir / kFingerprintFile);
    f << fingerprint_ << "\n";
    if (!f) throw OutputError((dir / kFingerprintFile).string() + ": cannot write");
  }
  for (Stream& s : streams_) {
    s.file = std::fopen(partial(dir / s.name).string().c_str(), "w");
    if (!s.file) throw OutputError(dir.string() + ": cannot create the output files");
    std::fputs(s.header, s.file);
  }
}

void RunFiles::resume_from_partial() {
  const std::string where = dir_.string();
  for (const Stream& s : streams_) {
    if (!std::filesystem::exists(partial(dir_ / s.name))) {
      throw InputError(where, "--resume",
                       std::filesystem::exists(dir_ / "timeseries.csv") ? "the run there is already complete"
                                                                        : "no interrupted run to resume there");
    }
  }
  std::ifstream fp(dir_ / kFingerprintFile);
  std::string stored;
  std::getline(fp, stored);
  if (stored != fingerprint_) {
    throw InputError(where, "--resume", "the interrupted run there used another scenario or other settings");
  }

  // Every file is streamed twice (count the complete rows, then re-read that many), so resuming
  // a year-long run holds one row at a time, not the file. A killed run may leave half a line:
  // only lines that end in a newline count.
  auto open_after_header = [](const std::filesystem::path& file, const char* header, std::ifstream& in) {
    in.open(file, std::ios::binary);
    std::string line;
    if (!std::getline(in, line) || in.eof()) throw InputError(file.string(), "line 1", "missing header");
    if (line + "\n" != header) throw InputError(file.string(), "line 1", "not written by this version of umbra");
    return static_cast<std::uintmax_t>(line.size() + 1);
  };
  auto count_lines = [&](const std::filesystem::path& file, const char* header) {
    std::ifstream in;
    open_after_header(file, header, in);
    size_t n = 0;
    std::string line;
    while (std::getline(in, line) && !in.eof()) ++n;
    return n;
  };
  long long complete = scenario_.step_count();
  for (const Stream& s : streams_) {
    if (s.rows_per_step == 0) continue;
    complete = std::min(complete,
                        static_cast<long long>(count_lines(partial(dir_ / s.name), s.header) / s.rows_per_step));
  }

  // The totals are rebuilt from the rows kept, read back as RunFiles::append reads them; each file
  // is then cut after its last complete step and reopened to append.
  const size_t n_sc = scenario_.spacecraft.size();
  for (size_t f = 0; f < streams_.size(); ++f) {
    Stream& s = streams_[f];
    const auto file = partial(dir_ / s.name);
    std::ifstream in;
    std::uintmax_t end = open_after_header(file, s.header, in);
    std::string text;
    size_t line = 1;
    for (long long k = 0; k < complete; ++k) {
      for (size_t sc = 0; sc < n_sc; ++sc) {
        const Spacecraft& craft = scenario_.spacecraft[sc].spacecraft;
        size_t rows = 0;
        if (f == 0) rows = craft.panels.size();
        if (f == 1) rows = face_rows_[sc];
        if (f == 2) rows = craft.srp ? 1 : 0;
        for (size_t i = 0; i < rows; ++i) {
          std::getline(in, text);
          ++line;
          end += text.size() + 1;
          long long step = 0;
          if (f == 0) {
            const TimeseriesRow row = internal::parse_series_row(text, sc, i, scenario_.step_s);
            step = row.step;
            summary_.add(row);
          } else if (f == 1) {
            const FaceRow row = internal::parse_face_row(text, sc, i, scenario_.step_s);
            step = row.step;
            summary_.add(row);
          } else {
            const SrpRow row = internal::parse_srp_row(text, sc, scenario_.step_s);
            step = row.step;
            summary_.add(row);
          }
          if (step != k) throw InputError(file.string(), "line " + std::to_string(line), "rows are not in step order");
        }
      }
    }
    in.close();
    std::filesystem::resize_file(file, end);
    s.file = std::fopen(file.string().c_str(), "a");
    if (!s.file) throw OutputError(where + ": cannot reopen the partial files");
  }
  resume_step_ = complete;
}

RunFiles::~RunFiles() {
  for (Stream& s : streams_) {
    if (s.file) std::fclose(s.file);
  }
  if (strings_) std::fclose(strings_);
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
  const std::string_view series = slice(rows.series, rows.series_end);
  const std::string_view faces = slice(rows.faces, rows.faces_end);
  const std::string_view srp = slice(rows.srp, rows.srp_end);
  std::fwrite(series.data(), 1, series.size(), streams_[0].file);
  std::fwrite(faces.data(), 1, faces.size(), streams_[1].file);
  if (streams_.size() > 2) std::fwrite(srp.data(), 1, srp.size(), streams_[2].file);
  if (strings_) {
    const std::string_view strings = slice(rows.strings, rows.strings_end);
    std::fwrite(strings.data(), 1, strings.size(), strings_);
  }
  // The totals are read back from the lines as printed, as a resumed run reads them.
  const auto each_line = [](std::string_view text, const auto& use) {
    size_t index = 0;
    for (size_t begin = 0; begin < text.size(); ++index) {
      const size_t end = text.find('\n', begin);
      use(text.substr(begin, end - begin), index);
      begin = end + 1;
    }
  };
  each_line(series, [&](std::string_view line, size_t i) {
    summary_.add(internal::parse_series_row(line, sc_index, i, scenario_.step_s));
  });
  each_line(faces, [&](std::string_view line, size_t i) {
    summary_.add(internal::parse_face_row(line, sc_index, i, scenario_.step_s));
  });
  each_line(srp, [&](std::string_view line, size_t) {
    summary_.add(internal::parse_srp_row(line, sc_index, scenario_.step_s));
  });
}

void RunFiles::write_strings_csv() {
  const auto file = dir_ / "strings.csv";
  strings_ = std::fopen(file.string().c_str(), "w");
  if (!strings_) throw OutputError(file.string() + ": cannot create file");
  printer_.print_strings(true);
  std::fputs("time_utc,t_s,spacecraft,panel,string,voltage_v,current_a,power_w\n", strings_);
}

void RunFiles::flush() {
  if (strings_) std::fflush(strings_);
  for (Stream& s : streams_) {
    if (s.file) std::fflush(s.file);
  }
}

std::string RunFiles::finish(const RunInfo& info) {
  for (Stream& s : streams_) {
    const bool failed = std::fflush(s.file) != 0 || std::ferror(s.file);
    std::fclose(s.file);
    s.file = nullptr;
    if (failed) throw OutputError(dir_.string() + ": writing the time series failed (disk full?)");
  }
  if (strings_) {
    const bool failed = std::fflush(strings_) != 0 || std::ferror(strings_);
    std::fclose(strings_);
    strings_ = nullptr;
    if (failed) throw OutputError((dir_ / "strings.csv").string() + ": write failed (disk full?)");
  }
  for (const Stream& s : streams_) {
    std::error_code ec;
    std::filesystem::rename(partial(dir_ / s.name), dir_ / s.name, ec);
    if (ec) throw OutputError((dir_ / s.name).string() + ": " + ec.message());
  }

  const std::string text = summary_.json(info);
  const auto file = dir_ / "summary.json";
  const auto tmp = dir_ / "summary.json.partial";
  {
    std::ofstream out(tmp);
    out << text;
    if (!out) throw OutputError(file.string() + ": cannot write");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) throw OutputError(file.string() + ": " + ec.message());
  std::filesystem::remove(dir_ / kFingerprintFile, ec);
  return text;
}

}  // namespace umbra

namespace umbra {

std::string run_fingerprint(const Scenario& scenario, SolverMethod method) {
  const std::string settings =
      "\nmethod=" + std::string(to_string(method)) + "\nk=" + std::to_string(scenario.solver.samples_per_cell) +
      "\nface_samples_per_m2=" + std::to_string(scenario.solver.face_samples_per_m2);
  uint64_t h = scenario.text_hash;  // FNV-1a is a stream: the text's state, continued with the settings
  for (unsigned char c : settings) h = (h ^ c) * 1099511628211ULL;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

}  // namespace umbra
