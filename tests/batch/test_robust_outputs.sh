#!/usr/bin/env bash
# No silent wrong answers from the command line: outputs never replace a link, a device or
# a FIFO and leave nothing partial on a full disk; integer options are read strictly;
# study files that would run something else than they say are refused; damaged case
# results run again; plugins load safely under parallel workers.
# Usage: test_robust_outputs.sh HPSIM SOURCE_DIR GAIN_PLUGIN
set -uo pipefail
# Absolute: the study files written below name models and plugins by these paths.
hpsim="$(realpath "$1")"
source_dir="$(realpath "$2")"
gain_plugin="$(realpath "$3")"
work="$(mktemp -d)"
mounts=()
cleanup() {
  for mount in "${mounts[@]}"; do umount "$mount" 2> /dev/null; done
  rm -rf "$work"
}
trap cleanup EXIT
source "$(dirname "$0")/lib.sh"
skipped=0
skip() {  # description
  skipped=$((skipped + 1))
  echo "skipped: $1"
}
model="$source_dir/models/basics/mass_spring_damper.yaml"

# ---- integer options: whole numbers in range, said in plain words ----
study="$source_dir/tests/batch/failing_study.yaml"
refuses "-j 0" "-j must be a whole number from 1 to 1024 (got '0')" "$hpsim" batch "$study" -j 0 -o "$work/j"
refuses "-j 2x" "-j must be a whole number from 1 to 1024 (got '2x')" "$hpsim" batch "$study" -j 2x -o "$work/j"
refuses "--jobs 1.5" "-j must be a whole number from 1 to 1024 (got '1.5')" "$hpsim" batch "$study" --jobs 1.5 -o "$work/j"
refuses "-j 99999999999" "got '99999999999'" "$hpsim" batch "$study" -j 99999999999 -o "$work/j"
for shard in 1/2x 0/2 3/2 2 1/ /2 ' 1/2' 1/-2; do
  refuses "--shard '$shard'" "--shard must be k/N with whole numbers 1 ≤ k ≤ N, e.g. 2/8 (got '$shard')" \
    "$hpsim" batch "$study" --shard "$shard" -o "$work/j"
done
check "nothing ran for a refused option" test ! -e "$work/j"
refuses "identify --na 2x" "--na must be a whole number from 0 to 1000 (got '2x')" \
  "$hpsim" identify "$model" --input u --output y --na 2x
refuses "identify --nb -1" "--nb must be a whole number from 0 to 1000 (got '-1')" \
  "$hpsim" identify "$model" --input u --output y --nb -1
refuses "identify --delay -1" "--delay must be a whole number from 0 to 1000000 (got '-1')" \
  "$hpsim" identify "$model" --input u --output y --delay -1
refuses "identify --max-order 0" "--max-order must be a whole number from 1 to 1000 (got '0')" \
  "$hpsim" identify "$model" --input u --output y --max-order 0

# ---- outputs: links followed, FIFOs and devices written in place, other kinds refused ----
kinds="$work/kinds"
mkdir -p "$kinds/data"
echo old > "$kinds/data/real.csv"
ln -s data/real.csv "$kinds/link.csv"
check "run -o a symbolic link" "$hpsim" run "$model" -o "$kinds/link.csv" -q
check "the link stays a link" test -L "$kinds/link.csv"
check "its target holds the rows" bash -c "head -1 '$kinds/data/real.csv' | grep -qx 'time,x,v,a,spring_force'"

mkfifo "$kinds/pipe.csv"
timeout 60 cat "$kinds/pipe.csv" > "$kinds/from_pipe.csv" &
reader=$!
check "run -o a FIFO" "$hpsim" run "$model" -o "$kinds/pipe.csv" -q
wait "$reader"
check "the FIFO's reader got the rows" bash -c "head -1 '$kinds/from_pipe.csv' | grep -qx 'time,x,v,a,spring_force' && test \$(wc -l < '$kinds/from_pipe.csv') -eq 5002"
check "the FIFO stays a FIFO, with no units file beside it" bash -c "test -p '$kinds/pipe.csv' && test ! -e '$kinds/pipe.units.csv'"

