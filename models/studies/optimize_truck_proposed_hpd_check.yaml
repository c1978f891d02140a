# The robustness of a tuned truck HPD (optimize_truck_proposed_hpd.yaml): the passive truck
# on three seeds of the class B road it was tuned on (seed 1) and on ISO 8608 class B roads,
# 10 s after 1 s. Run it twice, with the paper's values and with the optimum
# (docs/reproduction.md):
#   hpsim batch models/studies/optimize_truck_proposed_hpd_check.yaml -o truck_check_paper
#   hpsim batch models/studies/optimize_truck_proposed_hpd_check.yaml --set-file opt_truck/best.yaml -o truck_check_optimum
study: optimize_truck_proposed_hpd_check
variants:
  - {name: filtered_noise_B, model: ../truck/passive_proposed_hpd.yaml, set: {road_class: B}}
  - {name: iso8608_B, model: ../truck/passive_proposed_hpd.yaml,
     set: {road_class: B, road_kind: iso8608}}
sweep:
  seed: [1, 2, 3]
metrics:
  - {name: sprung_acceleration_wk, output: body_az, statistic: wk_rms}
  - {name: front_deflection, output: defl_1, statistic: rms}
  - {name: rear_deflection, output: defl_5, statistic: rms}
  - {name: front_tyre_load, output: tyre_load_1, statistic: rms}
settings: {t_end: 10 s, metrics_from: 1 s}
