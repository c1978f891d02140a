#!/bin/bash
# The model library, installed: `subsystem: dampers/hydraulic.yaml` resolves from any
# folder to <prefix>/share/hpsim/models; a folder on HPSIM_PATH comes before it, and the
# netlist's own folder before both; `describe` takes a subsystem file and `list
# --subsystems` lists the library.
# Usage: tests/model_library/test_installed_library.sh BUILD_DIR
set -euo pipefail
build=$1
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
cmake --install "$build" --prefix "$scratch/prefix" >/dev/null
hpsim="$scratch/prefix/bin/hpsim"
failures=0
expect() {  # expect DESCRIPTION TEXT-EXPECTED COMMAND...
  local what=$1 expected=$2; shift 2
  local output
  if ! output=$("$@" 2>&1); then echo "FAIL: $what: exit $?: $output"; failures=$((failures + 1)); return; fi
  if ! grep -qF -- "$expected" <<<"$output"; then
    echo "FAIL: $what: no '$expected' in: $output"; failures=$((failures + 1)); return
  fi
  echo "ok: $what"
}
mkdir -p "$scratch/work" "$scratch/mine"
cat > "$scratch/work/strut.yaml" <<'YAML'
model: strut
components:
  base: {type: translational.ground}
  load: {type: translational.mass, mass: 100 kg}
  damper: {subsystem: dampers/hydraulic.yaml}
connections:
  - [base.p, damper.lower]
  - [damper.upper, load.p]
simulation: {t_end: 0.1 s}
YAML
cd "$scratch/work"
unset HPSIM_PATH
expect "a library subsystem resolves from anywhere" "strut: ok" "$hpsim" check strut.yaml
expect "describe finds it in the installed library" \
  "$scratch/prefix/share/hpsim/models/dampers/hydraulic.yaml" "$hpsim" describe dampers/hydraulic.yaml
expect "list --subsystems lists the library" "dampers/proposed_hpd.yaml" "$hpsim" list --subsystems
# A folder on HPSIM_PATH comes first.
mkdir -p "$scratch/mine/dampers"
sed 's/^subsystem: .*/subsystem: my_hydraulic/' \
  "$scratch/prefix/share/hpsim/models/dampers/hydraulic.yaml" > "$scratch/mine/dampers/hydraulic.yaml"
cp "$scratch/prefix/share/hpsim/models/dampers/parameters.yaml" "$scratch/mine/dampers/"
expect "HPSIM_PATH comes before the installed library" "subsystem my_hydraulic ($scratch/mine" \
  env HPSIM_PATH="$scratch/nowhere:$scratch/mine" "$hpsim" describe dampers/hydraulic.yaml
expect "a subsystem on HPSIM_PATH loads" "strut: ok" env HPSIM_PATH="$scratch/mine" "$hpsim" check strut.yaml
# The netlist's own folder comes before both.
mkdir -p "$scratch/work/dampers"
sed 's/^subsystem: .*/subsystem: local_hydraulic/' \
  "$scratch/prefix/share/hpsim/models/dampers/hydraulic.yaml" > "$scratch/work/dampers/hydraulic.yaml"
cp "$scratch/prefix/share/hpsim/models/dampers/parameters.yaml" "$scratch/work/dampers/"
expect "the netlist's folder comes first" "subsystem local_hydraulic ($scratch/work" \
  env HPSIM_PATH="$scratch/mine" "$hpsim" describe dampers/hydraulic.yaml
# A file found nowhere names the places searched.
sed -i 's|dampers/hydraulic.yaml|dampers/no_such_damper.yaml|' strut.yaml
if output=$("$hpsim" check strut.yaml 2>&1); then
  echo "FAIL: a missing subsystem loaded"; failures=$((failures + 1))
elif grep -qF "no file 'dampers/no_such_damper.yaml' on the model search path" <<<"$output" &&
     grep -qF "$scratch/prefix/share/hpsim/models/dampers/no_such_damper.yaml" <<<"$output"; then
  echo "ok: a missing subsystem names the search path"
else
  echo "FAIL: missing subsystem message: $output"; failures=$((failures + 1))
fi
echo "$failures failed"
[[ $failures -eq 0 ]]
