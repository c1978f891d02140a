#!/bin/bash
# tests/check_layers.py must fail, naming the file and line, on a copy of the tree with an
# include that points up (core -> netlist), two that point sideways (io -> solvers, the
# back-edge recorder.hpp once had, and netlist -> assembly),
# a SUNDIALS header outside solvers/ and a CMake layer that links a layer above it.
# Usage: tests/check_layers_catches_back_edges.sh SOURCE_DIR
set -euo pipefail
source_dir=$1
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
cp -r "$source_dir/framework" "$source_dir/components" "$source_dir/solvers" \
  "$source_dir/study" "$source_dir/cli" "$source_dir/CMakeLists.txt" "$scratch/"
echo '#include "solvers/simulator.hpp"' >> "$scratch/framework/io/recorder.hpp"
echo '#include "framework/assembly/system.hpp"' >> "$scratch/framework/netlist/netlist.hpp"
echo '#include "framework/netlist/netlist.hpp"' >> "$scratch/framework/core/registry.hpp"
echo '#include <nvector/nvector_serial.h>' >> "$scratch/framework/core/units.cpp"
sed -i 's/hpsim_layer(assembly DIRECTORIES framework\/assembly LAYERS core)/hpsim_layer(assembly DIRECTORIES framework\/assembly LAYERS core solvers)/' \
  "$scratch/CMakeLists.txt"
if output=$(/usr/bin/python3 "$source_dir/tests/check_layers.py" "$scratch"); then
  echo "check_layers.py passed a tree with back-edges:"; echo "$output"; exit 1
fi
echo "$output"
recorder_line=$(wc -l < "$scratch/framework/io/recorder.hpp")
netlist_line=$(wc -l < "$scratch/framework/netlist/netlist.hpp")
units_line=$(wc -l < "$scratch/framework/core/units.cpp")
registry_line=$(wc -l < "$scratch/framework/core/registry.hpp")
for expected in \
  "framework/io/recorder.hpp:$recorder_line: includes solvers/simulator.hpp (solvers), which points sideways" \
  "framework/core/registry.hpp:$registry_line: includes framework/netlist/netlist.hpp (netlist), which points up" \
  "framework/netlist/netlist.hpp:$netlist_line: includes framework/assembly/system.hpp (assembly), which points sideways" \
  "framework/core/units.cpp:$units_line: includes a SUNDIALS header" \
  "CMakeLists.txt: hpsim_assembly links core, solvers; the rule says core"; do
  if ! grep -qF "$expected" <<<"$output"; then echo "missing: $expected"; exit 1; fi
done
echo "every planted fault was named"
