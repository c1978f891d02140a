# The 22-DOF four-axle truck (paper Sec. 4.1, Eqs. 20-34): a 6-DOF body on eight corners
# (wheel vertical and spin DOF each), anti-roll bars on every axle, the two front axles
# steered. Wheels: 1 = axle 1 left, 2 = axle 1 right, ..., 8 = axle 4 right. `damper`
# names the damper subsystem of every corner.
subsystem: truck
include_parameters: parameters.yaml
parameters:
  damper: proposed_hpd
  controller: none                # corner controllers: none, pid or mpc (../controllers)
  interconnection: link_none      # per axle, left-right: link_none, link_orifices, link_hoses
  road_delays: 1                  # 0: every axle sees the road at once (a shaker, Case 2)
  phase_1: 0 rad                  # each wheel's phase on a sine road (Eq. 61)
  phase_2: 0 rad
  phase_3: 0 rad
  phase_4: 0 rad
  phase_5: 0 rad
  phase_6: 0 rad
  phase_7: 0 rad
  phase_8: 0 rad
  right_track_seed_offset: 1000   # right wheels see another track; 0: a symmetric road
  road_coherence: none            # right tracks: none (independent of the left) or isotropic
  # Spring seats: each spring's preload is its stiffness times an installation compression
  # that is linear over the body's plan, level_a + level_b x + level_c y (x forward, y left of
  # the CG, at the spring's corner). The trim below solves level_a, level_b and level_c with
  # the truck at rest, so that the body rests level with the dampers at mid-stroke on
  # average: whatever the dampers' gas forces, the wheels' weights and the tyres' deflections
  # are, the static solution accounts for them (docs/reproduction.md, "Truck at rest").
  # The values here are only the solve's first guess: a rigid, level body on the springs
  # alone (force and pitch balance of k_i (a + b x_i)).
  S0: 2 * $k_s_front + 2 * $k_s_rear
  S1: $k_s_front * ($L1 + $L3) - $k_s_rear * ($L4 + $L2)
  S2: $k_s_front * ($L1^2 + $L3^2) + $k_s_rear * ($L4^2 + $L2^2)
  level_a: ($m_s * g_n / 2) / ($S0 - $S1^2 / $S2)
  level_b: -$level_a * $S1 / $S2
  level_c: 0
  preload_1: -$k_s_front * ($level_a + $level_b * $L1 + $level_c * $half_track)
  preload_2: -$k_s_front * ($level_a + $level_b * $L1 - $level_c * $half_track)
  preload_3: -$k_s_front * ($level_a + $level_b * $L3 + $level_c * $half_track)
  preload_4: -$k_s_front * ($level_a + $level_b * $L3 - $level_c * $half_track)
  preload_5: -$k_s_rear * ($level_a - $level_b * $L4 + $level_c * $half_track)
  preload_6: -$k_s_rear * ($level_a - $level_b * $L4 - $level_c * $half_track)
  preload_7: -$k_s_rear * ($level_a - $level_b * $L2 + $level_c * $half_track)
  preload_8: -$k_s_rear * ($level_a - $level_b * $L2 - $level_c * $half_track)
