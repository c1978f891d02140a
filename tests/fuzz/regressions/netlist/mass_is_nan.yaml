components:
  ground: {type: translational.ground}
  body: {type: translational.mass, mass: sqrt(-1) kg}
connections:
  - [ground.p, body.p]
