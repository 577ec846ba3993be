#!/bin/sh
# How much the finite solar disk changes the examples' results (docs/models.md, "Finite solar disk"):
# runs each example as it is and with "solver": {"sun_disk": true}, then prints one table row
# per panel (mean lit fraction, mean shadow area over the sunlit steps, incident energy).
#   tools/sun_disk_effect.sh [UMBRA] [WORKDIR]     (default build/tools/umbra, a fresh temp dir)
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
umbra=${1:-$here/build/tools/umbra}
case $umbra in /*) ;; *) umbra=$PWD/$umbra ;; esac
work=${2:-$(mktemp -d)}
# year_run (525 601 steps) is left out for its length; it is the paper's day repeated.
examples="fixed_sun_snapshot paper_single_axis_day dawn_dusk_sso two_axis_tracking two_spacecraft
          tle_sentinel2a oem_orbit gltf_spacecraft paper_single_axis_power"
cp -r "$here/examples/." "$work/"
cd "$work"
for f in $examples; do
  /usr/bin/python3 -c 'import json, sys
j = json.load(open(sys.argv[1] + ".json")); j.setdefault("solver", {})["sun_disk"] = True
json.dump(j, open(sys.argv[1] + ".disk.json", "w"))' "$f"
  "$umbra" run "$f.json" --out "out-$f" --quiet > /dev/null
  "$umbra" run "$f.disk.json" --out "out-$f.disk" --quiet > /dev/null
done
/usr/bin/python3 - $examples <<'EOF'
import csv, json, sys

def mean_shadow(path):
    acc = {}
    for r in csv.DictReader(open(path)):
        if float(r["sunlit_fraction"]) > 0:
            a = acc.setdefault((r["spacecraft"], r["panel"]), [0.0, 0])
            a[0] += float(r["shadow_area_m2"]); a[1] += 1
    return {k: s / n for k, (s, n) in acc.items()}

print("| example | panel | mean lit fraction | mean shadow area [m^2] | incident energy [Wh] | energy change |")
print("|---|---|---|---|---|---|")
for name in sys.argv[1:]:
    runs = [json.load(open(f"out-{name}{v}/summary.json")) for v in ("", ".disk")]
    shadows = [mean_shadow(f"out-{name}{v}/timeseries.csv") for v in ("", ".disk")]
    for sa, sb in zip(runs[0]["spacecraft"], runs[1]["spacecraft"]):
        for pa, pb in zip(sa["panels"], sb["panels"]):
            key = (sa["name"], pa["name"])
            ea, eb = pa["incident_energy_Wh"], pb["incident_energy_Wh"]
            change = f"{100 * (eb - ea) / ea:+.4f} %" if ea > 0 else "-"
            label = name if len(runs[0]["spacecraft"]) == 1 else f"{name} ({sa['name']})"
            print(f"| {label} | {pa['name']} | {pa['mean_lit_fraction']:.5f} -> {pb['mean_lit_fraction']:.5f} "
                  f"| {shadows[0].get(key, 0):.5f} -> {shadows[1].get(key, 0):.5f} | {ea:.2f} -> {eb:.2f} | {change} |")
EOF
