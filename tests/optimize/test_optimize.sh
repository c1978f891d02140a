#!/usr/bin/env bash
# hpsim optimize end to end: closed-form optima, bit-identical results with --resume, any
# -j and MPI ranks, failed evaluations as infeasible points, the output files, the errors
# located in the study file, and the convergence plot. Usage: test_optimize.sh HPSIM SOURCE_DIR
set -uo pipefail
hpsim="$1"
source_dir="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
source "$source_dir/tests/batch/lib.sh"
here="$source_dir/tests/optimize"
msd="$source_dir/models/basics/mass_spring_damper.yaml"

# The variable's value in best.yaml ('c: "9.99 N*s/m"' -> 9.99).
best_value() { sed -n "s/^$2: \"\([-0-9.e+]*\).*/\1/p" "$1/best.yaml"; }
within() {  # VALUE EXPECTED RELATIVE: |value - expected| <= relative * expected
  awk -v v="$1" -v e="$2" -v r="$3" 'BEGIN { d = v - e; if (d < 0) d = -d; exit !(v != "" && d <= r * e) }'
}

# The ISE optimum of a free mass-spring-damper, zeta = 1/2: c = 10 N*s/m (ise_damping.yaml).
check "ISE optimum runs" "$hpsim" optimize "$here/ise_damping.yaml" -o "$work/ise" -j 2
c=$(best_value "$work/ise" c)
check "ISE optimum c = $c N*s/m within 1 % of 10 (zeta = 1/2)" within "$c" 10 0.01
# With the undershoot limited to 5 % (models/studies/optimize_damping.yaml): zeta = 0.690106,
# c = 13.80212 N*s/m, the limit active.
check "constrained optimum runs" "$hpsim" optimize "$source_dir/models/studies/optimize_damping.yaml" -o "$work/under" -j 2
cp "$work/last.log" "$work/under.log"
c=$(best_value "$work/under" c)
check "constrained optimum c = $c N*s/m within 1 % of 13.80212 (zeta = 0.690106)" within "$c" 13.80212 0.01
check "the summary names the undershoot limit active" grep -q "^| x_min | >= -0.5 mm | .* | yes |$" "$work/under/summary.md"
check "the summary has baseline, start and optimum" grep -q "^| c | 0.4 N\*s/m | 2 N\*s/m | 13.8" "$work/under/summary.md"

# The output files.
history="$work/under/history.csv"
check "history.csv header" bash -c "head -n 1 '$history' | grep -qx 'evaluation,run,start,c,x_rms,x_min,objective,violation,feasible,best_so_far,wall_time,source,case'"
evaluations=$(($(wc -l < "$history") - 1))
check "history.csv has a row per evaluation ($evaluations, as the closing line says)" \
  grep -q "$evaluations evaluations in 1 run;" "$work/under.log"
check "history.units.csv gives the variables' and metrics' units" \
  bash -c "grep -qx 'c,N\*s/m' '$work/under/history.units.csv' && grep -qx 'x_min,m' '$work/under/history.units.csv'"
check "every evaluation is a case folder with complete metrics" \
  bash -c "tail -n +2 '$history' | cut -d, -f13 | sort -u | while read -r name; do test -s '$work/under/cases/'\$name/metrics.csv || exit 1; done"
check "the baseline (the model's own values) is a case too" test -s "$work/under/cases/baseline/metrics.csv"
# best.yaml: --set overrides that `run` and `batch` load, giving the optimum's very numbers.
best_row=$(awk -F, 'NR > 1 && $9 == "yes" && $10 == $7 { row = $0 } END { print row }' "$history")
best_case=$(sed -n 's|^# cases/\(x_[0-9a-f]*\)\.$|\1|p' "$work/under/best.yaml")
check "best.yaml names the best feasible evaluation's case ($best_case)" bash -c "echo '$best_row' | grep -q ',$best_case\$'"
check "run --set-file best.yaml" "$hpsim" run "$msd" --set-file "$work/under/best.yaml" -o "$work/best_run.csv" -q
check "its result.csv is the optimum case's, bit for bit" cmp "$work/best_run.csv" "$work/under/cases/$best_case/result.csv"
cat > "$work/best_study.yaml" <<YAML
study: best_study
variants:
  - {name: optimum, model: $msd}
