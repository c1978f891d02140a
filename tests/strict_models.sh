#!/usr/bin/env bash
# Runs every top-level netlist under models/ and examples/ over its full default run with
# --strict (a variable leaving its physical range is an error) and prints a Markdown table:
# model, exit status, wall time, events and the first line of any error.
#   tests/strict_models.sh build/hpsim [SOURCE_DIR]
set -uo pipefail
hpsim=$(realpath "$1")
source_dir=$(realpath "${2:-.}")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$source_dir"
echo "| model | exit | wall [s] | events | outcome |"
echo "|---|---:|---:|---:|---|"
for model in $(grep -l '^components:' models/*/*.yaml examples/*.yaml | xargs grep -L '^subsystem:'); do
  start=$(date +%s.%N)
  "$hpsim" run "$model" --strict -o "$work/run.csv" > "$work/out.txt" 2> "$work/err.txt"
  status=$?
  seconds=$(echo "$(date +%s.%N) - $start" | bc)
  events=$(sed -n 's/.* \([0-9]*\) events,.*/\1/p' "$work/out.txt")
  outcome=$([ "$status" -eq 0 ] && echo "no violation" || head -n 1 "$work/err.txt")
  printf '| %s | %d | %.1f | %s | %s |\n' "$model" "$status" "$seconds" "${events:--}" "$outcome"
done
