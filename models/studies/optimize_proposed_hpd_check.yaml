# The robustness of a tuned proposed HPD (optimize_proposed_hpd.yaml): the quarter car of
# Table 1 on six seeds of the paper's random-step road (the optimization saw seeds 1-3)
# and on ISO 8608 roads of class C at 20 m/s. Run it twice, with the paper's values and
# with the optimum (docs/reproduction.md):
#   hpsim batch models/studies/optimize_proposed_hpd_check.yaml -o check_paper
#   hpsim batch models/studies/optimize_proposed_hpd_check.yaml --set-file opt_qc/best.yaml -o check_optimum
study: optimize_proposed_hpd_check
variants:
  - {name: steps, model: ../quarter_car/proposed_hpd.yaml}
  - {name: iso8608_C, model: ../quarter_car/proposed_hpd.yaml, set: {road.kind: iso8608}}
sweep:
  seed: [1, 2, 3, 4, 5, 6]
metrics:
  - {name: sprung_acceleration_wk, output: sprung_acc, statistic: wk_rms}
  - {name: sprung_acceleration, output: sprung_acc, statistic: rms}
  - {name: suspension_travel, output: susp_travel, statistic: rms}
  - {name: tyre_load, output: tyre_load, statistic: rms}
