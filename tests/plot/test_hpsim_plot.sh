#!/usr/bin/env bash
# Smoke test of tools/hpsim_plot.py: every subcommand to PNG and SVG on synthetic CSVs,
# and the error cases (exit 2, one-line message, no output file left behind).
# Usage: tests/plot/test_hpsim_plot.sh path/to/hpsim_plot.py
set -euo pipefail
plot="${1:?usage: $0 path/to/hpsim_plot.py}"
python="${PYTHON:-/usr/bin/python3}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
passed=0
failed=0

pass() { passed=$((passed + 1)); }
fail() { failed=$((failed + 1)); echo "FAIL: $*" >&2; }

# --- synthetic hpsim-style results (1 kHz, header "time,...", units sidecars) ---
awk 'BEGIN { print "time,x,acc"; pi = atan2(0, -1)
  for (i = 0; i <= 4000; i++) { t = i / 1000; printf "%.6g,%.9g,%.9g\n", t, 0.01 * sin(2*pi*3*t), -0.01*(2*pi*3)^2 * sin(2*pi*3*t) } }' \
  > "$work/sine.csv"
printf 'name,unit\ntime,s\nx,m\nacc,m/s^2\n' > "$work/sine.units.csv"
awk 'BEGIN { print "time,x,acc"; pi = atan2(0, -1)
  for (i = 0; i <= 4000; i++) { t = i / 1000; e = exp(-0.8 * t)
    printf "%.6g,%.9g,%.9g\n", t, 0.01 * e * sin(2*pi*5*t), -0.01 * e * (2*pi*5)^2 * sin(2*pi*5*t) } }' \
  > "$work/damped.csv"   # no sidecar: labels without units must work too
awk 'BEGIN { print "time,displacement,velocity,force"; pi = atan2(0, -1); w = 2*pi*3
  for (i = 0; i <= 2000; i++) { t = i / 1000; z = 0.025 * sin(w*t); v = 0.025 * w * cos(w*t)
    f = (v > 0 ? 30000 : 12000) * v + 2e5 * z; printf "%.6g,%.9g,%.9g,%.9g\n", t, z, v, f } }' \
  > "$work/loop.csv"
printf 'name,unit\ntime,s\ndisplacement,m\nvelocity,m/s\nforce,N\n' > "$work/loop.units.csv"
awk 'BEGIN { print "metric,unit,hydraulic,hydro_pneumatic,proposed_hpd,improvement_proposed_hpd_pct"
  print "sprung_acc_rms,m/s^2,1.23,1.10,0.95,22.8"; print "tyre_load_rms,N,812,790,701,13.7"
  print "susp_travel_rms,m,0.0121,0.0113,0.0109,9.9" }' > "$work/summary.csv"
