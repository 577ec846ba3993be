// The run's tables as TableOptions asks for them (issue 28 item 18): --columns cuts every table to
// the named columns, the time and the names kept, each field the whole table's; an unknown name is
// refused naming it and the valid ones; --format netcdf writes NetCDF-4 whose every value is the
// CSV's, read back through the netCDF C API; --resume refuses a changed choice.
#include "umbra/model/error.hpp"
#include "umbra/scenario/run.hpp"

#include <gtest/gtest.h>
#include <netcdf.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "support/compare.hpp"
#include "support/interrupted_run.hpp"
#include "support/temp_dir.hpp"

namespace umbra {
namespace {

namespace fs = std::filesystem;
using Rows = std::vector<std::vector<std::string>>;

// Two spacecraft with different numbers of panels (the NetCDF row dimension is padded), an
// electrical layout on one panel only (empty power fields elsewhere: the fill value), strings
// and an srp block on the first spacecraft only (the second has no srp rows).
const char* kScenario = R"({
  "name": "tables", "epoch": "2026-03-20T00:00:00Z", "duration_s": 5940, "step_s": 20,
  "sun": {"model": "precise"}, "solver": {"method": "projection"},
  "spacecraft": [
    {"name": "a",
     "orbit": {"type": "keplerian", "a_m": 6878137, "e": 0.001, "i_deg": 97.4, "raan_deg": 35, "argp_deg": 0,
               "ta_deg": 0},
     "attitude": {"type": "nadir"},
     "body": [{"type": "box", "name": "bus", "size_m": [1, 1, 1.5], "optical": {"specular": 0.2, "diffuse": 0.3}}],
     "panels": [
       {"name": "wing", "origin_m": [0, 0.55, -0.5], "u": [0, 1, 0], "v": [0, 0, 1], "length_m": 2, "width_m": 1,
        "cells": [8, 4], "optical": {"specular": 0.1, "diffuse": 0.1}, "optical_back": {"specular": 0, "diffuse": 0.5},
        "electrical": {"strings": {"layout": "rows", "cells_per_string": 8}}},
       {"name": "deck", "origin_m": [-0.5, -0.5, 0.76], "u": [1, 0, 0], "v": [0, 1, 0], "length_m": 1, "width_m": 1,
        "cells": [4, 4], "optical": {"specular": 0.1, "diffuse": 0.1},
        "optical_back": {"specular": 0, "diffuse": 0.5}}],
     "srp": {"center_of_mass_m": [0, 0, 0], "mass_kg": 100}},
    {"name": "b",
     "orbit": {"type": "keplerian", "a_m": 7078137, "e": 0, "i_deg": 51.6, "raan_deg": 200, "argp_deg": 0,
               "ta_deg": 90},
     "attitude": {"type": "sun", "axis": [1, 0, 0], "secondary_axis": [0, 0, 1]},
     "body": [{"type": "box", "name": "bus", "size_m": [0.6, 0.6, 0.6]}],
     "panels": [{"name": "deck", "origin_m": [0.35, -1, -0.5], "u": [0, 1, 0], "v": [0, 0, 1], "length_m": 2,
                 "width_m": 1, "cells": [4, 4]}]}]})";

class RunTables : public ::testing::Test {
 protected:
  fs::path dir = test::fresh_temp_dir(std::string("run_tables_") +
                                      ::testing::UnitTest::GetInstance()->current_test_info()->name());
  Scenario scenario = parse_scenario(kScenario, "tables.json", fs::path("."));
  bool strings = true;  // strings.csv too (a scenario with an electrical layout)

  void TearDown() override { fs::remove_all(dir); }

  // `interrupt`: stopped after its first batch.
  RunResult run(const fs::path& out, const TableOptions& tables, bool resume = false, bool interrupt = false) {
    RunRequest request;
    request.strings = strings;
    request.tables = tables;
    return test::run_maybe_interrupted(scenario, out, resume, interrupt, request);
  }
};

Rows read_csv(const fs::path& file) {
  Rows rows;
  std::istringstream in(test::read_file(file));
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string>& fields = rows.emplace_back();
    for (size_t begin = 0;;) {
      const size_t end = std::min(line.find(',', begin), line.size());
      fields.push_back(line.substr(begin, end - begin));
      if (end == line.size()) break;
      begin = end + 1;
    }
  }
  return rows;
}

nlohmann::json summary_without_time(const fs::path& out) {
  nlohmann::json j = nlohmann::json::parse(test::read_file(out / "summary.json"));
  j.erase("run_seconds");
  return j;
}

bool leftovers(const fs::path& out) {
  for (const fs::directory_entry& e : fs::directory_iterator(out)) {
    const std::string name = e.path().filename().string();
    if (name.ends_with(".partial") || name.ends_with(".tmp") || name == ".umbra-run") return true;
  }
  return false;
}

