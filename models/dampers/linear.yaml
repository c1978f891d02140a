# A linear viscous damper with the ports and outputs of the hydraulic damper subsystems,
# so any model can swap it in (`damper: linear`); a zero-rate spring measures the travel.
subsystem: linear_damper
parameters:
  damping: 10000 N*s/m
ports:
  upper: damper.b
  lower: damper.a
  command: ~
  rebound: ~
  compression: ~          # passive: no valve command (the active variants use it)
components:
  damper: {type: translational.damper, damping: $damping}
  gauge: {type: translational.spring, stiffness: 0 N/m}
connections:
  - [damper.b, gauge.b]
  - [damper.a, gauge.a]
outputs:
  force: damper.force
  velocity: damper.velocity
  travel: gauge.travel
  stroke: gauge.s