printf 'metric,unit,improvement_a_pct\nm,1,5\n' > "$work/only_improvements.csv"
# A sensitivity summary as `hpsim batch` writes it: rows of each metric by swing.
cat > "$work/sensitivity.csv" <<'CSV'
metric,unit,parameter,nominal,low,high,baseline,value_low,value_high,change_low,change_high,change_low_pct,change_high_pct,swing,swing_pct
acc_rms,m/s^2,orifice,3 mm,2.7 mm,3.3 mm,2,1.7,2.5,-0.3,0.5,-15,25,0.8,40
acc_rms,m/s^2,seed,1,2,3,2,2.1,1.8,0.1,-0.2,5,-10,0.3,15
acc_rms,m/s^2,gas,"0.2 L","0.18 L","0.22 L",2,n/a,2.05,n/a,0.05,n/a,2.5,n/a,n/a
travel_rms,m,orifice,3 mm,2.7 mm,3.3 mm,0.015,0.016,0.014,0.001,-0.001,6.667,-6.667,0.002,13.33
CSV
printf 'metric,unit,parameter,nominal,low,high,baseline,value_low,value_high,change_low,change_high,change_low_pct,change_high_pct,swing,swing_pct\nm,1,p,1,0.9,1.1,2,2,2,x,0,0,0,0,0\n' > "$work/bad_sensitivity.csv"
# An optimization's results folder as `hpsim optimize` writes it: two runs, a failed and
# an infeasible evaluation, the best feasible so far of each run.
mkdir -p "$work/optimization"
cat > "$work/optimization/history.csv" <<'CSV'
evaluation,run,start,c,x_rms,x_min,objective,violation,feasible,best_so_far,wall_time,source,case
1,1,0,2,0.0023,-0.0073,0.0023,13.6,no,,0.01,run,x_1
2,1,0,8,0.0015,-0.0004,0.0015,0,yes,0.0015,0.01,run,x_2
3,1,0,12,,,,,failed,0.0015,0.01,run,x_3
4,1,0,10,0.0014,-0.0005,0.0014,0,yes,0.0014,0.01,run,x_4
5,2,1,20,0.0016,-0.0002,0.0016,0,yes,0.0016,0.01,run,x_5
6,2,1,15,0.00145,-0.0003,0.00145,0,yes,0.00145,0.01,kept,x_6
CSV
printf 'name,unit\nc,N*s/m\nx_rms,m\nx_min,m\nobjective,m\nviolation,1\nbest_so_far,m\nwall_time,s\n' > "$work/optimization/history.units.csv"
mkdir -p "$work/not_optimization" && cp "$work/summary.csv" "$work/not_optimization/history.csv"
# Guard the generators: a flat signal would still make a "valid" (blank) figure.
for f in sine damped loop; do
  if awk -F, 'NR > 1 && ($2 > 0.005 || $2 < -0.005) { found = 1 } END { exit !found }' "$work/$f.csv"; then
    pass
  else
    fail "generator: $f.csv column 2 is flat"
  fi
done

# expect_figure NAME ARGS...: runs the tool to $work/out/NAME and checks the file.
expect_figure() {
  local name="$1"; shift
  local out="$work/out/$name" rc=0
  "$python" "$plot" "$@" -o "$out" 2> "$work/stderr" || rc=$?
  if [[ $rc -ne 0 ]]; then fail "$name: exit $rc: $(cat "$work/stderr")"; return; fi
  if [[ ! -f "$out" ]]; then fail "$name: not written"; return; fi
  case "$name" in
    *.png)
      if [[ $(stat -c %s "$out") -le 5120 ]]; then fail "$name: only $(stat -c %s "$out") bytes"; return; fi
      if [[ $(head -c 8 "$out" | od -An -tx1 | tr -d ' \n') != 89504e470d0a1a0a ]]; then
        fail "$name: no PNG signature"; return
      fi ;;
    *.svg)
      if ! grep -q "<svg" "$out"; then fail "$name: no <svg element"; return; fi ;;
  esac
  pass
}

# expect_error WHAT ARGS...: the tool must exit 2 with one "hpsim plot: error:" line
# and leave no output file (nor a temporary) in $work/err.
expect_error() {
  local what="$1"; shift
  local rc=0
  "$python" "$plot" "$@" 2> "$work/stderr" > /dev/null || rc=$?
  if [[ $rc -ne 2 ]]; then fail "$what: exit $rc, expected 2"; return; fi
  if [[ $(wc -l < "$work/stderr") -ne 1 ]] || ! grep -q '^hpsim plot: error: ' "$work/stderr"; then
    fail "$what: stderr is not one 'hpsim plot: error:' line: $(cat "$work/stderr")"; return
  fi
  if [[ -n $(ls -A "$work/err") ]]; then fail "$what: left files: $(ls -A "$work/err")"; return; fi
  pass
}