TEST_F(RunTables, ColumnsKeepTheTimeTheNamesAndTheNamedColumnsAsTheWholeTableHasThem) {
  ASSERT_TRUE(run(dir / "whole", {}).complete());
  ASSERT_TRUE(run(dir / "cut", {{"lit_fraction", "power_w", "torque_body_x_Nm"}}).complete());
  const std::map<std::string, std::vector<std::string>> expected = {
      {"timeseries.csv", {"time_utc", "t_s", "spacecraft", "panel", "lit_fraction", "power_w"}},
      {"faces.csv", {"time_utc", "t_s", "spacecraft", "face", "lit_fraction"}},
      {"srp.csv", {"time_utc", "t_s", "spacecraft", "torque_body_x_Nm"}},
      {"strings.csv", {"time_utc", "t_s", "spacecraft", "panel", "string", "power_w"}},  // its own power_w
  };
  for (const auto& [file, header] : expected) {
    const Rows whole = read_csv(dir / "whole" / file), cut = read_csv(dir / "cut" / file);
    ASSERT_EQ(cut.size(), whole.size()) << file;
    EXPECT_EQ(cut[0], header) << file;
    std::vector<size_t> index;
    for (const std::string& name : header)
      index.push_back(std::find(whole[0].begin(), whole[0].end(), name) - whole[0].begin());
    for (size_t r = 1; r < whole.size(); ++r) {
      std::vector<std::string> fields;
      for (size_t i : index) fields.push_back(whole[r][i]);
      ASSERT_EQ(cut[r], fields) << file << " line " << r + 1;
    }
  }
  // The totals are the whole run's: they are read from the whole rows.
  EXPECT_EQ(summary_without_time(dir / "cut"), summary_without_time(dir / "whole"));
  EXPECT_FALSE(leftovers(dir / "cut"));
}

TEST_F(RunTables, AnUnknownColumnIsRefusedByNameWithTheValidOnesBeforeAnythingIsWritten) {
  try {
    run(dir / "bad", {{"lit_fraction", "lit_fractoin"}});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.location(), "--columns");
    const std::string m = e.message();
    EXPECT_NE(m.find("'lit_fractoin'"), std::string::npos) << m;
    EXPECT_NE(m.find("timeseries.csv: time_utc, t_s, spacecraft, panel, sunlit_fraction"), std::string::npos) << m;
    for (const char* other : {"faces.csv: ", "srp.csv: ", "strings.csv: ", "power_w", "torque_body_x_Nm"})
      EXPECT_NE(m.find(other), std::string::npos) << other << " in " << m;
  }
  EXPECT_FALSE(fs::exists(dir / "bad"));
}

// The NetCDF file of one table, read through the C API.
class NcReader {
 public:
  explicit NcReader(const fs::path& file) { EXPECT_EQ(nc_open(file.c_str(), NC_NOWRITE, &id_), NC_NOERR) << file; }
  ~NcReader() { nc_close(id_); }
  NcReader(const NcReader&) = delete;
  NcReader& operator=(const NcReader&) = delete;

  int var(const std::string& name) const {
    int v = -1;
    EXPECT_EQ(nc_inq_varid(id_, name.c_str(), &v), NC_NOERR) << name;
    return v;
  }
  size_t dim(const char* name) const {
    int d = -1;
    size_t n = 0;
    if (nc_inq_dimid(id_, name, &d) != NC_NOERR) return 0;
    nc_inq_dimlen(id_, d, &n);
    return n;
  }
  std::vector<double> doubles(const std::string& name, size_t count) const {
    std::vector<double> v(count);
    EXPECT_EQ(nc_get_var_double(id_, var(name), v.data()), NC_NOERR) << name;
    return v;
  }
  std::vector<std::string> strings(const std::string& name, size_t count) const {
    std::vector<char*> p(count, nullptr);
    EXPECT_EQ(nc_get_var_string(id_, var(name), p.data()), NC_NOERR) << name;
    std::vector<std::string> out(p.begin(), p.end());
    nc_free_string(count, p.data());
    return out;
  }
  std::string text(const std::string& name, const char* attribute) const {
    const int v = name.empty() ? NC_GLOBAL : var(name);
    size_t n = 0;
    if (nc_inq_attlen(id_, v, attribute, &n) != NC_NOERR) return "";
    std::string s(n, '\0');
    nc_get_att_text(id_, v, attribute, s.data());
    return s;
  }
  int id() const { return id_; }

 private:
  int id_ = -1;
};

double number(const std::string& field) {
  if (field.empty()) return std::nan("");
  double v = 0;
  std::from_chars(field.data(), field.data() + field.size(), v);
  return v;
}

