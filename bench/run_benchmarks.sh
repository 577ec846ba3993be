#!/usr/bin/env bash
# Runs Umbra's benchmarks and prints the table with the ratio columns (BENCHMARKS.md).
#
#   bench/run_benchmarks.sh [--quick | --realistic | --faces] [--build-dir DIR] [--out DIR] [--no-build]
#
#   --quick      1000^2 cells only, box and 100k-triangle sphere, the day runs (about a minute)
#   --realistic  only the realistic scenes (the wing's plane through CAD-like bodies), in the bench
#                and through `umbra run` (a few minutes)
#   --faces      only the receivers (every body face and panel side) with both solvers (a minute)
#   --build-dir  CMake build folder (default: build); configured Release and built if needed
#   --out        where the results go (default: BUILD_DIR/bench-out)
#
# Writes OUT/solver_bench.json (Google Benchmark's JSON, every measurement), OUT/cli_runs.json
# (`umbra run` of a year with each solver: wall time and peak memory), OUT/machine.json,
# OUT/summary.json (headline ratios and goal checks) and OUT/table.md, which it also prints.
# Every ratio comes from this one run. The machine should be quiet: the script prints the load.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(dirname "$here")"
build="$root/build"
out=""
quick=0
realistic=0
faces=0
do_build=1
while [[ $# -gt 0 ]]; do
  case "$1" in
    --quick) quick=1 ;;
    --realistic) realistic=1 ;;
    --faces) faces=1 ;;
    --build-dir) build="$(realpath -m "$2")"; shift ;;
    --out) out="$(realpath -m "$2")"; shift ;;
    --no-build) do_build=0 ;;
    -h|--help) sed -n '2,17p' "$0"; exit 0 ;;
    *) echo "run_benchmarks.sh: unknown argument $1" >&2; exit 2 ;;
  esac
  shift
done
[[ -n "$out" ]] || out="$build/bench-out"
mkdir -p "$out"

if [[ $do_build -eq 1 ]]; then
  if [[ ! -f "$build/CMakeCache.txt" ]]; then
    cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
  fi
  cmake --build "$build" -j"$(nproc)" --target solver_bench umbra >/dev/null
fi
bench="$build/bench/solver_bench"
umbra="$build/tools/umbra"

# The machine, as BENCHMARKS.md records it.
pkg_version() { dpkg-query -W -f='${Version}' "$1" 2>/dev/null || echo "?"; }
python3 - "$out/machine.json" <<EOF
import json, os, subprocess, sys
def lscpu(key):
    for line in subprocess.run(["lscpu"], capture_output=True, text=True).stdout.splitlines():
        if line.split(":")[0].strip() == key:
            return line.split(":", 1)[1].strip()
    return "?"
json.dump({
    "cpu": lscpu("Model name") + " (family " + lscpu("CPU family") + ", model " + lscpu("Model") + ")",
    "cores": os.cpu_count(),
    "caches": "L2 " + lscpu("L2 cache") + ", L3 " + lscpu("L3 cache"),
    "hypervisor": lscpu("Hypervisor vendor"),
    "flags": " ".join(f for f in ("avx2", "avx512f") if f in lscpu("Flags").split()),
    "embree": "$(pkg_version libembree-dev)",
    "tbb": "$(pkg_version libtbb-dev)",
    "cgal": "$(pkg_version libcgal-dev)",
    "google benchmark": "$(pkg_version libbenchmark-dev)",
    "compiler": subprocess.run(["c++", "--version"], capture_output=True, text=True).stdout.splitlines()[0],
    "load average before": open("/proc/loadavg").read().split()[:3],
}, open(sys.argv[1], "w"), indent=1)
EOF
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg) (the figures are only as good as the machine is quiet)" >&2

args=(--benchmark_out="$out/solver_bench.json" --benchmark_out_format=json)
[[ $quick -eq 1 ]] && args+=(--quick)
[[ $realistic -eq 1 ]] && args+=(--benchmark_filter=/cad_)
[[ $faces -eq 1 ]] && args+=(--benchmark_filter='^(faces|panels)\.')
# The realistic scenes write their OBJ files to TMPDIR/umbra_bench_meshes; the `umbra run` step
# costs below read the same files.
mkdir -p "$out/tmp"
TMPDIR="$out/tmp" "$bench" "${args[@]}" | tee "$out/solver_bench.txt" >&2

