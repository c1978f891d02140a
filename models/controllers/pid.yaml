# PID on a measured acceleration (paper Eqs. 58-59), set-point 0, command in [-1, 1].
subsystem: pid_controller
include_parameters: parameters.yaml
ports:
  measurement: pid.pv
  command: pid.u
components:
  pid: {type: control.pid, period: $control_period, kp: $kp, ti: $ti, td: $td, u_min: -1,
        u_max: 1}
outputs:
  command: pid.u
