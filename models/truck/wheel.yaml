# One truck wheel: unsprung mass (vertical), wheel spin, slip tyre, and the road under it.
# The wheel's mass along x and y moves with the body: the truck adds it to the body's
# horizontal mass (a mass of its own on the body's imposed x/y nets would raise the DAE's
# index).
subsystem: truck_wheel
include_parameters: parameters.yaml
parameters:
  delay: 0 s           # this axle's road delay: distance behind axle 1 / speed
  road_phase: 0 rad    # this wheel's phase on a sine road (Eq. 61)
  road_coherence: none # none, or isotropic: coherent with the track of partner_seed
  partner_seed: 0      # the other wheel track of the axle (for a right wheel: the left)
  track_spacing: 2 * $half_track
ports:
  hub: wheel.p
  x: tyre.x
  y: tyre.y
  steer: tyre.steer
  drive: spin.p        # drive or brake torque acts here (Eq. 33)
components:
  road: {type: vehicle.road, kind: $road_kind, class: $road_class, speed: $speed, delay: $delay,
         seed: $seed, amplitude: $road_amplitude, frequency: $road_frequency, phase: $road_phase,
         coherence: $road_coherence, partner_seed: $partner_seed, track_spacing: $track_spacing}
  # The tyre damps its deflection rate, z_us' - z_r' (paper Eq. 19).
  tyre: {type: vehicle.tyre, stiffness: $k_us, damping: $c_us, damping_on: relative, radius: $tyre_radius,
         longitudinal_stiffness: $longitudinal_stiffness, cornering_stiffness: $cornering_stiffness}
  wheel: {type: translational.mass, mass: $m_us, gravity: true}
  spin: {type: rotational.inertia, inertia: $wheel_inertia, w0: $speed / $tyre_radius}
connections:
  - [wheel.p, tyre.hub]
  - [road.y, tyre.road]
  - [road.dy, tyre.road_rate]
  - [tyre.spin, spin.p]
outputs:
  tyre_load: tyre.load_change
  tyre_force: tyre.force
  road: road.y
