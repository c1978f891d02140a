# Quarter car (paper Eqs. 18-19) with the proposed HPD (paper Fig. 3), on the paper's
# random-step road, started at static equilibrium.
model: quarter_car_proposed_hpd
include_parameters: parameters.yaml
components:
  road: {type: vehicle.road, kind: random_steps, min: $road_min, max: $road_max,
         period: $road_period, rise_time: $road_rise_time, seed: $seed}
  tyre: {type: vehicle.tyre_vertical, stiffness: $k_us, damping: $c_us, damping_on: $tyre_damping_on}
  wheel: {type: translational.mass, mass: $m_us, gravity: true}
  spring: {type: translational.spring, stiffness: $k_s}
  damper: {subsystem: ../dampers/proposed_hpd.yaml}
  body: {type: translational.mass, mass: $m_s, gravity: true}
connections:
  - [road.y, tyre.road]
  - [road.dy, tyre.road_rate]
  - [tyre.hub, wheel.p, spring.a, damper.lower]
  - [spring.b, damper.upper, body.p]
outputs:
  sprung_acc: body.a
  sprung_disp: body.x
  susp_travel: damper.stroke
  tyre_load: tyre.load_change
  unsprung_acc: wheel.a
  road: road.y
  damper_force: damper.force
  p_rebound: damper.p_rebound
  p_compression: damper.p_compression
  p_gas_rebound: damper.p_gas_rebound
  p_gas_compression: damper.p_gas_compression
  q_cv1: damper.q_cv1
  q_cv2: damper.q_cv2
  q_cv3: damper.q_cv3
  q_cv4: damper.q_cv4
# The spring's preload is what carries the body at rest with the spring at its installed
# length (s = 0), after the damper's static force: solved with the static equilibrium.
trim: {unknowns: [spring.preload], targets: {spring.s: 0 m}}
simulation: {t_end: 20 s, output_interval: 1 ms, rtol: 1e-6, start: equilibrium}