TEST_F(RunTables, NetcdfHoldsEveryValueOfTheCsvOverTimeSpacecraftAndRow) {
  ASSERT_TRUE(run(dir / "csv", {}).complete());
  ASSERT_TRUE(run(dir / "nc", {{}, TableFormat::netcdf}).complete());
  EXPECT_EQ(summary_without_time(dir / "nc"), summary_without_time(dir / "csv"));
  EXPECT_FALSE(leftovers(dir / "nc"));
  const size_t steps = static_cast<size_t>(scenario.step_count());
  const std::vector<std::string> crafts = {"a", "b"};
  struct Table {
    const char* csv;
    const char* nc;
    const char* row;                 // the row dimension; none: one row per spacecraft
    std::vector<std::string> texts;  // the text columns after spacecraft: <name>_name over (spacecraft, row)
  };
  for (const Table& t :
       {Table{"timeseries.csv", "timeseries.nc", "panel", {"panel"}}, Table{"faces.csv", "faces.nc", "face", {"face"}},
        Table{"srp.csv", "srp.nc", nullptr, {}}, Table{"strings.csv", "strings.nc", "string", {"panel", "string"}}}) {
    SCOPED_TRACE(t.nc);
    EXPECT_FALSE(fs::exists(dir / "nc" / t.csv));
    const Rows csv = read_csv(dir / "csv" / t.csv);
    const NcReader nc(dir / "nc" / t.nc);
    EXPECT_EQ(nc.text("", "Conventions"), "CF-1.8");
    EXPECT_EQ(nc.dim("time"), steps);
    EXPECT_EQ(nc.dim("spacecraft"), 2u);
    const size_t items = t.row ? nc.dim(t.row) : 1;
    ASSERT_GT(items, 0u);
    EXPECT_EQ(nc.strings("spacecraft", 2), crafts);
    EXPECT_EQ(nc.text("time", "units"), "seconds since 2026-03-20T00:00:00.000Z");
    const std::vector<double> time = nc.doubles("time", steps);
    const std::vector<std::string>& header = csv[0];
    const size_t first_value = 3 + t.texts.size();
    std::map<std::string, std::vector<double>> values;
    for (size_t c = first_value; c < header.size(); ++c) {
      values[header[c]] = nc.doubles(header[c], steps * 2 * items);
      // Deflated, and chunked by time over whole (spacecraft, row) planes.
      int shuffle = 0, deflate = 0, level = 0, storage = 0;
      size_t chunks[3] = {0, 0, 0};
      nc_inq_var_deflate(nc.id(), nc.var(header[c]), &shuffle, &deflate, &level);
      nc_inq_var_chunking(nc.id(), nc.var(header[c]), &storage, chunks);
      EXPECT_TRUE(deflate && storage == NC_CHUNKED && chunks[1] == 2) << header[c];
    }
    std::vector<std::vector<std::string>> names;
    for (const std::string& text : t.texts) names.push_back(nc.strings(text + "_name", 2 * items));
    // Every row of the CSV at its (time, spacecraft, row): the same double, or NaN for an empty field.
    std::map<std::string, size_t> row_in_step;
    size_t compared = 0;
    for (size_t r = 1; r < csv.size(); ++r) {
      const std::vector<std::string>& f = csv[r];
      const size_t k = static_cast<size_t>(std::llround(number(f[1]) / scenario.step_s));
      ASSERT_LT(k, steps);
      EXPECT_EQ(time[k], number(f[1]));
      const size_t sc = f[2] == "a" ? 0 : 1;
      const size_t i = t.row ? row_in_step[f[2] + std::to_string(k)]++ : 0;
      ASSERT_LT(i, items);
      for (size_t n = 0; n < t.texts.size(); ++n) EXPECT_EQ(names[n][sc * items + i], f[3 + n]);
      for (size_t c = first_value; c < header.size(); ++c) {
        const double want = number(f[c]), got = values[header[c]][(k * 2 + sc) * items + i];
        if (std::isnan(want)) {
          EXPECT_TRUE(std::isnan(got)) << header[c] << " line " << r + 1;
        } else {
          EXPECT_EQ(std::memcmp(&want, &got, sizeof want), 0) << header[c] << " line " << r + 1 << ": " << got;
        }
        ++compared;
      }
    }
    EXPECT_EQ(compared, (csv.size() - 1) * (header.size() - first_value));
  }
  // Units and names from the columns' names; the padded rows (b has one panel, a two) are fill.
  const NcReader series(dir / "nc" / "timeseries.nc");
  EXPECT_EQ(series.text("lit_area_m2", "units"), "m2");
  EXPECT_EQ(series.text("power_w", "units"), "W");
  EXPECT_EQ(series.text("sun_panel_incidence_deg", "units"), "degree");
  EXPECT_EQ(series.text("sun_panel_incidence_deg", "long_name"), "sun panel incidence");
  EXPECT_EQ(series.text("lit_fraction", "units"), "1");
  EXPECT_EQ(series.dim("panel"), 2u);
  EXPECT_TRUE(std::isnan(series.doubles("lit_fraction", steps * 4)[3]));  // step 0, b, its second panel
}

TEST_F(RunTables, ResumeRefusesChangedColumnsOrFormatAndOtherwiseFinishesTheSameTables) {
  const TableOptions lit{{"lit_fraction"}};
  ASSERT_TRUE(run(dir / "full", lit).complete());
  const RunResult cut = run(dir / "cut", lit, false, true);
  ASSERT_FALSE(cut.complete());
  const auto refusal = [&](const TableOptions& tables) {
    try {
      run(dir / "cut", tables, true, true);
    } catch (const InputError& e) {
      return e.message();
    }
    return std::string();
  };
  EXPECT_NE(refusal({}).find("--columns changed from 'lit_fraction' to ''"), std::string::npos) << refusal({});
  EXPECT_NE(refusal({{"lit_fraction"}, TableFormat::netcdf}).find("--format changed from csv to netcdf"),
            std::string::npos);
  ASSERT_TRUE(run(dir / "cut", lit, true).complete());
  for (const char* file : {"timeseries.csv", "faces.csv", "srp.csv", "strings.csv"})
    EXPECT_EQ(test::read_file(dir / "cut" / file), test::read_file(dir / "full" / file)) << file;
  EXPECT_EQ(summary_without_time(dir / "cut"), summary_without_time(dir / "full"));
  EXPECT_FALSE(leftovers(dir / "cut"));

  // A NetCDF run into the folder replaces the CSV tables, which would pass for its own.
  ASSERT_TRUE(run(dir / "cut", {{}, TableFormat::netcdf}).complete());
  EXPECT_TRUE(fs::exists(dir / "cut" / "timeseries.nc"));
  EXPECT_FALSE(fs::exists(dir / "cut" / "timeseries.csv"));
}

