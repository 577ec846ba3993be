#!/usr/bin/env bash
# CI robustness stage (issue 7): the test suite under ASan + UBSan, the TBB-parallel tests under
# TSan, and a short run of every libFuzzer target. Called from .ci/run after the Release tests.
#
#   tools/ci_robustness.sh            the ASan + UBSan suite and the fuzzers
#   env: UMBRA_FUZZ_SECONDS  seconds per fuzz target (default 30; 0 skips fuzzing)
#        UMBRA_FUZZ_SEED     libFuzzer seed (default 1: CI's short run is a regression gate whose
#                            verdict must be reproducible; `tools/fuzz.sh 600` with no seed set
#                            explores with a random seed each time)
#        UMBRA_ROBUSTNESS    stages to run, a subset of "asan tsan fuzz" (default "asan fuzz")
#        UMBRA_JOBS          build and test parallelism (default nproc)
#        UMBRA_WERROR        the fuzz build's (Clang's) warnings are errors (default ON; OFF to try
#                            another compiler). The GCC sanitizer builds keep warnings as warnings:
#                            GCC's manual recommends against -Werror with sanitizers, whose
#                            instrumentation raises false positives (-Wmaybe-uninitialized); the
#                            Release build (tools/setup.sh test) is GCC's -Werror gate.
# Needs clang and libclang-rt-14-dev for the fuzz stage (tools/setup.sh installs them).
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
jobs=${UMBRA_JOBS:-$(nproc)}
# TSan is not in the default: Debian's libtbb is not instrumented, so TSan cannot see TBB's task
# spawn and join and reports every variable a parallel_for body captures from its caller (a false
# race on each; see tests/sanitizers/tsan.supp). It becomes useful with a TSan-built oneTBB.
stages=${UMBRA_ROBUSTNESS:-asan fuzz}
fuzz_seconds=${UMBRA_FUZZ_SECONDS:-30}
werror=${UMBRA_WERROR:-ON}
source tools/ci_lib.sh
use_ccache "$root"

# The TSan subset: the tests that run our code on several TBB workers at once (the ray tracer's
# parallel tiles, the simulation's parallel steps, the CLI's --threads). Everything else is
# single-threaded and covered by the ASan run. The test filter is the tsan test preset's.
tsan_targets=(raytrace_test simulation_test cli_test)
[ -f tests/raytrace_adaptive_test.cpp ] && grep -q raytrace_adaptive tests/CMakeLists.txt && tsan_targets+=(raytrace_adaptive_test)

for stage in $stages; do
  case "$stage" in
    asan)
      stage_begin "ASan + UBSan: configure and build (preset asan, build-asan)"
      cmake --preset asan -DUMBRA_WERROR=OFF "${ccache_args[@]}" >/dev/null
      cmake --build --preset asan -j "$jobs"
      stage_end
      stage_begin "ASan + UBSan: ctest"
      ctest --preset asan -j "$jobs"
      stage_end
      ;;
    tsan)
      stage_begin "TSan: configure and build ${tsan_targets[*]} (preset tsan, build-tsan)"
      cmake --preset tsan -DUMBRA_WERROR=OFF "${ccache_args[@]}" >/dev/null
      cmake --build --preset tsan -j "$jobs" --target "${tsan_targets[@]}"
      stage_end
      # The preset's filter picks the multi-threaded tests of those programs (CMakePresets.json).
      stage_begin "TSan: ctest --preset tsan"
      ctest --preset tsan -j 1
      stage_end
      ;;
    fuzz)
      if [ "$fuzz_seconds" -gt 0 ]; then
        stage_begin "libFuzzer: build, then ${fuzz_seconds} s per target (build-fuzz)"
        # The gate fuzzes our own readers and clipper. fuzz_mesh feeds Debian's Assimp, which leaks
        # and loops on malformed input inside libassimp.so (tests/fuzz/regressions/README.md): its
        # findings are Assimp's, so it runs by hand (`tools/fuzz.sh 600 mesh`) and its corpus and
        # regressions are replayed by fuzz_regressions_test in every suite instead.
        UMBRA_WERROR=$werror UMBRA_JOBS=$jobs UMBRA_FUZZ_SEED=${UMBRA_FUZZ_SEED:-1} tools/fuzz.sh "$fuzz_seconds" scenario clip tle oem aem serve
        stage_end
      fi
      ;;
    *) echo "tools/ci_robustness.sh: unknown stage '$stage' (asan, tsan, fuzz)" >&2; exit 2 ;;
  esac
done
echo "== robustness stages passed: $stages"