components:
  body: {type: vehicle.rigid_body, mass: $m_s, inertia_xx: $inertia_xx, inertia_yy: $inertia_yy,
         inertia_zz: $inertia_zz, u0: $speed, carried_mass: 8 * $m_us, z_ports: world,
         acceleration_outputs: true,
         points_x: [$L1, $L1, $L3, $L3, -$L4, -$L4, -$L2, -$L2],
         points_y: [$half_track, -$half_track, $half_track, -$half_track, $half_track, -$half_track, $half_track, -$half_track],
         points_z: [-$mount_height, -$mount_height, -$mount_height, -$mount_height, -$mount_height, -$mount_height, -$mount_height, -$mount_height]}
  corner1: {subsystem: corner.yaml, damper: $damper, controller: $controller, m_us: $m_us, k_us: $k_us, c_us: $c_us, tyre_radius: $tyre_radius, longitudinal_stiffness: $longitudinal_stiffness, cornering_stiffness: $cornering_stiffness, wheel_inertia: $wheel_inertia, speed: $speed, road_kind: $road_kind, road_class: $road_class, road_amplitude: $road_amplitude, road_frequency: $road_frequency, road_phase: $phase_1, k_s: $k_s_front, spring_preload: $preload_1, delay: 0 s, seed: $seed}
  corner2: {subsystem: corner.yaml, damper: $damper, controller: $controller, m_us: $m_us, k_us: $k_us, c_us: $c_us, tyre_radius: $tyre_radius, longitudinal_stiffness: $longitudinal_stiffness, cornering_stiffness: $cornering_stiffness, wheel_inertia: $wheel_inertia, speed: $speed, road_kind: $road_kind, road_class: $road_class, road_amplitude: $road_amplitude, road_frequency: $road_frequency, road_phase: $phase_2, k_s: $k_s_front, spring_preload: $preload_2, delay: 0 s, seed: $seed + $right_track_seed_offset, road_coherence: $road_coherence, partner_seed: $seed, track_spacing: 2 * $half_track}
  corner3: {subsystem: corner.yaml, damper: $damper, controller: $controller, m_us: $m_us, k_us: $k_us, c_us: $c_us, tyre_radius: $tyre_radius, longitudinal_stiffness: $longitudinal_stiffness, cornering_stiffness: $cornering_stiffness, wheel_inertia: $wheel_inertia, speed: $speed, road_kind: $road_kind, road_class: $road_class, road_amplitude: $road_amplitude, road_frequency: $road_frequency, road_phase: $phase_3, k_s: $k_s_front, spring_preload: $preload_3, delay: $road_delays * ($L1 - $L3) / $speed, seed: $seed}
  corner4: {subsystem: corner.yaml, damper: $damper, controller: $controller, m_us: $m_us, k_us: $k_us, c_us: $c_us, tyre_radius: $tyre_radius, longitudinal_stiffness: $longitudinal_stiffness, cornering_stiffness: $cornering_stiffness, wheel_inertia: $wheel_inertia, speed: $speed, road_kind: $road_kind, road_class: $road_class, road_amplitude: $road_amplitude, road_frequency: $road_frequency, road_phase: $phase_4, k_s: $k_s_front, spring_preload: $preload_4, delay: $road_delays * ($L1 - $L3) / $speed, seed: $seed + $right_track_seed_offset, road_coherence: $road_coherence, partner_seed: $seed, track_spacing: 2 * $half_track}
  corner5: {subsystem: corner.yaml, damper: $damper, controller: $controller, m_us: $m_us, k_us: $k_us, c_us: $c_us, tyre_radius: $tyre_radius, longitudinal_stiffness: $longitudinal_stiffness, cornering_stiffness: $cornering_stiffness, wheel_inertia: $wheel_inertia, speed: $speed, road_kind: $road_kind, road_class: $road_class, road_amplitude: $road_amplitude, road_frequency: $road_frequency, road_phase: $phase_5, k_s: $k_s_rear, spring_preload: $preload_5, delay: $road_delays * ($L1 + $L4) / $speed, seed: $seed}
  corner6: {subsystem: corner.yaml, damper: $damper, controller: $controller, m_us: $m_us, k_us: $k_us, c_us: $c_us, tyre_radius: $tyre_radius, longitudinal_stiffness: $longitudinal_stiffness, cornering_stiffness: $cornering_stiffness, wheel_inertia: $wheel_inertia, speed: $speed, road_kind: $road_kind, road_class: $road_class, road_amplitude: $road_amplitude, road_frequency: $road_frequency, road_phase: $phase_6, k_s: $k_s_rear, spring_preload: $preload_6, delay: $road_delays * ($L1 + $L4) / $speed, seed: $seed + $right_track_seed_offset, road_coherence: $road_coherence, partner_seed: $seed, track_spacing: 2 * $half_track}
  corner7: {subsystem: corner.yaml, damper: $damper, controller: $controller, m_us: $m_us, k_us: $k_us, c_us: $c_us, tyre_radius: $tyre_radius, longitudinal_stiffness: $longitudinal_stiffness, cornering_stiffness: $cornering_stiffness, wheel_inertia: $wheel_inertia, speed: $speed, road_kind: $road_kind, road_class: $road_class, road_amplitude: $road_amplitude, road_frequency: $road_frequency, road_phase: $phase_7, k_s: $k_s_rear, spring_preload: $preload_7, delay: $road_delays * ($L1 + $L2) / $speed, seed: $seed}
  corner8: {subsystem: corner.yaml, damper: $damper, controller: $controller, m_us: $m_us, k_us: $k_us, c_us: $c_us, tyre_radius: $tyre_radius, longitudinal_stiffness: $longitudinal_stiffness, cornering_stiffness: $cornering_stiffness, wheel_inertia: $wheel_inertia, speed: $speed, road_kind: $road_kind, road_class: $road_class, road_amplitude: $road_amplitude, road_frequency: $road_frequency, road_phase: $phase_8, k_s: $k_s_rear, spring_preload: $preload_8, delay: $road_delays * ($L1 + $L2) / $speed, seed: $seed + $right_track_seed_offset, road_coherence: $road_coherence, partner_seed: $seed, track_spacing: 2 * $half_track}
  link1: {subsystem: ../interconnected/$interconnection.yaml}
  link2: {subsystem: ../interconnected/$interconnection.yaml}
  link3: {subsystem: ../interconnected/$interconnection.yaml}
  link4: {subsystem: ../interconnected/$interconnection.yaml}
  arb1: {type: vehicle.anti_roll_bar, stiffness: $k_ar, track: 2 * $half_track}
  arb2: {type: vehicle.anti_roll_bar, stiffness: $k_ar, track: 2 * $half_track}
  arb3: {type: vehicle.anti_roll_bar, stiffness: $k_ar, track: 2 * $half_track}
  arb4: {type: vehicle.anti_roll_bar, stiffness: $k_ar, track: 2 * $half_track}
  steering: {type: signal.step, height: $steer_angle, time: $steer_time}
  # Axles 3 and 4 are driven, with the same torque on each wheel.
  drive_command: {type: signal.constant, value: $drive_torque / (1 N*m)}
  drive5: {type: rotational.torque}
  drive6: {type: rotational.torque}
  drive7: {type: rotational.torque}
  drive8: {type: rotational.torque}