mkdir "$kinds/folder.csv"
refuses "run -o a folder" "cannot write '$kinds/folder.csv': it is a folder" "$hpsim" run "$model" -o "$kinds/folder.csv"
if mknod "$kinds/null" c 1 3 2> /dev/null; then
  check "run -o a character device" "$hpsim" run "$model" -o "$kinds/null" -q
  check "the device stays a device" test -c "$kinds/null"
else
  skip "run -o a character device (mknod not permitted)"
fi

echo old > "$kinds/data/model.yaml"
ln -s data/model.yaml "$kinds/model.yaml"
check "linearize --save a symbolic link" "$hpsim" linearize "$model" --save "$kinds/model.yaml"
check "the link stays, its target is the model" bash -c "test -L '$kinds/model.yaml' && grep -q '^kind: continuous' '$kinds/data/model.yaml'"
cat > "$kinds/plant.yaml" << 'EOF'
components:
  u: {type: signal.random_binary, amplitude: 1, period: 10 ms, seed: 3}
  plant: {type: signal.low_pass, cutoff: 2 Hz, gain: 3}
connections:
  - [u.y, plant.u]
outputs: {u: u.y, y: plant.y}
simulation: {t_end: 4 s, output_interval: 10 ms}
EOF
check "a plant run" "$hpsim" run "$kinds/plant.yaml" -o "$kinds/plant.csv" -q
mkfifo "$kinds/identified.yaml"
timeout 60 cat "$kinds/identified.yaml" > "$kinds/from_identify.yaml" &
reader=$!
check "identify --save a FIFO" "$hpsim" identify "$kinds/plant.csv" --input u --output y --na 1 --save "$kinds/identified.yaml"
wait "$reader"
check "the FIFO stays, its reader got the model" bash -c "test -p '$kinds/identified.yaml' && grep -q '^kind: discrete' '$kinds/from_identify.yaml'"

ln -s data/figure.png "$kinds/figure.png"
check "plot -o a symbolic link" "$hpsim" plot time "$kinds/plant.csv" --outputs y -o "$kinds/figure.png"
check "the link stays, its target is the figure" bash -c "test -L '$kinds/figure.png' && test -s '$kinds/data/figure.png'"
mkfifo "$kinds/figure.svg"
timeout 60 cat "$kinds/figure.svg" > "$kinds/from_plot.svg" &
reader=$!
check "plot -o a FIFO" "$hpsim" plot time "$kinds/plant.csv" --outputs y -o "$kinds/figure.svg"
wait "$reader"
check "the FIFO stays, its reader got the figure" bash -c "test -p '$kinds/figure.svg' && grep -q '<svg' '$kinds/from_plot.svg'"
mkdir "$kinds/folder.png"
refuses "plot -o a folder" "cannot write '$kinds/folder.png': it is a folder" \
  "$hpsim" plot time "$kinds/plant.csv" --outputs y -o "$kinds/folder.png"
check "no temporary file anywhere" bash -c "! find '$kinds' -name '*.tmp*' -o -name '.*.png*' -o -name '.*.svg*' | grep -q ."

# ---- a study to run ----
cat > "$work/small.yaml" << EOF
study: small
variants:
  - {name: soft, model: $model}
  - {name: stiff, model: $model, set: {k: 400 N/m}}
sweep: {c: [0.4 N*s/m, 0.8 N*s/m]}
metrics: [{output: x, statistic: rms}]
settings: {t_end: 0.5 s}
EOF
check "a small study" "$hpsim" batch "$work/small.yaml" -j 2 -o "$work/small"
cp "$work/small/summary.csv" "$work/small_summary.csv"
one="$work/small/cases/soft__c_0.4N_s_m"

# batch writes its summary through a link like any other output.
mkdir -p "$work/linked/kept" "$work/linked/results"
ln -s ../kept/summary.csv "$work/linked/results/summary.csv"
check "batch with summary.csv a link" "$hpsim" batch "$work/small.yaml" -j 2 -o "$work/linked/results"
check "the summary link stays, its target is the summary" bash -c "test -L '$work/linked/results/summary.csv' && cmp '$work/linked/kept/summary.csv' '$work/small_summary.csv'"

