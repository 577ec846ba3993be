#include "umbra/flight/sgp4.hpp"

#include "umbra/flight/tle.hpp"

#include <erfa.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace umbra {
namespace {

const std::string kTleDir = std::string(UMBRA_TEST_DATA_DIR) + "/tle";
const std::string kReferenceDir = std::string(UMBRA_TEST_DATA_DIR) + "/../reference";

std::vector<std::string> read_lines(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << "cannot open " << path;
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  return lines;
}

// One case of SGP4-VER.TLE: the element set and the span printed after column 69 of line 2
// (start, stop, step in minutes from epoch).
struct VerificationCase {
  TleElements tle;
  double start_min = 0, stop_min = 0, step_min = 0;
};

std::vector<VerificationCase> verification_cases() {
  std::vector<VerificationCase> cases;
  const std::vector<std::string> lines = read_lines(kTleDir + "/SGP4-VER.TLE");
  TleParseOptions options;
  options.source = "SGP4-VER.TLE";
  // The synthetic cases 33333-33335 were hand-edited by the paper's authors and carry wrong
  // checksums; every other set is verified (TleFile.VerificationSetChecksums below).
  options.verify_checksum = false;
  for (size_t k = 0; k + 1 < lines.size(); ++k) {
    if (lines[k].rfind("1 ", 0) != 0) continue;
    VerificationCase c;
    options.first_file_line = static_cast<int>(k) + 1;
    c.tle = parse_tle(lines[k], lines[k + 1], options);
    std::istringstream extra(lines[k + 1].substr(69));
    extra >> c.start_min >> c.stop_min >> c.step_min;
    EXPECT_TRUE(extra) << "no start/stop/step after line " << k + 2;
    cases.push_back(c);
    ++k;
  }
  return cases;
}

// tcppver.out: "<catalog> xx" then lines "t x y z vx vy vz [elements...]" in km, km/s.
struct ExpectedRow {
  double t_min;
  Vec3 r_km, v_kmps;
};
struct ExpectedBlock {
  int catalog = 0;
  std::vector<ExpectedRow> rows;
};

std::vector<ExpectedBlock> expected_blocks() {
  std::vector<ExpectedBlock> blocks;
  for (const std::string& line : read_lines(kTleDir + "/tcppver.out")) {
    if (line.find("xx") != std::string::npos) {
      blocks.push_back({std::stoi(line), {}});
      continue;
    }
    std::istringstream in(line);
    ExpectedRow row{};
    if (in >> row.t_min >> row.r_km.x() >> row.r_km.y() >> row.r_km.z() >> row.v_kmps.x() >> row.v_kmps.y() >>
        row.v_kmps.z()) {
      blocks.back().rows.push_back(row);
    }
  }
  return blocks;
}

// The error codes the paper's code reports for the verification set (the cases whose output in
// tcppver.out stops early). Catalogue number 20413 appears twice; only its second case, run over
// 1844000-1845100 min (3.5 years past epoch), decays.
struct ExpectedError {
  int catalog;
  double t_min;  // first time of the case's time list that fails; 0 for a failure at epoch
  Sgp4Status status;
};
const std::vector<ExpectedError> kExpectedErrors = {
    {22312, 494.2028672, Sgp4Status::mean_eccentricity},
    {28350, 1560.0, Sgp4Status::mean_eccentricity},
    {28872, 55.0, Sgp4Status::decayed},
    {29141, 440.0, Sgp4Status::decayed},
    {33333, 25.0, Sgp4Status::semi_latus_rectum},
    {33334, 0.0, Sgp4Status::perturbed_eccentricity},
    {20413, 1844345.0, Sgp4Status::decayed},
};

TEST(Sgp4, VerificationSetWithinOneMetre) {
  // Vallado et al. 2006, AIAA 2006-6753: SGP4-VER.TLE with the C++ code's output tcppver.out
  // (both as shipped by python3-sgp4 2.15, see tests/data/tle/README.md). Every printed state must
  // agree within 1 m in position (and 1 mm/s in velocity) over each case's whole span, and the
  // cases that fail must fail at the same time with the same error code.
  const std::vector<VerificationCase> cases = verification_cases();
  const std::vector<ExpectedBlock> blocks = expected_blocks();
  ASSERT_EQ(cases.size(), 33u);
  ASSERT_EQ(blocks.size(), cases.size());
  double max_dr_m = 0, max_dv_mps = 0;
  int compared = 0, deep = 0, resonant12 = 0, resonant24 = 0;
  size_t next_error = 0;
  for (size_t i = 0; i < cases.size(); ++i) {
    const VerificationCase& c = cases[i];
    const ExpectedBlock& b = blocks[i];
    ASSERT_EQ(b.catalog, c.tle.catalog_number);
    const Sgp4 model(c.tle);
    deep += model.deep_space();
    resonant12 += model.resonance() == Sgp4Resonance::half_day_12h;
    resonant24 += model.resonance() == Sgp4Resonance::synchronous_24h;
    const bool expect_error = next_error < kExpectedErrors.size() &&
                              kExpectedErrors[next_error].catalog == c.tle.catalog_number &&
                              (c.tle.catalog_number != 20413 || c.stop_min > 1e6);
    if (expect_error && kExpectedErrors[next_error].t_min == 0.0) {
      EXPECT_EQ(model.epoch_status(), kExpectedErrors[next_error].status) << c.tle;
      EXPECT_THROW(TlePropagator{c.tle}, Sgp4Error);
      ++next_error;
      continue;  // tcppver.out repeats the previous case's line for it
    }
    ASSERT_EQ(model.epoch_status(), Sgp4Status::ok) << c.tle;
    for (const ExpectedRow& row : b.rows) {
      const TemeState s = model.propagate(row.t_min);
      ASSERT_EQ(s.status, Sgp4Status::ok) << c.tle << " t=" << row.t_min;
      const double dr_m = (s.r_km - row.r_km).norm() * 1000.0;
      const double dv_mps = (s.v_kmps - row.v_kmps).norm() * 1000.0;
      EXPECT_LT(dr_m, 1.0) << c.tle << " t=" << row.t_min << " min";
      EXPECT_LT(dv_mps, 1e-3) << c.tle << " t=" << row.t_min << " min";
      max_dr_m = std::max(max_dr_m, dr_m);
      max_dv_mps = std::max(max_dv_mps, dv_mps);
      ++compared;
    }
    ASSERT_FALSE(b.rows.empty());
    if (expect_error) {
      const ExpectedError& e = kExpectedErrors[next_error++];
      const double next_t = b.rows.size() == 1 ? c.start_min : b.rows.back().t_min + c.step_min;
      EXPECT_NEAR(next_t, e.t_min, 1e-6) << c.tle;
      const TemeState s = model.propagate(next_t);
      EXPECT_EQ(s.status, e.status) << c.tle << " t=" << next_t;
      EXPECT_TRUE(s.r_km.allFinite() && s.v_kmps.allFinite()) << "never NaN";
    } else {
      EXPECT_NEAR(b.rows.back().t_min, c.stop_min, 1e-6) << c.tle << ": the case must run to its end";
    }
  }
  EXPECT_EQ(next_error, kExpectedErrors.size());
  EXPECT_EQ(compared, 666);  // 700 lines less 33 headers and the one repeated line
  EXPECT_GE(deep, 15);
  EXPECT_GE(resonant12, 3);
  EXPECT_GE(resonant24, 3);
  std::printf(
      "SGP4 verification: %d states of %zu cases (%d deep space, %d 12 h and %d 24 h resonant): "
      "max |dr| = %.3g m, max |dv| = %.3g m/s\n",
      compared, cases.size(), deep, resonant12, resonant24, max_dr_m, max_dv_mps);
}

TEST(Sgp4, ErrorsAreMessagesNotNaN) {
  // Catalogue number 28872 (SGP4-VER.TLE, perigee below 100 km) decays 55 min after epoch: the
  // GCRF query throws a message naming the satellite and the cause, the TEME query reports it.
  const std::vector<VerificationCase> cases = verification_cases();
  const auto it =
      std::find_if(cases.begin(), cases.end(), [](const VerificationCase& c) { return c.tle.catalog_number == 28872; });
  ASSERT_NE(it, cases.end());
  const TlePropagator p(it->tle);
  EXPECT_NO_THROW(p.state_gcrf(it->tle.epoch + 50 * 60.0));
  try {
    p.state_gcrf(it->tle.epoch + 55 * 60.0);
    FAIL() << "expected Sgp4Error";
  } catch (const Sgp4Error& e) {
    EXPECT_EQ(e.status(), Sgp4Status::decayed);
    const std::string what = e.what();
    EXPECT_NE(what.find("28872"), std::string::npos) << what;
    EXPECT_NE(what.find("decayed"), std::string::npos) << what;
  }
  const TemeState s = p.state_teme(it->tle.epoch + 55 * 60.0);
  EXPECT_EQ(s.status, Sgp4Status::decayed);
  // Far past decay the eccentricity or the semi-latus rectum fails first: still a status, no NaN.
  for (double days : {1.0, 10.0, 100.0}) {
    const TemeState late = p.state_teme(it->tle.epoch + days * 86400.0);
    EXPECT_NE(late.status, Sgp4Status::ok) << days;
    EXPECT_TRUE(late.r_km.allFinite() && late.v_kmps.allFinite()) << days;
  }
}

TEST(TemeToGcrf, RotationAndVallado2006Example) {
  // An orthonormal rotation close to the precession since J2000 (0.3 deg in 2026).
  const Epoch t = Epoch::from_iso8601("2026-03-20T12:00:00Z");
  const Mat3 m = teme_to_gcrf(t);
  EXPECT_LT((m * m.transpose() - Mat3::Identity()).norm(), 1e-14);
  EXPECT_NEAR(m.determinant(), 1.0, 1e-14);
  const double angle = Eigen::AngleAxisd(m).angle();
  EXPECT_GT(angle, 0.2 * kDegToRad);
  EXPECT_LT(angle, 0.5 * kDegToRad);

  // TEME z (the true pole) lands on the CIP: the third row of ERFA's NPB matrix, and TEME x is
  // Eq = GAST - GMST east of the true equinox (both IAU 2006/2000A).
  const JulianDate tt = t.tt();
  double npb[3][3];
  eraPnm06a(tt.jd1, tt.jd2, npb);
  const Vec3 cip(npb[2][0], npb[2][1], npb[2][2]);
  EXPECT_LT((m * Vec3::UnitZ() - cip).norm(), 1e-15);
  const JulianDate ut = t.utc();  // UT1 ~ UTC for this identity: both sides use the same value
  const double eq = eraGst06a(ut.jd1, ut.jd2, tt.jd1, tt.jd2) - eraGmst06(ut.jd1, ut.jd2, tt.jd1, tt.jd2);
  EXPECT_NEAR(eq, eraEe06a(tt.jd1, tt.jd2), 1e-15);

  // Vallado et al. 2006, sec. "Coordinate frames" example (also Vallado, "Fundamentals", 4th ed.,
  // Example 3-15): 2004-04-06 07:51:28.386009 UTC,
  //   r_TEME = (5094.18016210, 6127.64465950, 6380.34453270) km
  //   r_GCRF = (5102.508958, 6123.011401, 6378.136928) km.
  // The book's chain is IAU-76/FK5 with the IERS dPsi/dEps corrections of that day; ours is
  // IAU 2006/2000A without them, so agreement is to a few metres (~0.1" at 10,000 km).
  const Epoch t0 = Epoch::from_utc(2004, 4, 6, 7, 51, 28.386009);
  const Vec3 r_teme(5094.18016210, 6127.64465950, 6380.34453270);
  const Vec3 r_gcrf(5102.508958, 6123.011401, 6378.136928);
  const double d_m = (teme_to_gcrf(t0) * r_teme - r_gcrf).norm() * 1000.0;
  std::printf("TEME -> GCRF against Vallado's example: %.3f m\n", d_m);
  EXPECT_LT(d_m, 5.0);
}

TEST(TlePropagator, GcrfStateIsTheRotatedTemeState) {
  const std::vector<VerificationCase> cases = verification_cases();
  const TlePropagator p(cases.front().tle);  // 00005, TEME example of the paper
  for (double minutes : {0.0, 360.0, 4320.0}) {
    const Epoch t = p.elements().epoch + minutes * 60.0;
    EXPECT_NEAR(p.minutes_since_epoch(t), minutes, 1e-9);
    const TemeState teme = p.state_teme(t);
    const StateVector s = p.state_gcrf(t);
    const Mat3 m = teme_to_gcrf(t);
    EXPECT_LT((s.r_m - m * teme.r_km * 1000.0).norm(), 1e-6);
    EXPECT_LT((s.v_mps - m * teme.v_kmps * 1000.0).norm(), 1e-9);
    EXPECT_NEAR(s.r_m.norm(), teme.r_km.norm() * 1000.0, 1e-6);
  }
}

TEST(TlePropagator, ElapsedTimeIsUtcAcrossALeapSecond) {
  // A TLE's minutes since epoch count UTC days: across 2016-12-31T23:59:60 one SI second more
  // elapses than the UTC clocks show.
  const TleElements tle = parse_tle("1 25544U 98067A   16366.50000000  .00016717  00000-0  10270-3 0  9005",
                                    "2 25544  51.6400 208.9163 0006317  69.9862  25.2906 15.54225995 36255",
                                    TleParseOptions{false, "<leap>", 1});
  const TlePropagator p(tle);
  const Epoch t = Epoch::from_utc(2017, 1, 1, 12, 0, 0.0);
  EXPECT_NEAR(t - tle.epoch, 86401.0, 1e-6);
  EXPECT_NEAR(p.minutes_since_epoch(t), 1440.0, 1e-9);
}

// python3-sgp4 (Debian) as an independent implementation, when /usr/bin/python3 has it. The script
// tests/reference/sgp4_python_reference.py reads "line1|line2|jd|fr" records and prints TEME r, v.
TEST(Sgp4, AgreesWithPythonSgp4) {
  const std::string python = "/usr/bin/python3";
  if (std::system((python + " -c 'import sgp4.api' >/dev/null 2>&1").c_str()) != 0) {
    GTEST_SKIP() << "python3-sgp4 is not installed for " << python;
  }
  struct Query {
    std::string line1, line2;
    double minutes;
    Sgp4Mode mode = Sgp4Mode::improved;
  };
  std::vector<Query> queries;
  const std::vector<std::string> lines = read_lines(kTleDir + "/sentinel2.tle");
  const std::vector<VerificationCase> cases = verification_cases();
  // Real sets (Sentinel-2A/B, LEO) and verification cases of every kind: near Earth (00005,
  // 06251), 12 h resonant (08195), 24 h (23599, 28626), deep space low inclination (14128).
  for (size_t k = 0; k + 2 < lines.size(); k += 3) {
    for (double minutes : {0.0, 97.3, 1440.0, 10080.0, -4321.5})
      queries.push_back({lines[k + 1], lines[k + 2], minutes});
  }
  const std::vector<std::string> ver = read_lines(kTleDir + "/SGP4-VER.TLE");
  for (int wanted : {5, 6251, 8195, 23599, 28626, 14128}) {
    for (size_t k = 0; k + 1 < ver.size(); ++k) {
      if (ver[k].rfind("1 ", 0) == 0 && std::stoi(ver[k].substr(2, 5)) == wanted) {
        for (double minutes : {0.0, 720.0, 2880.0, 14400.0}) {
          queries.push_back({ver[k], ver[k + 1].substr(0, 69), minutes});
          // AFSPC mode: another sidereal time at epoch and node wrap in the Lyddane branch.
          queries.push_back({ver[k], ver[k + 1].substr(0, 69), minutes, Sgp4Mode::afspc});
        }
      }
    }
  }
  ASSERT_GE(queries.size(), 50u);
  const std::string input = ::testing::TempDir() + "/sgp4_python_queries.txt";
  {
    std::ofstream out(input);
    out.precision(17);
    for (const Query& q : queries) {
      const TleElements tle = parse_tle(q.line1, q.line2, TleParseOptions{false, "<query>", 1});
      // Ask python for the same instant through its Julian-date interface (UTC JD, two parts).
      const JulianDate jd = (tle.epoch + q.minutes * 60.0).utc();
      out << q.line1 << "|" << q.line2 << "|" << jd.jd1 << "|" << jd.jd2 << "|"
          << (q.mode == Sgp4Mode::afspc ? "a" : "i") << "\n";
    }
  }
  const std::string command = python + " " + kReferenceDir + "/sgp4_python_reference.py < " + input;
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  ASSERT_TRUE(pipe);
  std::string output;
  std::array<char, 4096> buffer{};
  while (size_t n = std::fread(buffer.data(), 1, buffer.size(), pipe.get())) output.append(buffer.data(), n);
  std::istringstream in(output);
  double max_dr_m = 0;
  for (const Query& q : queries) {
    int error = -1;
    Vec3 r, v;
    ASSERT_TRUE(in >> error >> r.x() >> r.y() >> r.z() >> v.x() >> v.y() >> v.z()) << output;
    const TleElements tle = parse_tle(q.line1, q.line2, TleParseOptions{false, "<query>", 1});
    const TlePropagator p(tle, "<query>", "", q.mode);
    const TemeState s = p.state_teme(tle.epoch + q.minutes * 60.0);
    EXPECT_EQ(static_cast<int>(s.status), error) << tle;
    if (error != 0) continue;
    const double dr_m = (s.r_km - r).norm() * 1000.0;
    // The two programs see the instant through different time arithmetic (our TAI Epoch, python's
    // two-part JD): 1e-9 day would be 7 mm at 7.5 km/s, so 0.01 m is the bound.
    EXPECT_LT(dr_m, 0.01) << tle << " t=" << q.minutes << " min";
    EXPECT_LT((s.v_kmps - v).norm() * 1000.0, 1e-4) << tle << " t=" << q.minutes;
    max_dr_m = std::max(max_dr_m, dr_m);
  }
  std::printf("python3-sgp4: %zu states, max |dr| = %.3g m\n", queries.size(), max_dr_m);
}

}  // namespace
}  // namespace umbra
