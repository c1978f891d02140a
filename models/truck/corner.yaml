# One corner of the truck: the suspension spring and damper between the body's mount and
# the wheel. `damper` names a file of ../dampers/ (proposed_hpd, hydraulic, ...), and
# `controller` one of ../controllers/ (none, pid, mpc) that drives an active damper's
# valve from the mount's measured vertical acceleration.
subsystem: truck_corner
include_parameters: parameters.yaml
parameters:
  damper: proposed_hpd
  controller: none
  k_s: 74000 N/m
  spring_preload: 0 N   # spring force at zero deflection (negative: pushing the body up)
  delay: 0 s
  road_phase: 0 rad
  road_coherence: none   # the road's two-track coherence with the track of partner_seed
  partner_seed: 0
  track_spacing: 2 * $half_track
ports:
  body: spring.b
  hub: spring.a
  x: wheel.x
  y: wheel.y
  steer: wheel.steer
  drive: wheel.drive
  acceleration: controller.measurement   # the body's vertical acceleration at the mount
  rebound: damper.rebound                # the damper's chambers, for an interconnection
  compression: damper.compression
components:
  spring: {type: translational.spring, stiffness: $k_s, preload: $spring_preload}
  damper: {subsystem: ../dampers/$damper.yaml}
  controller: {subsystem: ../controllers/$controller.yaml}
  # Subsystems do not inherit parameters: everything the wheel uses is passed down.
  wheel: {subsystem: wheel.yaml, delay: $delay, seed: $seed, m_us: $m_us, k_us: $k_us,
          c_us: $c_us, tyre_radius: $tyre_radius, longitudinal_stiffness: $longitudinal_stiffness,
          cornering_stiffness: $cornering_stiffness, wheel_inertia: $wheel_inertia, speed: $speed,
          road_kind: $road_kind, road_class: $road_class, road_amplitude: $road_amplitude,
          road_frequency: $road_frequency, road_phase: $road_phase,
          road_coherence: $road_coherence, partner_seed: $partner_seed,
          track_spacing: $track_spacing}
connections:
  - [spring.b, damper.upper]
  - [spring.a, damper.lower, wheel.hub]
  - [controller.command, damper.command]
outputs:
  defl: damper.travel
  defl_vel: damper.velocity
  tyre_load: wheel.tyre_load
  tyre_force: wheel.tyre_force
