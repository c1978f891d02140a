parameters: {a: $b, b: $c, c: $a}
components:
  ground: {type: translational.ground}
  body: {type: translational.mass, mass: $a}
connections:
  - [ground.p, body.p]
