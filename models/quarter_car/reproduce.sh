#!/usr/bin/env bash
# Table 1 of the paper: RMS of the quarter car's outputs for each damper, same road
# (seed 1) for all. Usage: models/quarter_car/reproduce.sh [path/to/hpsim] [output dir]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
hpsim="${1:-$here/../../build/hpsim}"
out="${2:-$(mktemp -d)}"
mkdir -p "$out"
for variant in hydraulic hydro_pneumatic proposed_hpd linear; do
  echo "== $variant"
  "$hpsim" run "$here/$variant.yaml" -o "$out/$variant.csv" -q --metrics \
    | grep -E '^\| (output|sprung_acc|sprung_disp|susp_travel|tyre_load|unsprung_acc) '
done
echo "CSV files in $out (plot_pressures.py draws the paper's Fig. 8 from them)"
