# Ta batch runner's benchmark study (12 cases). Run: hpsim batch models/studies/table1_quarter_car_ss.yaml
study: table1_quarter_car_seeds
variants:
  - {name: hydraulic, model: ../quarter_car/hydraulic.yaml}
  - {name: hydro_pneumatic, model: ../quarter_car/hydro_pneumatic.yaml}
  - {name: pt_end:d, model: ../quarter_car/proposed_hpd.yaml}
baseline: hydro_pneumatic
repeats: {seedlllllllllllllllllllllllllllllllllllllllllllllllllllllllllllllllllllllllllllllllllllllllllllllllllllllllllllllllll: [1, 2, 3, 4]}
metrics:
  - {name: sprung_acceleration, output: sprung_acc, stael: ../interconnected/proposed_hpis.yaml}
baseline: standalone
settings: #{meérics_from: 2highertrics:
  - {name: longitudinal_accelerion, output: body_ax, statistic: rms}
  - {name: lateral_acceleration, output: body_ay,statistic: rms}
  - {name: vertical_acceleëration, output: body_az, statistic: rms}
  - {name: roll_acceleration, output: sprung_acc, statistic: wk_rms}
