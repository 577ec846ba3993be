#!/bin/sh
# `umbra run` under mpirun (issue 17): the files of 2 and 3 ranks (an uneven split) are the bytes
# one process writes, for a Walker and a TLE-file constellation and for one spacecraft with power
# and strings.csv split into step blocks; ranks that loaded different scenarios are refused; a rank killed mid-run fails the
# run within a bounded time naming the rank, and --resume under another rank count ends with the
# uninterrupted run's bytes; an output folder that cannot be made exits 2, a full disk 1.
# Spacecraft that carry state from step to step (issue 27: thermal panels, a power_system): one on
# 1, 2 and 3 ranks, and a constellation mixing them with stateless ones, give the single process's
# bytes, power_budget.csv included, and so does --resume after a run cut short under another rank
# count.
#   mpi_run_test.sh UMBRA MPIEXEC SOURCE_DIR WORK_DIR
set -u
umbra=$1
mpiexec=$2
src=$3
work=$4
rm -rf "$work"
mkdir -p "$work"
# Containers: the shared-memory transport's single-copy mode needs ptrace.
export OMPI_MCA_btl_vader_single_copy_mechanism=none
# In the ASan stage: Open MPI never frees what MPI_Init allocates and unloads its plugins before
# LeakSanitizer looks, so its leaks cannot be suppressed by library ("<unknown module>"). Leaks
# are off for the MPI processes only; every other test, all of our code, keeps leak checking.
if [ -n "${ASAN_OPTIONS:-}" ]; then export ASAN_OPTIONS="$ASAN_OPTIONS:detect_leaks=0"; fi
# The curves (matplotlib) are not what is tested here, and would be most of the time.
export UMBRA_PLOT_SCRIPT="$work/no-curves.py"
mpirun() { "$mpiexec" --allow-run-as-root --oversubscribe -n "$@"; }
status=0
fail() {
  echo "FAIL: $*"
  status=1
}

