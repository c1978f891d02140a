# The proposed hydro-pneumatic damper (paper Fig. 3) on the test rig: the rod driven by
# z = amplitude sin(2 pi frequency t), the body fixed. The damper is ../dampers/proposed_hpd.yaml.
model: rig_proposed_hpd
parameters:
  amplitude: 25 mm
  frequency: 3 Hz
components:
  actuator: {type: translational.prescribed_motion, kind: sine, amplitude: $amplitude,
             frequency: $frequency}
  frame: {type: translational.ground}
  damper: {subsystem: ../dampers/proposed_hpd.yaml}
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
  p_gas_rebound: damper.p_gas_rebound
  p_gas_compression: damper.p_gas_compression
  q_cv1: damper.q_cv1
  q_cv2: damper.q_cv2
  q_cv3: damper.q_cv3
  q_cv4: damper.q_cv4
simulation: {t_end: 2 s, output_interval: 0.25 ms, rtol: 1e-6}
