// The SRP attitude table (issue 29): every grid point equals the snapshot's SRP for a Sun fixed in
// that direction (projection, one bounce, to 1e-12), the SPAD file read back by a reader written
// here from the format's definition, the CSV, the refusals, cancel and progress, and the same bits
// for any thread count.
#include "umbra/model/error.hpp"
#include "umbra/model/srp.hpp"
#include "umbra/scenario/run.hpp"
#include "umbra/scenario/spacecraft_srp.hpp"
#include "umbra/scenario/srp_table.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <atomic>
#include <cmath>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "support/input_error.hpp"
#include "support/srp_scenes.hpp"

namespace umbra {
namespace {

// The optical default spacecraft (tests/support/srp_scenes.hpp) with its centre of mass off the
// origin, so that the torques are not zero.
Scenario optical_default(int bounces = 1) {
  Scenario s = test::optical_default_scenario(bounces);
  s.spacecraft[0].spacecraft.srp->center_of_mass_m = Vec3(0.02, -0.01, 0.05);
  return s;
}

SrpTableRequest projection_every(double step_deg) {
  SrpTableRequest r;
  r.step_deg = step_deg;
  r.method = SolverMethod::projection;
  return r;
}

// What `umbra snapshot --faces` computes for a Sun fixed at s.
StepSrp snapshot_srp(Scenario s, const Vec3& sun) {
  s.sun.model = SunModelKind::fixed;
  s.sun.direction_body = sun;
  return test::snapshot_srp(s, SolverMethod::projection);
}

TEST(SrpTable, EveryGridPointIsTheSnapshotForThatSunDirection) {
  const Scenario s = optical_default();
  const SrpTable table = srp_table(s, projection_every(30.0));
  ASSERT_TRUE(table.complete);
  ASSERT_EQ(table.rows.size(), 13u * 7u);
  EXPECT_EQ(table.directions, 12 * 5 + 2);
  double largest = 0.0;
  for (const SrpTableRow& row : table.rows) largest = std::max(largest, row.force_per_flux.norm());
  ASSERT_GT(largest, 0.0);
  for (const SrpTableRow& row : table.rows) {
    const StepSrp snap = snapshot_srp(s, sun_direction_body(row.azimuth_deg, row.elevation_deg));
    const double flux = snap.pressure_pa * kSpeedOfLight_m_s;
    const Vec3 f = snap.body.total.force_N / flux;
    const Vec3 t = snap.body.total.torque_Nm / flux;
    EXPECT_LE((row.force_per_flux - f).norm(), 1e-12 * f.norm() + 1e-15 * largest)
        << row.azimuth_deg << " " << row.elevation_deg;
    EXPECT_LE((row.torque_per_flux - t).norm(), 1e-12 * t.norm() + 1e-15 * largest);
    EXPECT_NEAR(row.cross_section_m2, snap.body.energy.incident_w / flux, 1e-12 * (1.0 + row.cross_section_m2));
  }
}

TEST(SrpTable, TheGridsEndsRepeatTheirDirection) {
  const SrpTable table = srp_table(optical_default(), projection_every(45.0));
  const size_t n_el = 5;
  // Azimuth 180 is azimuth -180; the poles are one direction each.
  for (size_t j = 0; j < n_el; ++j) {
    EXPECT_EQ(table.rows[8 * n_el + j].force_per_flux, table.rows[j].force_per_flux);
  }
  for (size_t i = 0; i <= 8; ++i) {
    EXPECT_EQ(table.rows[i * n_el].force_per_flux, table.rows[0].force_per_flux);
    EXPECT_EQ(table.rows[i * n_el + 4].force_per_flux, table.rows[4].force_per_flux);
    EXPECT_EQ(table.rows[i * n_el].azimuth_deg, -180.0 + 45.0 * static_cast<double>(i));
  }
  // The Sun down +x (az 0, el 0) on a box bus: the force pushes along -x.
  const SrpTableRow& x = table.rows[4 * n_el + 2];
  EXPECT_EQ(x.azimuth_deg, 0.0);
  EXPECT_EQ(x.elevation_deg, 0.0);
  EXPECT_LT(x.force_per_flux.x(), 0.0);
  EXPECT_EQ(sun_direction_body(0.0, 0.0), Vec3::UnitX());
  EXPECT_EQ(sun_direction_body(90.0, 0.0), Vec3::UnitY());
  EXPECT_EQ(sun_direction_body(-180.0, 90.0), Vec3::UnitZ());
}

// A SPAD reader written from the format's definition (srp_table_files.cpp's header comment).
struct Spad {
  std::map<std::string, std::string> header;
  struct Motion {
    std::string name, method;
    double minimum = 0, maximum = 0, step = 0;
  };
  std::vector<Motion> motions;
  long long record_count = -1;
  std::vector<std::array<double, 5>> records;
  std::vector<std::string> units;
};

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t");
  const auto b = s.find_last_not_of(" \t\r");
  return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
}

Spad read_spad(const std::string& text) {
  Spad out;
  std::istringstream in(text);
  std::string line;
  enum { header, meta, data } part = header;
  while (std::getline(in, line)) {
    const std::string t = trim(line);
    if (t.empty()) continue;
    if (part != data && t.rfind("Motion", 0) == 0) part = meta;
    if (part == meta && t.rfind("Azimuth", 0) == 0) {
      part = data;
      continue;  // the title line
    }
    if (part == data) {
      if (t.find_first_not_of("- ") == std::string::npos) continue;  // the dashes
      std::istringstream fields(t);
      if (t.rfind("degrees", 0) == 0) {
        std::string u;
        while (fields >> u) out.units.push_back(u);
        continue;
      }
      std::array<double, 5> r{};
      for (double& v : r) fields >> v;
      EXPECT_TRUE(fields) << line;
      out.records.push_back(r);
      continue;
    }
    if (part == meta && t.find("END") != std::string::npos) continue;
    const auto colon = t.find(':');
    EXPECT_NE(colon, std::string::npos) << line;
    EXPECT_EQ(t.find(':', colon + 1), std::string::npos) << "one colon per line: " << line;
    const std::string key = trim(t.substr(0, colon));
    const std::string value = trim(t.substr(colon + 1));
    if (part == header) {
      out.header[key] = value;
    } else if (key == "Motion") {
      out.motions.emplace_back();
    } else if (key == "Name") {
      out.motions.back().name = value;
    } else if (key == "Method") {
      out.motions.back().method = value;
    } else if (key == "Minimum") {
      out.motions.back().minimum = std::stod(value);
    } else if (key == "Maximum") {
      out.motions.back().maximum = std::stod(value);
    } else if (key == "Step") {
      out.motions.back().step = std::stod(value);
    } else if (key == "Record count") {
      out.record_count = std::stoll(value);
    } else {
      ADD_FAILURE() << "unknown meta key " << key;
    }
  }
  return out;
}

TEST(SrpTable, SpadFileRoundTripsThroughAReaderOfTheFormat) {
  Scenario s = optical_default();
  s.spacecraft[0].spacecraft.srp->bounces = 2;
  const SrpTable table = srp_table(s, projection_every(15.0));
  const Spad spad = read_spad(srp_table_spad(table));
  EXPECT_EQ(spad.header.at("Analysis Type"), "Area");
  EXPECT_EQ(spad.header.at("Reflections"), "1");
  EXPECT_EQ(spad.header.at("Reemission"), "false");
  ASSERT_EQ(spad.motions.size(), 2u);
  EXPECT_EQ(spad.motions[0].name, "Azimuth");
  EXPECT_EQ(spad.motions[1].name, "Elevation");
  for (const Spad::Motion& m : spad.motions) {
    EXPECT_EQ(m.method, "Step");
    EXPECT_EQ(m.step, 15.0);
  }
  EXPECT_EQ(spad.motions[0].minimum, -180.0);
  EXPECT_EQ(spad.motions[0].maximum, 180.0);
  EXPECT_EQ(spad.motions[1].minimum, -90.0);
  EXPECT_EQ(spad.motions[1].maximum, 90.0);
  EXPECT_EQ(spad.record_count, (360 / 15 + 1) * (180 / 15 + 1));
  EXPECT_EQ(spad.units, (std::vector<std::string>{"degrees", "degrees", "m^2", "m^2", "m^2"}));
  ASSERT_EQ(static_cast<long long>(spad.records.size()), spad.record_count);
  for (size_t k = 0; k < table.rows.size(); ++k) {
    const SrpTableRow& row = table.rows[k];
    const auto& r = spad.records[k];
    EXPECT_EQ(r[0], row.azimuth_deg);
    EXPECT_EQ(r[1], row.elevation_deg);
    // The area vector c F / Phi [m^2], written to 1e-12 m^2.
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(r[2 + c], kSpeedOfLight_m_s * row.force_per_flux[c], 6e-13);
  }
  // The Sun down +x pushes the spacecraft along -x: the area vector is the force's direction.
  const auto& x = spad.records[12 * 13 + 6];
  EXPECT_EQ(x[0], 0.0);
  EXPECT_EQ(x[1], 0.0);
  EXPECT_LT(x[2], 0.0);
}

TEST(SrpTable, CsvHasOneLinePerRowAndItsNumbersToTwelveDigits) {
  const SrpTable table = srp_table(optical_default(), projection_every(45.0));
  std::istringstream in(srp_table_csv(table));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line,
            "azimuth_deg,elevation_deg,force_x_N_per_W_m2,force_y_N_per_W_m2,force_z_N_per_W_m2,torque_x_Nm_per_W_m2,"
            "torque_y_Nm_per_W_m2,torque_z_Nm_per_W_m2,lit_area_m2,cross_section_m2");
  size_t k = 0;
  while (std::getline(in, line)) {
    ASSERT_LT(k, table.rows.size());
    std::vector<double> v;
    std::istringstream fields(line);
    std::string f;
    while (std::getline(fields, f, ',')) v.push_back(std::stod(f));
    ASSERT_EQ(v.size(), 10u);
    const SrpTableRow& row = table.rows[k++];
    EXPECT_EQ(v[0], row.azimuth_deg);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(v[2 + c], row.force_per_flux[c], 1e-11 * row.force_per_flux.norm());
    EXPECT_NEAR(v[9], row.cross_section_m2, 1e-11 * (1.0 + row.cross_section_m2));
  }
  EXPECT_EQ(k, table.rows.size());
}

