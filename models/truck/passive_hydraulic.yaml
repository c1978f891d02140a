# The passive 22-DOF truck with hydraulic dampers on the paper's Case 1 road (filtered white
# noise, Eq. 60, class C at 20 m/s), settled on its suspension before the run.
model: truck_passive_hydraulic
include_parameters: parameters.yaml
components:
  # Through-rod hydraulic dampers carry no gas force: the springs take the whole load.
  truck: {subsystem: truck.yaml, damper: hydraulic, road_kind: $road_kind, road_class: $road_class,
          speed: $speed, seed: $seed, steer_angle: $steer_angle, steer_time: $steer_time}
outputs:
  body_ax: truck.body_ax
  body_ay: truck.body_ay
  body_az: truck.body_az
  roll_acc: truck.roll_acc
  pitch_acc: truck.pitch_acc
  yaw_acc: truck.yaw_acc
  roll: truck.roll
  pitch: truck.pitch
  yaw_rate: truck.yaw_rate
  speed: truck.speed
  defl_1: truck.defl_1
  defl_2: truck.defl_2
  defl_3: truck.defl_3
  defl_4: truck.defl_4
  defl_5: truck.defl_5
  defl_6: truck.defl_6
  defl_7: truck.defl_7
  defl_8: truck.defl_8
  defl_vel_1: truck.defl_vel_1
  defl_vel_2: truck.defl_vel_2
  defl_vel_3: truck.defl_vel_3
  defl_vel_4: truck.defl_vel_4
  defl_vel_5: truck.defl_vel_5
  defl_vel_6: truck.defl_vel_6
  defl_vel_7: truck.defl_vel_7
  defl_vel_8: truck.defl_vel_8
  tyre_load_1: truck.tyre_load_1
  tyre_load_2: truck.tyre_load_2
  tyre_load_3: truck.tyre_load_3
  tyre_load_4: truck.tyre_load_4
  tyre_load_5: truck.tyre_load_5
  tyre_load_6: truck.tyre_load_6
  tyre_load_7: truck.tyre_load_7
  tyre_load_8: truck.tyre_load_8
simulation: {t_end: 20 s, output_interval: 5 ms, rtol: 1e-5, start: settle}