# ---- damaged case results: run again on --resume, named by file and line ----
truncate -s -1 "$one/metrics.csv"
check "--resume with a metrics.csv cut short" "$hpsim" batch "$work/small.yaml" -j 2 -o "$work/small" --resume
cp "$work/last.log" "$work/resume.log"
check "says the case was damaged and runs it again" bash -c "grep -q 'soft__c_0.4N_s_m: damaged result (.*metrics.csv: cut short' '$work/resume.log' && grep -q '3 complete cases kept' '$work/resume.log'"
check "the case is complete again" bash -c "test \$(tail -c 1 '$one/metrics.csv' | wc -l) -eq 1"
check "the summary is the same as before" cmp "$work/small/summary.csv" "$work/small_summary.csv"

cp -r "$work/small" "$work/damaged"
sed -i '2s/,[^,]*$/,abc/' "$work/damaged/cases/soft__c_0.4N_s_m/metrics.csv"
refuses "merge with a damaged metrics.csv" \
  "damaged result, listed as missing: $work/damaged/cases/soft__c_0.4N_s_m/metrics.csv:2: the value 'abc' is not a number" \
  "$hpsim" merge "$work/small.yaml" "$work/damaged" -o "$work/merged"
check "merge said no 'stod'" bash -c "! grep -q stod '$work/last.log'"
check "the merged summary lists the damaged case" grep -q "soft__c_0.4N_s_m: damaged result" "$work/merged/summary.md"
check "merge takes the complete copy from another folder" "$hpsim" merge "$work/small.yaml" "$work/damaged" "$work/small" -o "$work/merged2"
check "... and gives the same summary" cmp "$work/merged2/summary.csv" "$work/small_summary.csv"

# Temporaries a killed run left are removed by --resume.
touch "$one/result.csv.tmp-99999-3" "$one/metrics.csv.tmp" "$work/small/summary.md.tmp" "$work/small/summary.csv.tmp-4242"
check "--resume after a killed run" "$hpsim" batch "$work/small.yaml" -o "$work/small" --resume
check "no stale temporary is left" bash -c "! find '$work/small' -name '*.tmp*' | grep -q ."

# ---- results folders that cannot be used ----
echo not a folder > "$work/a_file"
refuses "batch -o a regular file" "cannot use '$work/a_file' as a folder: it is a file" \
  "$hpsim" batch "$work/small.yaml" -o "$work/a_file"
refuses "merge -o a regular file" "cannot use '$work/a_file' as a folder: it is a file" \
  "$hpsim" merge "$work/small.yaml" "$work/small" -o "$work/a_file"
mkdir -p "$work/readonly"
if [ "$(id -u)" -ne 0 ]; then
  chmod a-w "$work/readonly"
  readonly_ok=1
elif mount -t tmpfs -o ro,size=64k tmpfs "$work/readonly" 2> /dev/null; then
  mounts+=("$work/readonly")
  readonly_ok=1
else
  readonly_ok=0
fi
if [ "$readonly_ok" -eq 1 ]; then
  refuses "batch -o a read-only folder" "cannot create the folder '$work/readonly/results/cases'" \
    "$hpsim" batch "$work/small.yaml" -o "$work/readonly/results"
else
  skip "batch -o a read-only folder (cannot make one as root without mount)"
fi

# ---- a full disk: nothing partial is left, the error names the file ----
full="$work/full"
mkdir -p "$full"
if mount -t tmpfs -o size=64k tmpfs "$full" 2> /dev/null; then
  mounts+=("$full")
  dd if=/dev/zero of="$full/filler" bs=4k 2> /dev/null
  refuses "run on a full disk" "No space left on device" "$hpsim" run "$model" -o "$full/out.csv"
  refuses "batch on a full disk" "No space left on device" "$hpsim" batch "$work/small.yaml" -j 2 -o "$full/results"
  check "nothing but the filler is left" bash -c "test \"\$(find '$full' -type f)\" = '$full/filler'"
else
  skip "a full tmpfs (mount not permitted); a file-size limit stands in below"
