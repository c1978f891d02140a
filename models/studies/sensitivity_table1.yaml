# Table 1's sensitivity to the values the paper does not give (docs/reproduction.md,
# "Sensitivity to the assumed parameters"): the quarter car with the proposed HPD, each
# assumed parameter changed alone around the values Table 1 uses (20 s, seed 1).
# Run: hpsim batch models/studies/sensitivity_table1.yaml -o sensitivity_table1
#      hpsim plot tornado sensitivity_table1/summary.csv -o tornado.png
study: sensitivity_table1
kind: sensitivity
description: Quarter car with the proposed HPD; tyre damping, road, orifice and accumulator sizes.
model: ../quarter_car/proposed_hpd.yaml
parameters:
  # Tyre damping: the paper's 6000 N s/m, on the tyre's deflection rate (Eq. 19).
  c_us: 50 %
  # Road "class": the height of the random steps (the paper's +-0.1 m), both bounds at once.
  road_amplitude: {set: [road_min, road_max], change: 20 %}
  # The steps' rise (chosen 20 ms: a 0.2 m contact patch at 10 m/s).
  road_rise_time: {low: 10 ms, high: 40 ms}
  # Another realisation of the same random-step road.
  seed: {low: 2, high: 3}
  # Damper sizes the paper does not give (models/dampers/parameters.yaml).
  damper.piston_orifice_diameter: 10 %
  damper.accumulator_volume: {low: 0.1 L, high: 0.5 L}
  damper.piston_diameter: 10 %
  damper.rod_diameter: 10 %
metrics:
  - {name: sprung_acceleration, output: sprung_acc, statistic: rms}
  - {name: sprung_acceleration_wk, output: sprung_acc, statistic: wk_rms}
  - {name: suspension_travel, output: susp_travel, statistic: rms}
  - {name: tyre_load, output: tyre_load, statistic: rms}
