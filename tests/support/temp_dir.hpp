#pragma once
// A scratch folder of this test process: named by the test and the process id, so that parallel
// ctest runs and reruns never share one, and emptied first, so that nothing a run left counts.

#include <unistd.h>

#include <filesystem>
#include <string>

namespace umbra::test {

/// temp_directory_path()/umbra_<name>_<pid>, removed if it exists (not created).
inline std::filesystem::path fresh_temp_dir(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("umbra_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir;
}

}  // namespace umbra::test
