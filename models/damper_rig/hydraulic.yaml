# Hydraulic damper (paper Fig. 1a): two chambers and the piston orifice, no accumulator.
# A single-rod damper without a reservoir cannot move (the rod volume would have to be
# absorbed by compressing the oil by several per cent), so this one is a through-rod
# damper: both chambers are annuli of the same piston and rod (docs/reproduction.md).
model: rig_hydraulic
include_parameters: damper_parameters.yaml
components:
  actuator: {type: translational.prescribed_motion, kind: sine, amplitude: $amplitude,
             frequency: $frequency}
  frame: {type: translational.ground}
  damper: {type: hydraulic.cylinder, piston_diameter: $piston_diameter, rod_diameter: $rod_diameter,
           through_rod: true, stroke: $stroke, dead_volume_rebound: $dead_volume,
           dead_volume_compression: $dead_volume, p0: $chamber_pressure}
  piston_orifice: {type: hydraulic.orifice, diameter: $piston_orifice_diameter}
connections:
  - [actuator.p, damper.rod]
  - [frame.p, damper.body]
  - [damper.rebound, piston_orifice.a]
  - [damper.compression, piston_orifice.b]
outputs:
  displacement: damper.z
  velocity: damper.velocity
  force: damper.force
  p_rebound: damper.rebound
  p_compression: damper.compression
  q_piston: piston_orifice.flow
simulation: {t_end: 2 s, output_interval: 0.25 ms, rtol: 1e-6}