connections:
  - [body.z1, corner1.body, arb1.left_body]
  - [corner1.hub, arb1.left_wheel]
  - [body.x1, corner1.x]
  - [body.y1, corner1.y]
  - [body.a1, corner1.acceleration]
  - [body.z2, corner2.body, arb1.right_body]
  - [corner2.hub, arb1.right_wheel]
  - [body.x2, corner2.x]
  - [body.y2, corner2.y]
  - [body.a2, corner2.acceleration]
  - [body.z3, corner3.body, arb2.left_body]
  - [corner3.hub, arb2.left_wheel]
  - [body.x3, corner3.x]
  - [body.y3, corner3.y]
  - [body.a3, corner3.acceleration]
  - [body.z4, corner4.body, arb2.right_body]
  - [corner4.hub, arb2.right_wheel]
  - [body.x4, corner4.x]
  - [body.y4, corner4.y]
  - [body.a4, corner4.acceleration]
  - [body.z5, corner5.body, arb3.left_body]
  - [corner5.hub, arb3.left_wheel]
  - [body.x5, corner5.x]
  - [body.y5, corner5.y]
  - [body.a5, corner5.acceleration]
  - [body.z6, corner6.body, arb3.right_body]
  - [corner6.hub, arb3.right_wheel]
  - [body.x6, corner6.x]
  - [body.y6, corner6.y]
  - [body.a6, corner6.acceleration]
  - [body.z7, corner7.body, arb4.left_body]
  - [corner7.hub, arb4.left_wheel]
  - [body.x7, corner7.x]
  - [body.y7, corner7.y]
  - [body.a7, corner7.acceleration]
  - [body.z8, corner8.body, arb4.right_body]
  - [corner8.hub, arb4.right_wheel]
  - [body.x8, corner8.x]
  - [body.y8, corner8.y]
  - [body.a8, corner8.acceleration]
  - [steering.y, corner1.steer, corner2.steer, corner3.steer, corner4.steer]
  - [drive_command.y, drive5.u, drive6.u, drive7.u, drive8.u]
  - [drive5.p, corner5.drive]
  - [drive6.p, corner6.drive]
  - [drive7.p, corner7.drive]
  - [drive8.p, corner8.drive]
  - [corner1.rebound, link1.left_rebound]
  - [corner1.compression, link1.left_compression]
  - [corner2.rebound, link1.right_rebound]
  - [corner2.compression, link1.right_compression]
  - [corner3.rebound, link2.left_rebound]
  - [corner3.compression, link2.left_compression]
  - [corner4.rebound, link2.right_rebound]
  - [corner4.compression, link2.right_compression]
  - [corner5.rebound, link3.left_rebound]
  - [corner5.compression, link3.left_compression]
  - [corner6.rebound, link3.right_rebound]
  - [corner6.compression, link3.right_compression]
  - [corner7.rebound, link4.left_rebound]
  - [corner7.compression, link4.left_compression]
  - [corner8.rebound, link4.right_rebound]
  - [corner8.compression, link4.right_compression]
