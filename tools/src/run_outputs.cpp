#include "umbra/tools/run_outputs.hpp"

#include "umbra/model/error.hpp"
#include "umbra/flight/orbit.hpp"
#include "umbra/tools/mask_writer.hpp"

#include <nlohmann/json.hpp>

#include <charconv>
#include <cstdio>
#include <string_view>
#include <system_error>
#include <cmath>
#include <cstdlib>
#include <fstream>

namespace umbra {

namespace {

// Parts with more distinct face orientations than this (curved CAD surfaces) are left out of
// faces.csv: a row per triangle per step would swamp the file and say little.
constexpr int kMaxFaceGroupsPerPart = 64;

constexpr const char* kSeriesHeader =
    "time_utc,t_s,spacecraft,panel,sunlit_fraction,sun_gcrf_x,sun_gcrf_y,sun_gcrf_z,"
    "sc_gcrf_x_m,sc_gcrf_y_m,sc_gcrf_z_m,sun_body_x,sun_body_y,sun_body_z,"
    "sun_panel_incidence_deg,hinge_deg,hinge2_deg,shadow_area_m2,lit_area_m2,lit_fraction,"
    "irradiance_w_m2,power_w,power_ideal_w\n";
constexpr const char* kFacesHeader = "time_utc,t_s,spacecraft,face,area_m2,sun_incidence_deg\n";
constexpr const char* kFingerprintFile = ".umbra-run";

double deg(double rad) { return rad * kRadToDeg; }

// One CSV line, its numbers written by std::to_chars with a precision, which the standard
// specifies as printf's %.<p>g / %.<p>f: the same bytes as the snprintf this replaces, 5-10x
// faster. Formatting with snprintf was 60 % of a year-long run (perf: __printf_fp_l, hack_digit,
// __mpn_divrem), more than solving the year with the projection solver.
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
  CsvLine& general(double v, int precision) { return number(v, std::chars_format::general, precision); }
  CsvLine& fixed(double v, int precision) { return number(v, std::chars_format::fixed, precision); }
  CsvLine& integer(size_t v) {
    separator();
    char buf[24];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    text_.append(buf, r.ptr);
    return *this;
  }
  /// The line without its newline (for parsing it back) and with it (for the file).
  std::string_view fields() const { return text_; }
  void write_to(std::FILE* file) {
    text_.push_back('\n');
    std::fwrite(text_.data(), 1, text_.size(), file);
    text_.pop_back();
  }

 private:
  void separator() {
    if (!first_) text_.push_back(',');
    first_ = false;
  }
  CsvLine& number(double v, std::chars_format format, int precision) {
    separator();
    char buf[352];  // %.12f of the largest double is 309 digits + 13
    const auto r = std::to_chars(buf, buf + sizeof buf, v, format, precision);
    UMBRA_CHECK(r.ec == std::errc());
    text_.append(buf, r.ptr);
    return *this;
  }
  std::string text_;
  bool first_ = true;
};

std::filesystem::path partial(const std::filesystem::path& file) { return file.string() + ".partial"; }

// Splits a CSV line (no quoting: names are restricted to [A-Za-z0-9_.-]) into its fields.
std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  size_t start = 0;
  for (size_t i = 0; i <= line.size(); ++i) {
    if (i == line.size() || line[i] == ',') {
      out.push_back(line.substr(start, i - start));
      start = i + 1;
    }
  }
  return out;
}

double number(std::string_view field) {
  // strtod, not from_chars: it reads the same text printf wrote, including "inf" if it ever did.
  const std::string text(field);
  return std::strtod(text.c_str(), nullptr);
}

}  // namespace

// One timeseries row as printed: the totals are built from these values only.
struct RunWriter::Row {
  long long step = 0;
  size_t sc = 0;
  size_t panel = 0;
  std::string utc;
  double t_s = 0;
  double sunlit = 0;
  double incidence_deg = 0;
  double lit_area = 0;
  double lit_fraction = 0;
  double irradiance = 0;
  bool has_power = false;  // the panel has an electrical layout (power fields not empty)
  double power = 0;
  double power_ideal = 0;