// Two polar orbits at the March equinox, when the Sun is near +x: RAAN 90 deg puts the orbit normal
// (sin i sin RAAN, -sin i cos RAAN, cos i) on +x (beta near 90 deg), RAAN 0 puts the Sun in the
// orbit plane (beta near 0). Two-body (no J2), so the normal is fixed at that closed form.
const char* kEquinox = R"({
  "name": "equinox", "epoch": "2026-03-20T14:46:00Z", "duration_s": 3600, "step_s": 60,
  "sun": {"model": "precise"}, "solver": {"method": "projection"},
  "spacecraft": [
    {"name": "facing", "orbit": {"type": "keplerian", "a_m": 7000000, "e": 0, "i_deg": 90, "raan_deg": 90,
                                 "argp_deg": 0, "ta_deg": 0},
     "attitude": {"type": "nadir"}, "body": [{"type": "box", "name": "bus", "size_m": [1, 1, 1]}],
     "panels": [{"name": "wing", "origin_m": [0, 0.55, -0.5], "u": [0, 1, 0], "v": [0, 0, 1], "length_m": 1,
                 "width_m": 1, "cells": [2, 2]}]},
    {"name": "in_plane", "orbit": {"type": "keplerian", "a_m": 7000000, "e": 0, "i_deg": 90, "raan_deg": 0,
                                   "argp_deg": 0, "ta_deg": 40},
     "attitude": {"type": "nadir"}, "body": [{"type": "box", "name": "bus", "size_m": [1, 1, 1]}],
     "panels": [{"name": "wing", "origin_m": [0, 0.55, -0.5], "u": [0, 1, 0], "v": [0, 0, 1], "length_m": 1,
                 "width_m": 1, "cells": [2, 2]}]}]})";

size_t column(const Rows& rows, const std::string& name) {
  return static_cast<size_t>(std::find(rows[0].begin(), rows[0].end(), name) - rows[0].begin());
}

TEST_F(RunTables, BetaAngleIsAnOptionalColumnAgainstTheOrbitNormalAndItsRangeIsInTheSummary) {
  scenario = parse_scenario(kEquinox, "equinox.json", fs::path("."));
  strings = false;
  ASSERT_TRUE(run(dir / "default", {}).complete());
  ASSERT_TRUE(run(dir / "plus", {{"+beta_deg"}}).complete());
  ASSERT_TRUE(run(dir / "named", {{"lit_fraction", "beta_deg"}}).complete());
  ASSERT_TRUE(run(dir / "nc", {{}, TableFormat::netcdf}).complete());
  // Not in the default table; `+beta_deg` is the default table with it appended, field for field.
  const Rows plain = read_csv(dir / "default" / "timeseries.csv"), plus = read_csv(dir / "plus" / "timeseries.csv");
  EXPECT_EQ(column(plain, "beta_deg"), plain[0].size());
  ASSERT_EQ(plus.size(), plain.size());
  ASSERT_EQ(plus[0].size(), plain[0].size() + 1);
  EXPECT_EQ(plus[0].back(), "beta_deg");
  for (size_t r = 0; r < plain.size(); ++r)
    ASSERT_EQ(std::vector<std::string>(plus[r].begin(), plus[r].end() - 1), plain[r]) << "line " << r + 1;
  EXPECT_EQ(read_csv(dir / "named" / "timeseries.csv")[0],
            (std::vector<std::string>{"time_utc", "t_s", "spacecraft", "panel", "lit_fraction", "beta_deg"}));
  // beta = asin(n . s) with n the closed-form orbit normal and s the row's own Sun direction.
  const double d2r = std::numbers::pi / 180.0;
  const std::map<std::string, std::array<double, 3>> normal = {{"facing", {std::sin(90 * d2r), -std::cos(90 * d2r), 0}},
                                                               {"in_plane", {0, -1, 0}}};
  const size_t sx = column(plus, "sun_gcrf_x"), beta = column(plus, "beta_deg");
  std::map<std::string, std::pair<double, double>> range;
  for (size_t r = 1; r < plus.size(); ++r) {
    const std::vector<std::string>& f = plus[r];
    const std::array<double, 3>& n = normal.at(f[2]);
    double dot = 0;
    for (size_t k = 0; k < 3; ++k) dot += n[k] * number(f[sx + k]);
    const double want = std::asin(dot) / d2r, got = number(f[beta]);
    EXPECT_LT(std::abs(got - want), 1e-6) << "line " << r + 1 << ": " << got << " against " << want;
    EXPECT_LT(std::abs(got - (f[2] == "facing" ? 90.0 : 0.0)), 1.0) << "line " << r + 1;  // the Sun near +x
    auto [it, fresh] = range.try_emplace(f[2], got, got);
    it->second = {std::min(it->second.first, got), std::max(it->second.second, got)};
  }
  // The summary's range is the column's, in every run (the partial file always carries it).
  for (const char* run : {"default", "plus", "nc"}) {
    const nlohmann::json summary = nlohmann::json::parse(test::read_file(dir / run / "summary.json"));
    for (const nlohmann::json& sc : summary["spacecraft"]) {
      const auto& [lo, hi] = range.at(sc["name"].get<std::string>());
      EXPECT_EQ(sc["min_beta_deg"].get<double>(), lo) << run;
      EXPECT_EQ(sc["max_beta_deg"].get<double>(), hi) << run;
    }
  }
  // NetCDF has it without being asked, the same doubles as the CSV column.
  const NcReader nc(dir / "nc" / "timeseries.nc");
  EXPECT_EQ(nc.text("beta_deg", "units"), "degree");
  const std::vector<double> values = nc.doubles("beta_deg", static_cast<size_t>(scenario.step_count()) * 2);
  for (size_t r = 1; r < plus.size(); ++r) EXPECT_EQ(values[r - 1], number(plus[r][beta])) << "line " << r + 1;
}

