# Quarter car of the paper (Sec. 3.3, Eqs. 18-19): its values.
m_s: 2100 kg        # sprung mass
m_us: 600 kg        # unsprung mass
c_us: 6000 N*s/m    # tyre damping (applied to the hub velocity, see vehicle.tyre_vertical)
k_s: 102600 N/m     # suspension spring, in parallel with the damper
k_us: 180000 N/m    # tyre stiffness
# The paper's road: random steps between -0.1 m and 0.1 m every 0.1 s.
road_min: -0.1 m
road_max: 0.1 m
road_period: 0.1 s
road_rise_time: 0 s  # 0: ideal steps; e.g. 20 ms for a smoothed road
seed: 1