  static Row parse(std::string_view line, size_t sc, size_t panel, double step_s) {
    const auto f = split(line);
    UMBRA_CHECK_OP(f.size(), ==, size_t{23});
    Row r;
    r.sc = sc;
    r.panel = panel;
    r.utc = std::string(f[0]);
    r.t_s = number(f[1]);
    r.step = std::llround(r.t_s / step_s);
    r.sunlit = number(f[4]);
    r.incidence_deg = number(f[14]);
    r.lit_area = number(f[18]);
    r.lit_fraction = number(f[19]);
    r.irradiance = number(f[20]);
    r.has_power = !f[21].empty();
    if (r.has_power) {
      r.power = number(f[21]);
      r.power_ideal = number(f[22]);
    }
    return r;
  }
};

struct RunWriter::PanelTotals {
  double lit_fraction_sum = 0;     // over all steps
  double min_lit_fraction = 1;
  double lit_time_s = 0;           // time with some light on the panel
  double energy_J = 0;             // incident on the lit area
  double unshadowed_energy_J = 0;  // what the whole panel would get without self-shadow
  bool has_power = false;
  double electrical_energy_J = 0;  // delivered at the operating point (power.hpp)
  double ideal_electrical_energy_J = 0;  // the same with the lit area spread evenly (no mismatch)
};

struct RunWriter::SpacecraftTotals {
  std::vector<PanelTotals> panels;
  double sunlit_time_s = 0;
  long long steps = 0;
  nlohmann::json eclipses = nlohmann::json::array();
  bool in_eclipse = false;
  std::string entry_utc;
  double entry_t_s = 0;
  double min_sunlit = 1;
  double last_t_s = 0;
};