TEST(SrpTable, RefusesWhatItCannotTabulate) {
  const Scenario s = optical_default();
  for (double step : {7.0, 0.25, 120.0, 0.0, -5.0, std::nan("")}) {
    EXPECT_TRUE(test::throws_input_error([&] { srp_table(s, projection_every(step)); },
                                         {.location = "step_deg", .words = {"divide 180"}}))
        << step;
  }
  EXPECT_TRUE(test::throws_input_error([&] { srp_table(default_scenario(), projection_every(10.0)); },
                                       {.location = "srp", .words = {"\"srp\" block"}}));
  SrpTableRequest other = projection_every(10.0);
  other.spacecraft = 3;
  EXPECT_TRUE(test::throws_input_error([&] { srp_table(s, other); }, {.location = "spacecraft"}));
  const SrpTable half = srp_table(s, projection_every(22.5));
  EXPECT_TRUE(test::throws_input_error([&] { srp_table_spad(half); },
                                       {.location = "--format spad", .words = {"whole-degree"}}));
}

TEST(SrpTable, CancelStopsItAndProgressCountsTheDirections) {
  const Scenario s = optical_default();
  std::atomic<bool> cancel{true};
  SrpTableRequest request = projection_every(5.0);
  request.cancel = &cancel;
  EXPECT_FALSE(srp_table(s, request).complete);
  cancel = false;
  std::vector<std::pair<long long, long long>> calls;
  request = projection_every(10.0);
  request.progress = [&](long long done, long long total) { calls.emplace_back(done, total); };
  const SrpTable table = srp_table(s, request);
  ASSERT_FALSE(calls.empty());
  EXPECT_EQ(calls.back().first, table.directions);
  EXPECT_EQ(calls.back().second, table.directions);
}

TEST(SrpTable, BitIdenticalForAnyThreadCountWithRaysAndBounces) {
  const Scenario s = optical_default(3);
  SrpTableRequest request;
  request.step_deg = 45.0;
  request.method = SolverMethod::raytrace;
  const SrpTable many = srp_table(s, request);
  SrpTable one;
  {
    tbb::global_control only(tbb::global_control::max_allowed_parallelism, 1);
    one = srp_table(s, request);
  }
  ASSERT_EQ(one.rows.size(), many.rows.size());
  for (size_t k = 0; k < one.rows.size(); ++k) {
    EXPECT_EQ(one.rows[k].force_per_flux, many.rows[k].force_per_flux) << k;
    EXPECT_EQ(one.rows[k].torque_per_flux, many.rows[k].torque_per_flux) << k;
  }
}

}  // namespace
}  // namespace umbra
