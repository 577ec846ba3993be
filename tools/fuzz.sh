#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz, clang++ with ASan + UBSan) in build-fuzz and runs each
# for a fixed time from a copy of its seed corpus. Fails on any crash, leak, timeout or
# out-of-memory; the inputs that did it are left in $UMBRA_FUZZ_WORK/<target>/ (crash-*, leak-*,
# timeout-*, oom-*). Each one found goes into tests/fuzz/regressions/<target>/ (replayed by
# tests/fuzz_regressions_test.cpp) together with its fix.
#
#   tools/fuzz.sh [SECONDS] [TARGET...]      default 60 s each, every target built
#   env: UMBRA_FUZZ_SECONDS (overrides the default), UMBRA_FUZZ_SEED (libFuzzer's -seed; unset:
#        a random seed per run), UMBRA_FUZZ_BUILD_DIR (build-fuzz),
#        UMBRA_FUZZ_WORK (a temporary folder), UMBRA_JOBS (build parallelism, and the fuzzers run at
#        once unless UMBRA_FUZZ_PARALLEL says), UMBRA_FUZZ_NO_BUILD=1,
#        UMBRA_WERROR (ON: warnings are errors, as tools/ci_robustness.sh builds; default OFF)
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
seconds=${1:-${UMBRA_FUZZ_SECONDS:-60}}
[ $# -gt 0 ] && shift
build=${UMBRA_FUZZ_BUILD_DIR:-$root/build-fuzz}
jobs=${UMBRA_JOBS:-$(nproc)}
work=${UMBRA_FUZZ_WORK:-$(mktemp -d "${TMPDIR:-/tmp}/umbra-fuzz.XXXXXX")}
# use_ccache: compile through ccache when it is installed.
source "$root/tools/ci_lib.sh"
use_ccache "$root"

if ! command -v clang++ >/dev/null; then
  echo "tools/fuzz.sh: clang++ not found (apt-get install clang libclang-rt-14-dev)" >&2
  exit 2
fi

if [ "${UMBRA_FUZZ_NO_BUILD:-0}" != 1 ]; then
  echo "== configuring fuzz targets (clang++, ASan + UBSan + libFuzzer) in $build"
  cmake -S "$root" -B "$build" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
    -DUMBRA_SANITIZE=address -DUMBRA_BUILD_FUZZ=ON -DUMBRA_BUILD_TESTS=OFF -DUMBRA_BUILD_BENCH=OFF \
    -DUMBRA_WERROR="${UMBRA_WERROR:-OFF}" "${ccache_args[@]}" >/dev/null
fi
# The `fuzz` target builds every fuzzer this tree has (TLE, OEM and AEM join once core builds
# their readers, tests/fuzz/readers.cmake); with no TARGET given, all of them run.
targets=("$@")
if [ "${UMBRA_FUZZ_NO_BUILD:-0}" != 1 ]; then
  if [ ${#targets[@]} -eq 0 ]; then
    echo "== building all fuzz targets"
    cmake --build "$build" -j "$jobs" --target fuzz
  else
    echo "== building: ${targets[*]}"
    cmake --build "$build" -j "$jobs" --target "${targets[@]/#/fuzz_}"
  fi
fi
if [ ${#targets[@]} -eq 0 ]; then
  for exe in "$build"/tests/fuzz/fuzz_*; do [ -x "$exe" ] && targets+=("$(basename "$exe" | sed 's/^fuzz_//')"); done
fi

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
# The libraries we do not build and whose leaks are not ours (tests/sanitizers/lsan.supp says why).
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$root/tests/sanitizers/lsan.supp:print_suppressions=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# Each fuzzer is one process on one core: UMBRA_FUZZ_PARALLEL of them (default UMBRA_JOBS) run at
# once, each for the full SECONDS, so CI's 2 cores fuzz the six targets in three rounds, not six.
parallel=${UMBRA_FUZZ_PARALLEL:-$jobs}

# Fuzzes target $1 from a copy of its corpus; the verdict goes to $work/$1/status (0: no finding).
fuzz_one() {
  local t=$1 status=0
  local extra=()
  [ -f "$root/tests/fuzz/$t.dict" ] && extra=(-dict="$root/tests/fuzz/$t.dict")
  [ -n "${UMBRA_FUZZ_SEED:-}" ] && extra+=(-seed="$UMBRA_FUZZ_SEED")
  # -timeout: one input may take 10 s at most (a hang); -rss_limit_mb: a parse may not need 2 GiB.
  (cd "$work/$t" && "$build/tests/fuzz/fuzz_$t" corpus "${extra[@]}" -max_total_time="$seconds" -timeout=10 \
     -rss_limit_mb=2048 -max_len=8192 -print_final_stats=1 -artifact_prefix="$work/$t/" >"$work/$t/log.txt" 2>&1) ||
    status=$?
  echo "$status" >"$work/$t/status"
}

failed=()
ran=()
running=0
for t in "${targets[@]}"; do
  exe="$build/tests/fuzz/fuzz_$t"
  [ -x "$exe" ] || { echo "tools/fuzz.sh: $exe was not built" >&2; failed+=("$t"); continue; }
  mkdir -p "$work/$t/corpus"
  if [ -d "$root/tests/fuzz/corpus/$t" ]; then cp -r "$root/tests/fuzz/corpus/$t/." "$work/$t/corpus/"; fi
  if [ -d "$root/tests/fuzz/regressions/$t" ]; then cp -r "$root/tests/fuzz/regressions/$t/." "$work/$t/corpus/"; fi
  rm -f "$work/$t/corpus/README.md" "$work/$t/status"
  echo "== fuzz_$t for ${seconds} s"
  fuzz_one "$t" &
  ran+=("$t")
  running=$((running + 1))
  if [ "$running" -ge "$parallel" ]; then
    wait -n || true
    running=$((running - 1))
  fi
done
wait
for t in "${ran[@]}"; do
  if [ "$(cat "$work/$t/status" 2>/dev/null)" != 0 ]; then
    echo "!! fuzz_$t failed; log and reproducer in $work/$t:" >&2
    # Enough to reproduce from the CI log alone: the broken property or sanitizer report, the
    # first frames, and the input as base64 (`base64 -d > crash` and run the fuzzer on it).
    grep -E "ERROR|SUMMARY|what\(\)|Test unit written|Base64|^ *#[0-9]+ |==[0-9]+==" "$work/$t/log.txt" | head -40 >&2 || true
    failed+=("$t")
  else
    echo -n "fuzz_$t: "
    grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "$work/$t/log.txt" | tr '\n' ' '
    echo
  fi
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "tools/fuzz.sh: FAILED: ${failed[*]} (inputs in $work)" >&2
  exit 1
fi
echo "tools/fuzz.sh: ${#targets[@]} targets, ${seconds} s each, no findings"
