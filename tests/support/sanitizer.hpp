#pragma once
// How much of a long property test a sanitizer build runs.
//
// Under ASan + UBSan (-O1, the asan preset) the numeric loops and whole `umbra run`s of a few tests
// run 10 to 25 times slower than in Release (the random Sun paths of contour_shadow_test: 2 s
// against 52 s; a 25-day run of run_resume_test: 1.5 s against 25 s). The sanitizer stage is there
// to catch memory and undefined-behaviour errors on every code path, and a test's first cases
// already take its paths; the Release suite, which CI runs first, still runs every case. So those
// tests run a fixed fraction of their cases, or a shorter run, in a sanitizer build, and say so in
// a comment where they call this.
#include <algorithm>

namespace umbra::test {

#if defined(UMBRA_SANITIZE_address) || defined(UMBRA_SANITIZE_thread)
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif

/// `n` in a Release build; `n / divisor`, at least 1, in a sanitizer build.
constexpr int sanitized_count(int n, int divisor) { return kSanitized ? std::max(1, n / divisor) : n; }

}  // namespace umbra::test
