#include "umbra/model/enum_names.hpp"

#include "umbra/flight/attitude.hpp"
#include "umbra/flight/ccsds.hpp"
#include "umbra/flight/eclipse.hpp"
#include "umbra/flight/oem.hpp"
#include "umbra/flight/power.hpp"
#include "umbra/flight/power_budget.hpp"
#include "umbra/flight/sun.hpp"
#include "umbra/raytrace/scene_renderer.hpp"
#include "umbra/scenario/run_files.hpp"
#include "umbra/scenario/scenario.hpp"

#include <gtest/gtest.h>

#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace umbra {
namespace {

enum class Colour { red, green, blue };
constexpr auto kColourNames =
    enum_names<Colour>({{Colour::red, "red"}, {Colour::green, "green"}, {Colour::blue, "blue"}});

TEST(EnumNames, ReadsWritesAndListsItsNames) {
  EXPECT_EQ(kColourNames.name(Colour::green), "green");
  EXPECT_EQ(kColourNames.name(static_cast<Colour>(7)), "?");
  EXPECT_EQ(kColourNames.parse("blue"), Colour::blue);
  EXPECT_EQ(kColourNames.parse("Blue"), std::nullopt);  // exact, case included
  EXPECT_EQ(kColourNames.parse(""), std::nullopt);
  EXPECT_EQ(kColourNames.names(), (std::vector<std::string>{"red", "green", "blue"}));
  EXPECT_EQ(kColourNames.joined(), "red, green, blue");
  EXPECT_EQ(kColourNames.joined(" "), "red green blue");
  EXPECT_EQ(kColourNames.joined(", ", " or "), "red, green or blue");
  static_assert(kColourNames.parse("red") == Colour::red && kColourNames.name(Colour::blue) == "blue",
                "the table reads and writes at compile time");
}

TEST(EnumNames, JoinsAnyListOfNames) {
  EXPECT_EQ(join_names(std::vector<std::string>{}), "");
  EXPECT_EQ(join_names(std::vector<std::string>{"a"}, ", ", " or "), "a");
  EXPECT_EQ(join_names(std::vector<std::string>{"a", "b"}, ", ", " or "), "a or b");
  EXPECT_EQ(join_names(kViewNames), "iso, sun, +x, -x, +y, -y, +z, -z");
}

// Every value's name reads back as that value and every name as the value that writes it; the
// enums' to_string is the table's name; the values are the enum's first N (these enums count from
// 0 without gaps), so a table cannot skip one of them.
template <class E, std::size_t N>
void expect_round_trip(const EnumNames<E, N>& table, const char* what) {
  std::set<int> values;
  for (const E v : table.values()) {
    EXPECT_EQ(table.parse(table.name(v)), v) << what << " " << table.name(v);
    EXPECT_EQ(to_string(v), table.name(v)) << what;
    values.insert(static_cast<int>(v));
  }
  for (const std::string& n : table.names()) EXPECT_EQ(table.name(*table.parse(n)), n) << what;
  EXPECT_EQ(values.size(), N) << what;
  EXPECT_EQ(*values.begin(), 0) << what;
  EXPECT_EQ(*values.rbegin(), static_cast<int>(N) - 1) << what;
}

TEST(EnumNames, EveryTableRoundTrips) {
  expect_round_trip(kSolverMethodNames, "SolverMethod");
  expect_round_trip(kSunModelNames, "SunModelKind");
  expect_round_trip(kEclipseModelNames, "EclipseModel");
  expect_round_trip(kEarthShapeNames, "EarthShape");
  expect_round_trip(kAttitudeSecondaryNames, "AttitudeLaw::Secondary");
  expect_round_trip(kSteeringTypeNames, "Steering::Type");
  expect_round_trip(kElectricalModeNames, "PanelElectrical::Mode");
  expect_round_trip(kCcsdsTimeSystemNames, "CcsdsTimeSystem");
  expect_round_trip(kOemInterpolationNames, "OemInterpolation");
  expect_round_trip(kRegulatorKindNames, "RegulatorKind");
  expect_round_trip(kTableFormatNames, "TableFormat");
  // EarthSurfaceModel has no to_string either: its names are the scenario's earth_radiation models.
  for (const EarthSurfaceModel v : kEarthSurfaceModelNames.values()) {
    EXPECT_EQ(kEarthSurfaceModelNames.parse(kEarthSurfaceModelNames.name(v)), v);
  }
  // AttitudeLaw::Type has no to_string (nothing prints it); its names are the scenario's.
  for (const AttitudeLaw::Type v : kAttitudeTypeNames.values()) {
    EXPECT_EQ(kAttitudeTypeNames.parse(kAttitudeTypeNames.name(v)), v);
  }
  EXPECT_EQ(kAttitudeTypeNames.name(AttitudeLaw::Type::history), "aem");
}

TEST(EnumNames, TheFileFormatsRefuseWhatTheirTablesLack) {
  EXPECT_EQ(parse_oem_interpolation("HERMITE"), OemInterpolation::hermite);
  EXPECT_EQ(parse_ccsds_time_system("TAI"), CcsdsTimeSystem::tai);
  try {
    parse_oem_interpolation("SPLINE");
    ADD_FAILURE() << "SPLINE accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "INTERPOLATION SPLINE is not supported (use LAGRANGE, HERMITE or LINEAR)");
  }
  try {
    parse_ccsds_time_system("TDB");
    ADD_FAILURE() << "TDB accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "TIME_SYSTEM TDB is not supported (use UTC, TAI, TT or GPS)");
  }
}

// Each solver names itself (ShadowSolver::method()) as its SolverMethod's row: sun_disk_test checks
// that for the solvers make_solver builds. Views have no enum: their list is kViewNames, and
// view_names() is the same list.
TEST(EnumNames, ViewNamesAreOneList) {
  EXPECT_EQ(view_names(), std::vector<std::string>(kViewNames.begin(), kViewNames.end()));
}

}  // namespace
}  // namespace umbra
