#!/usr/bin/env bash
# Builds (Release) and runs the volume-chain benchmark: hpsim against hand-coded IDA.
# See docs/benchmarks.md.
#
#   bench/run_volume_chain.sh              CPU times, N = 10 100 1000 10000, KLU, plus dense at N = 10
#   bench/run_volume_chain.sh --callgrind  also instruction counts of the timed region
#                                          per solver (needs valgrind; noise-free)
#
# REPEATS (default 21) sets how many runs each median is taken over.
set -euo pipefail

root=$(cd "$(dirname "$(readlink -f "$0")")/.." && pwd)
build="$root/build"
repeats=${REPEATS:-21}
sizes=(10 100 1000 10000)

cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j2 --target bench_volume_chain >/dev/null
bench="$build/bench/bench_volume_chain"

echo "machine: $(nproc) cores,$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2-)"
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
echo
"$bench" --repeats "$repeats" "${sizes[@]}"
echo
echo "dense LU at N = 10, for both programs:"
"$bench" --repeats "$repeats" --linear-solver dense 10 | sed -n '/^hpsim against/,/^growth/p' | sed '$d'

if [[ "${1:-}" == "--callgrind" ]]; then
  # Instructions executed in exactly the region the CPU times cover: System
  # construction + simulate() for hpsim, IDA setup + solve for the hand-coded runs.
  scratch=$(mktemp -d)
  trap 'rm -rf "$scratch"' EXIT
  instructions() {  # solver N
    local toggles=()
    if [[ "$1" == hpsim ]]; then
      toggles=(--toggle-collect='hpsim::System::System*' --toggle-collect='hpsim::simulate*'
               --toggle-collect='hpsim::System::~System*')
    else
      toggles=(--toggle-collect='*run_hand_coded*')
    fi
    # One run's count is taken as (3 runs - 1 run) / 2: the first run in a process
    # also pays for the heap left behind by loading the netlist.
    local counts=()
    for runs in 1 3; do
      valgrind --tool=callgrind "${toggles[@]}" --callgrind-out-file="$scratch/out" \
        "$bench" --only "$1" --repeats "$runs" "$2" >/dev/null 2>&1
      counts+=("$(sed -n 's/^summary: //p' "$scratch/out")")
    done
    echo $(( (counts[1] - counts[0]) / 2 ))
  }
  echo
  echo "instructions executed (callgrind), millions:"
  echo
  echo "| N | hpsim | hand, minimal | hand, hpsim's unknowns | hpsim / minimal | hpsim / same unknowns |"
  echo "|---:|---:|---:|---:|---:|---:|"
  for n in "${sizes[@]}"; do
    framework=$(instructions hpsim "$n")
    minimal=$(instructions minimal "$n")
    same=$(instructions as-hpsim "$n")
    awk -v n="$n" -v f="$framework" -v m="$minimal" -v s="$same" 'BEGIN {
      printf "| %d | %.1f | %.1f | %.1f | %.2f | %.2f |\n", n, f / 1e6, m / 1e6, s / 1e6, f / m, f / s }'
  done
fi