TEST_F(RunTables, BetaAngleIsEmptyForAFixedSunAndItsRangeNull) {
  scenario = parse_scenario(R"({"name": "fixed", "sun": {"model": "fixed", "direction_body": [0.6, -0.7, 0.2]},
    "body": [{"type": "box", "name": "bus", "size_m": [1, 1, 1]}],
    "panels": [{"name": "wing", "origin_m": [0, 0.55, -0.5], "u": [0, 1, 0], "v": [0, 0, 1], "length_m": 1,
                "width_m": 1, "cells": [2, 2]}], "solver": {"method": "projection"}})",
                            "fixed.json", fs::path("."));
  strings = false;
  ASSERT_TRUE(run(dir / "fixed", {{"+beta_deg"}}).complete());
  const Rows rows = read_csv(dir / "fixed" / "timeseries.csv");
  const size_t beta = column(rows, "beta_deg");
  ASSERT_LT(beta, rows[0].size());
  for (size_t r = 1; r < rows.size(); ++r) EXPECT_EQ(rows[r][beta], "") << "line " << r + 1;
  const nlohmann::json summary = nlohmann::json::parse(test::read_file(dir / "fixed" / "summary.json"));
  EXPECT_TRUE(summary["spacecraft"][0]["min_beta_deg"].is_null());
  EXPECT_TRUE(summary["spacecraft"][0]["max_beta_deg"].is_null());
}

// The tables scenario over 2.5 days at 10-minute steps: days 0 and 1 whole, day 2 the run's last
// half day (partial).
Scenario days_scenario(double duration_s) {
  std::string text = kScenario;
  const std::string from = R"("duration_s": 5940, "step_s": 20)";
  text.replace(text.find(from), from.size(), R"("duration_s": )" + std::to_string(duration_s) + R"(, "step_s": 600)");
  return parse_scenario(text, "days.json", fs::path("."));
}

// The self-shadow of a timeseries.csv row, as tools/plot/curves.py drew it before daily.csv had
// it: where the Sun is up and in front of the panel, its shadow area (in the penumbra the part the
// Earth's share f of the disk leaves dark taken out: area - lit / f); none elsewhere.
std::optional<double> self_shadow(double sunlit, double incidence_deg, double shadow_m2, double lit_m2) {
  if (!(sunlit > 0 && incidence_deg < 90)) return std::nullopt;
  if (sunlit >= 1) return shadow_m2;
  const double area = shadow_m2 + lit_m2;
  return std::clamp(area - lit_m2 / sunlit, 0.0, area);
}

