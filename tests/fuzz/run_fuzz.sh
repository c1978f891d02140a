#!/bin/bash
# Runs one fuzz target for a given time on its seeds and the regression inputs.
# Usage: run_fuzz.sh FUZZER TARGET SOURCE_DIR WORK_DIR SECONDS [libFuzzer options...]
# New corpus entries go to WORK_DIR/corpus/TARGET, never into the source tree; a crash
# input is written to WORK_DIR/crash-* and the script fails.
set -euo pipefail
fuzzer=$(realpath "$1") target=$2 source=$(realpath "$3") work=$4 seconds=$5
shift 5
here="$source/tests/fuzz"
mkdir -p "$work/corpus/$target"
work=$(realpath "$work")
seeds=("$here/seeds/$target" "$here/regressions/$target")
case $target in
  netlist) seeds+=("$source/models/basics" "$source/models/quarter_car" "$source/models/dampers"
                   "$source/models/damper_rig" "$source/models/truck" "$source/models/interconnected"
                   "$source/models/controllers") ;;
  study) seeds+=("$source/models/studies") ;;
esac
existing=()
for dir in "${seeds[@]}"; do [ -d "$dir" ] && existing+=("$dir"); done
# Every regression input must pass first, on its own.
if [ -d "$here/regressions/$target" ] && [ -n "$(ls -A "$here/regressions/$target")" ]; then
  "$fuzzer" "$here/regressions/$target"/*
fi
dictionary=()
[ -f "$here/$target.dict" ] && dictionary=(-dict="$here/$target.dict")
cd "$work"
"$fuzzer" "$work/corpus/$target" "${existing[@]}" "${dictionary[@]}" \
  -max_total_time="$seconds" -max_len=8192 -timeout=20 -rss_limit_mb=4096 \
  -artifact_prefix="$work/crash-$target-" -print_final_stats=1 "$@"
