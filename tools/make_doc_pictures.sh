#!/bin/sh
# The pictures in docs/ (README.md and docs/cli.md show them), made again from a build's umbra:
#   tools/make_doc_pictures.sh [UMBRA] [DIR]     (default build/tools/umbra, docs)
#   docs/default_iso.png      `umbra render` of the default scenario at its epoch, iso view, 800 x 600
#   docs/dish_srp_torque.png  curves/srp_torque.png of `umbra run examples/dish_srp.json`
#   docs/app.png              the browser app (`umbra serve`, /app/) on the default scenario at t = 600 s
#                             after its run, 1440 x 900, in headless Chromium (tests/web/app_test.mjs)
# Run it after a change to the renderer, the curves or these scenarios, and commit the pictures:
# tests/docs (test_doc_pictures_are_current) makes them again and fails when docs/*.png differ.
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
umbra=${1:-$here/build/tools/umbra}
out=${2:-$here/docs}
mkdir -p "$out"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$umbra" render --at 0 --view iso --size 800x600 --samples 2 --out "$out/default_iso.png" > /dev/null
"$umbra" run "$here/examples/dish_srp.json" --out "$work/dish" --quiet > /dev/null
if [ ! -s "$work/dish/curves/srp_torque.png" ]; then
  echo "make_doc_pictures.sh: umbra run drew no curves (python3-matplotlib is needed)" >&2
  exit 1
fi
cp "$work/dish/curves/srp_torque.png" "$out/dish_srp_torque.png"
# The app's picture needs node, Chromium and the build's app (npm ci in tools/web before the build).
status=0
node "$here/tests/web/app_test.mjs" "$umbra" --screenshot "$out/app.png" > "$work/app.log" 2>&1 || status=$?
if [ "$status" -eq 77 ]; then
  # Without Chromium or tools/web's packages the app cannot be drawn here: the other two are made,
  # and the exit status says one picture was skipped (what ctest counts as a skip).
  echo "make_doc_pictures.sh: docs/app.png skipped: $(cat "$work/app.log")" >&2
  exit 77
fi
if [ "$status" -ne 0 ]; then
  echo "make_doc_pictures.sh: docs/app.png not made (exit $status):" >&2
  cat "$work/app.log" >&2
  exit 1
fi
echo "wrote $out/default_iso.png, $out/dish_srp_torque.png, $out/app.png"
