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

// Parts with more distinct face orientations than this (curved CAD surfaces) are left out of
// faces.csv: a row per triangle per step would swamp the file and say little.
constexpr int kMaxFaceGroupsPerPart = 64;
constexpr const char* kFingerprintFile = ".umbra-run";

double deg(double rad) { return rad * kRadToDeg; }

std::filesystem::path partial(const std::filesystem::path& file) { return file.string() + ".partial"; }

}  // namespace

void StepRows::clear() {
  series.clear();
  faces.clear();
  strings.clear();
  series_end.clear();
  faces_end.clear();
  strings_end.clear();
}

RowPrinter::RowPrinter(const Scenario& scenario, bool strings) : scenario_(scenario), strings_(strings) {
  for (const SpacecraftConfig& sc : scenario.spacecraft)
    groups_.push_back(face_groups(sc.spacecraft, kMaxFaceGroupsPerPart));
}

void RowPrinter::write(size_t sc_index, const StepState& st, const Illumination& result) {
  const SpacecraftConfig& sc = scenario_.spacecraft[sc_index];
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
  const Vec3& sb = st.body.sun_body;
  for (const FaceGroup& g : groups_[sc_index]) {
    line.clear();
    line.text(utc).fixed(st.t_s, 3).text(sc.name).text(g.name).general(g.area_m2, 9);
    line.general(deg(angle_between(g.normal_body, sb)), 9);
    add(rows_.faces);
  }
  rows_.series_end.push_back(rows_.series.size());
  rows_.faces_end.push_back(rows_.faces.size());
  rows_.strings_end.push_back(rows_.strings.size());
}

RunFiles::RunFiles(const Scenario& scenario, const std::filesystem::path& dir, const std::string& fingerprint,
                   bool resume)
    : scenario_(scenario), dir_(dir), fingerprint_(fingerprint), printer_(scenario, false), summary_(scenario) {
  for (const SpacecraftConfig& sc : scenario.spacecraft) {
    rows_per_step_ += sc.spacecraft.panels.size();
    face_rows_per_step_ += face_groups(sc.spacecraft, kMaxFaceGroupsPerPart).size();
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
  series_ = std::fopen(partial(dir / "timeseries.csv").string().c_str(), "w");
  faces_ = std::fopen(partial(dir / "faces.csv").string().c_str(), "w");
  if (!series_ || !faces_) throw OutputError(dir.string() + ": cannot create the output files");
  std::fputs(kSeriesHeader, series_);
  std::fputs(kFacesHeader, faces_);
}

void RunFiles::resume_from_partial() {
  const std::string where = dir_.string();
  const auto series_file = partial(dir_ / "timeseries.csv");
  const auto faces_file = partial(dir_ / "faces.csv");
  if (!std::filesystem::exists(series_file) || !std::filesystem::exists(faces_file)) {
    throw InputError(where, "--resume",
                     std::filesystem::exists(dir_ / "timeseries.csv") ? "the run there is already complete"
                                                                      : "no interrupted run to resume there");
  }
  std::ifstream fp(dir_ / kFingerprintFile);
  std::string stored;
  std::getline(fp, stored);
  if (stored != fingerprint_) {
    throw InputError(where, "--resume", "the interrupted run there used another scenario or other settings");
  }

  // Both files are streamed twice (count the complete rows, then re-read that many), so resuming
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
  long long complete = static_cast<long long>(count_lines(series_file, kSeriesHeader) / rows_per_step_);
  if (face_rows_per_step_ > 0) {
    complete = std::min(complete, static_cast<long long>(count_lines(faces_file, kFacesHeader) / face_rows_per_step_));
  }
  complete = std::min(complete, scenario_.step_count());

  std::ifstream series_in;
  std::uintmax_t series_end = open_after_header(series_file, kSeriesHeader, series_in);
  std::string text;
  size_t line = 1;
  for (long long k = 0; k < complete; ++k) {
    for (size_t sc = 0; sc < scenario_.spacecraft.size(); ++sc) {
      for (size_t p = 0; p < scenario_.spacecraft[sc].spacecraft.panels.size(); ++p) {
        std::getline(series_in, text);
        ++line;
        series_end += text.size() + 1;
        const TimeseriesRow row = internal::parse_series_row(text, sc, p, scenario_.step_s);
        if (row.step != k)
          throw InputError(series_file.string(), "line " + std::to_string(line), "rows are not in step order");
        summary_.add(row);
      }
    }
  }
  std::ifstream faces_in;
  std::uintmax_t faces_end = open_after_header(faces_file, kFacesHeader, faces_in);
  for (size_t r = 0; r < static_cast<size_t>(complete) * face_rows_per_step_ && std::getline(faces_in, text); ++r) {
    faces_end += text.size() + 1;
  }
  series_in.close();
  faces_in.close();
  std::filesystem::resize_file(series_file, series_end);
  std::filesystem::resize_file(faces_file, faces_end);
  series_ = std::fopen(series_file.string().c_str(), "a");
  faces_ = std::fopen(faces_file.string().c_str(), "a");
  if (!series_ || !faces_) throw OutputError(where + ": cannot reopen the partial files");
  resume_step_ = complete;
}

RunFiles::~RunFiles() {
  if (series_) std::fclose(series_);
  if (faces_) std::fclose(faces_);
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
  std::fwrite(series.data(), 1, series.size(), series_);
  const std::string_view faces = slice(rows.faces, rows.faces_end);
  std::fwrite(faces.data(), 1, faces.size(), faces_);
  if (strings_) {
    const std::string_view strings = slice(rows.strings, rows.strings_end);
    std::fwrite(strings.data(), 1, strings.size(), strings_);
  }
  // The totals are read back from the lines as printed, as a resumed run reads them.
  size_t panel = 0;
  for (size_t begin = 0; begin < series.size(); ++panel) {
    const size_t end = series.find('\n', begin);
    summary_.add(internal::parse_series_row(series.substr(begin, end - begin), sc_index, panel, scenario_.step_s));
    begin = end + 1;
  }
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
  if (series_) std::fflush(series_);
  if (faces_) std::fflush(faces_);
}

std::string RunFiles::finish(const RunInfo& info) {
  for (std::FILE** f : {&series_, &faces_}) {
    const bool failed = std::fflush(*f) != 0 || std::ferror(*f);
    std::fclose(*f);
    *f = nullptr;
    if (failed) throw OutputError(dir_.string() + ": writing the time series failed (disk full?)");
  }
  if (strings_) {
    const bool failed = std::fflush(strings_) != 0 || std::ferror(strings_);
    std::fclose(strings_);
    strings_ = nullptr;
    if (failed) throw OutputError((dir_ / "strings.csv").string() + ": write failed (disk full?)");
  }
  for (const char* name : {"timeseries.csv", "faces.csv"}) {
    std::error_code ec;
    std::filesystem::rename(partial(dir_ / name), dir_ / name, ec);
    if (ec) throw OutputError((dir_ / name).string() + ": " + ec.message());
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
      "\nmethod=" + std::string(to_string(method)) + "\nk=" + std::to_string(scenario.solver.samples_per_cell);
  uint64_t h = scenario.text_hash;  // FNV-1a is a stream: the text's state, continued with the settings
  for (unsigned char c : settings) h = (h ^ c) * 1099511628211ULL;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

}  // namespace umbra