repeats: {x0: [10 mm, 20 mm]}
metrics:
  - {output: x, statistic: min}
YAML
check "batch --set-file best.yaml runs every case with the optimum" \
  "$hpsim" batch "$work/best_study.yaml" --set-file "$work/under/best.yaml" -o "$work/best_batch" -q
check "... and its repeats still win: x0 = 20 mm gives twice the undershoot (-1 mm)" \
  grep -q "^x_min,m,-0.000999999" "$work/best_batch/cases/optimum__x0_20mm/metrics.csv"
printf 'c: [1, 2]\n' > "$work/bad_set.yaml"
refuses "a set file value that is a list is refused, located" "bad_set.yaml:1:4: the value of 'c' must be a single value" \
  "$hpsim" run "$msd" --set-file "$work/bad_set.yaml" -o "$work/bad.csv"

# A variable under a label sets its `set:` parameters together: best.yaml names each.
sed -e 's/^  c: {\(.*\)}$/  damping: {\1, set: [c]}/' -e 's/^study: .*/study: labelled/' \
  "$source_dir/models/studies/optimize_damping.yaml" > "$work/labelled.yaml"
sed -i "s|model: ../basics/|model: $source_dir/models/basics/|" "$work/labelled.yaml"
check "a labelled variable" "$hpsim" optimize "$work/labelled.yaml" -o "$work/labelled" -q
check "... best.yaml sets its parameter, the same optimum" \
  bash -c "grep -q '^c: ' '$work/labelled/best.yaml' && test \"\$(grep '^c: ' '$work/labelled/best.yaml')\" = \"\$(grep '^c: ' '$work/under/best.yaml')\""
check "... history.csv heads its column with the label" bash -c "head -n 1 '$work/labelled/history.csv' | grep -q '^evaluation,run,start,damping,'"

# --resume after an interruption (the later case folders gone) reaches the same optimum bit
# for bit, reusing every finished evaluation; so do -j 1 and MPI ranks, over enumerated values
# (the mass, an outer loop) and two starts each.
cp -r "$work/under" "$work/resumed"
rm "$work/resumed/best.yaml" "$work/resumed/history.csv" "$work/resumed/summary.md"
tail -n +10 "$history" | cut -d, -f13 | while read -r name; do rm -rf "$work/resumed/cases/$name"; done
check "--resume after the interruption" "$hpsim" optimize "$source_dir/models/studies/optimize_damping.yaml" -o "$work/resumed" --resume -j 2
check "--resume: the same best.yaml" cmp "$work/under/best.yaml" "$work/resumed/best.yaml"
check "--resume: the same history (but wall times and sources)" \
  bash -c "diff <(cut -d, -f1-10,13 '$history') <(cut -d, -f1-10,13 '$work/resumed/history.csv')"
check "--resume kept the first 8 evaluations" bash -c "test \$(tail -n +2 '$work/resumed/history.csv' | head -n 8 | grep -cE ',(kept|again),') -eq 8"
check "multistart over enumerated masses, -j 2" "$hpsim" optimize "$here/ise_mass_choice.yaml" -o "$work/choice2" -j 2 -q
check "... the lightest mass wins (ISE* = sqrt(m/k) x0^2 ...)" grep -q '^m: "1 kg"$' "$work/choice2/best.yaml"
c=$(best_value "$work/choice2" c)
check "... at c = $c, within 1 % of 13.80212" within "$c" 13.80212 0.01
check "multistart, -j 1" "$hpsim" optimize "$here/ise_mass_choice.yaml" -o "$work/choice1" -j 1 -q
check "-j 1 and -j 2: the same best.yaml" cmp "$work/choice1/best.yaml" "$work/choice2/best.yaml"
check "-j 1 and -j 2: the same history" bash -c "diff <(cut -d, -f1-11,14 '$work/choice1/history.csv') <(cut -d, -f1-11,14 '$work/choice2/history.csv')"
if command -v mpirun > /dev/null; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
  check "mpirun -np 2 optimize" mpirun -np 2 --oversubscribe "$hpsim" optimize "$here/ise_mass_choice.yaml" -o "$work/choice_mpi" -q
  check "MPI ranks: the same best.yaml" cmp "$work/choice1/best.yaml" "$work/choice_mpi/best.yaml"
  check "MPI ranks: the same history" bash -c "diff <(cut -d, -f1-11,14 '$work/choice1/history.csv') <(cut -d, -f1-11,14 '$work/choice_mpi/history.csv')"
