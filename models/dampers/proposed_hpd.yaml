# The proposed hydro-pneumatic damper (paper Fig. 3, Eqs. 13-17): each chamber reaches
# its accumulator only through a pair of check valves, so the gas pressure is decoupled
# from the chamber pressure inside the cracking band.
#   cv1: rebound chamber P1 -> upper accumulator LU     cv2: LU -> P1
#   cv3: compression chamber P2 -> lower accumulator LL cv4: LL -> P2
subsystem: proposed_hpd
include_parameters: parameters.yaml
ports:
  upper: damper.rod    # to the sprung side: moves +z when the damper extends
  lower: damper.body   # to the unsprung side
  command: ~           # passive: no valve command (active_proposed_hpd uses it)
  rebound: damper.rebound          # the chambers, for an interconnection or a valve
  compression: damper.compression
components:
  damper: {type: hydraulic.cylinder, piston_diameter: $piston_diameter, rod_diameter: $rod_diameter,
           stroke: $stroke, dead_volume_rebound: $dead_volume, dead_volume_compression: $dead_volume,
           p0: $chamber_pressure}
  piston_orifice: {type: hydraulic.orifice, diameter: $piston_orifice_diameter}
  accumulator_upper: {type: hydraulic.accumulator, volume: $accumulator_volume, precharge: $precharge,
                     p0: $accumulator_pressure, gamma: $gamma}
  accumulator_lower: {type: hydraulic.accumulator, volume: $accumulator_volume, precharge: $precharge,
                     p0: $accumulator_pressure, gamma: $gamma}
  cv1: {type: hydraulic.check_valve, cracking_pressure: $cracking_pressure, gradient: $check_valve_gradient}
  cv2: {type: hydraulic.check_valve, cracking_pressure: $cracking_pressure, gradient: $check_valve_gradient}
  cv3: {type: hydraulic.check_valve, cracking_pressure: $cracking_pressure, gradient: $check_valve_gradient}
  cv4: {type: hydraulic.check_valve, cracking_pressure: $cracking_pressure, gradient: $check_valve_gradient}
connections:
  - [damper.rebound, piston_orifice.a, cv1.a, cv2.b]
  - [damper.compression, piston_orifice.b, cv3.a, cv4.b]
  - [accumulator_upper.a, cv1.b, cv2.a]
  - [accumulator_lower.a, cv3.b, cv4.a]
outputs:
  force: damper.force
  stroke: damper.z
  travel: damper.travel
  velocity: damper.velocity
  p_rebound: damper.rebound
  p_compression: damper.compression
  q_piston: piston_orifice.flow
  q_rebound: damper.flow_rebound
  q_compression: damper.flow_compression
  p_gas_rebound: accumulator_upper.gas_pressure
  p_gas_compression: accumulator_lower.gas_pressure
  q_cv1: cv1.flow
  q_cv2: cv2.flow
  q_cv3: cv3.flow
  q_cv4: cv4.flow
