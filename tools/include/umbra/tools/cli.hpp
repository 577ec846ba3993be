#pragma once
// The `umbra` command line, callable in-process so tests can check exit codes and messages.

#include <iosfwd>

namespace umbra {

/// Exit codes: 0 success, 2 bad input or usage (one line on `err` naming the file and key path; an
/// output folder that cannot be written too), 1 internal error or the storage failing under a write
/// (a full disk: the line names the file; `umbra run --resume` continues), 3 interrupted (Ctrl-C /
/// SIGTERM; `umbra run --resume` continues), 4 `umbra compare` found the solvers further apart than
/// the ray grid's bound.
inline constexpr int kExitOk = 0;
inline constexpr int kExitInternal = 1;
inline constexpr int kExitStorage = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitInterrupted = 3;
inline constexpr int kExitDisagree = 4;

int run_cli(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

}  // namespace umbra