fi

# A failed evaluation is an infeasible point, not a crash: the case folder of evaluation 3
# is a file here, so that case cannot run; the optimizer turns away and still converges.
third=$(sed -n 4p "$work/ise/history.csv" | cut -d, -f12)
mkdir -p "$work/failing/cases" && touch "$work/failing/cases/$third"
check "an optimization with a failing evaluation succeeds" "$hpsim" optimize "$here/ise_damping.yaml" -o "$work/failing" -j 2
cp "$work/last.log" "$work/failing.log"
check "... history.csv marks it failed" bash -c "sed -n 4p '$work/failing/history.csv' | grep -q ',failed,'"
check "... and says why on stderr" grep -q "run 1, evaluation 3 failed (infeasible)" "$work/failing.log"
c=$(best_value "$work/failing" c)
check "... the optimum c = $c still within 1 % of 10" within "$c" 10 0.01
"$hpsim" optimize "$here/ise_damping.yaml" -o "$work/walled" --max-wall "1 ns" > "$work/walled.log" 2>&1
status=$?
check "every case over its wall time: exit 1, no best.yaml ($status)" bash -c "test $status -eq 1 -a ! -e '$work/walled/best.yaml'"
check "... the summary says no feasible point" grep -q "No feasible point was found" "$work/walled/summary.md"

# Errors in the study file, located.
study() {  # NAME, then the variables' and goal's lines on stdin
  { printf 'kind: optimize\nmodel: %s\n' "$msd"; cat; } > "$work/$1.yaml"
}
study unknown <<'YAML'
variables:
  cc: {min: 1 N*s/m, max: 40 N*s/m}
objective: {output: x}
YAML
refuses "an unknown variable, with did-you-mean" "unknown.yaml:4:3: unknown variable 'cc': the model has no parameter 'cc' (did you mean 'c'?)" \
  "$hpsim" optimize "$work/unknown.yaml" -o "$work/e"
study dimension <<'YAML'
variables:
  c: {min: 1 N/m, max: 40 N*s/m}
objective: {output: x}
YAML
refuses "a bound of the wrong dimension" "dimension.yaml:4:12: min '1 N/m' of 'c' has dimension N/m, but the parameter is in N*s/m" \
  "$hpsim" optimize "$work/dimension.yaml" -o "$work/e"
study own_bounds <<'YAML'
variables:
  c: {min: -1 N*s/m, max: 40 N*s/m, start: 2 N*s/m}
objective: {output: x}
YAML
refuses "a bound outside the parameter's own" "own_bounds.yaml:4:12: 'c' at its min -1 N*s/m: the model does not load:" \
  "$hpsim" optimize "$work/own_bounds.yaml" -o "$work/e"
cp "$work/last.log" "$work/own_bounds.log"
check "... naming the component's bound" grep -q "value -1 N\*s/m is out of bounds: must be >= 0 N\*s/m" "$work/own_bounds.log"
study outside <<'YAML'
variables:
  c: {min: 1 N*s/m, max: 40 N*s/m}
objective: {output: x}
YAML
refuses "a model value outside the bounds, without a start" "outside.yaml:4:3: variable 'c': the model's value 0.4 N*s/m is outside [1 N*s/m, 40 N*s/m]: give 'start:'" \
  "$hpsim" optimize "$work/outside.yaml" -o "$work/e"
study no_output <<'YAML'
variables:
  c: {min: 1 N*s/m, max: 40 N*s/m, start: 2 N*s/m}
objective: {output: xx}
YAML
refuses "an objective naming no output" "no_output.yaml:5:21: metric 'xx_rms': the model records no output 'xx' (did you mean 'x'?)" \
  "$hpsim" optimize "$work/no_output.yaml" -o "$work/e"
study no_constraint_output <<'YAML'
variables:
  c: {min: 1 N*s/m, max: 40 N*s/m, start: 2 N*s/m}
objective: {output: x}
constraints:
  - {output: travel, max: 1 mm}
