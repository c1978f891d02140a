#!/usr/bin/env bash
# Reproduces the paper's Fig. 4 (check-valve flow gradients) and Fig. 5 (F-V of the
# damper variants) numbers: branch forces at 0.34 m/s, hysteresis, energy per cycle.
# Usage: models/damper_rig/reproduce.sh [path/to/hpsim] [output directory]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
hpsim="${1:-$here/../../build/hpsim}"
out="${2:-$(mktemp -d)}"
mkdir -p "$out"
period="(1/3) s"   # the rig runs at 3 Hz (damper_parameters.yaml)

echo "== Fig. 5: damper variants, 25 mm at 3 Hz"
for variant in hydraulic compression_accumulator rebound_accumulator hydro_pneumatic proposed_hpd; do
  "$hpsim" run "$here/$variant.yaml" -o "$out/$variant.csv" -q
  echo "-- $variant"
  "$hpsim" loop "$out/$variant.csv" --period "$period" --at "0.34 m/s"
done

echo "== Fig. 4: proposed damper, check-valve gradients"
for gradient in "0.01 L/min/bar" "0.1 L/min/bar" "1 L/min/bar" "10 L/min/bar"; do
  file="$out/proposed_gradient_${gradient%% *}.csv"
  "$hpsim" run "$here/proposed_hpd.yaml" -o "$file" -q --set "damper.check_valve_gradient=$gradient"
  echo "-- gradient $gradient"
  "$hpsim" loop "$file" --period "$period" --at "0.34 m/s"
done
echo "CSV files in $out"
