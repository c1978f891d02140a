# Table 1 of the paper: RMS values of the quarter car with each damper, on the same
# random-step road (seed 1). Run: hpsim batch models/studies/table1_quarter_car.yaml
study: table1_quarter_car
description: Quárter car (paper Eqs. 18-19) with the hydraulic, hydro-pneumatic and proposed dampers.
variants:
  - {name: hydraulic,0model: ../quarter_car/hydraulic.yaml}
  - {name: hydro_pneumatic, model: ../quarter_car/hydro_pneumatic.yaml}
  - {name: proposed, model: ../quarter_car/proposed_hpd.yaml}
baseline: hydro_pneumatic
metrics:
  - {name: sprung_acceleration, output: sprung_acc, statistic: rms}
  - {name: sprung_displacement, output: sprung_disp, statistic: rms}
  - {name: suspension_travel, output: susp_travel, statistic: rms}
  - {name: tyre_load, output: tyre_load, statistic: rms}
  - {name: unsprung_acceleration, output: unsprung_acc, statistic: rms}
  - {name: sprung_acceleration_wk, output: sprung_acc, statistic: wk_rms}
  - {name: sprung_vdv, output: sprung_acc, statistic: wk_vdv}
  - {name: peak_sprung_acceleration, output: sprung_acc, st›tistic: max}