# The same files, byte for byte; summary.json without its timing.
same_files() {
  if [ ! -e "$2/summary.json" ]; then
    fail "$2 holds no complete run"
    return
  fi
  for f in timeseries.csv faces.csv; do
    [ -e "$1/$f" ] || fail "$1/$f is missing"
  done
  # Every table (timeseries, faces, srp, strings, power_budget), and no other.
  for f in "$1"/*.csv; do
    cmp -s "$f" "$2/$(basename "$f")" || fail "$2/$(basename "$f") differs from $f"
  done
  for f in "$2"/*.csv; do
    [ -e "$1/$(basename "$f")" ] || fail "$2/$(basename "$f") is not in $1"
  done
  # daily.csv and faces_daily.csv, for the runs over a day (the ten-day run killed and resumed): the
  # curves' source (the loops above compare them too; named here so a run over a day must have both).
  if [ -e "$1/daily.csv" ]; then
    for f in daily.csv faces_daily.csv; do
      [ -e "$1/$f" ] || fail "$1/$f is missing"
      cmp -s "$1/$f" "$2/$f" || fail "$2/$f differs from $1/$f"
    done
  fi
  grep -v '"run_seconds"' "$1/summary.json" >"$work/a.json"
  grep -v '"run_seconds"' "$2/summary.json" >"$work/b.json"
  cmp -s "$work/a.json" "$work/b.json" || fail "$2/summary.json differs from $1/summary.json"
  # The masks of the worst step (the EXR files carry their time of writing, so the PNGs and step.json).
  for f in "$1"/masks/*.png "$1"/masks/step.json; do
    [ -e "$f" ] || continue
    cmp -s "$f" "$2/masks/$(basename "$f")" || fail "$2/masks/$(basename "$f") differs"
  done
}

# The example at one face sample per m^2: this test is about the partition and the merge (every
# file, faces.csv included, byte for byte), and the default density's face rays would be two thirds
# of its time, past its budget under ASan.
walker=$work/walker.json
sed 's/"samples_per_cell": 1}/"samples_per_cell": 1, "face_samples_per_m2": 1}/' \
  "$src/examples/constellation_walker.json" >"$walker"
grep -q '"face_samples_per_m2": 1' "$walker" || fail "the Walker example's solver line changed: update this test's sed"
"$umbra" run "$walker" --out "$work/w1" --threads 1 >"$work/w1.log" 2>&1 || fail "single-process Walker run: $(cat "$work/w1.log")"
for n in 2 3; do
  mpirun "$n" "$umbra" run "$walker" --out "$work/w$n" --threads 1 >"$work/w$n.log" 2>&1 ||
    fail "mpirun -n $n Walker run: $(tail -5 "$work/w$n.log")"
  grep -q "on $n MPI ranks" "$work/w$n.log" || fail "-n $n: no 'on $n MPI ranks' in the header"
  same_files "$work/w1" "$work/w$n"
done
[ "$(grep -c ',walker-P[1-3]-S[1-8],' "$work/w1/timeseries.csv")" -eq $((24 * 1441 * 2)) ] ||
  fail "timeseries.csv does not hold 24 satellites x 1441 steps x 2 panels"

# An output folder that cannot be created (a regular file in its path) is bad input: exit 2 naming
# it. A full disk under rank 0 (a file size limit on the ranks, not on mpirun, whose shared memory
# needs the room) is the storage failing: exit 1 naming the file; --resume with room again ends
# with the uninterrupted run's bytes.
echo "not a folder" >"$work/a_file"
mpirun 2 "$umbra" run "$walker" --out "$work/a_file/out" --threads 1 >"$work/nodir.log" 2>&1
code=$?
[ "$code" -eq 2 ] || fail "an output folder that cannot be created exited $code, not 2"
grep -q "a_file/out: cannot create folder" "$work/nodir.log" || fail "the folder is not named: $(cat "$work/nodir.log")"
# shellcheck disable=SC2016
mpirun 2 sh -c 'trap "" XFSZ; ulimit -f 500; exec "$0" "$@"' "$umbra" run "$walker" --out "$work/cramped" \
  --threads 1 >"$work/cramped.log" 2>&1
code=$?
[ "$code" -eq 1 ] || fail "a full disk exited $code, not 1"
grep -q "cramped/timeseries.csv.partial: cannot write: File too large" "$work/cramped.log" ||
  fail "the full disk's file is not named: $(grep 'umbra run' "$work/cramped.log")"
[ ! -e "$work/cramped/timeseries.csv" ] || fail "a full disk left a complete-looking timeseries.csv"
mpirun 2 "$umbra" run "$walker" --out "$work/cramped" --threads 1 --resume >"$work/cramped-resume.log" 2>&1 ||
  fail "--resume after a full disk: $(tail -5 "$work/cramped-resume.log")"
same_files "$work/w1" "$work/cramped"

# A TLE-file constellation (more ranks than satellites: some ranks get blocks, not spacecraft).
cat >"$work/tle.json" <<JSON
{"name": "sentinels", "epoch": "2024-07-05T06:00:00Z", "duration_s": 21600, "step_s": 60,
 "sun": {"model": "precise"}, "eclipse": {"model": "conical"},
 "constellation": {"tle_file": "$src/tests/data/tle/sentinel2.tle", "names": "sentinel-2*",
   "template": {"attitude": {"type": "nadir"},
     "body": [{"type": "box", "name": "bus", "size_m": [3.4, 1.8, 2.35]}],
     "panels": [{"name": "wing", "origin_m": [-1.5, -7.0, 0.0], "u": [1, 0, 0], "v": [0, 1, 0],
                 "length_m": 3.0, "width_m": 6.0, "cells": [12, 24],
                 "steering": {"type": "single_axis", "axis": [0, 1, 0], "hinge_m": [0, -1.0, 0]}}]}},
 "solver": {"method": "projection"}}
JSON
"$umbra" run "$work/tle.json" --out "$work/t1" --threads 1 >"$work/t1.log" 2>&1 || fail "single-process TLE run: $(cat "$work/t1.log")"
for n in 2 3; do
  mpirun "$n" "$umbra" run "$work/tle.json" --out "$work/t$n" --threads 1 >"$work/t$n.log" 2>&1 ||
    fail "mpirun -n $n TLE run: $(tail -5 "$work/t$n.log")"
  same_files "$work/t1" "$work/t$n"
done

# Ranks that load different scenarios (mpirun's MPMD form gives rank 1 another file, as a node
# with another copy would): the run is refused before any step, exit 2, naming rank 1, rather
# than rank 0 writing rank 1's rows as its own.
sed 's/"width_m": 6.0/"width_m": 6.5/' "$work/tle.json" >"$work/tle-other.json"
grep -q '"width_m": 6.5' "$work/tle-other.json" || fail "the TLE scenario's wing changed: update this test's sed"
"$mpiexec" --allow-run-as-root --oversubscribe -n 1 "$umbra" run "$work/tle.json" --out "$work/mixed" --threads 1 : \
  -n 1 "$umbra" run "$work/tle-other.json" --out "$work/mixed" --threads 1 >"$work/mixed.log" 2>&1
code=$?
[ "$code" -eq 2 ] || fail "ranks with different scenarios: mpirun exited $code, not 2"
grep -q "MPI rank 1 of 2 loaded another scenario" "$work/mixed.log" || fail "the refusal does not name rank 1: $(cat "$work/mixed.log")"
[ ! -e "$work/mixed/timeseries.csv" ] && [ ! -e "$work/mixed/timeseries.csv.partial" ] ||
  fail "ranks with different scenarios left rows in $work/mixed"

# One spacecraft with an electrical layout (per-cell results, the power model, strings.csv), split
# into step blocks only.
sed 's/"duration_s": 86400/"duration_s": 21600/' "$src/examples/paper_single_axis_power.json" >"$work/power.json"
"$umbra" run "$work/power.json" --out "$work/p1" --threads 1 --strings >"$work/p1.log" 2>&1 || fail "single-process power run"
mpirun 2 "$umbra" run "$work/power.json" --out "$work/p2" --threads 1 --strings >"$work/p2.log" 2>&1 ||
  fail "mpirun -n 2 power run: $(tail -5 "$work/p2.log")"
same_files "$work/p1" "$work/p2"
cmp -s "$work/p1/strings.csv" "$work/p2/strings.csv" || fail "strings.csv differs under 2 ranks"

# A spacecraft that carries state (the example's thermal panels and battery, its first 96 min):
# its blocks are solved on one rank in step order, each from the state the last one ended with.
sed 's/"duration_s": 17280/"duration_s": 5760/' "$src/examples/leo_power_budget.json" >"$work/leo.json"
grep -q '"duration_s": 5760' "$work/leo.json" || fail "the power budget example's duration changed: update this test's sed"
"$umbra" run "$work/leo.json" --out "$work/e1" --threads 1 >"$work/e1.log" 2>&1 || fail "single-process power budget run: $(cat "$work/e1.log")"
[ -s "$work/e1/power_budget.csv" ] || fail "the power budget run wrote no power_budget.csv"
for n in 1 2 3; do
  mpirun "$n" "$umbra" run "$work/leo.json" --out "$work/e$n-mpi" --threads 1 >"$work/e$n-mpi.log" 2>&1 ||
    fail "mpirun -n $n power budget run: $(tail -5 "$work/e$n-mpi.log")"
  same_files "$work/e1" "$work/e$n-mpi"
done

# A constellation that mixes them: thermal panels and a battery, a battery alone, thermal panels
# alone, and neither (split over the ranks as before). With 3 ranks the three that carry state are
# pinned to three ranks, so their rows come from rank 1 and 2 too.
craft() { # name a_m raan_deg thermal(yes/no) battery(yes/no)
  thermal=""
  [ "$4" = yes ] && thermal=', "thermal": {"absorptance_front": 0.91, "absorptance_back": 0.3, "emissivity_front": 0.85,
      "emissivity_back": 0.8, "heat_capacity_j_m2_k": 2500, "initial_c": 5}'
  battery=""
  [ "$5" = yes ] && battery=', "power_system": {"regulator": {"type": "mppt", "efficiency": 0.92}, "load_w": [[0, 4], [1800, 9]],
      "battery": {"capacity_wh": 10, "initial_soc": 0.7, "charge_efficiency": 0.95, "discharge_efficiency": 0.95, "min_soc": 0.5}}'
  cat <<JSON
  {"name": "$1", "orbit": {"type": "keplerian", "a_m": $2, "e": 0.0, "i_deg": 97.6, "raan_deg": $3, "argp_deg": 0, "ta_deg": 0},
   "attitude": {"type": "nadir"},
   "body": [{"type": "box", "name": "bus", "size_m": [0.1, 0.1, 0.3]}],
   "panels": [{"name": "wing", "origin_m": [0, 0.06, -0.15], "u": [0, 1, 0], "v": [0, 0, 1], "length_m": 0.2, "width_m": 0.3,
     "cells": [2, 6], "steering": {"type": "single_axis", "axis": [0, 1, 0], "hinge_m": [0, 0.06, 0]},
     "electrical": {"strings": {"layout": "rows", "cells_per_string": 6}}$thermal}]$battery}
JSON
}
{
  echo '{"name": "mixed-state", "epoch": "2026-03-20T00:00:00Z", "duration_s": 11520, "step_s": 60,'
  echo ' "sun": {"model": "precise"}, "eclipse": {"model": "conical"},'
  echo ' "earth_radiation": {"albedo": {"model": "constant", "value": 0.3}, "ir": {"model": "constant", "olr_w_m2": 237}, "directions": 64},'
  echo ' "solver": {"method": "projection"}, "spacecraft": ['
  craft both 6928137 0 yes yes
  echo ,
  craft plain 6978137 40 no no
  echo ,
  craft battery 7028137 80 no yes
  echo ,
  craft thermal 6878137 120 yes no
  echo ']}'
} >"$work/mixed-state.json"
"$umbra" run "$work/mixed-state.json" --out "$work/m1" --threads 1 >"$work/m1.log" 2>&1 || fail "single-process mixed-state run: $(cat "$work/m1.log")"
# power_budget.csv: the two with a battery, 193 steps each (its third column is the spacecraft).
[ "$(cut -d, -f3 "$work/m1/power_budget.csv" | sort | uniq -c | tr -s ' ' | tr '\n' ';')" = " 193 battery; 193 both; 1 spacecraft;" ] ||
  fail "power_budget.csv does not hold 193 rows of 'both' and of 'battery'"
for n in 2 3; do
  mpirun "$n" "$umbra" run "$work/mixed-state.json" --out "$work/m$n" --threads 1 >"$work/m$n.log" 2>&1 ||
    fail "mpirun -n $n mixed-state run: $(tail -5 "$work/m$n.log")"
  same_files "$work/m1" "$work/m$n"
done
# Cut short (a file size limit under every rank, as for the full disk above) on 2 ranks, then
# --resume on 3: the carried temperatures and states of charge are those rank 0 reads back from
# the rows, as a resumed single process has them, and the pinned spacecraft move to other ranks.
# shellcheck disable=SC2016
mpirun 2 sh -c 'trap "" XFSZ; ulimit -f 100; exec "$0" "$@"' "$umbra" run "$work/mixed-state.json" --out "$work/mcut" \
  --threads 1 >"$work/mcut.log" 2>&1
code=$?
[ "$code" -eq 1 ] || fail "the mixed-state run cut short exited $code, not 1: $(tail -3 "$work/mcut.log")"
kept=$(($(wc -l <"$work/mcut/power_budget.csv.partial") - 1))
echo "mixed-state run cut short with $kept power budget rows of $((2 * 193))"
[ "$kept" -gt 0 ] && [ "$kept" -lt $((2 * 193)) ] || fail "the cut run kept $kept power budget rows: not cut mid-run"
mpirun 3 "$umbra" run "$work/mixed-state.json" --out "$work/mcut" --threads 1 --resume >"$work/mcut-resume.log" 2>&1 ||
  fail "--resume of the mixed-state run on 3 ranks: $(tail -5 "$work/mcut-resume.log")"
same_files "$work/m1" "$work/mcut"

# Kill rank 1 mid-run (ten days, killed as soon as rows arrive, so that the kill lands mid-run
# even on a fast idle machine): the run must fail, within a bounded time, naming rank 1; then --resume
# under 3 ranks must end with the bytes of an uninterrupted single-process run.
sed 's/"duration_s": 86400/"duration_s": 864000/; s/"cells": \[16, 8\]/"cells": [4, 2]/' "$walker" >"$work/long.json"
"$umbra" run "$work/long.json" --out "$work/l1" --threads 1 >"$work/l1.log" 2>&1 || fail "single-process long run"
mpirun 2 "$umbra" run "$work/long.json" --out "$work/k" --threads 1 >"$work/k.log" 2>&1 &
launcher=$!
victim=""
for _ in $(seq 1 200); do
  for p in $(pgrep -f "umbra run $work/long.json" || true); do
    if tr '\0' '\n' <"/proc/$p/environ" 2>/dev/null | grep -qx 'OMPI_COMM_WORLD_RANK=1'; then victim=$p; fi
  done
  [ -n "$victim" ] && [ -s "$work/k/timeseries.csv.partial" ] && break
  sleep 0.1
done
if [ -z "$victim" ]; then
  fail "rank 1 of the long run never started"
  kill "$launcher" 2>/dev/null
else
  kill -9 "$victim"
  killed_at=$(date +%s)
  waited=0
  while kill -0 "$launcher" 2>/dev/null && [ $waited -lt 300 ]; do
    sleep 0.1
    waited=$((waited + 1))
  done
  if kill -0 "$launcher" 2>/dev/null; then
    fail "mpirun still running 30 s after rank 1 was killed"
    kill "$launcher"
  fi
  wait "$launcher"
  code=$?
  echo "killed rank 1; mpirun exited $code after $(($(date +%s) - killed_at)) s"
  [ "$code" -ne 0 ] || fail "a run with a killed rank exited 0"
  grep -qi "rank 1" "$work/k.log" || fail "the message does not name rank 1: $(cat "$work/k.log")"
  [ ! -e "$work/k/timeseries.csv" ] || fail "a failed run left a complete-looking timeseries.csv"
  echo "kept $(($(wc -l <"$work/k/timeseries.csv.partial") - 1)) rows of $((24 * 14401 * 2)); resuming on 3 ranks"
  mpirun 3 "$umbra" run "$work/long.json" --out "$work/k" --threads 1 --resume >"$work/r.log" 2>&1 ||
    fail "mpirun -n 3 --resume: $(tail -5 "$work/r.log")"
  same_files "$work/l1" "$work/k"
fi

exit $status
