# HIS: hydraulic dampers (no accumulators), left and right interconnected per axle.
# Paper Case 2 (Sec. 6): no anti-roll bars; every wheel on a sine (Eq. 61), 90 degrees
# ahead on axle 1 right, axle 2 left, axle 3 right and axle 4 left; no road delay
# between axles. The paper gives neither amplitude nor frequency: 1 Hz, near the bounce
# mode, and the amplitude at which the standalone truck has the paper's RMS vertical
# acceleration, 3.37 m/s^2 (calibrate_sine.py; docs/reproduction.md, "Interconnected
# suspensions"). Through-rod dampers carry no static gas force: the
# trim of ../truck/truck.yaml finds spring preloads that carry the whole load.
model: interconnected_his
include_parameters: ../truck/parameters.yaml
parameters:
  sine_amplitude: 0.108 m       # calibrated: standalone RMS vertical 3.37 m/s^2 (calibrate_sine.py)
  sine_frequency: 1 Hz          # near the bounce mode; see docs/reproduction.md
  quarter_turn: pi / 2 * 1 rad
components:
  truck: {subsystem: ../truck/truck.yaml, damper: hydraulic, interconnection: link_orifices, k_ar: 0 N*m/rad,
          road_kind: sine, road_delays: 0, road_amplitude: $sine_amplitude,
          road_frequency: $sine_frequency, phase_2: $quarter_turn, phase_3: $quarter_turn,
          phase_6: $quarter_turn, phase_7: $quarter_turn, speed: $speed, seed: $seed}
outputs:
  body_ax: truck.body_ax
  body_ay: truck.body_ay
  body_az: truck.body_az
  roll_acc: truck.roll_acc
  pitch_acc: truck.pitch_acc
  yaw_acc: truck.yaw_acc
  q_piston_1: truck.corner1.damper.q_piston
  q_compression_1: truck.corner1.damper.q_compression
  q_rebound_1: truck.corner1.damper.q_rebound
  q_piston_2: truck.corner2.damper.q_piston
  q_compression_2: truck.corner2.damper.q_compression
  q_rebound_2: truck.corner2.damper.q_rebound
  q_piston_3: truck.corner3.damper.q_piston
  q_compression_3: truck.corner3.damper.q_compression
  q_rebound_3: truck.corner3.damper.q_rebound
  q_piston_4: truck.corner4.damper.q_piston
  q_compression_4: truck.corner4.damper.q_compression
  q_rebound_4: truck.corner4.damper.q_rebound
  q_piston_5: truck.corner5.damper.q_piston
  q_compression_5: truck.corner5.damper.q_compression
  q_rebound_5: truck.corner5.damper.q_rebound
  q_piston_6: truck.corner6.damper.q_piston
  q_compression_6: truck.corner6.damper.q_compression
  q_rebound_6: truck.corner6.damper.q_rebound
  q_piston_7: truck.corner7.damper.q_piston
  q_compression_7: truck.corner7.damper.q_compression
  q_rebound_7: truck.corner7.damper.q_rebound
  q_piston_8: truck.corner8.damper.q_piston
  q_compression_8: truck.corner8.damper.q_compression
  q_rebound_8: truck.corner8.damper.q_rebound
  q_in1_1: truck.link1.q_in1
  q_in2_1: truck.link1.q_in2
  q_in1_2: truck.link2.q_in1
  q_in2_2: truck.link2.q_in2
  q_in1_3: truck.link3.q_in1
  q_in2_3: truck.link3.q_in2
  q_in1_4: truck.link4.q_in1
  q_in2_4: truck.link4.q_in2
simulation: {t_end: 10 s, output_interval: 5 ms, rtol: 1e-5, start: settle}
