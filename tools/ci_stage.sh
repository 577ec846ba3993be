# Sourced by tools/setup.sh and tools/ci_robustness.sh: each CI stage prints its wall time when it
# ends, with the load average (the machine may be shared). With UMBRA_STAGE_TIMES set (.ci/run
# does), every stage also appends "seconds<TAB>name" to that file for the summary at the end.
#   stage_begin "ASan build"; ...commands...; stage_end
stage_begin() {
  _stage_name=$1
  _stage_start=$SECONDS
  echo "== $_stage_name"
}
stage_end() {
  local took=$((SECONDS - _stage_start))
  printf '== %s: %d s (%d:%02d), load %s\n' "$_stage_name" "$took" $((took / 60)) $((took % 60)) \
    "$(cut -d' ' -f1-3 /proc/loadavg)"
  if [ -n "${UMBRA_STAGE_TIMES:-}" ]; then printf '%d\t%s\n' "$took" "$_stage_name" >>"$UMBRA_STAGE_TIMES"; fi
}
