# Roll-plane half car of the truck: one axle's share of the sprung mass on a planar body
# (heave and roll), a spring and the proposed HPD (paper Fig. 3) on each side, the wheels'
# vertical masses and tyres, and a road track under each wheel. `interconnection` names a
# link of ../interconnected/ between the two dampers' chambers: link_none (each damper on
# its own) or link_orifices (left rebound to right compression and left compression to
# right rebound, each through an orifice, as the interconnected truck's axles are).
# Sources (docs/netlist-format.md, "A new layout: the roll-plane half car"):
# ../truck/parameters.yaml for the body, springs, wheels and tyres,
# ../dampers/parameters.yaml for the dampers.
subsystem: half_car
include_parameters: ../truck/parameters.yaml
parameters:
  interconnection: link_none
  m_axle: $m_s / 4                 # the 16 t body shared evenly by the truck's four axles
  inertia_roll: $inertia_xx / 4    # its roll inertia shared the same way
  k_s: $k_s_front                  # axle 1's springs
  bump_height_left: 50 mm          # a one-sided bump: under the left wheel only
  bump_height_right: 0 m
  # Each spring's preload is solved with the static equilibrium so that the springs rest
  # at their installed length (s = 0), carrying what the dampers' gas forces leave; the
  # values here are only the first guess: the springs alone.
  preload_left: -$m_axle * g_n / 2
  preload_right: -$m_axle * g_n / 2
components:
  body: {type: vehicle.planar_body, plane: roll, mass: $m_axle, inertia: $inertia_roll,
         points_y: [$half_track, -$half_track], points_z: [-$mount_height, -$mount_height]}
  left: {subsystem: side.yaml, k_s: $k_s, spring_preload: $preload_left, m_us: $m_us, k_us: $k_us,
         c_us: $c_us, speed: $speed, bump_height: $bump_height_left}
  right: {subsystem: side.yaml, k_s: $k_s, spring_preload: $preload_right, m_us: $m_us,
          k_us: $k_us, c_us: $c_us, speed: $speed, bump_height: $bump_height_right}
  link: {subsystem: ../interconnected/$interconnection.yaml}
connections:
  - [body.z1, left.body]
  - [body.z2, right.body]
  - [left.rebound, link.left_rebound]
  - [left.compression, link.left_compression]
  - [right.rebound, link.right_rebound]
  - [right.compression, link.right_compression]
outputs:
  roll: body.roll
  heave: body.Z
  roll_acc: body.roll_acc
  body_az: body.az
trim:
  unknowns: [preload_left, preload_right]
  targets: {left.spring.s: 0 m, right.spring.s: 0 m}
