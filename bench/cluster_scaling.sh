#!/usr/bin/env bash
# Strong scaling of `umbra run` from 1 to 2 MPI ranks at 1 thread each, and the cost of rank 0's
# merge (BENCHMARKS.md, "On a cluster").
#
#   bench/cluster_scaling.sh [BUILD_DIR] [REPEATS]
#
# The scenario is examples/constellation_walker.json (24 satellites, 2 wings each) for 6 hours
# with 100 x 100 cells per wing, ray-traced, so solving dominates. Prints each run's solve time
# (the CLI's "solved ... in") and the best of REPEATS for 1 and 2 ranks, their ratio, and rank 0's
# figures (UMBRA_MPI_STATS=1): its own solving, its wait for the other ranks' rows, and the
# appends per row. The machine should be quiet: the script prints the load.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"
repeats="${2:-3}"
umbra="$build/tools/umbra"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
export OMPI_MCA_btl_vader_single_copy_mechanism=none UMBRA_PLOT_SCRIPT="$work/no-curves.py" UMBRA_MPI_STATS=1
sed 's/"duration_s": 86400/"duration_s": 21600/; s/"cells": \[16, 8\]/"cells": [100, 100]/' \
  "$root/examples/constellation_walker.json" >"$work/bench.json"
echo "load: $(cut -d' ' -f1-3 /proc/loadavg), $(nproc) cores"
solve_s() { sed -n 's/^solved .* in \([0-9.]*\) s.*/\1/p' "$1"; }
best1=""
best2=""
for r in $(seq 1 "$repeats"); do
  rm -rf "$work/o1" "$work/o2"
  "$umbra" run "$work/bench.json" --out "$work/o1" --threads 1 --quiet >"$work/1.log" 2>&1
  mpirun --allow-run-as-root --oversubscribe -n 2 "$umbra" run "$work/bench.json" --out "$work/o2" --threads 1 \
    --quiet >"$work/2.log" 2>&1
  cmp -s "$work/o1/timeseries.csv" "$work/o2/timeseries.csv" || { echo "timeseries.csv differs"; exit 1; }
  t1=$(solve_s "$work/1.log")
  t2=$(solve_s "$work/2.log")
  echo "run $r: 1 rank $t1 s, 2 ranks $t2 s; $(grep 'rank 0 solved' "$work/2.log" | sed 's/^umbra run: //')"
  best1=$(printf '%s\n%s\n' "$t1" "${best1:-$t1}" | sort -g | head -1)
  best2=$(printf '%s\n%s\n' "$t2" "${best2:-$t2}" | sort -g | head -1)
done
rows=$(($(wc -l <"$work/o1/timeseries.csv") - 1))
echo "best: 1 rank $best1 s, 2 ranks $best2 s, speed-up $(awk -v a="$best1" -v b="$best2" 'BEGIN { printf "%.2f", a / b }')x; $rows timeseries rows"
