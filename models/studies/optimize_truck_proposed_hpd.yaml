# The truck's proposed HPD tuned on a smooth road: four damper parameters, the same at all
# eight corners, that minimize the ISO 2631 weighted vertical body acceleration of the
# passive 22-DOF truck on a class B road (the paper's Case 1 road, Eq. 60, at half
# class C's roughness amplitude: Gq(n0) = 64e-6 m^3) at 20 m/s, while the front and rear
# suspension deflections and the front tyre load (RMS) stay within those of the paper's
# values (6.6417 mm, 4.4563 mm and 1.7992 kN: the baseline of the summary, rounded up).
# 10 s, after 1 s: minutes on two cores.
# Run: hpsim optimize models/studies/optimize_truck_proposed_hpd.yaml -o opt_truck
study: optimize_truck_proposed_hpd
kind: optimize
model: ../truck/passive_proposed_hpd.yaml
set: {road_class: B}
variables:
  cracking_pressure:
    {min: 0.1 MPa, max: 3 MPa, scale: log,
     set: [truck.corner1.damper.cracking_pressure, truck.corner2.damper.cracking_pressure, truck.corner3.damper.cracking_pressure, truck.corner4.damper.cracking_pressure, truck.corner5.damper.cracking_pressure, truck.corner6.damper.cracking_pressure, truck.corner7.damper.cracking_pressure, truck.corner8.damper.cracking_pressure]}
  check_valve_gradient:
    {min: 0.2 L/min/bar, max: 5 L/min/bar, scale: log,
     set: [truck.corner1.damper.check_valve_gradient, truck.corner2.damper.check_valve_gradient, truck.corner3.damper.check_valve_gradient, truck.corner4.damper.check_valve_gradient, truck.corner5.damper.check_valve_gradient, truck.corner6.damper.check_valve_gradient, truck.corner7.damper.check_valve_gradient, truck.corner8.damper.check_valve_gradient]}
  accumulator_volume:
    {min: 0.05 L, max: 1 L, scale: log,
     set: [truck.corner1.damper.accumulator_volume, truck.corner2.damper.accumulator_volume, truck.corner3.damper.accumulator_volume, truck.corner4.damper.accumulator_volume, truck.corner5.damper.accumulator_volume, truck.corner6.damper.accumulator_volume, truck.corner7.damper.accumulator_volume, truck.corner8.damper.accumulator_volume]}
  piston_orifice_diameter:
    {min: 1.5 mm, max: 6 mm,
     set: [truck.corner1.damper.piston_orifice_diameter, truck.corner2.damper.piston_orifice_diameter, truck.corner3.damper.piston_orifice_diameter, truck.corner4.damper.piston_orifice_diameter, truck.corner5.damper.piston_orifice_diameter, truck.corner6.damper.piston_orifice_diameter, truck.corner7.damper.piston_orifice_diameter, truck.corner8.damper.piston_orifice_diameter]}
objective: {name: sprung_acceleration_wk, output: body_az, statistic: wk_rms}
constraints:
  - {name: front_deflection, output: defl_1, statistic: rms, max: 6.642 mm}
  - {name: rear_deflection, output: defl_5, statistic: rms, max: 4.457 mm}
  - {name: front_tyre_load, output: tyre_load_1, statistic: rms, max: 1.800 kN}
metrics:
  - {name: sprung_acceleration, output: body_az, statistic: rms}
  - {name: pitch_acceleration, output: pitch_acc, statistic: rms}
  - {name: roll_acceleration, output: roll_acc, statistic: rms}
settings: {t_end: 10 s, metrics_from: 1 s}
algorithm: {name: cobyla, max_evaluations: 50, xtol_rel: 1e-3, initial_step: 0.2}
multistart: 2
