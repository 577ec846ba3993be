// `umbra srp-table` through the command line in-process (issue 29): the files it writes equal the
// library's table, the SPAD file with --format spad, and its refusals with exit 2; a full disk
// exits 1 naming the file and keeps the table written before.
#include "umbra/scenario/scenario.hpp"
#include "umbra/scenario/srp_table.hpp"
#include "umbra/tools/cli.hpp"
#include "support/cli_runner.hpp"
#include "support/compare.hpp"
#include "support/temp_dir.hpp"

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace umbra {
namespace {

namespace fs = std::filesystem;
using test::cli;

const std::string kDish = UMBRA_SOURCE_DIR "/examples/dish_srp.json";

using test::read_file;

// The CLI makes the folder.
fs::path fresh_dir(const std::string& name) { return test::fresh_temp_dir("srp_table_" + name); }

TEST(CliSrpTable, WritesTheLibrarysTableAndItsSpadFile) {
  const fs::path dir = fresh_dir("dish");
  const auto r = cli({"srp-table", kDish, "--step-deg", "30", "--out", dir.string(), "--format", "spad", "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("91 rows (62 directions)"), std::string::npos) << r.out;
  SrpTableRequest request;
  request.step_deg = 30.0;
  const SrpTable table = srp_table(load_scenario(kDish), request);
  EXPECT_EQ(read_file(dir / "srp_table.csv"), srp_table_csv(table));
  EXPECT_EQ(read_file(dir / "srp_table.spad"), srp_table_spad(table));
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

// The real program under a file size limit standing for a full disk (RLIMIT_FSIZE with SIGXFSZ
// ignored: a write past it fails with EFBIG, as one fails with ENOSPC); its exit status.
int run_with_file_size_limit(const std::vector<std::string>& args, rlim_t limit, const fs::path& stderr_file) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    if (!freopen(stderr_file.c_str(), "w", stderr) || !freopen("/dev/null", "w", stdout)) _exit(125);
    signal(SIGXFSZ, SIG_IGN);
    const rlimit r{limit, limit};
    if (setrlimit(RLIMIT_FSIZE, &r) != 0) _exit(126);
    execv(UMBRA_EXE, argv.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// The table's files go through the library's one atomic writer: a full disk is exit 1 naming the
// file, and the table an earlier run wrote stays whole, with no temporary file beside it.
TEST(CliSrpTable, AFullDiskExitsOneNamingTheFileAndKeepsTheEarlierTable) {
  const fs::path dir = fresh_dir("full");
  ASSERT_EQ(cli({"srp-table", kDish, "--step-deg", "90", "--out", dir.string(), "--quiet"}).status, 0);
  const std::string earlier = read_file(dir / "srp_table.csv");
  ASSERT_LT(earlier.size(), 20'000u);
  const fs::path err = fs::temp_directory_path() / ("umbra_srp_table_full_" + std::to_string(::getpid()) + ".txt");
  EXPECT_EQ(run_with_file_size_limit(
                {"umbra", "srp-table", kDish, "--step-deg", "10", "--out", dir.string(), "--quiet"}, 20'000, err),
            kExitStorage);
  const std::string message = read_file(err);
  EXPECT_NE(message.find("srp_table.csv"), std::string::npos) << message;
  EXPECT_NE(message.find("cannot write: File too large"), std::string::npos) << message;
  EXPECT_EQ(read_file(dir / "srp_table.csv"), earlier);
  for (const auto& entry : fs::directory_iterator(dir)) {
    EXPECT_EQ(entry.path().filename(), "srp_table.csv") << "left beside the table: " << entry.path();
  }
  fs::remove(err);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace umbra
