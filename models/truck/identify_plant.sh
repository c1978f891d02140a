#!/bin/bash
# Identifies the MPC's prediction model of one corner (paper Sec. 5.2): runs
# identify_plant.yaml with corner 1's valve driven by a random binary command on a flat
# road, then fits command_1 -> accel_1 and writes corner_plant.yaml.
# Usage: models/truck/identify_plant.sh [path/to/hpsim] [work directory]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
hpsim=${1:-$here/../../build/hpsim}
work=${2:-$(mktemp -d)}
mkdir -p "$work"
flat=()
for k in 1 2 3 4 5 6 7 8; do flat+=(--set "truck.corner$k.wheel.road.amplitude=0 m"); done
"$hpsim" run "$here/identify_plant.yaml" -o "$work/identify.csv" \
  --set truck.corner1.controller=excitation "${flat[@]}"
"$hpsim" identify "$work/identify.csv" --input command_1 --output accel_1 --delay 1 \
  --max-order 8 --noise equation_error --save "$here/corner_plant.yaml"
