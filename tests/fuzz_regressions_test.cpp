// Every input that ever crashed a fuzzer (tests/fuzz/regressions/<target>/), and the seed corpora
// (tests/fuzz/corpus/<target>/), replayed through the fuzz targets' own entry points
// (tests/fuzz/fuzz_entry_points.hpp). Each must return normally: the entry points swallow
// InputError, so any exception or sanitizer report here is a bug coming back.
#include "fuzz/fuzz_entry_points.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "support/compare.hpp"

namespace umbra::fuzz {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> inputs(const std::string& target) {
  std::vector<fs::path> files;
  for (const char* kind : {"regressions", "corpus"}) {
    const fs::path dir = fs::path(UMBRA_FUZZ_DIR) / kind / target;
    if (!fs::is_directory(dir)) continue;
    for (const auto& entry : fs::directory_iterator(dir)) {
      if (entry.is_regular_file() && entry.path().filename() != "README.md") files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

void replay(const std::string& target, void (*entry)(const uint8_t*, size_t)) {
  const std::vector<fs::path> files = inputs(target);
  EXPECT_FALSE(files.empty()) << "no inputs for " << target;
  for (const fs::path& file : files) {
    const std::string bytes = test::read_file(file);
    EXPECT_NO_THROW(entry(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size())) << file;
  }
}

TEST(FuzzRegressions, Scenario) { replay("scenario", &scenario); }
TEST(FuzzRegressions, Mesh) { replay("mesh", &mesh); }
TEST(FuzzRegressions, Clip) { replay("clip", &clip); }
TEST(FuzzRegressions, Tle) { replay("tle", &tle); }
TEST(FuzzRegressions, Oem) { replay("oem", &oem); }
TEST(FuzzRegressions, Aem) { replay("aem", &aem); }
TEST(FuzzRegressions, Serve) { replay("serve", &serve_request); }

}  // namespace
}  // namespace umbra::fuzz
