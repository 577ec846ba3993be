#!/bin/sh
# `umbra run --report` opened in a real headless browser (Debian's chromium): the page must load
# without console errors, fetch nothing from the network, and decode every embedded image (the page
# checks itself on load and writes the result into <body data-image-check="ok N/N">). The
# screenshot and the browser's log stay in the output folder for a human to look at. Two runs: the
# default scenario, and examples/paper_single_axis_power.json for the electrical table and curve.
#
#   report_test.sh UMBRA_EXE OUT_DIR
# Exit 77 (ctest: skipped) when chromium is not installed.
set -eu
umbra=$1
out=$2
chromium=${UMBRA_CHROMIUM:-/usr/bin/chromium}
if [ ! -x "$chromium" ]; then
  echo "SKIP: $chromium not installed (apt-get install chromium)"
  exit 77
fi

rm -rf "$out"
mkdir -p "$out"
profile=$(mktemp -d)
trap 'rm -rf "$profile"' EXIT

# check_page NAME MIN_IMAGES [SCENARIO]: `umbra run --report` into $out/NAME, opened in the browser.
check_page() {
  name=$1
  min_images=$2
  shift 2
  "$umbra" run "$@" --out "$out/$name" --report --quiet > "$out/$name.log" 2>&1 || { cat "$out/$name.log"; exit 1; }
  page="$out/$name/report.html"
  [ -s "$page" ] || { echo "FAIL: $page not written"; exit 1; }

  # Self-contained: no src or href that reaches the network.
  if grep -Eq '(src|href)="(https?:)?//' "$page"; then
    echo "FAIL: the report references the network:"; grep -Eo '(src|href)="(https?:)?//[^"]*' "$page"; exit 1
  fi

  browse() {
    # A fresh profile and no background traffic, so the run is the same on every machine.
    timeout 120 "$chromium" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
      --disable-background-networking --disable-component-update --disable-sync --user-data-dir="$profile" \
      --enable-logging=stderr --v=0 "$@" "file://$page"
  }
  browse --dump-dom > "$out/${name}_dom.html" 2> "$out/${name}_chromium_dom.log"
  browse --screenshot="$out/$name.png" --window-size=1200,2000 > /dev/null 2> "$out/${name}_chromium_screenshot.log"

  check=$(grep -o 'data-image-check="[^"]*"' "$out/${name}_dom.html" || true)
  echo "$name: image check: ${check:-none}"
  case "$check" in
    'data-image-check="ok '*) ;;
    *) echo "FAIL: the page's image check did not pass (or its script did not run)"; exit 1 ;;
  esac
  n=$(echo "$check" | sed 's/.*ok \([0-9]*\)\/.*/\1/')
  [ "$n" -ge "$min_images" ] || { echo "FAIL: only $n images"; exit 1; }

  # Console errors from the page (uncaught exceptions, failed loads) are logged as CONSOLE lines.
  if grep -E 'CONSOLE|Uncaught|Failed to load resource|net::ERR_' "$out/${name}_chromium_dom.log" \
      "$out/${name}_chromium_screenshot.log"; then
    echo "FAIL: console errors (above)"; exit 1
  fi
  [ -s "$out/$name.png" ] || { echo "FAIL: no screenshot"; exit 1; }
  echo "ok: $page, screenshot $out/$name.png"
}

# The default scenario: at least the two renders and one shadow mask per panel (curves too when
# matplotlib is installed).
check_page run 4
# With an electrical model: the power table is in the page as the browser built it, and with
# matplotlib its curve is one more image (2 renders, 2 masks, 5 curves).
examples=$(dirname "$0")/../examples
check_page power 4 "$examples/paper_single_axis_power.json" --method projection
grep -q '<table class="power">' "$out/power_dom.html" || { echo "FAIL: no electrical table in the power report"; exit 1; }
if [ -s "$out/power/curves/power.png" ]; then
  n=$(grep -o 'data-image-check="ok [0-9]*' "$out/power_dom.html" | sed 's/.*ok //')
  [ "$n" -ge 9 ] || { echo "FAIL: the power report has $n images, not the 9 with power.png"; exit 1; }
fi
