# Hydro-pneumatic damper (paper Fig. 1d): an accumulator directly on each chamber, so the
# gas pressures follow the chamber pressures.
model: rig_hydro_pneumatic
include_parameters: damper_parameters.yaml
components:
  actuator: {type: translational.prescribed_motion, kind: sine, amplitude: $amplitude,
             frequency: $frequency}
  frame: {type: translational.ground}
  damper: {type: hydraulic.cylinder, piston_diameter: $piston_diameter, rod_diameter: $rod_diameter,
           stroke: $stroke, dead_volume_rebound: $dead_volume, dead_volume_compression: $dead_volume,
           p0: $chamber_pressure}
  piston_orifice: {type: hydraulic.orifice, diameter: $piston_orifice_diameter}
  accumulator_upper: {type: hydraulic.accumulator, volume: $accumulator_volume, precharge: $precharge,
                      p0: $accumulator_pressure, gamma: $gamma}
  accumulator_lower: {type: hydraulic.accumulator, volume: $accumulator_volume, precharge: $precharge,
                      p0: $accumulator_pressure, gamma: $gamma}
connections:
  - [actuator.p, damper.rod]
  - [frame.p, damper.body]
  - [damper.rebound, piston_orifice.a, accumulator_upper.a]
  - [damper.compression, piston_orifice.b, accumulator_lower.a]
outputs:
  displacement: damper.z
  velocity: damper.velocity
  force: damper.force
  p_rebound: damper.rebound
  p_compression: damper.compression
  p_gas_rebound: accumulator_upper.gas_pressure
  p_gas_compression: accumulator_lower.gas_pressure
  q_piston: piston_orifice.flow
simulation: {t_end: 2 s, output_interval: 0.25 ms, rtol: 1e-6}
