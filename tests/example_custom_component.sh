#!/usr/bin/env bash
# Installs hpsim into a temporary prefix, builds the out-of-tree custom-component example
# against it, runs the example's own tests, then runs its netlist with the installed CLI
# (which loads the plugin through the netlist's `plugins:` list).
# Usage: example_custom_component.sh BUILD_DIR EXAMPLE_SOURCE_DIR
set -euo pipefail
build="$1"
example="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
cmake -S "$example" -B "$work/example/build" -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/configure.log"
cmake --build "$work/example/build" -j2 > "$work/build.log"
ctest --test-dir "$work/example/build" --output-on-failure
# The netlist names its plugin relative to itself (build/librelief_valve.so).
cp "$example/relief_circuit.yaml" "$work/example/"
"$work/prefix/bin/hpsim" run "$work/example/relief_circuit.yaml" -o "$work/example/relief.csv" --strict
# The relief valve holds the pump's line just above its 100 bar cracking pressure.
tail -n 1 "$work/example/relief.csv" | awk -F, '{ if ($2 < 100e5 || $2 > 115e5) { print "line pressure " $2 " Pa not just above cracking"; exit 1 } }'
echo "example OK: $(tail -n 1 "$work/example/relief.csv")"
