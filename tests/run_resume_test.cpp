// An interrupted run loses nothing: killing `umbra run` mid-way (politely with SIGINT, or with
// SIGKILL, which may cut a row in half) and continuing with --resume gives byte-identical CSVs.
#include "umbra/tools/cli.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <optional>
#include <thread>

#include "support/compare.hpp"
#include "support/sanitizer.hpp"

namespace umbra {
namespace {

namespace fs = std::filesystem;

// Both runs' copies of one output file, compared as text (the first differing row is reported).
::testing::AssertionResult same_file(const fs::path& dir, const std::string& file) {
  return test::same_text(test::read_file(dir / "full" / file), test::read_file(dir / "cut" / file));
}

// How a child runs: where its stderr goes, and a file size limit standing for a full disk
// (RLIMIT_FSIZE with SIGXFSZ ignored: a write past it fails with EFBIG, as one fails with ENOSPC).
struct ChildOptions {
  fs::path stderr_file = "/dev/null";
  std::optional<rlim_t> file_size_limit;
};

// Runs the real program (signals need a process of its own); returns the child's pid.
pid_t spawn(const std::vector<std::string>& args, const ChildOptions& options = {}) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    setenv("UMBRA_PLOT_SCRIPT", "/nonexistent", 1);  // curves are not what this test is about
    freopen(options.stderr_file.c_str(), "w", stderr);
    freopen("/dev/null", "w", stdout);
    if (options.file_size_limit) {
      signal(SIGXFSZ, SIG_IGN);
      const rlimit limit{*options.file_size_limit, *options.file_size_limit};
      if (setrlimit(RLIMIT_FSIZE, &limit) != 0) _exit(126);
    }
    execv(UMBRA_EXE, argv.data());
    _exit(127);
  }
  return pid;
}