// daily.csv's mean_/min_/max_ columns of every figure the per-day curves draw, and each day's first
// and last step, against the same aggregates of `series`'s rows computed here: the minimum and
// maximum exactly (a printed value printed again), the mean to daily.csv's 9 digits (a sum in
// another order is far inside that). `figures`: daily.csv's stems besides the self-shadow, each
// also a timeseries.csv column. Returns how many (row, figure) pairs had a value.
size_t expect_daily_ranges(const Rows& series, const Rows& daily, const std::vector<std::string>& figures) {
  struct Range {
    long long n = 0;
    double sum = 0, lo = 1e300, hi = -1e300;
    void add(double v) {
      ++n;
      sum += v;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  };
  using Key = std::tuple<long long, std::string, std::string>;  // day, spacecraft, panel
  std::map<Key, std::map<std::string, Range>> want;
  std::map<Key, std::pair<double, double>> span;
  const size_t t = column(series, "t_s"), sunlit = column(series, "sunlit_fraction"),
               incidence = column(series, "sun_panel_incidence_deg"), shadow = column(series, "shadow_area_m2"),
               lit = column(series, "lit_area_m2");
  for (size_t r = 1; r < series.size(); ++r) {
    const std::vector<std::string>& f = series[r];
    const double t_s = number(f[t]);
    const Key key{static_cast<long long>(std::floor(t_s / 86400.0)), f[2], f[3]};
    auto& ranges = want[key];
    for (const std::string& name : figures) {
      const size_t c = column(series, name);
      EXPECT_LT(c, f.size()) << name;
      if (c < f.size() && !f[c].empty()) ranges[name].add(number(f[c]));
    }
    if (const auto v = self_shadow(number(f[sunlit]), number(f[incidence]), number(f[shadow]), number(f[lit]))) {
      ranges["self_shadow_area_m2"].add(*v);
    }
    auto [it, fresh] = span.try_emplace(key, t_s, t_s);
    it->second = {std::min(it->second.first, t_s), std::max(it->second.second, t_s)};
  }
  std::vector<std::string> stems = figures;
  stems.push_back("self_shadow_area_m2");
  const size_t first = column(daily, "first_step_t_s"), last = column(daily, "last_step_t_s");
  size_t checked = 0;
  for (size_t r = 1; r < daily.size(); ++r) {
    const std::vector<std::string>& f = daily[r];
    SCOPED_TRACE("daily.csv line " + std::to_string(r + 1));
    const Key key{std::stoll(f[0]), f[2], f[3]};
    if (!want.count(key)) {
      ADD_FAILURE() << "a day, spacecraft and panel without timeseries.csv rows";
      continue;
    }
    EXPECT_EQ(number(f[first]), span.at(key).first);
    EXPECT_EQ(number(f[last]), span.at(key).second);
    for (const std::string& stem : stems) {
      SCOPED_TRACE(stem);
      const size_t mean = column(daily, "mean_" + stem), lo = column(daily, "min_" + stem),
                   hi = column(daily, "max_" + stem);
      if (std::max({mean, lo, hi}) >= f.size()) {
        ADD_FAILURE() << "no such columns";
        continue;
      }
      const auto found = want.at(key).find(stem);
      if (found == want.at(key).end()) {  // no step of the day has it
        EXPECT_EQ(f[mean] + f[lo] + f[hi], "");
        continue;
      }
      const Range& w = found->second;
      const double m = w.sum / static_cast<double>(w.n);
      EXPECT_LE(std::abs(number(f[mean]) - m), 1e-8 * std::max(1.0, std::abs(m))) << f[mean];
      if (stem == "self_shadow_area_m2") {  // computed in the penumbra: to the 9 digits
        EXPECT_LE(std::abs(number(f[lo]) - w.lo), 1e-8 * std::max(1.0, std::abs(w.lo))) << f[lo];
        EXPECT_LE(std::abs(number(f[hi]) - w.hi), 1e-8 * std::max(1.0, std::abs(w.hi))) << f[hi];
      } else {
        EXPECT_EQ(number(f[lo]), w.lo) << f[lo];
        EXPECT_EQ(number(f[hi]), w.hi) << f[hi];
      }
      ++checked;
    }
  }
  return checked;
}

// faces_daily.csv against the same aggregates of faces.csv's rows computed here, as
// tools/plot/curves.py computed them from faces.csv: per (day, spacecraft, face) the steps, the first
// and last step, whether the day is partial (`partial_days`), and the mean, minimum and maximum of
// each figure over the day's rows that have it (the minimum and maximum exactly: printed values
// printed again; the mean to 9 digits), the columns empty where no row has it. Returns how many
// (row, figure) pairs had a value.
size_t expect_face_daily(const Rows& faces, const Rows& daily, const std::set<long long>& partial_days) {
  const std::vector<std::string> stems{"sun_incidence_deg", "lit_fraction", "absorbed_flux_w_m2"};
  EXPECT_EQ(daily.at(0), (std::vector<std::string>{"day", "day_start_utc", "spacecraft", "face", "steps",
                                                   "partial_day", "first_step_t_s", "last_step_t_s",
                                                   "mean_sun_incidence_deg", "min_sun_incidence_deg",
                                                   "max_sun_incidence_deg", "mean_lit_fraction", "min_lit_fraction",
                                                   "max_lit_fraction", "mean_absorbed_flux_w_m2",
                                                   "min_absorbed_flux_w_m2", "max_absorbed_flux_w_m2"}));
  struct Range {
    long long n = 0;
    double sum = 0, lo = 1e300, hi = -1e300;
  };
  struct Day {
    long long steps = 0;
    double first = 1e300, last = -1e300;
    std::map<std::string, Range> ranges;
  };
  using Key = std::tuple<long long, std::string, std::string>;  // day, spacecraft, face
  std::map<Key, Day> want;
  const size_t t = column(faces, "t_s"), sc = column(faces, "spacecraft"), face = column(faces, "face");
  for (size_t r = 1; r < faces.size(); ++r) {
    const std::vector<std::string>& f = faces[r];
    const double t_s = number(f[t]);
    Day& d = want[{static_cast<long long>(std::floor(t_s / 86400.0)), f[sc], f[face]}];
    ++d.steps;
    d.first = std::min(d.first, t_s);
    d.last = std::max(d.last, t_s);
    for (const std::string& stem : stems) {
      const std::string& v = f[column(faces, stem)];
      if (v.empty()) continue;
      Range& g = d.ranges[stem];
      ++g.n;
      g.sum += number(v);
      g.lo = std::min(g.lo, number(v));
      g.hi = std::max(g.hi, number(v));
    }
  }
  EXPECT_EQ(daily.size() - 1, want.size());
  size_t checked = 0;
  for (size_t r = 1; r < daily.size(); ++r) {
    const std::vector<std::string>& f = daily[r];
    SCOPED_TRACE("faces_daily.csv line " + std::to_string(r + 1));
    const long long day = std::stoll(f[0]);
    const auto found = want.find({day, f[2], f[3]});
    if (found == want.end()) {
      ADD_FAILURE() << "a day, spacecraft and face without faces.csv rows";
      continue;
    }
    const Day& d = found->second;
    EXPECT_EQ(std::stoll(f[4]), d.steps);
    EXPECT_EQ(f[5], partial_days.count(day) ? "1" : "0");
    EXPECT_EQ(number(f[6]), d.first);
    EXPECT_EQ(number(f[7]), d.last);
    for (size_t i = 0; i < stems.size(); ++i) {
      SCOPED_TRACE(stems[i]);
      const size_t mean = 8 + 3 * i;
      const auto g = d.ranges.find(stems[i]);
      if (g == d.ranges.end()) {
        EXPECT_EQ(f[mean] + f[mean + 1] + f[mean + 2], "");
        continue;
      }
      const double m = g->second.sum / static_cast<double>(g->second.n);
      EXPECT_LE(std::abs(number(f[mean]) - m), 1e-8 * std::max(1.0, std::abs(m))) << f[mean];
      EXPECT_EQ(number(f[mean + 1]), g->second.lo) << f[mean + 1];
      EXPECT_EQ(number(f[mean + 2]), g->second.hi) << f[mean + 2];
      ++checked;
    }
  }
  return checked;
}

TEST_F(RunTables, DailyAggregatesAreTheDaysOfTheTimeseriesRowsAndAPartialDayIsFlagged) {
  scenario = days_scenario(216000);
  ASSERT_TRUE(run(dir / "days", {}).complete());
  const Rows series = read_csv(dir / "days" / "timeseries.csv"), daily = read_csv(dir / "days" / "daily.csv");
  ASSERT_FALSE(daily.empty());
  EXPECT_EQ(daily[0], (std::vector<std::string>{"day", "day_start_utc", "spacecraft", "panel", "steps", "partial_day",
                                                "energy_wh", "mean_power_w", "min_power_w", "max_power_w",
                                                "mean_lit_fraction", "eclipse_time_s", "first_step_t_s",
                                                "last_step_t_s", "mean_power_ideal_w", "min_power_ideal_w",
                                                "max_power_ideal_w", "mean_self_shadow_area_m2",
                                                "min_self_shadow_area_m2", "max_self_shadow_area_m2",
                                                "mean_lit_area_m2", "min_lit_area_m2", "max_lit_area_m2",
                                                "mean_sun_panel_incidence_deg", "min_sun_panel_incidence_deg",
                                                "max_sun_panel_incidence_deg"}));
  // The same figures by hand from the printed rows: the trapezoid weights (half at the run's first
  // and last step), the day floor(t_s / 86400).
  struct Day {
    long long steps = 0;
    double energy_j = 0, power_sum = 0, power_min = 1e300, power_max = -1e300, lit_sum = 0, eclipse_s = 0;
    bool power = false;
  };
  std::map<std::tuple<long long, std::string, std::string>, Day> want;
  const long long last = scenario.step_count() - 1;
  const size_t t = column(series, "t_s"), sunlit = column(series, "sunlit_fraction"),
               lit = column(series, "lit_fraction"), power = column(series, "power_w");
  for (size_t r = 1; r < series.size(); ++r) {
    const std::vector<std::string>& f = series[r];
    const double t_s = number(f[t]);
    const long long step = std::llround(t_s / scenario.step_s);
    const double w = (step == 0 || step == last ? 0.5 : 1.0) * scenario.step_s;
    Day& d = want[{static_cast<long long>(std::floor(t_s / 86400.0)), f[2], f[3]}];
    ++d.steps;
    d.lit_sum += number(f[lit]);
    d.eclipse_s += (1.0 - number(f[sunlit])) * w;
    if (!f[power].empty()) {
      const double p = number(f[power]);
      d.power = true;
      d.energy_j += p * w;
      d.power_sum += p;
      d.power_min = std::min(d.power_min, p);
      d.power_max = std::max(d.power_max, p);
    }
  }
  ASSERT_EQ(daily.size() - 1, want.size());
  ASSERT_EQ(want.size(), 3u * 3u);                            // 3 days x 3 panels
  const auto near = [](const std::string& field, double v) {  // daily.csv prints 9 digits
    return std::abs(number(field) - v) <= 1e-8 * std::max(1.0, std::abs(v));
  };
  double wing_wh = 0;
  for (size_t r = 1; r < daily.size(); ++r) {
    const std::vector<std::string>& f = daily[r];
    SCOPED_TRACE("daily.csv line " + std::to_string(r + 1));
    const long long day = std::stoll(f[0]);
    const Day& d = want.at({day, f[2], f[3]});
    EXPECT_EQ(std::stoll(f[4]), d.steps);
    EXPECT_EQ(f[5], day == 2 ? "1" : "0");
    EXPECT_EQ(d.steps, day == 2 ? 73 : 144);
    if (d.power) {
      EXPECT_TRUE(near(f[6], d.energy_j / 3600.0)) << f[6];
      EXPECT_TRUE(near(f[7], d.power_sum / static_cast<double>(d.steps))) << f[7];
      EXPECT_TRUE(near(f[8], d.power_min)) << f[8];
      EXPECT_TRUE(near(f[9], d.power_max)) << f[9];
      wing_wh += number(f[6]);
    } else {
      for (size_t c = 6; c < 10; ++c) EXPECT_EQ(f[c], "") << c;
    }
    EXPECT_TRUE(near(f[10], d.lit_sum / static_cast<double>(d.steps))) << f[10];
    EXPECT_LT(std::abs(number(f[11]) - d.eclipse_s), 1e-3) << f[11];
  }
  EXPECT_EQ(daily[1][1], "2026-03-20T00:00:00.000Z");
  // What the per-day curves draw: 9 rows, 4 figures each (power on the one wing, the self-shadow
  // on the days the Sun is in front of a panel outside eclipse).
  const size_t ranges = expect_daily_ranges(series, daily, {"power_w", "power_ideal_w", "lit_area_m2",
                                                            "sun_panel_incidence_deg"});
  EXPECT_GE(ranges, 9u * 3u + 3u * 2u);
  // The days add up to the run's energy in summary.json.
  const nlohmann::json summary = nlohmann::json::parse(test::read_file(dir / "days" / "summary.json"));
  const double energy = summary["spacecraft"][0]["panels"][0]["power"]["energy_Wh"].get<double>();
  EXPECT_LT(std::abs(wing_wh - energy), 1e-7 * energy);

  // The body face groups' days (faces_daily.csv) are faces.csv's: 3 days x 6 faces of a's bus and
  // 6 of b's, every face with its Sun incidence and lit fraction, a's also the absorbed flux (b's
  // bus has no optical properties: its flux columns are empty).
  const Rows faces = read_csv(dir / "days" / "faces.csv"), faces_daily = read_csv(dir / "days" / "faces_daily.csv");
  ASSERT_FALSE(faces_daily.empty());
  EXPECT_EQ(faces_daily.size() - 1, 3u * 12u);
  EXPECT_EQ(expect_face_daily(faces, faces_daily, {2}), 3u * 12u * 2u + 3u * 6u);

  // A resumed run rebuilds them from its partial files: the same files.
  const RunResult cut = run(dir / "resumed", {}, false, true);
  ASSERT_FALSE(cut.complete());
  ASSERT_TRUE(run(dir / "resumed", {}, true).complete());
  EXPECT_EQ(test::read_file(dir / "resumed" / "daily.csv"), test::read_file(dir / "days" / "daily.csv"));
  EXPECT_EQ(test::read_file(dir / "resumed" / "faces_daily.csv"), test::read_file(dir / "days" / "faces_daily.csv"));

  // A run of one day has none (and the files an earlier run left there are removed).
  scenario = days_scenario(86400);
  ASSERT_TRUE(run(dir / "days", {}).complete());
  EXPECT_FALSE(fs::exists(dir / "days" / "daily.csv"));
  EXPECT_FALSE(fs::exists(dir / "days" / "faces_daily.csv"));
}


// A cubesat with the Earth's light, a thermal wing and the conical eclipse (penumbra steps, where the
// self-shadow is computed, not copied) over 1.5 days at 1-minute steps.
const char* kEarthDays = R"({
  "name": "earth-days", "epoch": "2026-03-20T00:00:00Z", "duration_s": 129600, "step_s": 60,
  "sun": {"model": "precise"}, "eclipse": {"model": "conical"}, "solver": {"method": "projection"},
  "orbit": {"type": "keplerian", "a_m": 6928137, "e": 0.0, "i_deg": 97.6, "raan_deg": 0, "argp_deg": 0, "ta_deg": 0},
  "attitude": {"type": "nadir"},
  "earth_radiation": {"albedo": {"model": "constant", "value": 0.3}, "ir": {"model": "constant", "olr_w_m2": 237},
                      "directions": 64},
  "body": [{"type": "box", "name": "bus", "size_m": [0.1, 0.1, 0.3]}],
  "panels": [{"name": "wing", "origin_m": [0, 0.06, -0.15], "u": [0, 1, 0], "v": [0, 0, 1],
              "length_m": 0.2, "width_m": 0.3, "cells": [2, 6],
              "electrical": {"strings": {"layout": "rows", "cells_per_string": 6}},
              "thermal": {"absorptance_front": 0.9, "absorptance_back": 0.3, "emissivity_front": 0.85,
                          "emissivity_back": 0.8, "heat_capacity_j_m2_k": 2000, "initial_c": 20}}]})";