# The realistic scenes through `umbra run`, as a user runs them: the wing_py of the default
# scenario, tracking the Sun about y with its hinge on the bus (its plane through the body), 1000^2
# cells, one thread, the body from the OBJ file; the marginal cost of a step is the `solved N steps
# in X s` time of 621 steps minus that of 21 (start-up not counted), for both solvers.
echo "[]" > "$out/cli_steps.json"
echo "{}" > "$out/cli_year_mesh.json"
if [[ $quick -eq 0 && $faces -eq 0 ]]; then
  for body in cad_box12 cad_sphere100k cad_torus100k cad_dish25k cad_soup200k; do
    mesh="$out/tmp/umbra_bench_meshes/$body.obj"
    for method in raytrace projection; do
      for steps in 21 621; do
        scenario="$out/cli_${body}_${method}_${steps}.json"
        python3 - "$root/examples/paper_single_axis_day.json" "$scenario" "$method" "$steps" "$body" "$mesh" <<'EOF2'
import json, sys
s = json.load(open(sys.argv[1]))
s["name"] = "cli-step-" + sys.argv[5]
s["duration_s"] = (int(sys.argv[4]) - 1) * 60
s["solver"] = {"method": sys.argv[3]}
if sys.argv[5] != "cad_box12":
    s["body"] = [{"type": "mesh", "name": "body", "file": sys.argv[6]}]
s["panels"] = [p for p in s["panels"] if p["name"] == "wing_py"]
s["panels"][0]["cells"] = [1000, 1000]
json.dump(s, open(sys.argv[2], "w"), indent=1)
EOF2
        rm -rf "$out/cli_run"
        UMBRA_PLOT_SCRIPT=/nonexistent "$umbra" run "$scenario" --threads 1 --out "$out/cli_run" \
          > "$out/cli_${body}_${method}_${steps}.txt" 2>&1 || true
      done
      python3 - "$out/cli_steps.json" "$out/cli_${body}_${method}_21.txt" "$out/cli_${body}_${method}_621.txt" \
        "$body" "$method" <<'EOF2'
import json, re, sys
def solved(path):
    m = re.search(r"solved (\d+) steps in ([0-9.]+) s", open(path).read())
    return (int(m.group(1)), float(m.group(2))) if m else None
runs = json.load(open(sys.argv[1]))
a, b = solved(sys.argv[2]), solved(sys.argv[3])
step = (b[1] - a[1]) / (b[0] - a[0]) if a and b and b[0] > a[0] else None
runs.append({"body": sys.argv[4], "method": sys.argv[5], "step_seconds": step})
json.dump(runs, open(sys.argv[1], "w"), indent=1)
EOF2
    done
  done
  rm -rf "$out/cli_run"
  # A year at 60 s of the same scenario, both wings at their 100 x 50 cells, with the 100k sphere
  # for its body, projection, 2 threads: the `solved N steps in X s` time (the engine and the CSV
  # rows) and the whole command's wall time (with loading, the summary and the curves drawn).
  year_mesh="$out/tmp/umbra_bench_meshes/cad_sphere100k.obj"
  if [[ -f "$year_mesh" ]]; then
    python3 - "$root/examples/paper_single_axis_day.json" "$out/year_sphere100k.json" "$year_mesh" <<'EOF2'
import json, sys
s = json.load(open(sys.argv[1]))
s["name"] = "single-axis-year-sphere100k"
s["duration_s"] = 365 * 86400
s["solver"] = {"method": "projection"}
s["body"] = [{"type": "mesh", "name": "body", "file": sys.argv[3]}]
json.dump(s, open(sys.argv[2], "w"), indent=1)
EOF2
    rm -rf "$out/year_sphere100k_run"
    start=$(date +%s.%N)
    "$umbra" run "$out/year_sphere100k.json" --threads 2 --out "$out/year_sphere100k_run" \
      > "$out/year_sphere100k.txt" 2>&1 || true
    end=$(date +%s.%N)
    python3 - "$out/cli_year_mesh.json" "$out/year_sphere100k.txt" "$start" "$end" <<'EOF2'
