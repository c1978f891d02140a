# Table 3 of the paper: RMS body accelerations of the truck with standalone dampers and
# with three roll-plane interconnected suspensions, every wheel on the sine input of Case 2
# (Eq. 61, 90-degree phase pattern). Run: hpsim batch models/studies/table3_interconnected.yaml
study: table3_interconnected
description: Truck (no anti-roll bars) standalone proposed HPD vs HIS, HPIS and proposed HPIS.
variants:
  - {name: standalone, model: ../interconnected/standalone.yaml}
  - {name: his, model: ../interconnected/his.yaml}
  - {name: hpis, model: ../interconnected/hpis.yaml}
  - {name: proposed_hpis, model: ../interconnected/proposed_hpis.yaml}
baseline: standalone
settings: {metrics_from: 2 s}
metrics:
  - {name: longitudinal_acceleration, output: body_ax, statistic: rms}
  - {name: lateral_acceleration, output: body_ay, statistic: rms}
  - {name: vertical_acceleration, output: body_az, statistic: rms}
  - {name: roll_acceleration, output: roll_acc, statistic: rms}
  - {name: pitch_acceleration, output: pitch_acc, statistic: rms}
  - {name: yaw_acceleration, output: yaw_acc, statistic: rms}
  - {name: piston_flow_axle1_left, output: q_piston_1, statistic: rms}
