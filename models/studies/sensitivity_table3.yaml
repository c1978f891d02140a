# Table 3's sensitivity to the values the paper does not give (docs/reproduction.md,
# "Sensitivity to the assumed parameters"): the truck with the proposed HPIS on the
# Case 2 sine input, each assumed parameter changed alone (10 s, RMS from 2 s, as Table 3).
# Run: hpsim batch models/studies/sensitivity_table3.yaml -o sensitivity_table3
#      hpsim plot tornado sensitivity_table3/summary.csv -o tornado.png
study: sensitivity_table3
kind: sensitivity
description: Proposed HPIS truck; link orifices, body inertias, CG height, sine input.
model: ../interconnected/proposed_hpis.yaml
parameters:
  # The link orifices of all four axles (3 mm, as the piston orifice; 4.24 mm: the
  # published HIS set's port valve).
  interconnect_diameter:
    set: [truck.link1.interconnect_diameter, truck.link2.interconnect_diameter,
          truck.link3.interconnect_diameter, truck.link4.interconnect_diameter]
    low: 2 mm
    high: 4.24 mm
  # The loaded 16 t body's inertias (8090 and 76400 kg m^2, from a stated mass
  # distribution): low, Chrono's unscaled 10.8 t body; high, 30 % above the model's.
  truck.inertia_xx: {low: 5238 kg*m^2, high: 10500 kg*m^2}
  truck.inertia_yy: {low: 43361 kg*m^2, high: 99300 kg*m^2}
  # Height of the CG above the suspension mounts (and the roll axis).
  truck.mount_height: {low: 0.4 m, high: 0.9 m}
  # The sine input of Eq. 61, whose amplitude and frequency the paper does not give.
  # Calibrated to 0.108 m at 1 Hz (models/interconnected/calibrate_sine.py); 0.8 Hz at
  # this amplitude lifts the tyres off.
  sine_amplitude: {low: 0.054 m, high: 0.15 m}
  sine_frequency: {low: 0.9 Hz, high: 1.5 Hz}
metrics:
  - {name: vertical_acceleration, output: body_az, statistic: rms}
  - {name: roll_acceleration, output: roll_acc, statistic: rms}
  - {name: pitch_acceleration, output: pitch_acc, statistic: rms}
  - {name: lateral_acceleration, output: body_ay, statistic: rms}
settings: {metrics_from: 2 s}