import json, re, sys
m = re.search(r"solved (\d+) steps in ([0-9.]+) s", open(sys.argv[2]).read())
json.dump({"body": "cad_sphere100k", "threads": 2, "steps": int(m.group(1)) if m else None,
           "solved_seconds": float(m.group(2)) if m else None,
           "wall_seconds": float(sys.argv[4]) - float(sys.argv[3])}, open(sys.argv[1], "w"), indent=1)
EOF2
    rm -rf "$out/year_sphere100k_run"
  fi
fi

# `umbra run` of a year, as a user runs it: CSV rows streamed to disk. Wall time and the peak
# resident memory of the process (GNU time), with each solver; the ray solver at 100 x 100 cells.
echo "[]" > "$out/cli_runs.json"
if [[ $quick -eq 0 && $realistic -eq 0 && $faces -eq 0 && -x /usr/bin/time ]]; then
  for method in projection raytrace; do
    scenario="$out/year_$method.json"
    # The paper's single-axis day (examples/), over 365 days.
    python3 - "$root/examples/paper_single_axis_day.json" "$scenario" "$method" <<'EOF'
import json, sys
s = json.load(open(sys.argv[1]))
s["name"] = "single-axis-year"
s["duration_s"] = 365 * 86400
s["solver"]["method"] = sys.argv[3]
if sys.argv[3] == "raytrace":
    for p in s["panels"]:
        p["cells"] = [100, 100]
json.dump(s, open(sys.argv[2], "w"), indent=1)
EOF
    rm -rf "$out/year_${method}_run"
    /usr/bin/time -f "%e %M" -o "$out/time_$method.txt" \
      "$umbra" run "$scenario" --out "$out/year_${method}_run" --quiet >/dev/null
    # The same process doing nothing but read the scenario: the resident size of the program and
    # the ~270 shared libraries Debian's OpenImageIO pulls in, which no run can go below.
    /usr/bin/time -f "%e %M" -o "$out/base_$method.txt" "$umbra" scenario --check "$scenario" >/dev/null
    python3 - "$out/cli_runs.json" "$out/time_$method.txt" "$method" "$scenario" "$out/base_$method.txt" <<'EOF'
import json, sys
runs = json.load(open(sys.argv[1]))
seconds, rss_kb = open(sys.argv[2]).read().split()[-2:]
base_kb = open(sys.argv[5]).read().split()[-1]
s = json.load(open(sys.argv[4]))
steps = int(s["duration_s"] // s["step_s"]) + 1
runs.append({"method": sys.argv[3], "label": "year", "seconds": float(seconds),
             "max_rss_mb": int(rss_kb) / 1024.0, "baseline_rss_mb": int(base_kb) / 1024.0, "steps": steps,
             "cells": "x".join(str(c) for c in s["panels"][0]["cells"])})
json.dump(runs, open(sys.argv[1], "w"), indent=1)
EOF
    rm -rf "$out/year_${method}_run"
  done
fi

# The service (issue 14): snapshot requests per second through `umbra serve` (on 127.0.0.1:0)
# against one `umbra snapshot` process per request.
if [ "$faces" -eq 0 ] && [ -x /usr/bin/python3 ] && [ -x "$umbra" ]; then
  /usr/bin/python3 "$here/serve_throughput.py" --umbra "$umbra" > "$out/serve.md"
fi

python3 "$here/report.py" "$out/solver_bench.json" --cli "$out/cli_runs.json" --cli-steps "$out/cli_steps.json" --cli-year-mesh "$out/cli_year_mesh.json" \
  --machine "$out/machine.json" --summary "$out/summary.json" | tee "$out/table.md"
[ -f "$out/serve.md" ] && { echo; echo "### The service"; echo; cat "$out/serve.md"; } | tee -a "$out/table.md"
