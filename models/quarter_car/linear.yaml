# Quarter car (paper Eqs. 18-19) with a linear spring and damper, on the paper's
# random-step road, started at static equilibrium. On a sine road (--set road.kind=sine)
# it is the closed-form quarter car of tests/test_quarter_car.cpp.
model: quarter_car_linear
include_parameters: parameters.yaml
parameters:
  c_s: 8000 N*s/m   # chosen: about 0.27 of critical damping for the sprung mass
components:
  road: {type: vehicle.road, kind: random_steps, min: $road_min, max: $road_max,
         period: $road_period, rise_time: $road_rise_time, seed: $seed}
  tyre: {type: vehicle.tyre_vertical, stiffness: $k_us, damping: $c_us, damping_on: $tyre_damping_on}
  wheel: {type: translational.mass, mass: $m_us, gravity: true}
  spring: {type: translational.spring, stiffness: $k_s}
  damper: {type: translational.damper, damping: $c_s}
  body: {type: translational.mass, mass: $m_s, gravity: true}
connections:
  - [road.y, tyre.road]
  - [road.dy, tyre.road_rate]
  - [tyre.hub, wheel.p, spring.a, damper.a]
  - [spring.b, damper.b, body.p]
outputs:
  sprung_acc: body.a
  sprung_disp: body.x
  susp_travel: spring.travel
  tyre_load: tyre.load_change
  unsprung_acc: wheel.a
  road: road.y
  road_rate: road.dy
# The spring's preload is what carries the body at rest with the spring at its installed
# length (s = 0), after the damper's static force: solved with the static equilibrium.
trim: {unknowns: [spring.preload], targets: {spring.s: 0 m}}
simulation: {t_end: 20 s, output_interval: 1 ms, rtol: 1e-6, start: equilibrium}
