# The paper's quarter car (parameters.yaml) with a linear damper, driven over one 50 mm
# cosine bump at 10 m/s, its outputs in the units a ride engineer reads: suspension travel
# and road height in mm, tyre load in kN, the body's acceleration in g (an expression
# output: body.a / g_n, dimensionless).
model: quarter_car_bump
include_parameters: parameters.yaml
parameters:
  c_s: 8000 N*s/m   # as linear.yaml
components:
  road: {type: vehicle.road, kind: bump, bump_height: 50 mm, bump_length: 2 m,
         bump_position: 5 m, speed: 10 m/s}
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
  road_mm: {of: road.y, unit: mm}
  travel_mm: {value: body.x - wheel.x, unit: mm}
  tyre_load_kN: {of: tyre.load_change, unit: kN}
  body_acc_g: {value: body.a / g_n}
trim: {unknowns: [spring.preload], targets: {spring.s: 0 m}}
simulation: {t_end: 2 s, output_interval: 1 ms, start: equilibrium}