mkdir -p "$work/out" "$work/err"
for ext in png svg; do
  expect_figure "time.$ext" time "$work/sine.csv" "$work/damped.csv" --outputs x acc \
    --labels sine "damped sine" --from 0.5 --to 3 --title "Synthetic time responses"
  expect_figure "psd.$ext" spectrum "$work/sine.csv" "$work/damped.csv" --outputs acc x --fmax 20
  expect_figure "fft.$ext" spectrum "$work/sine.csv" "$work/damped.csv" --outputs x --method fft --from 1
  expect_figure "loop.$ext" loop "$work/loop.csv" --period 0.3333
  expect_figure "bars.$ext" bars "$work/summary.csv" --metrics sprung_acc_rms tyre_load_rms
  expect_figure "tornado.$ext" tornado "$work/sensitivity.csv" --metrics acc_rms
done

expect_figure "tornado_all.png" tornado "$work/sensitivity.csv"
expect_figure "tornado_top.svg" tornado "$work/sensitivity.csv" --metrics acc_rms --top 2 --relative
# The tornado's bars, read back from the SVG: each from the baseline, as long as its
# change, largest swing on top; --relative draws the % changes, --top keeps the largest.
tornado_geometry() {  # SVG METRIC RELATIVE(0/1) TOP
  "$python" - "$@" <<'PY'
import re, sys, xml.etree.ElementTree as tree
svg, metric, relative, top = sys.argv[1], sys.argv[2], sys.argv[3] == "1", int(sys.argv[4])
boxes = {}
for element in tree.parse(svg).iter():
    gid = element.get("id", "")
    if not gid.startswith("tornado|" + metric + "|"):
        continue
    numbers = [float(v) for path in element.iter() if path.get("d")
               for v in re.findall(r"-?\d+(?:\.\d+)?(?:e-?\d+)?", path.get("d"))]
    xs, ys = numbers[0::2], numbers[1::2]
    boxes[tuple(gid.split("|")[2:])] = (min(xs), max(xs), (min(ys) + max(ys)) / 2)
rows = [("orifice", -0.3, 0.5, -15, 25), ("seed", 0.1, -0.2, 5, -10), ("gas", None, 0.05, None, 2.5)][:top]
expected = {(p, side): (pct if relative else change) for p, lo, hi, plo, phi in rows
            for side, change, pct in (("low", lo, plo), ("high", hi, phi)) if change is not None}
assert set(boxes) == set(expected), f"bars {sorted(boxes)}, expected {sorted(expected)}"
scale = (boxes[("orifice", "high")][1] - boxes[("orifice", "high")][0]) / abs(expected[("orifice", "high")])
centre = boxes[("orifice", "high")][0]
for key, change in expected.items():
    left, right, _ = boxes[key]
    assert abs((right - left) - scale * abs(change)) < 0.01 * scale * 0.5, f"{key}: width {right - left}"
    assert abs((left if change > 0 else right) - centre) < 0.01, f"{key}: not from the baseline"
ys = [boxes[(p, "high")][2] for p, *_ in rows]
assert ys == sorted(ys), f"rows not largest swing on top: {ys}"
PY
}
if tornado_geometry "$work/out/tornado.svg" acc_rms 0 3 2> "$work/stderr"; then pass; else fail "tornado bars: $(cat "$work/stderr")"; fi
if tornado_geometry "$work/out/tornado_top.svg" acc_rms 1 2 2> "$work/stderr"; then pass; else fail "tornado --relative --top 2: $(cat "$work/stderr")"; fi
expect_figure "loop_all.png" loop "$work/loop.csv" --force force --velocity velocity --displacement displacement
expect_figure "bars_all.png" bars "$work/summary.csv" --title "All metrics"
# Successful runs leave only their figures (temporaries are renamed into place).
if [[ $(ls -A "$work/out" | grep -cv '\.\(png\|svg\)$') -eq 0 ]]; then pass; else fail "stray files in out/"; fi

