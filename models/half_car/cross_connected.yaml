# The roll-plane half car (half_car.yaml) with its two proposed HPDs cross-connected
# through two orifices (../interconnected/link_orifices.yaml: left rebound to right
# compression, left compression to right rebound), over a 50 mm bump under the left wheel
# only, started at static equilibrium.
model: half_car_cross_connected
components:
  car: {subsystem: half_car.yaml, interconnection: link_orifices}
outputs:
  roll: car.roll
  heave: car.heave
  roll_acc: car.roll_acc
  body_az: car.body_az
  defl_left: car.left.defl
  defl_right: car.right.defl
  tyre_load_left: car.left.tyre_load
  tyre_load_right: car.right.tyre_load
  q_in1: car.link.q_in1
  q_in2: car.link.q_in2
simulation: {t_end: 2 s, output_interval: 1 ms, rtol: 1e-6, start: equilibrium}