fi
# The same with a file-size limit (ulimit -f, in 512-byte blocks): files past 512 bytes fail.
mkdir -p "$work/limited"
refuses "run with a file-size limit" "File too large" \
  bash -c "ulimit -f 1; trap '' XFSZ; exec '$hpsim' run '$model' -o '$work/limited/out.csv'"
check "run left nothing" bash -c "test -z \"\$(ls -A '$work/limited')\""
refuses "batch with a file-size limit" "File too large" \
  bash -c "ulimit -f 1; trap '' XFSZ; exec '$hpsim' batch '$work/small.yaml' -j 2 -o '$work/limited/results'"
check "batch left no temporary, no empty file, no result.csv" \
  bash -c "! find '$work/limited' \\( -name '*.tmp*' -o -name result.csv -o \\( -type f -empty \\) \\) | grep -q ."

# ---- study files that say one thing and would run another ----
cat > "$work/duplicate.yaml" << EOF
variants:
  - {name: a, model: $model}
sweep: {k: [100 N/m, 200 N/m], k: [300 N/m, 400 N/m]}
metrics: [{output: x}]
EOF
refuses "a repeated sweep key" "duplicate.yaml:3:32: 'sweep:': duplicate key 'k' (first defined at $work/duplicate.yaml:3:9)" \
  "$hpsim" batch "$work/duplicate.yaml" -o "$work/duplicate"
values=$(seq -s, 1 256)
cat > "$work/huge.yaml" << EOF
variants:
  - {name: a, model: $model}
sweep:
  a: [$values]
  b: [$values]
  c: [$values]
  d: [$values]
metrics: [{output: x}]
EOF
refuses "a sweep of 256^4 points" "huge.yaml:4:3: the study has 4294967296 cases" \
  timeout 10 "$hpsim" batch "$work/huge.yaml" -o "$work/huge"
mkdir -p "$work/inside"
cat > "$work/inside/escape.yaml" << EOF
variants:
  - {model: $model,
     name: ../../escaped}
metrics: [{output: x}]
EOF
refuses "a variant name that is a path" "escape.yaml:3:12: a variant name '../../escaped' must be a single folder name" \
  "$hpsim" batch "$work/inside/escape.yaml" -o "$work/inside/results"
check "nothing was written outside the results folder" bash -c "test ! -e '$work/escaped' -a ! -e '$work/inside/results'"

# ---- plugins: loaded once before the workers start, safely from any thread ----
plugged="$work/plugged"
mkdir -p "$plugged/lib"
ln -s "$gain_plugin" "$plugged/lib/gain.so"
cat > "$plugged/gain.yaml" << 'EOF'
plugins: [lib/gain.so]
components:
  wave: {type: signal.sine, amplitude: 1, frequency: 1 Hz}
  double: {type: plugintest.gain, gain: 2}
connections:
  - [wave.y, double.u]
outputs: {wave: wave.y, doubled: double.y}
simulation: {t_end: 0.1 s, output_interval: 0.01 s}
EOF
cat > "$plugged/study.yaml" << 'EOF'
variants:
  - {name: gain, model: gain.yaml}
sweep: {double.gain: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16]}
metrics: [{output: doubled, statistic: max}]
EOF
plugin_failures=0
for run in $(seq 1 50); do
  if ! "$hpsim" batch "$plugged/study.yaml" -j 8 -o "$plugged/run$run" > "$plugged/run$run.log" 2>&1; then
    plugin_failures=$((plugin_failures + 1))
    cp "$plugged/run$run.log" "$work/last.log"
  fi
  rm -rf "$plugged/run$run"
done
echo "plugin study at -j 8: $((50 - plugin_failures))/50 runs without a failed case"
record "50 batches at -j 8 of a study whose model loads a plugin" "$plugin_failures" "$work/last.log"
refuses "a folder given as a plugin" "plugin '$plugged/lib' is a folder; a plugin must be a shared library file (.so)" \
  "$hpsim" list --plugin "$plugged/lib"

echo "$passed passed, $failed failed, $skipped skipped"
test "$failed" -eq 0
