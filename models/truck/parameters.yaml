# The four-axle truck of the paper (its Abbreviations table), and what it lacks, chosen
# with sources in docs/reproduction.md ("Truck parameters").
m_s: 16000 kg          # paper: sprung mass
m_us: 500 kg           # paper: unsprung mass per wheel
k_s_front: 74000 N/m   # paper: suspension stiffness, axles 1-2
k_s_rear: 82000 N/m    # paper: axles 3-4
k_us: 400000 N/m       # paper: tyre stiffness
c_us: 2000 N*s/m       # chosen: the paper's 100,000 N s/m is a damper's value, not a tyre's
k_ar: 80000 N*m/rad    # paper: anti-roll bar, every axle
half_track: 1.08 m     # paper: 2d = 2160 mm
L1: 2.90 m             # paper: axle 1 ahead of the CG
L3: 1.17 m             # paper: axle 2 ahead of the CG
L4: 1.82 m             # paper: axle 3 behind the CG
L2: 3.20 m             # paper: axle 4 behind the CG
# Body inertias of the loaded 16 t body (the paper gives none), from a stated mass
# distribution (docs/reproduction.md, "Truck body inertias"): Chrono's MAN 10t chassis
# (10,785 kg; 5,238, 43,361, 44,746 kg m^2 about its COM, 2.248 m behind axle 1) with its
# length scaled from its 7.0 m axle spread to the paper's 6.10 m (pitch and yaw x 0.759),
# plus 5,215 kg of payload: dry gravel (1,500 kg/m^3) spread in an 8x4 tipper's 5.6 m x
# 2.3 m body (0.27 m deep), its floor 0.25 m above the chassis COM, the body placed so
# that the CG is where the paper's axle distances put it (centre 1.95 m behind the CG).
inertia_xx: 8090 kg*m^2
inertia_yy: 76400 kg*m^2
inertia_zz: 79200 kg*m^2
mount_height: 0.6 m    # chosen: CG above the suspension mounts and the roll axis
tyre_radius: 0.499 m   # 335/65R22.5 (Chrono's truck tyre data)
longitudinal_stiffness: 190 kN   # same source, per unit slip
cornering_stiffness: 199 kN/rad  # same source
wheel_inertia: 20 kg*m^2          # chosen: truck wheel and tyre
speed: 20 m/s          # chosen: 72 km/h
road_kind: filtered_noise  # the paper's Case 1 road (Eq. 60)
road_class: C          # Gq(n0) = 256e-6 m^3, the paper's "256 x 10^-6"
road_amplitude: 0.01 m # sine road (road_kind: sine, paper Eq. 61): amplitude
road_frequency: 1 Hz   # and frequency; each wheel's phase is a truck parameter
seed: 1
steer_angle: 0 rad     # front-axle steer step (0: straight driving)
steer_time: 1 s
drive_torque: 0 N*m    # chosen: torque on each driven wheel (axles 3-4); 0: coasting
