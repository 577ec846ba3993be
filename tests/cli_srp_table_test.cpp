// `umbra srp-table` through the command line in-process (issue 29): the files it writes equal the
// library's table, the SPAD file with --format spad, and its refusals with exit 2.
#include "umbra/scenario/scenario.hpp"
#include "umbra/scenario/srp_table.hpp"
#include "umbra/tools/cli.hpp"
#include "support/cli_runner.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <unistd.h>
#include <string>

namespace umbra {
namespace {

namespace fs = std::filesystem;
using test::cli;

const std::string kDish = UMBRA_SOURCE_DIR "/examples/dish_srp.json";

std::string read(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("umbra_srp_table_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

TEST(CliSrpTable, WritesTheLibrarysTableAndItsSpadFile) {
  const fs::path dir = fresh_dir("dish");
  const auto r = cli({"srp-table", kDish, "--step-deg", "30", "--out", dir.string(), "--format", "spad", "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("91 rows (62 directions)"), std::string::npos) << r.out;
  SrpTableRequest request;
  request.step_deg = 30.0;
  const SrpTable table = srp_table(load_scenario(kDish), request);
  EXPECT_EQ(read(dir / "srp_table.csv"), srp_table_csv(table));
  EXPECT_EQ(read(dir / "srp_table.spad"), srp_table_spad(table));
  EXPECT_FALSE(fs::exists(dir / "srp_table.csv.partial"));
  fs::remove_all(dir);
}

TEST(CliSrpTable, RefusesWhatItCannotTabulateWithExit2) {
  const fs::path dir = fresh_dir("refused");
  // The default scenario has no "srp" block.
  auto r = cli({"srp-table", "--step-deg", "10", "--out", dir.string()});
  EXPECT_EQ(r.status, kExitBadInput);
  EXPECT_NE(r.err.find("\"srp\" block"), std::string::npos) << r.err;
  r = cli({"srp-table", kDish, "--step-deg", "7", "--out", dir.string()});
  EXPECT_EQ(r.status, kExitBadInput);
  EXPECT_NE(r.err.find("step_deg"), std::string::npos) << r.err;
  r = cli({"srp-table", kDish, "--step-deg", "22.5", "--format", "spad", "--out", dir.string()});
  EXPECT_EQ(r.status, kExitBadInput);
  EXPECT_NE(r.err.find("whole-degree"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "srp_table.csv"));
  r = cli({"srp-table", kDish, "--format", "xml"});
  EXPECT_EQ(r.status, kExitBadInput);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace umbra
