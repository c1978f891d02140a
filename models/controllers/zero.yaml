# A closed valve: command 0 (an active damper left passive, or a corner not excited).
subsystem: zero_command
ports:
  measurement: ~
  command: zero.y
components:
  zero: {type: signal.constant, value: 0}
outputs:
  command: zero.y
