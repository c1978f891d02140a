# The damper with an accumulator on its compression chamber (paper Fig. 1b) on the test rig: the rod driven by
# z = amplitude sin(2 pi frequency t), the body fixed. The damper is ../dampers/compression_accumulator.yaml.
model: rig_compression_accumulator
parameters:
  amplitude: 25 mm
  frequency: 3 Hz
components:
  actuator: {type: translational.prescribed_motion, kind: sine, amplitude: $amplitude,
             frequency: $frequency}
  frame: {type: translational.ground}
  damper: {subsystem: ../dampers/compression_accumulator.yaml}
connections:
  - [actuator.p, damper.upper]
  - [frame.p, damper.lower]
outputs:
  displacement: damper.stroke
  velocity: damper.velocity
  force: damper.force
  p_rebound: damper.p_rebound
  p_compression: damper.p_compression
  q_piston: damper.q_piston
  p_gas_compression: damper.p_gas_compression
simulation: {t_end: 2 s, output_interval: 0.25 ms, rtol: 1e-6}
