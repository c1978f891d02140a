# One side of the roll-plane half car: the suspension spring and the proposed HPD between
# the body's mount and the wheel, the wheel's vertical mass, its tyre and the road under
# it (one track). Values from ../truck/parameters.yaml unless the half car passes its own.
subsystem: half_car_side
include_parameters: ../truck/parameters.yaml
parameters:
  k_s: $k_s_front             # the truck's axle 1
  spring_preload: 0 N         # spring force at zero deflection (negative: pushing the body up)
  bump_height: 50 mm          # 0: a flat track
  bump_length: 0.5 m
  bump_position: 5 m          # from the start: crossed at 0.25 s at 20 m/s
ports:
  body: [spring.b, damper.upper]
  rebound: damper.rebound     # the damper's chambers, for an interconnection
  compression: damper.compression
components:
  spring: {type: translational.spring, stiffness: $k_s, preload: $spring_preload}
  damper: {subsystem: ../dampers/proposed_hpd.yaml}
  wheel: {type: translational.mass, mass: $m_us, gravity: true}
  # The tyre damps its deflection rate, z_us' - z_r' (paper Eq. 19), as the truck's do.
  tyre: {type: vehicle.tyre_vertical, stiffness: $k_us, damping: $c_us, damping_on: relative}
  road: {type: vehicle.road, kind: bump, speed: $speed, bump_height: $bump_height,
         bump_length: $bump_length, bump_position: $bump_position}
connections:
  - [road.y, tyre.road]
  - [road.dy, tyre.road_rate]
  - [tyre.hub, wheel.p, spring.a, damper.lower]
outputs:
  defl: damper.travel
  damper_force: damper.force
  tyre_load: tyre.load_change
  road: road.y
  p_rebound: damper.p_rebound
  p_compression: damper.p_compression
