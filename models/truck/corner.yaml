# One corner of the truck: the suspension spring and damper between the body's mount and
# the wheel. `damper` names a file of ../dampers/ (proposed_hpd, hydraulic, ...).
subsystem: truck_corner
include_parameters: parameters.yaml
parameters:
  damper: proposed_hpd
  k_s: 74000 N/m
  spring_preload: 0 N   # spring force at zero deflection (negative: pushing the body up)
  delay: 0 s
ports:
  body: spring.b
  hub: spring.a
  x: wheel.x
  y: wheel.y
  steer: wheel.steer
components:
  spring: {type: translational.spring, stiffness: $k_s, preload: $spring_preload}
  damper: {subsystem: ../dampers/$damper.yaml}
  wheel: {subsystem: wheel.yaml, delay: $delay, seed: $seed}
connections:
  - [spring.b, damper.upper]
  - [spring.a, damper.lower, wheel.hub]
outputs:
  defl: damper.travel
  defl_vel: damper.velocity
  tyre_load: wheel.tyre_load
  tyre_force: wheel.tyre_force
