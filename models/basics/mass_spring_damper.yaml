# Free vibration of a mass on a spring and a damper to ground (no gravity).
# Closed form: x(t) = x0 e^(-zeta wn t) (cos wd t + zeta wn / wd sin wd t)
model: mass_spring_damper
parameters:
  m: 1 kg
  k: 100 N/m
  c: 0.4 N*s/m
  x0: 10 mm
components:
  ground: {type: translational.ground}
  spring: {type: translational.spring, stiffness: $k, s0: $x0}
  damper: {type: translational.damper, damping: $c}
  body:   {type: translational.mass, mass: $m, x0: $x0}
connections:
  - [ground.p, spring.a, damper.a]
  - [spring.b, damper.b, body.p]
outputs:
  x: body.x
  v: body.v
  a: body.a
  spring_force: spring.force
simulation: {t_end: 5 s, output_interval: 1 ms, rtol: 1e-8, atol: 1e-10}
