# The proposed HPD of Table 1 tuned: the five damper parameters the paper chose by hand
# (check-valve cracking pressure and gradient, accumulator volume and precharge, piston
# orifice) that minimize the quarter car's ISO 2631 weighted body acceleration, averaged
# over three seeds of the paper's random-step road, while the suspension travel and the
# tyre load (RMS, means over the same seeds) stay within those of the paper's values
# (17.515 mm and 14.780 kN, the baseline of the summary, rounded up).
# Run: hpsim optimize models/studies/optimize_proposed_hpd.yaml -o opt_qc (docs/reproduction.md)
study: optimize_proposed_hpd
kind: optimize
model: ../quarter_car/proposed_hpd.yaml
variables:
  damper.cracking_pressure: {min: 0.1 MPa, max: 3 MPa, scale: log}
  damper.check_valve_gradient: {min: 0.2 L/min/bar, max: 5 L/min/bar, scale: log}
  damper.accumulator_volume: {min: 0.05 L, max: 1 L, scale: log}
  damper.precharge: {min: 2 MPa, max: 6.5 MPa}
  damper.piston_orifice_diameter: {min: 1.5 mm, max: 6 mm}
objective: {name: sprung_acceleration_wk, output: sprung_acc, statistic: wk_rms}
constraints:
  - {name: suspension_travel, output: susp_travel, statistic: rms, max: 17.52 mm}
  - {name: tyre_load, output: tyre_load, statistic: rms, max: 14.79 kN}
metrics:
  - {name: sprung_acceleration, output: sprung_acc, statistic: rms}
robust: {repeats: {seed: [1, 2, 3]}}
algorithm: {name: cobyla, max_evaluations: 120, xtol_rel: 1e-3, initial_step: 0.2}
multistart: 2
