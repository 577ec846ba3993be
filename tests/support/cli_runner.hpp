#pragma once
// The command line run in-process, as a user types it: status, stdout and stderr.

#include "umbra/tools/cli.hpp"

#include <sstream>
#include <string>
#include <vector>

namespace umbra::test {

struct CliResult {
  int status;
  std::string out;
  std::string err;
};

/// `umbra <args...>` through run_cli.
inline CliResult cli(std::vector<std::string> args) {
  args.insert(args.begin(), "umbra");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  std::ostringstream out, err;
  const int status = run_cli(static_cast<int>(argv.size()), argv.data(), out, err);
  return {status, out.str(), err.str()};
}

}  // namespace umbra::test