RunWriter::RunWriter(const Scenario& scenario, const std::filesystem::path& dir, const std::string& fingerprint,
                     bool resume)
    : scenario_(scenario), dir_(dir), fingerprint_(fingerprint) {
  for (const SpacecraftConfig& sc : scenario.spacecraft) {
    groups_.push_back(face_groups(sc.spacecraft, kMaxFaceGroupsPerPart));
    rows_per_step_ += sc.spacecraft.panels.size();
    face_rows_per_step_ += groups_.back().size();
    SpacecraftTotals t;
    t.panels.resize(sc.spacecraft.panels.size());
    totals_.push_back(std::move(t));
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

void RunWriter::resume_from_partial() {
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
        const Row row = Row::parse(text, sc, p, scenario_.step_s);
        if (row.step != k) throw InputError(series_file.string(), "line " + std::to_string(line), "rows are not in step order");
        accumulate(row);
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

RunWriter::~RunWriter() {
  if (series_) std::fclose(series_);
  if (faces_) std::fclose(faces_);
  if (strings_) std::fclose(strings_);
}

void RunWriter::write(size_t sc_index, const StepState& st, const Illumination& result) {
  const SpacecraftConfig& sc = scenario_.spacecraft[sc_index];
  const std::string utc = st.t.iso8601_utc(3);
  const Vec3& sb = st.body.sun_body;
  const double flux = solar_flux_w_m2(st);
  CsvLine line;
  for (size_t i = 0; i < result.panels.size(); ++i) {
    const PanelIllumination& p = result.panels[i];
    const double irradiance = flux * std::max(0.0, std::cos(p.incidence_rad)) * st.body.sunlit_fraction;
    line.clear();
    line.text(utc).fixed(st.t_s, 3).text(sc.name).text(p.name).general(st.body.sunlit_fraction, 9);
    for (int k = 0; k < 3; ++k) line.general(st.sun_gcrf[k], 12);
    for (int k = 0; k < 3; ++k) line.fixed(st.sc_gcrf.r_m[k], 6);
    for (int k = 0; k < 3; ++k) line.general(sb[k], 12);
    line.general(deg(p.incidence_rad), 9).general(deg(st.hinges[i].angle_rad), 9).general(deg(st.hinges[i].angle2_rad), 9);
    line.general(p.shadow_area_m2, 9).general(p.lit_area_m2, 9).general(p.lit_fraction, 9).general(irradiance, 9);
    const bool has_power = i < st.power.size() && st.power[i] && i < st.power_ideal.size() && st.power_ideal[i];
    if (has_power) {
      const PanelPower& pw = *st.power[i];
      line.general(pw.power_w, 9).general(st.power_ideal[i]->power_w, 9);
      if (strings_) {
        CsvLine row;
        for (size_t k = 0; k < pw.strings.size(); ++k) {
          row.clear();
          row.text(utc).fixed(st.t_s, 3).text(sc.name).text(p.name).integer(k);
          row.general(pw.strings[k].voltage_v, 9).general(pw.strings[k].current_a, 9).general(pw.strings[k].power_w, 9);
          row.write_to(strings_);
        }
      }
    } else {
      line.text("").text("");  // a panel without an electrical layout: empty power fields
    }
    line.write_to(series_);
    accumulate(Row::parse(line.fields(), sc_index, i, scenario_.step_s));
  }
  for (const FaceGroup& g : groups_[sc_index]) {
    line.clear();
    line.text(utc).fixed(st.t_s, 3).text(sc.name).text(g.name).general(g.area_m2, 9);
    line.general(deg(angle_between(g.normal_body, sb)), 9);
    line.write_to(faces_);
  }
}

void RunWriter::accumulate(const Row& r) {
  // Trapezoid weights: the run's ends stand for half a step each.
  const long long last = scenario_.step_count() - 1;
  const double dt = last == 0 ? 0.0 : (r.step == 0 || r.step == last ? 0.5 : 1.0) * scenario_.step_s;
  SpacecraftTotals& tot = totals_[r.sc];
  const double area = scenario_.spacecraft[r.sc].spacecraft.panels[r.panel].area_m2();
  // irradiance = flux * cos(incidence) * sunlit fraction, so flux * cos = irradiance / sunlit.
  const double flux_cos = r.sunlit > 0 ? r.irradiance / r.sunlit : 0.0;

  PanelTotals& pt = tot.panels[r.panel];
  pt.lit_fraction_sum += r.lit_fraction;
  pt.min_lit_fraction = std::min(pt.min_lit_fraction, r.lit_fraction);
  if (r.lit_area > 0) pt.lit_time_s += dt;
  pt.energy_J += flux_cos * r.lit_area * dt;
  pt.unshadowed_energy_J += r.irradiance * area * dt;
  if (r.has_power) {
    pt.has_power = true;
    pt.electrical_energy_J += r.power * dt;
    pt.ideal_electrical_energy_J += r.power_ideal * dt;
  }
  const double shadow = 1.0 - r.lit_fraction;
  if (r.sunlit >= 1.0 && r.incidence_deg < 90.0 && shadow > worst_.shadow_fraction) {
    worst_ = {r.step, r.sc, r.panel, shadow};
  }
  if (r.panel != 0) return;

  // Per spacecraft, once a step. Eclipse intervals, to the step: an interval runs from the first
  // step with any of the solar disk hidden to the first step after it with the whole disk back.
  ++tot.steps;
  tot.sunlit_time_s += dt * r.sunlit;
  const bool eclipsed = r.sunlit < 1.0;
  if (eclipsed && !tot.in_eclipse) {
    tot.in_eclipse = true;
    tot.entry_utc = r.utc;
    tot.entry_t_s = r.t_s;
    tot.min_sunlit = 1;
  }
  if (eclipsed) tot.min_sunlit = std::min(tot.min_sunlit, r.sunlit);
  if (!eclipsed && tot.in_eclipse) close_eclipse(tot, r.utc.c_str(), r.t_s);
  tot.last_t_s = r.t_s;
}

void RunWriter::close_eclipse(SpacecraftTotals& tot, const char* exit_utc, double exit_t_s) {
  tot.in_eclipse = false;
  tot.eclipses.push_back({{"entry_utc", tot.entry_utc},
                          {"exit_utc", exit_utc ? nlohmann::json(exit_utc) : nlohmann::json(nullptr)},
                          {"duration_s", exit_t_s - tot.entry_t_s},
                          {"umbra", tot.min_sunlit <= 0.0},
                          {"min_sunlit_fraction", tot.min_sunlit}});
}

nlohmann::json RunWriter::power_summary(const PanelTotals& pt, const SpacecraftConfig& cfg) const {
  // Energy per day and per orbit: the run's energy scaled to those spans (the run's mean power
  // times the span), so a run of a few orbits or days reads directly.
  const double span_s = scenario_.duration_s;
  const double wh = pt.electrical_energy_J / 3600.0, ideal_wh = pt.ideal_electrical_energy_J / 3600.0;
  const double period_s = cfg.orbit ? 2.0 * std::acos(-1.0) * std::sqrt(std::pow(cfg.orbit->a_m, 3) / kEarthMu_m3s2) : 0.0;
  nlohmann::json j = {
      {"energy_Wh", wh},
      {"ideal_energy_Wh", ideal_wh},
      {"mismatch_loss_fraction", ideal_wh > 0 ? 1.0 - wh / ideal_wh : 0.0},
      {"mean_power_w", span_s > 0 ? nlohmann::json(pt.electrical_energy_J / span_s) : nlohmann::json(nullptr)},
      {"energy_per_day_Wh", span_s > 0 ? nlohmann::json(wh * 86400.0 / span_s) : nlohmann::json(nullptr)},
      {"orbit_period_s", period_s > 0 ? nlohmann::json(period_s) : nlohmann::json(nullptr)},
      {"energy_per_orbit_Wh", span_s > 0 && period_s > 0 ? nlohmann::json(wh * period_s / span_s) : nlohmann::json(nullptr)},
  };
  return j;
}

void RunWriter::write_strings_csv() {
  const auto file = dir_ / "strings.csv";
  strings_ = std::fopen(file.string().c_str(), "w");
  if (!strings_) throw OutputError(file.string() + ": cannot create file");
  std::fputs("time_utc,t_s,spacecraft,panel,string,voltage_v,current_a,power_w\n", strings_);
}

void RunWriter::flush() {
  if (strings_) std::fflush(strings_);
  if (series_) std::fflush(series_);
  if (faces_) std::fflush(faces_);
}

nlohmann::json RunWriter::finish(const nlohmann::json& extra) {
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

  nlohmann::json spacecraft = nlohmann::json::array();
  for (size_t s = 0; s < scenario_.spacecraft.size(); ++s) {
    SpacecraftTotals& tot = totals_[s];
    // Still in shadow when the run ends: the interval has an entry but no exit.
    if (tot.in_eclipse) close_eclipse(tot, nullptr, tot.last_t_s);
    nlohmann::json panels = nlohmann::json::array();
    const auto& cfg = scenario_.spacecraft[s];
    for (size_t i = 0; i < tot.panels.size(); ++i) {
      const PanelTotals& pt = tot.panels[i];
      panels.push_back({
          {"name", cfg.spacecraft.panels[i].name},
          {"mean_lit_fraction", tot.steps ? pt.lit_fraction_sum / static_cast<double>(tot.steps) : 0.0},
          {"min_lit_fraction", pt.min_lit_fraction},
          {"lit_time_s", pt.lit_time_s},
          {"incident_energy_Wh", pt.energy_J / 3600.0},
          {"unshadowed_energy_Wh", pt.unshadowed_energy_J / 3600.0},
          // Energy-weighted lit fraction: the share of the light reaching the panel's plane that
          // self-shadow lets through to the cells.
          {"energy_weighted_lit_fraction", pt.unshadowed_energy_J > 0 ? pt.energy_J / pt.unshadowed_energy_J : 0.0},
      });
      if (pt.has_power) panels.back()["power"] = power_summary(pt, cfg);
    }
    spacecraft.push_back({{"name", cfg.name},
                          {"steps", tot.steps},
                          {"sunlit_time_s", tot.sunlit_time_s},
                          {"eclipse_intervals", tot.eclipses},
                          {"panels", std::move(panels)}});
  }
  nlohmann::json summary = {
      {"scenario", scenario_.name},
      {"epoch_utc", scenario_.epoch ? nlohmann::json(scenario_.epoch->iso8601_utc(3)) : nlohmann::json(nullptr)},
      {"duration_s", scenario_.duration_s},
      {"step_s", scenario_.step_s},
      {"steps", scenario_.step_count()},
      {"sun_model", scenario_.sun.model},
      {"solar_flux_1au_W_m2", kSolarFluxAt1Au_W_m2},
      {"spacecraft", std::move(spacecraft)},
  };
  summary.update(extra);
  const auto file = dir_ / "summary.json";
  const auto tmp = dir_ / "summary.json.partial";
  {
    std::ofstream out(tmp);
    out << summary.dump(2) << "\n";
    if (!out) throw OutputError(file.string() + ": cannot write");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) throw OutputError(file.string() + ": " + ec.message());
  std::filesystem::remove(dir_ / kFingerprintFile, ec);
  return summary;
}

}  // namespace umbra
