// The one writer of every file a run or a job leaves: checked writes, atomic replacement, and a
// full disk reported with the file and the reason. A full disk is a file size limit here
// (RLIMIT_FSIZE with SIGXFSZ ignored, so a write past it fails with EFBIG), set in a forked child
// so that this process keeps writing freely.
#include "umbra/model/error.hpp"
#include "umbra/model/output_file.hpp"

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <string>

namespace umbra {
namespace {

namespace fs = std::filesystem;

class OutputFileTest : public ::testing::Test {
 protected:
  fs::path dir = fs::temp_directory_path() / ("umbra_output_file_" + std::to_string(::getpid()) + "_" +
                                              ::testing::UnitTest::GetInstance()->current_test_info()->name());
  void SetUp() override {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }

  size_t files_in_dir() const {
    size_t n = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
    return n;
  }

  // Runs `body` in a child limited to `limit` bytes per file; returns what it wrote to the pipe
  // (the StorageError's text) and whether it exited 0.
  static std::pair<std::string, bool> with_file_size_limit(rlim_t limit, const std::function<void(int fd)>& body) {
    int pipe_fd[2];
    if (::pipe(pipe_fd) != 0) return {"pipe failed", false};
    const pid_t pid = ::fork();
    if (pid == 0) {
      ::close(pipe_fd[0]);
      ::signal(SIGXFSZ, SIG_IGN);
      const rlimit rl{limit, limit};
      if (::setrlimit(RLIMIT_FSIZE, &rl) != 0) ::_exit(3);
      body(pipe_fd[1]);
      ::_exit(0);
    }
    ::close(pipe_fd[1]);
    std::string text;
    char buf[512];
    for (ssize_t n; (n = ::read(pipe_fd[0], buf, sizeof buf)) > 0;) text.append(buf, static_cast<size_t>(n));
    ::close(pipe_fd[0]);
    int status = 0;
    ::waitpid(pid, &status, 0);
    return {text, WIFEXITED(status) && WEXITSTATUS(status) == 0};
  }

  static void say(int fd, const std::string& text) {
    if (::write(fd, text.data(), text.size()) < 0) ::_exit(4);
  }
};

TEST_F(OutputFileTest, ReplacesAFileWholeAndLeavesNoTemporaryFile) {
  const fs::path file = dir / "status.json";
  write_file_atomically(file, "first\n");
  EXPECT_EQ(read_whole_file(file), "first\n");
  write_file_atomically(file, "second, longer\n");
  EXPECT_EQ(read_whole_file(file), "second, longer\n");
  EXPECT_EQ(files_in_dir(), 1u);
}

TEST_F(OutputFileTest, AFullDiskNamesTheFileKeepsTheOldOneAndRemovesTheTemporary) {
  const fs::path file = dir / "summary.json";
  write_file_atomically(file, "old\n");
  const auto [message, ok] = with_file_size_limit(1000, [&](int fd) {
    try {
      write_file_atomically(file, std::string(5000, 'x'));
      say(fd, "no error");
    } catch (const StorageError& e) {  // the storage failed, not the folder: exit 1, resumable
      say(fd, e.what());
    }
  });
  EXPECT_TRUE(ok);
  EXPECT_NE(message.find("summary.json"), std::string::npos) << message;
  EXPECT_NE(message.find("File too large"), std::string::npos) << message;
  EXPECT_EQ(read_whole_file(file), "old\n");
  EXPECT_EQ(files_in_dir(), 1u);
}

TEST_F(OutputFileTest, AStreamKeepsWhatWasWrittenBeforeTheDiskFilledAndAppendsAfter) {
  const fs::path file = dir / "rows.csv.partial";
  const std::string row = std::string(99, 'r') + "\n";
  const auto [message, ok] = with_file_size_limit(2000, [&](int fd) {
    try {
      OutputFile out(file);
      for (int i = 0; i < 100; ++i) out.write(row);
      out.flush();
      say(fd, "no error");
    } catch (const StorageError& e) {
      say(fd, e.what());
    }
  });
  EXPECT_TRUE(ok);
  EXPECT_NE(message.find("rows.csv.partial: cannot write: File too large"), std::string::npos) << message;
  // Everything up to the limit reached the file; appending continues after it.
  EXPECT_EQ(fs::file_size(file), 2000u);
  {
    OutputFile more(file, OutputFile::Mode::append);
    more.write("end\n");
    more.commit(dir / "rows.csv");
  }
  EXPECT_FALSE(fs::exists(file));
  EXPECT_EQ(fs::file_size(dir / "rows.csv"), 2004u);
}

// A folder that cannot be written is the user's to fix (another --out): an OutputError, not a
// StorageError.
TEST_F(OutputFileTest, OpeningFailuresNameTheFile) {
  try {
    OutputFile missing(dir / "absent.partial", OutputFile::Mode::append);
    FAIL() << "appending to a missing file was accepted";
  } catch (const StorageError& e) {
    FAIL() << "not a storage failure: " << e.what();
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("absent.partial: cannot reopen: No such file"), std::string::npos) << e.what();
  }
  try {
    write_file_atomically(dir / "no" / "such" / "folder.json", "x");
    FAIL() << "a file in a missing folder was accepted";
  } catch (const StorageError& e) {
    FAIL() << "not a storage failure: " << e.what();
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("folder.json"), std::string::npos) << e.what();
  }
  EXPECT_EQ(read_whole_file(dir / "absent"), std::nullopt);
}

}  // namespace
}  // namespace umbra
