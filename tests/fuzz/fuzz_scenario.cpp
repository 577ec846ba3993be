// libFuzzer target: the scenario parser on arbitrary bytes must only ever throw InputError.
#include "fuzz_entry_points.hpp"

#include "umbra/model/error.hpp"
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
  try {
    (void)parse_scenario(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.json", base);
  } catch (const InputError&) {
  }
}

}  // namespace umbra::fuzz

#ifndef UMBRA_FUZZ_NO_MAIN
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  umbra::fuzz::scenario(data, size);
  return 0;
}
#endif
