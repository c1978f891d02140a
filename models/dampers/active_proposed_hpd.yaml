# The proposed hydro-pneumatic damper made active (paper Sec. 4.2, Eqs. 35-40): a 4/3
# servo valve connects a supply (the pump's pressure) and a tank to the two chambers.
# Command u > 0 opens P -> A (rebound chamber) and B -> T: the damper pulls in; u < 0
# pushes it out. u = 0 closes the valve but for its leakage.
subsystem: active_proposed_hpd
include_parameters: parameters.yaml
ports:
  upper: hpd.upper
  lower: hpd.lower
  command: valve.u
  rebound: hpd.rebound          # the chambers, for an interconnection
  compression: hpd.compression
components:
  hpd: {subsystem: proposed_hpd.yaml}
  valve: {type: hydraulic.servo_valve, max_area: $valve_area, natural_frequency: $valve_frequency,
          damping_ratio: $valve_damping}
  supply: {type: hydraulic.pressure_source, pressure: $supply_pressure}
  tank: {type: hydraulic.tank}
connections:
  - [supply.a, valve.P]
  - [tank.a, valve.T]
  - [valve.A, hpd.rebound]
  - [valve.B, hpd.compression]
outputs:
  force: hpd.force
  stroke: hpd.stroke
  travel: hpd.travel
  velocity: hpd.velocity
  p_rebound: hpd.p_rebound
  p_compression: hpd.p_compression
  q_piston: hpd.q_piston
  spool: valve.x
  q_valve_a: valve.flow_A
  q_supply: valve.flow_P