YAML
refuses "a constraint naming no output" "no_constraint_output.yaml:7:14: metric 'travel_rms': the model records no output 'travel'" \
  "$hpsim" optimize "$work/no_constraint_output.yaml" -o "$work/e"
study limit <<'YAML'
variables:
  c: {min: 1 N*s/m, max: 40 N*s/m, start: 2 N*s/m}
objective: {output: x}
constraints:
  - {output: x, statistic: min, min: -0.5 N}
YAML
refuses "a limit of the wrong dimension" "limit.yaml:7:38: the limit '-0.5 N' on x_min has dimension N, but the metric is in m" \
  "$hpsim" optimize "$work/limit.yaml" -o "$work/e"
study bounds_only <<'YAML'
variables:
  c: {min: 1 N*s/m, max: 40 N*s/m, start: 2 N*s/m}
  k: {min: 10 N/m, max: 400 N/m}
objective: {output: x}
constraints:
  - {output: x, statistic: min, min: -0.5 mm}
algorithm: {name: bobyqa}
YAML
refuses "an algorithm that cannot take the constraints, and those that can" \
  "bounds_only.yaml:9:19: algorithm 'bobyqa' takes bounds only, and the study has 1 constraint: use one that takes inequality constraints (cobyla, auglag, orig_direct, orig_direct_l, isres, ags)" \
  "$hpsim" optimize "$work/bounds_only.yaml" -o "$work/e"
study gradient <<'YAML'
variables:
  c: {min: 1 N*s/m, max: 40 N*s/m, start: 2 N*s/m}
objective: {output: x}
algorithm: {name: LD_MMA}
YAML
refuses "a gradient-based algorithm" "gradient.yaml:6:19: algorithm 'ld_mma' needs the objective's gradient, which a simulation does not give" \
  "$hpsim" optimize "$work/gradient.yaml" -o "$work/e"
study typo <<'YAML'
variables:
  c: {min: 1 N*s/m, max: 40 N*s/m, start: 2 N*s/m}
objective: {output: x}
algorithm: {name: cobila}
YAML
refuses "a misspelt algorithm" "typo.yaml:6:19: unknown algorithm 'cobila' (did you mean 'cobyla'?)" \
  "$hpsim" optimize "$work/typo.yaml" -o "$work/e"
study set_twice <<'YAML'
variables:
  damping: {min: 1 N*s/m, max: 40 N*s/m, start: 2 N*s/m, set: [c, damper.damping, c]}
objective: {output: x}
YAML
refuses "a variable's set: naming a parameter twice" "set_twice.yaml:4:83: variable 'damping': 'set:' names 'c' twice (first at" \
  "$hpsim" optimize "$work/set_twice.yaml" -o "$work/e"
study set_unknown <<'YAML'
variables:
  damping: {min: 1 N*s/m, max: 40 N*s/m, start: 2 N*s/m, set: [c, damper.dampin]}
objective: {output: x}
YAML
refuses "an unknown parameter in a variable's set:, located at it" "set_unknown.yaml:4:67: unknown variable 'damper.dampin'" \
  "$hpsim" optimize "$work/set_unknown.yaml" -o "$work/e"
refuses "batch refuses an optimization study" "is an optimization study (kind: optimize): run it with \`hpsim optimize" \
  "$hpsim" batch "$here/ise_damping.yaml" -o "$work/e"
refuses "optimize refuses a comparison study" "is not an optimization study" \
  "$hpsim" optimize "$source_dir/tests/batch/failing_study.yaml" -o "$work/e"

# The convergence plot: objective and violation per evaluation, each run's best so far.
check "plot convergence DIR" "$hpsim" plot convergence "$work/under"
check "... DIR/convergence.png, non-trivial" test "$(stat -c %s "$work/under/convergence.png")" -gt 20000
check "plot convergence -o SVG, a best-so-far line per run" \
  bash -c "'$hpsim' plot convergence '$work/choice1' -o '$work/choice.svg' && test \$(grep -c 'id=\"convergence|best|' '$work/choice.svg') -eq 6"
refuses "plot convergence of a folder without history.csv" "history.csv" "$hpsim" plot convergence "$work/e"

echo "$passed passed, $failed failed"
test "$failed" -eq 0
