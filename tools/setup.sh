#!/usr/bin/env bash
# One entry point for a fresh Debian 12 clone: installs what is missing (apt), builds in Release,
# then either runs the main job on the embedded default scenario (`run`) or the whole test suite
# (`test`). The README's two commands and .ci/run call this script.
set -euo pipefail

mode=${1:-run}
case "$mode" in run|test) ;; *) echo "usage: tools/setup.sh run|test" >&2; exit 2 ;; esac

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${UMBRA_BUILD_DIR:-$root/build}
jobs=${UMBRA_JOBS:-$(nproc)}
# stage_begin / stage_end (each step prints its time when it ends) and use_ccache.
source "$root/tools/ci_lib.sh"

packages=(
  build-essential cmake pkg-config
  libembree-dev libtbb-dev libeigen3-dev libopenimageio-dev
  # DejaVu Sans: the one font file of the renders' text (tools/output/src/render_command.cpp).
  fonts-dejavu-core
  libgtest-dev libgmock-dev libbenchmark-dev liberfa-dev libcli11-dev nlohmann-json3-dev
  libpolyclipping-dev libassimp-dev
  # `umbra run --format netcdf`: NetCDF-4 tables; xarray and netCDF4 read them in the tests and docs.
  libnetcdf-dev python3-netcdf4 python3-xarray
  # `umbra serve`: Boost.Beast and Asio (1.74; not libboost1.81-dev, which would remove scipy).
  libboost-dev
  # `umbra run` under mpirun / srun (tools/cluster): Open MPI.
  openmpi-bin libopenmpi-dev
  python3-matplotlib python3-sgp4
  # The Python module (tools/python) and its tests; `pip install .` offline into a venv.
  pybind11-dev python3-dev python3-numpy python3-pandas python3-pytest
  python3-venv python3-setuptools python3-wheel
)
# The test mode also opens the HTML report in a real headless browser (tests/report_test.sh),
# runs the service's curl lines of docs/service.md (tests/docs), checks the service against the
# OGC schemas and with generated requests (tests/serve: jsonschema, hypothesis), and .ci/run's
# robustness stage builds the libFuzzer targets with clang; ccache keeps the compiled objects of the
# three build trees (Release, ASan, fuzz) for the next run.
if [ "$mode" = test ]; then
  packages+=(chromium curl clang libclang-rt-14-dev ccache python3-hypothesis python3-jsonschema)
fi
stage_begin "apt: packages"
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  echo "== installing: ${missing[*]}"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
stage_end

# The browser app (tools/web, served at /app/): its npm packages as package-lock.json pins them,
# through the machine's Node.js (20.19 or later) and npm; without them the service runs without
# its app. Not again while node_modules is newer than the lock (npm ci starts from nothing).
web=$root/tools/web
if ! command -v npm > /dev/null 2>&1; then
  echo "== no npm: the browser app is not built (tools/web needs Node.js 20 and npm)"
elif [ ! "$web/node_modules/.package-lock.json" -nt "$web/package-lock.json" ]; then
  stage_begin "npm ci (tools/web)"
  (cd "$web" && npm ci --prefer-offline --no-audit --no-fund --loglevel=error > /dev/null)
  stage_end
fi

# Warnings are errors for `test` (CI: Debian 12's GCC 12 must build without one), not for `run`:
# a user on another compiler may see warnings this project has not met, and still gets a program.
# Given each time, so a tree configured by one mode does not keep the other's setting.
# UMBRA_WERROR=OFF tools/setup.sh test runs the suite without it.
werror=OFF
[ "$mode" = test ] && werror=ON
werror=${UMBRA_WERROR:-$werror}

use_ccache "$root"
stage_begin "Release: configure and build in $build"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DUMBRA_WERROR="$werror" "${ccache_args[@]}"
cmake --build "$build" -j "$jobs"
stage_end

if [ "$mode" = run ]; then
  out=${UMBRA_OUT:-$root/umbra-out}
  echo "== umbra run: default scenario -> $out"
  "$build/tools/umbra" run --out "$out"
else
  stage_begin "Release: ctest"
  ctest --test-dir "$build" --output-on-failure -j "$jobs"
  stage_end
fi
