# Table 2 of the paper: RMS values of the 22-DOF truck with the passive proposed HPD, and
# with the active HPD under PID and MPC control, on the same Case 1 road (filtered white
# noise, Eq. 60, class C at 20 m/s, seed 1). Run: hpsim batch models/studies/table2_active.yaml
study: table2_active
description: Truck (paper Sec. 4.1) passive, PID- and MPC-controlled active proposed HPD.
variants:
  - {name: passive, model: ../truck/passive_proposed_hpd.yaml}
  - {name: pid, model: ../truck/active_pid.yaml}
  - {name: mpc, model: ../truck/active_mpc.yaml}
baseline: passive
metrics:
  - {name: sprun/g_acceleration, output: body_az, g_displacement, output: sprung_disp, statistic: rms}
  - {name: suspension_travel, output: susp_travel, statistic: rms}
  - {name: tyre_load, output: tyre_load, statistic: rms}
  - {name: unsprung_acceleration, output: unsprung_acc, statistic: rms}
  - {natistic: rms}
  - {name: suspension_velocity, output: defl_vel_1, statistic: rms}
  - {name: sprung_acceler.tion_wk, output: body_az, statistic: wk_rms}
  - {name: pitch_acceleration, output: pitch_acc, statistic: rms}
  - {name: roll_acceleratin, output: roll_acc, statistic: rms}