TEST_F(RunTables, DailyRangesOfTheEarthsLightAndTemperatureComeWithTheirKeys) {
  scenario = parse_scenario(kEarthDays, "earth_days.json", fs::path("."));
  strings = false;
  ASSERT_TRUE(run(dir / "days", {}).complete());
  const Rows series = read_csv(dir / "days" / "timeseries.csv"), daily = read_csv(dir / "days" / "daily.csv");
  ASSERT_EQ(daily.size(), 1u + 2u);  // day 0 whole, day 1 the last half
  const std::vector<std::string> tail(daily[0].end() - 9, daily[0].end());
  EXPECT_EQ(tail, (std::vector<std::string>{"mean_albedo_w_m2", "min_albedo_w_m2", "max_albedo_w_m2",
                                            "mean_earth_ir_w_m2", "min_earth_ir_w_m2", "max_earth_ir_w_m2",
                                            "mean_temperature_c", "min_temperature_c", "max_temperature_c"}));
  const size_t ranges = expect_daily_ranges(series, daily, {"power_w", "power_ideal_w", "lit_area_m2",
                                                            "sun_panel_incidence_deg", "albedo_w_m2",
                                                            "earth_ir_w_m2", "temperature_c"});
  EXPECT_EQ(ranges, 2u * 8u);
  // Penumbra steps were among them (the computed self-shadow), else the conical case is untested.
  const size_t sunlit = column(series, "sunlit_fraction");
  EXPECT_TRUE(std::any_of(series.begin() + 1, series.end(), [&](const std::vector<std::string>& f) {
    const double v = number(f[sunlit]);
    return v > 0 && v < 1;
  }));
}

}  // namespace
}  // namespace umbra
