# shellcheck shell=bash
# Shell functions the build scripts share (sourced by tools/setup.sh, tools/ci_robustness.sh and
# tools/fuzz.sh).
#
# Stage times: each CI stage prints its wall time when it ends, with the load average (the machine
# may be shared). With UMBRA_STAGE_TIMES set (.ci/run does), every stage also appends
# "seconds<TAB>name" to that file for the summary at the end of the log.
#   stage_begin "ASan build"; ...commands...; stage_end
# Each stage also prints the CPU seconds its commands used (user + system of the processes it
# waited for): on a shared machine the wall time depends on the load, the CPU time hardly does.
stage_begin() {
  _stage_name=$1
  _stage_start=$SECONDS
  _children_cpu
  _stage_cpu=$_cpu
  echo "== $_stage_name"
}
stage_end() {
  _children_cpu
  local took=$((SECONDS - _stage_start)) cpu=$((_cpu - _stage_cpu))
  printf '== %s: %d s (%d:%02d), CPU %d s, load %s\n' "$_stage_name" "$took" $((took / 60)) $((took % 60)) "$cpu" \
    "$(cut -d' ' -f1-3 /proc/loadavg)"
  if [ -n "${UMBRA_STAGE_TIMES:-}" ]; then printf '%d\t%s (CPU %d s)\n' "$took" "$_stage_name" "$cpu" >>"$UMBRA_STAGE_TIMES"; fi
}
# Sets _cpu to the CPU seconds of this shell's finished children so far, from the builtin `times`
# (its second line, "XmY.YYYs XmY.YYYs": user and system). `times` runs in this shell: in $(...)
# its subshell would start with no children's time.
_children_cpu() {
  local f
  f=$(mktemp "${TMPDIR:-/tmp}/umbra-times.XXXXXX")
  times >"$f"
  _cpu=$(awk 'NR == 2 { s = 0; for (i = 1; i <= 2; i++) { split($i, a, /[ms]/); s += a[1] * 60 + a[2] } printf "%d", s }' "$f")
  rm -f "$f"
}

# The compiler cache: with ccache installed (tools/setup.sh test installs it), every build tree
# compiles through it, so a second CI run, or a tree configured again, compiles only what changed.
# CCACHE_BASEDIR (default: the source tree) makes the cached commands relative, so another clone
# of the same commit hits the Release objects too; the sanitizer and fuzz trees, built with -g,
# hit from their own path only (ccache hashes the folder into their debug information).
# Sets the array ccache_args to the CMake option, or to nothing without ccache (or with
# UMBRA_CCACHE=0).
#   use_ccache ROOT; cmake ... "${ccache_args[@]}"
# shellcheck disable=SC2034  # ccache_args is read by the scripts that source this file
use_ccache() {
  ccache_args=()
  if [ "${UMBRA_CCACHE:-1}" != 0 ] && command -v ccache >/dev/null 2>&1; then
    ccache_args=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
    export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$1}
    # The precompiled headers (UMBRA_PCH): without these, ccache compiles every file that uses
    # one uncached. pch_defines: the header's macros are hashed with it; time_macros: ours use
    # no __DATE__ or __TIME__.
    export CCACHE_SLOPPINESS=${CCACHE_SLOPPINESS:-pch_defines,time_macros}
  fi
}
