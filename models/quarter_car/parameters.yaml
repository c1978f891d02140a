# Quarter car of the paper (Sec. 3.3, Eqs. 18-19): its values.
m_s: 2100 kg        # sprung mass
m_us: 600 kg        # unsprung mass
c_us: 6000 N*s/m    # tyre damping
tyre_damping_on: relative  # the damper acts on z_us' - z_r' as in Eq. 19; hub: on z_us' only
k_s: 102600 N/m     # suspension spring, in parallel with the damper
k_us: 180000 N/m    # tyre stiffness
# The paper's road: random steps between -0.1 m and 0.1 m every 0.1 s.
road_min: -0.1 m
road_max: 0.1 m
road_period: 0.1 s
# Each step rises as a half-cosine over road_rise_time, so the tyre's c_us z_r' stays
# finite: 20 ms, a 0.2 m contact patch crossing the step at 10 m/s (chosen; the paper
# gives no speed). Ideal steps (0 s) need tyre_damping_on: hub.
road_rise_time: 20 ms
seed: 1
