# Damper with one accumulator, directly on the rebound chamber (paper Fig. 1c).
subsystem: rebound_accumulator_damper
include_parameters: parameters.yaml
ports:
  upper: damper.rod    # to the sprung side: moves +z when the damper extends
  lower: damper.body   # to the unsprung side
  command: ~          # passive: no valve command (the active variants use it)
  rebound: damper.rebound          # the chambers, for an interconnection or a valve
  compression: damper.compression
components:
  damper: {type: hydraulic.cylinder, piston_diameter: $piston_diameter, rod_diameter: $rod_diameter,
           stroke: $stroke, dead_volume_rebound: $dead_volume, dead_volume_compression: $dead_volume,
           p0: $chamber_pressure}
  piston_orifice: {type: hydraulic.orifice, diameter: $piston_orifice_diameter}
  accumulator_upper: {type: hydraulic.accumulator, volume: $accumulator_volume, precharge: $precharge,
                     p0: $accumulator_pressure, gamma: $gamma}
connections:
  - [damper.rebound, piston_orifice.a, accumulator_upper.a]
  - [damper.compression, piston_orifice.b]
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
