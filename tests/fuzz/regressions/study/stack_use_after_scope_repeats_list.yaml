# Table 1 over four road seeds (the paper used one): means of the RMS values, and the
# batch runner's benchmark study (12 cases). Run: hpsim batch models/studies/table1_quarter_car_seeds.yaml
study: table1_quarter_car_seeds
variants:
  - {name: hydraulic, model: ../quarter_car/hydraulic.yaml}
  - {name: hydro_pneumatic, model: ../quarter_car/hydro_pneumatic.yaml}
  - {name: proposed, model: ../quarter_car/proposed_hpd.yaml}
baseline: hydro_pneumatic
repeats: {seed: [1, 2, 3, 4]}
metrics:
  - {name: sprung_acceleration, output: sprung_acc, statistic: rms}
  - {name: sprung_displacement, output: sprung_disp, statistic: rms}
  - {name: suspension_travel, output: susp_travel, statistic: rms}
  - {name: tyre_load, output: tyre_load, statistic: rms}
  - {name: unsprung_acceleration, output: unsprung_acc, statistic: rms}
  - {name: sprung_acceleration_wk, output: sprung_acc, statistic: wk_rms}