e="$work/err/fig.png"
expect_error "missing file" time "$work/nope.csv" --outputs x -o "$e"
expect_error "unknown column" time "$work/sine.csv" --outputs nope -o "$e"
if grep -q 'available: x, acc' "$work/stderr"; then pass; else fail "unknown column: available columns not listed"; fi
expect_error "unknown loop column" loop "$work/loop.csv" --force drag -o "$e"
expect_error "unknown metric" bars "$work/summary.csv" --metrics nope -o "$e"
expect_error "improvement columns are not variants" bars "$work/only_improvements.csv" -o "$e"
expect_error "bad method" spectrum "$work/sine.csv" --outputs x --method wavelet -o "$e"
expect_error "unknown option" time "$work/sine.csv" --outputs x --colour red -o "$e"
expect_error "unknown kind" histogram "$work/sine.csv" -o "$e"
expect_error "no kind"
expect_error "missing --outputs" time "$work/sine.csv" -o "$e"
expect_error "missing -o" time "$work/sine.csv" --outputs x
expect_error "non-numeric --from" time "$work/sine.csv" --outputs x --from soon -o "$e"
expect_error "empty window" time "$work/sine.csv" --outputs x --from 10 -o "$e"
expect_error "inverted window" spectrum "$work/sine.csv" --outputs x --from 3 --to 1 -o "$e"
expect_error "bad extension" time "$work/sine.csv" --outputs x -o "$work/err/fig.pdf"
expect_error "labels count" time "$work/sine.csv" "$work/damped.csv" --outputs x --labels one -o "$e"
expect_error "negative period" loop "$work/loop.csv" --period -1 -o "$e"
expect_error "tornado of a comparison summary" tornado "$work/summary.csv" -o "$e"
expect_error "bars of a sensitivity summary" bars "$work/sensitivity.csv" -o "$e"
if grep -q 'plot tornado' "$work/stderr"; then pass; else fail "bars of a sensitivity summary: tornado not named"; fi
expect_error "tornado: unknown metric" tornado "$work/sensitivity.csv" --metrics nope -o "$e"
if grep -q 'available: acc_rms, travel_rms' "$work/stderr"; then pass; else fail "tornado: metrics not listed"; fi
expect_error "tornado: non-numeric value" tornado "$work/bad_sensitivity.csv" -o "$e"
expect_error "tornado: --top 0" tornado "$work/sensitivity.csv" --top 0 -o "$e"
expect_figure "convergence.png" convergence "$work/optimization"
expect_figure "convergence.svg" convergence "$work/optimization" --title "Two runs"
# Each run's best feasible so far, read back from the SVG: one line per run, never rising.
if "$python" - "$work/out/convergence.svg" <<'PY' 2> "$work/stderr"; then pass; else fail "convergence lines: $(cat "$work/stderr")"; fi
import re, sys, xml.etree.ElementTree as tree
lines = {}
for element in tree.parse(sys.argv[1]).iter():
    gid = element.get("id", "")
    if gid.startswith("convergence|best|"):
        d = next(p.get("d") for p in element.iter() if p.get("d"))
        numbers = [float(v) for v in re.findall(r"-?\d+(?:\.\d+)?(?:e-?\d+)?", d)]
        lines[gid.split("|")[2]] = numbers[1::2]
assert sorted(lines) == ["1", "2"], f"lines {sorted(lines)}"
for run, ys in lines.items():  # SVG y grows downwards: a falling objective has growing y
    assert all(b >= a - 1e-6 for a, b in zip(ys, ys[1:])), f"run {run}: best so far rises: {ys}"
PY
"$python" "$plot" convergence "$work/optimization" 2> "$work/stderr" && test -s "$work/optimization/convergence.png" && pass || fail "convergence: no default DIR/convergence.png"
expect_error "convergence of a folder without history.csv" convergence "$work/err"
expect_error "convergence of another CSV named history.csv" convergence "$work/not_optimization" -o "$e"
expect_error "missing directory" time "$work/sine.csv" --outputs x -o "$work/err/no/such/fig.png"

echo "$passed passed, $failed failed"
[[ $failed -eq 0 ]]
