// libFuzzer target: the scenario parser on arbitrary bytes must only ever throw InputError.
#include "fuzz_entry_points.hpp"

#include "umbra/scenario/scenario.hpp"

#include <filesystem>
#include <string_view>
#include <unistd.h>

namespace umbra::fuzz {

void scenario(const uint8_t* data, size_t size) {
  // An empty folder per process: relative "mesh" files are simply not found, never a user file.
  static const std::filesystem::path base = [] {
    std::filesystem::path p = std::filesystem::temp_directory_path() / ("umbra-fuzz-scn-" + std::to_string(getpid()));
    std::filesystem::create_directories(p);
    return p;
  }();
  swallow_input_errors([&] { (void)parse_scenario(as_text(data, size), "fuzz.json", base); });
}

}  // namespace umbra::fuzz

UMBRA_FUZZ_TARGET(umbra::fuzz::scenario);