outputs:
  body_ax: body.ax
  body_ay: body.ay
  body_az: body.az
  roll_acc: body.roll_acc
  pitch_acc: body.pitch_acc
  yaw_acc: body.yaw_acc
  roll: body.roll
  pitch: body.pitch
  yaw_rate: body.r
  speed: body.u
  defl_1: corner1.defl
  defl_2: corner2.defl
  defl_3: corner3.defl
  defl_4: corner4.defl
  defl_5: corner5.defl
  defl_6: corner6.defl
  defl_7: corner7.defl
  defl_8: corner8.defl
  defl_vel_1: corner1.defl_vel
  defl_vel_2: corner2.defl_vel
  defl_vel_3: corner3.defl_vel
  defl_vel_4: corner4.defl_vel
  defl_vel_5: corner5.defl_vel
  defl_vel_6: corner6.defl_vel
  defl_vel_7: corner7.defl_vel
  defl_vel_8: corner8.defl_vel
  tyre_load_1: corner1.tyre_load
  tyre_load_2: corner2.tyre_load
  tyre_load_3: corner3.tyre_load
  tyre_load_4: corner4.tyre_load
  tyre_load_5: corner5.tyre_load
  tyre_load_6: corner6.tyre_load
  tyre_load_7: corner7.tyre_load
  tyre_load_8: corner8.tyre_load
  tyre_force_1: corner1.tyre_force
  tyre_force_2: corner2.tyre_force
  tyre_force_3: corner3.tyre_force
  tyre_force_4: corner4.tyre_force
  tyre_force_5: corner5.tyre_force
  tyre_force_6: corner6.tyre_force
  tyre_force_7: corner7.tyre_force
  tyre_force_8: corner8.tyre_force
# The body level at rest (pitch and roll zero) and at the height where the dampers are at
# mid-stroke on average: its CG as far below its start height as the tyres deflect on
# average under the truck's weight (the body starts with every damper at mid-stroke on
# undeflected tyres). Trimmed on level ground: a road that starts with a wheel raised (a
# sine's phase) moves the truck in the settle, not its spring seats.
trim:
  unknowns: [level_a, level_b, level_c]
  targets:
    body.pitch: 0 rad
    body.roll: 0 rad
    body.Z: -($m_s + 8 * $m_us) * g_n / (8 * $k_us)
  hold:
    corner1.wheel.road.y: 0
    corner2.wheel.road.y: 0
    corner3.wheel.road.y: 0
    corner4.wheel.road.y: 0
    corner5.wheel.road.y: 0
    corner6.wheel.road.y: 0
    corner7.wheel.road.y: 0
    corner8.wheel.road.y: 0
