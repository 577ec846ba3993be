#!/bin/sh
# `umbra run` under mpirun (issue 17): the files of 2 and 3 ranks (an uneven split) are the bytes
# one process writes, for a Walker and a TLE-file constellation and for one spacecraft with power
# and strings.csv split into step blocks; ranks that loaded different scenarios are refused; a rank killed mid-run fails the
# run within a bounded time naming the rank, and --resume under another rank count ends with the
# uninterrupted run's bytes; an output folder that cannot be made exits 2, a full disk 1.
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
  for f in timeseries.csv faces.csv; do
    cmp -s "$1/$f" "$2/$f" || fail "$2/$f differs from $1/$f"
  done
  # daily.csv, for the runs over a day (the ten-day run killed and resumed): the curves' source.
  if [ -e "$1/daily.csv" ]; then cmp -s "$1/daily.csv" "$2/daily.csv" || fail "$2/daily.csv differs from $1/daily.csv"; fi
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