int wait_for(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

class RunResume : public ::testing::Test {
 protected:
  fs::path dir = fs::temp_directory_path() /
                 ("umbra_resume_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
  fs::path scenario;
  void SetUp() override {
    fs::remove_all(dir);
    fs::create_directories(dir);
    // The paper's single-axis experiment over 25 days: long enough (~2 s) to be stopped mid-way.
    // A sanitizer build, ten times slower, runs 5 days, which take as long there and still write
    // ten times the rows interrupt() waits for (tests/support/sanitizer.hpp).
    nlohmann::json j =
        nlohmann::json::parse(std::ifstream(std::string(UMBRA_SOURCE_DIR) + "/examples/paper_single_axis_day.json"));
    j["duration_s"] = test::sanitized_count(25, 5) * 86400;
    scenario = dir / "long.json";
    std::ofstream(scenario) << j.dump();
  }
  void TearDown() override { fs::remove_all(dir); }

  std::vector<std::string> flags;  // more options for every run

  std::vector<std::string> run_args(const fs::path& out, bool resume) {
    std::vector<std::string> a = {"umbra", "run", scenario.string(), "--quiet", "--out", out.string()};
    if (resume) a.push_back("--resume");
    a.insert(a.end(), flags.begin(), flags.end());
    return a;
  }

  // Starts a run, waits until it has written some rows, then sends `sig`. Returns false when the
  // run finished before it could be stopped (a very fast machine): the caller then skips.
  bool interrupt(const fs::path& out, int sig, int& status) {
    const pid_t pid = spawn(run_args(out, false));
    const fs::path partial = out / "timeseries.csv.partial";
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    std::error_code ec;
    while (std::chrono::steady_clock::now() < deadline) {
      if (fs::exists(partial) && fs::file_size(partial, ec) > 200'000) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    kill(pid, sig);
    status = wait_for(pid);
    return !fs::exists(out / "timeseries.csv");
  }
};

TEST_F(RunResume, SigintThenResumeGivesByteIdenticalFiles) {
  ASSERT_EQ(wait_for(spawn(run_args(dir / "full", false))), kExitOk);
  int status = 0;
  if (!interrupt(dir / "cut", SIGINT, status)) GTEST_SKIP() << "the run finished before it could be interrupted";
  EXPECT_EQ(status, kExitInterrupted);
  EXPECT_TRUE(fs::exists(dir / "cut" / "timeseries.csv.partial"));
  EXPECT_FALSE(fs::exists(dir / "cut" / "summary.json"));
  ASSERT_EQ(wait_for(spawn(run_args(dir / "cut", true))), kExitOk);
  EXPECT_TRUE(same_file(dir, "timeseries.csv"));
  EXPECT_TRUE(same_file(dir, "faces.csv"));
  auto summary = [&](const fs::path& p) {
    nlohmann::json j = nlohmann::json::parse(std::ifstream(p / "summary.json"));
    j.erase("run_seconds");
    return j;
  };
  EXPECT_EQ(summary(dir / "full"), summary(dir / "cut"));
}

TEST_F(RunResume, SigkillMidRowThenResumeGivesByteIdenticalFiles) {
  ASSERT_EQ(wait_for(spawn(run_args(dir / "full", false))), kExitOk);
  int status = 0;
  if (!interrupt(dir / "cut", SIGKILL, status)) GTEST_SKIP() << "the run finished before it could be killed";
  ASSERT_EQ(wait_for(spawn(run_args(dir / "cut", true))), kExitOk);
  EXPECT_TRUE(same_file(dir, "timeseries.csv"));
}

// strings.csv resumes like the other files (it was cut to the resumed steps): the paper's power
// example over half a day, each string's operating point at every step.
TEST_F(RunResume, StringsCsvResumesByteIdentical) {
  nlohmann::json j =
      nlohmann::json::parse(std::ifstream(std::string(UMBRA_SOURCE_DIR) + "/examples/paper_single_axis_power.json"));
  j["duration_s"] = 43200;
  std::ofstream(scenario) << j.dump();
  flags = {"--strings"};
  ASSERT_EQ(wait_for(spawn(run_args(dir / "full", false))), kExitOk);
  int status = 0;
  if (!interrupt(dir / "cut", SIGINT, status)) GTEST_SKIP() << "the run finished before it could be interrupted";
  EXPECT_EQ(status, kExitInterrupted);
  EXPECT_TRUE(fs::exists(dir / "cut" / "strings.csv.partial"));
  ASSERT_EQ(wait_for(spawn(run_args(dir / "cut", true))), kExitOk);
  EXPECT_TRUE(same_file(dir, "strings.csv"));
  EXPECT_TRUE(same_file(dir, "timeseries.csv"));
}

// A file the scenario reads, edited while the run was interrupted: the resume refuses with exit 2
// and names the file by its key, instead of mixing two spacecraft's rows in one file.
TEST_F(RunResume, AMeshEditedSinceTheInterruptionIsRefusedByItsKey) {
  fs::copy_file(fs::path(UMBRA_TEST_DATA_DIR) / "meshes" / "box.obj", dir / "box.obj");
  nlohmann::json j = nlohmann::json::parse(std::ifstream(scenario));
  j["body"].push_back(
      {{"type", "mesh"}, {"name", "antenna"}, {"file", "box.obj"}, {"scale", 0.2}, {"offset_m", {0.0, 0.0, -2.0}}});
  std::ofstream(scenario) << j.dump();
  int status = 0;
  if (!interrupt(dir / "cut", SIGINT, status)) GTEST_SKIP() << "the run finished before it could be interrupted";
  const std::string mesh = test::read_file(dir / "box.obj");
  std::ofstream(dir / "box.obj", std::ios::app) << "# edited\n";
  ChildOptions options;
  options.stderr_file = dir / "stderr.txt";
  EXPECT_EQ(wait_for(spawn(run_args(dir / "cut", true), options)), kExitBadInput);
  const std::string message = test::read_file(options.stderr_file);
  const std::string key = "body[" + std::to_string(j["body"].size() - 1) + "].file";
  EXPECT_NE(message.find(key + " box.obj changed since the interrupted run"), std::string::npos) << message;
  std::ofstream(dir / "box.obj", std::ios::binary | std::ios::trunc) << mesh;
  EXPECT_EQ(wait_for(spawn(run_args(dir / "cut", true))), kExitOk);
}

// A full disk while the rows stream: exit 1 naming the file and the reason, and the rows written
// before stay resumable; the resume, with room again, ends with an uninterrupted run's files.
TEST_F(RunResume, AFullDiskExitsOneNamingTheFileAndTheRunResumes) {
  ASSERT_EQ(wait_for(spawn(run_args(dir / "full", false))), kExitOk);
  ChildOptions cramped;
  cramped.stderr_file = dir / "stderr.txt";
  cramped.file_size_limit = 300'000;  // a few hundred steps of timeseries.csv
  EXPECT_EQ(wait_for(spawn(run_args(dir / "cut", false), cramped)), kExitStorage);
  const std::string message = test::read_file(cramped.stderr_file);
  EXPECT_NE(message.find(".csv.partial: cannot write: File too large"), std::string::npos) << message;
  EXPECT_FALSE(fs::exists(dir / "cut" / "timeseries.csv"));
  ASSERT_EQ(wait_for(spawn(run_args(dir / "cut", true))), kExitOk);
  EXPECT_TRUE(same_file(dir, "timeseries.csv"));
  EXPECT_TRUE(same_file(dir, "faces.csv"));
}

// An output folder that cannot be created (here a regular file stands in its path) is the user's
// to fix, not the storage failing: exit 2 naming the folder, as any bad input, not 1.
TEST_F(RunResume, AnOutputFolderThatCannotBeCreatedIsBadInputNamingIt) {
  std::ofstream(dir / "a_file") << "not a folder";
  ChildOptions options;
  options.stderr_file = dir / "stderr.txt";
  EXPECT_EQ(wait_for(spawn(run_args(dir / "a_file" / "out", false), options)), kExitBadInput);
  const std::string message = test::read_file(options.stderr_file);
  EXPECT_NE(message.find((dir / "a_file" / "out").string() + ": cannot create folder"), std::string::npos) << message;
  EXPECT_EQ(wait_for(spawn(run_args(dir / "a_file", false), options)), kExitBadInput);
}

TEST_F(RunResume, ResumeRefusesWhatItCannotContinue) {
  EXPECT_EQ(wait_for(spawn(run_args(dir / "nothing", true))), kExitBadInput);
  ASSERT_EQ(wait_for(spawn({"umbra", "run", "--quiet", "--out", (dir / "done").string()})), kExitOk);
  EXPECT_EQ(wait_for(spawn({"umbra", "run", "--quiet", "--out", (dir / "done").string(), "--resume"})), kExitBadInput);
}

}  // namespace
}  // namespace umbra
